#include "server/api/problem.hpp"

#include <nlohmann/json.hpp>

namespace sunroute::api {

Response problem_response(const Error& error, unsigned version, bool keep_alive) {
  const ErrorInfo& row = error.info();
  nlohmann::ordered_json body = {
      // about:blank: the title is the HTTP status phrase; `code` is the stable machine name.
      {"type", "about:blank"},
      {"title", row.title},
      {"status", row.http_status},
      {"detail", error.what()},
      {"code", row.problem}};
  if (!error.pointer().empty()) body["pointer"] = error.pointer();
  Response response{static_cast<http::status>(row.http_status), version};
  response.set(http::field::content_type, "application/problem+json");
  response.keep_alive(keep_alive);
  // The detail may quote the request's own bytes (a path, a field): invalid UTF-8 there is
  // replaced rather than thrown about, so a bad request never becomes a 500.
  response.body() = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  response.prepare_payload();
  return response;
}

}  // namespace sunroute::api
