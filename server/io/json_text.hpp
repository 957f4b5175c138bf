#pragma once
// JSON text for answers that may quote a request's own bytes (an id, a parse error's "last
// read"): invalid UTF-8 in a string becomes U+FFFD instead of an exception, so that a bad input
// is never answered as an internal error.
#include <string>

#include <nlohmann/json.hpp>

namespace sunroute::io {

template <class Json>
std::string json_text(const Json& value, int indent = -1) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace sunroute::io
