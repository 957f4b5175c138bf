#pragma once
// RFC 9457 problem details: every error the API answers is application/problem+json with type,
// title, status, detail, a stable `code` and, for a bad field, a JSON pointer. Code, status and
// title are the Error's row of the one table (core/error.hpp); nothing here chooses them.
#include <string>
#include <string_view>

#include <boost/beast/http.hpp>

#include "core/error.hpp"

namespace sunroute::api {

namespace http = boost::beast::http;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

// Boost 1.74's Beast has its own string_view; these convert at the boundary.
inline std::string_view to_std(boost::beast::string_view text) {
  return {text.data(), text.size()};
}
inline boost::beast::string_view to_beast(std::string_view text) {
  return {text.data(), text.size()};
}

// The response for `error` (its row's status and codes, its message as the detail, its pointer
// when it has one), in the request's HTTP version and keep-alive.
Response problem_response(const Error& error, unsigned version, bool keep_alive);

}  // namespace sunroute::api
