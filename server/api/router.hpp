#pragma once
// Requests to handlers by method and path pattern ("/api/v1/maps/{id}"), as a pure function:
// 404 for an unknown path, 405 with Allow for a known path and another method, OPTIONS answered
// for CORS preflights, and CORS headers on every answer, errors included.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "server/api/problem.hpp"

namespace sunroute::api {

// What a handler gets besides the request: the path's {names}, the query's parameters.
struct Call {
  const Request& request;
  std::map<std::string, std::string> path;
  std::map<std::string, std::string> query;
  std::string route;  // the pattern that matched, for metrics and logs
  // The query parameter, or `fallback`.
  std::string param(const std::string& name, const std::string& fallback = "") const;
  // The query parameter `name` as a whole number in [0, most], or `fallback` when absent;
  // anything else answers 400 InvalidOptions naming it.
  std::int64_t count(const std::string& name, std::int64_t fallback, std::int64_t most) const;
  // The path parameter `name` as a positive integer id; anything else answers 404 NotFound.
  std::int64_t id(const std::string& name) const;
};

using RouteHandler = std::function<Response(const Call&)>;

class Router {
 public:
  void add(http::verb method, std::string pattern, RouteHandler handler);
  // Never throws: a handler's Error becomes its problem response; anything else, and an Error
  // whose row is a 500, is answered "internal error" (the message goes to `internal_errors`).
  Response operator()(const Request& request) const;
  // The pattern that `target` matches ("" for none), for metrics labels.
  std::string route_of(std::string_view target) const;
  std::vector<std::string> patterns() const;
  std::function<void(const std::string&)> internal_errors;

 private:
  struct Route {
    http::verb method;
    std::string pattern;
    std::vector<std::string> parts;
    RouteHandler handler;
  };
  std::vector<Route> routes_;
};

// Splits "/a/b?x=1&y=%20" into the path and its decoded query parameters.
std::pair<std::string, std::map<std::string, std::string>> split_target(std::string_view target);

// A JSON response (200 unless given), keep-alive and version as the request's.
Response json_response(const Request& request, const std::string& body,
                       http::status status = http::status::ok,
                       std::string_view content_type = "application/json");

// 204 No Content for `request` (a DELETE done).
Response no_content(const Request& request);

}  // namespace sunroute::api
