#include "server/api/router.hpp"

#include <charconv>
#include <set>

#include "server/api/memory.hpp"

namespace sunroute::api {
namespace {

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t slash = std::min(path.find('/', start), path.size());
    parts.emplace_back(path.substr(start, slash - start));
    start = slash + 1;
  }
  if (!parts.empty() && parts.back().empty()) parts.pop_back();  // "/a/" is "/a"
  return parts;
}

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decode(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '+') {
      out += ' ';
    } else if (text[i] == '%' && i + 2 < text.size() && hex(text[i + 1]) >= 0 &&
               hex(text[i + 2]) >= 0) {
      out += static_cast<char>(hex(text[i + 1]) * 16 + hex(text[i + 2]));
      i += 2;
    } else {
      out += text[i];
    }
  }
  return out;
}

bool match(const std::vector<std::string>& pattern, const std::vector<std::string>& parts,
           std::map<std::string, std::string>& names) {
  if (pattern.size() != parts.size()) return false;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (pattern[i].size() > 2 && pattern[i].front() == '{' && pattern[i].back() == '}') {
      if (parts[i].empty()) return false;
      names[pattern[i].substr(1, pattern[i].size() - 2)] = decode(parts[i]);
    } else if (pattern[i] != parts[i]) {
      return false;
    }
  }
  return true;
}

void add_cors(Response& response) {
  response.set(http::field::access_control_allow_origin, "*");
  response.set(http::field::access_control_expose_headers, "Location, Content-Disposition");
}

}  // namespace

std::string Call::param(const std::string& name, const std::string& fallback) const {
  const auto found = query.find(name);
  return found == query.end() ? fallback : found->second;
}

std::int64_t Call::count(const std::string& name, std::int64_t fallback, std::int64_t most) const {
  const std::string text = param(name);
  if (text.empty()) return fallback;
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 0 || value > most)
    fail(ErrorCode::invalid_argument, name + " is a whole number from 0 to " + std::to_string(most),
         name);
  return value;
}

std::int64_t Call::id(const std::string& name) const {
  const std::string& text = path.at(name);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value <= 0)
    fail(ErrorCode::not_found, "no " + name + " \"" + text + "\"");
  return value;
}

std::pair<std::string, std::map<std::string, std::string>> split_target(std::string_view target) {
  const std::size_t question = target.find('?');
  std::map<std::string, std::string> query;
  if (question != std::string_view::npos) {
    std::string_view rest = target.substr(question + 1);
    while (!rest.empty()) {
      const std::size_t amp = std::min(rest.find('&'), rest.size());
      const std::string_view pair = rest.substr(0, amp);
      const std::size_t equals = pair.find('=');
      if (!pair.empty())
        query[decode(pair.substr(0, equals))] =
            equals == std::string_view::npos ? "" : decode(pair.substr(equals + 1));
      rest = amp < rest.size() ? rest.substr(amp + 1) : std::string_view{};
    }
  }
  return {std::string(target.substr(0, question)), std::move(query)};
}

void Router::add(http::verb method, std::string pattern, RouteHandler handler) {
  routes_.push_back({method, pattern, split_path(pattern), std::move(handler)});
}

std::vector<std::string> Router::patterns() const {
  std::vector<std::string> out;
  for (const Route& route : routes_)
    if (out.empty() || out.back() != route.pattern) out.push_back(route.pattern);
  return out;
}

std::string Router::route_of(std::string_view target) const {
  const auto parts = split_path(split_target(target).first);
  for (const Route& route : routes_) {
    std::map<std::string, std::string> names;
    if (match(route.parts, parts, names)) return route.pattern;
  }
  return "";
}

Response Router::operator()(const Request& request) const {
  // Whatever the handler freed (a search's labels, an import's features), given back to the
  // system once the answer is made, above a threshold and now and then (server/api/memory.hpp).
  struct GiveBack {
    ~GiveBack() { give_back_memory_now_and_then(); }
  } give_back;
  const unsigned version = request.version();
  const bool keep_alive = request.keep_alive();
  Response response;
  try {
    auto [path, query] = split_target(to_std(request.target()));
    const auto parts = split_path(path);
    std::set<std::string> allowed;
    for (const Route& route : routes_) {
      std::map<std::string, std::string> names;
      if (!match(route.parts, parts, names)) continue;
      allowed.insert(std::string(http::to_string(route.method)));
      if (route.method == request.method() ||
          (request.method() == http::verb::head && route.method == http::verb::get)) {
        const Call call{request, std::move(names), std::move(query), route.pattern};
        response = route.handler(call);
        if (request.method() == http::verb::head) response.body().clear();
        add_cors(response);
        return response;
      }
    }
    if (allowed.empty()) fail(ErrorCode::not_found, "no resource at " + path);
    std::string allow;
    for (const std::string& method : allowed)
      allow += (allow.empty() ? "" : ", ") + method;
    allow += ", OPTIONS";
    if (request.method() == http::verb::options) {  // a CORS preflight
      response = Response{http::status::no_content, version};
      response.keep_alive(keep_alive);
      response.set(http::field::allow, allow);
      response.set(http::field::access_control_allow_methods, allow);
      response.set(http::field::access_control_allow_headers, "Content-Type");
      response.set(http::field::access_control_max_age, "86400");
      add_cors(response);
      return response;
    }
    response = problem_response(Error(ErrorCode::method_not_allowed,
                                      std::string(request.method_string()) + " is not allowed on " +
                                          path + " (allowed: " + allow + ")"),
                                version, keep_alive);
    response.set(http::field::allow, allow);
  } catch (const Error& error) {
    // A 5xx of the table (a corrupt database, a bug) shows no detail: it goes to the log. A 503
    // (unavailable, busy) is no fault of ours to hide: its detail tells the client what to do.
    if (error.info().http_status >= 500 && error.info().http_status != 503) {
      if (internal_errors) internal_errors(error.what());
      response = problem_response(Error(error.code(), "internal error"), version, keep_alive);
    } else {
      response = problem_response(error, version, keep_alive);
    }
  } catch (const std::exception& error) {
    if (internal_errors) internal_errors(error.what());
    response = problem_response(Error(ErrorCode::internal, "internal error"), version, keep_alive);
  }
  add_cors(response);
  return response;
}

Response json_response(const Request& request, const std::string& body, http::status status,
                       std::string_view content_type) {
  Response response{status, request.version()};
  response.set(http::field::content_type, to_beast(content_type));
  response.keep_alive(request.keep_alive());
  response.body() = body;
  response.prepare_payload();
  return response;
}

Response no_content(const Request& request) {
  Response response{http::status::no_content, request.version()};
  response.keep_alive(request.keep_alive());
  response.prepare_payload();
  return response;
}

}  // namespace sunroute::api
