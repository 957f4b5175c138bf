#include "server/api/problem.hpp"

#include <nlohmann/json.hpp>

#include "server/io/json_text.hpp"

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
  // The detail may quote the request's own bytes (a path, a field): see json_text.
  response.body() = io::json_text(body) + "\n";
  response.prepare_payload();
  return response;
}

}  // namespace sunroute::api
