// Fuzz target http_request: the bytes a client sends on one connection, read as
// http::detail::Session reads them, without a socket: Beast's request parser under the
// server's header limit, the framing checks of server/http/framing.cpp (request smuggling,
// Host), the body limit decided from the header, 100-continue, then the request answered by
// the API's Router (api/router.cpp: path patterns, query decoding, JSON bodies by
// api::json_body, problem answers) and the answer framed (detail::frame) and serialized.
// Pipelined requests are read one after the other while the connection stays open.
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "fuzz/fuzz_support.hpp"
#include "server/api/json_body.hpp"
#include "server/api/router.hpp"
#include "server/http/framing.hpp"
#include "server/http/server.hpp"

namespace {

using namespace sunroute;
namespace bhttp = boost::beast::http;

constexpr const char* kTarget = "http_request";
constexpr std::size_t kMaxRequests = 16;  // per input: pipelining, not a loop
// The API's default bounds (server/api/api.hpp): JSON bodies and map uploads.
constexpr std::uint64_t kJsonBodyLimit = 1024 * 1024;
constexpr std::uint64_t kUploadBodyLimit = 64 * 1024 * 1024;

// A router with the shapes of the API's routes; each handler reads what the real one reads
// from the request before it does its work (ids, query parameters, the JSON body).
const api::Router& router() {
  static const api::Router built = [] {
    api::Router r;
    using bhttp::verb;
    // The query's decoded bytes are not UTF-8 necessarily: text, not JSON, is what echoes them.
    auto echo = [](const api::Call& call) {
      std::string answer = call.route;
      for (const auto& [key, value] : call.query)
        answer += "\n" + key + "=" + value;
      return api::json_response(call.request, answer, bhttp::status::ok, "text/plain");
    };
    r.add(verb::get, "/health", echo);
    r.add(verb::get, "/api/v1/maps", echo);
    r.add(verb::post, "/api/v1/maps", [](const api::Call& call) {
      if (call.request.body().empty()) fail(ErrorCode::bad_request, "the upload is empty");
      return api::json_response(call.request, call.param("name", "upload"), bhttp::status::created);
    });
    r.add(verb::get, "/api/v1/maps/{map}", [](const api::Call& call) {
      return api::json_response(call.request, std::to_string(call.id("map")));
    });
    auto with_body = [](const api::Call& call) {
      (void)call.id("map");
      return api::json_response(call.request, api::json_body(call).dump(), bhttp::status::created);
    };
    r.add(verb::post, "/api/v1/maps/{map}/routes", with_body);
    r.add(verb::post, "/api/v1/maps/{map}/routes/compare", with_body);
    r.add(verb::post, "/api/v1/maps/{map}/missions", with_body);
    r.add(verb::post, "/api/v1/solve", [](const api::Call& call) {
      return api::json_response(call.request, api::json_body(call).dump());
    });
    r.add(verb::get, "/api/v1/routes/{route}", [](const api::Call& call) {
      return api::json_response(call.request,
                                std::to_string(call.id("route")) + call.param("f", "geojson"));
    });
    r.add(verb::get, "/ogcapi/collections/{collection}/items", echo);
    r.internal_errors = [](const std::string& message) {
      fuzz::check(false, kTarget, "the router answered 500: " + message);
    };
    return r;
  }();
  return built;
}

// As Api::body_limit: uploads may be larger than JSON bodies.
std::uint64_t body_limit(const bhttp::request_header<>& header) {
  const std::string_view target(header.target().data(), header.target().size());
  const std::string_view path = target.substr(0, target.find('?'));
  return header.method() == bhttp::verb::post && path == "/api/v1/maps" ? kUploadBodyLimit
                                                                        : kJsonBodyLimit;
}

// Feeds the parser what is buffered. False when the input ends before the parser is where it
// must be, or on an error (the session answers 400, 413 or 431, or closes).
bool feed(bhttp::request_parser<bhttp::string_body>& parser, boost::beast::flat_buffer& buffer,
          bool header_only) {
  for (;;) {
    if (header_only ? parser.is_header_done() : parser.is_done()) return true;
    if (buffer.size() == 0) {
      // The input ended: Beast's read would see end_of_stream. A body without a length ends
      // there (put_eof), anything else is the client leaving.
      boost::beast::error_code eof;
      parser.put_eof(eof);
      return !eof && (header_only ? parser.is_header_done() : parser.is_done());
    }
    boost::beast::error_code ec;
    std::size_t used = 0;
    try {
      used = parser.put(buffer.data(), ec);
    } catch (const std::length_error&) {
      // Beast 1.74 throws this for a chunked trailer field over 64 KiB; server.cpp's I/O loop
      // catches it and closes only that connection (docs/HTTP-SERVER.md). Known, handled.
      return false;
    }
    buffer.consume(used);
    if (ec == bhttp::error::need_more && used > 0) continue;
    if (ec) return false;  // an error, or need_more with nothing more to come
  }
}

void one_connection(std::string_view bytes) {
  if (bytes.empty()) return;  // the client connected and left
  boost::beast::flat_buffer buffer;
  auto space = buffer.prepare(bytes.size());
  std::memcpy(space.data(), bytes.data(), bytes.size());
  buffer.commit(bytes.size());
  for (std::size_t n = 0; n < kMaxRequests && buffer.size() > 0; ++n) {
    bhttp::request_parser<bhttp::string_body> parser;
    parser.header_limit(http::Config{}.header_limit);
    parser.body_limit(std::numeric_limits<std::uint64_t>::max());
    if (!feed(parser, buffer, true)) return;
    const bhttp::request_header<>& header = parser.get();
    if (http::detail::framing_problem(header)) return;  // 400 and close
    const std::uint64_t limit = body_limit(header);
    if (const auto length = parser.content_length(); length && *length > limit) return;  // 413
    parser.body_limit(limit);
    (void)http::detail::expects_continue(header);
    if (!feed(parser, buffer, false)) return;
    const http::Request request = parser.release();
    http::Response response = router()(request);
    const bool keep_alive = request.keep_alive() && !http::detail::asks_to_close(response);
    response.version(request.version());
    response.keep_alive(keep_alive);
    http::detail::frame(response, request.method() == bhttp::verb::head);
    std::ostringstream written;
    written << response;
    if (!keep_alive) return;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run_input(kTarget, [&] { one_connection(fuzz::as_text(data, size)); });
  return 0;
}
