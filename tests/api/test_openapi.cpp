// GET /openapi.json (server/api/openapi.json) kept true: the document is OpenAPI 3.0, every path
// and method it documents answers through the real API with a status (and media type) it
// documents, its examples are accepted, and every route the router has is documented.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "geo/import.hpp"
#include "server/api/api.hpp"
#include "server/api/openapi.hpp"
#include "server/io/map_json.hpp"
#include "tests/api/api_fixture.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;
namespace http = boost::beast::http;

struct Fixture : ApiFixture {
  Fixture() { REQUIRE(city == 1); }
};

json document() {
  return json::parse(api::openapi_json());
}

// The object a {"$ref": "#/..."} names, or `node` itself.
const json& resolve(const json& doc, const json& node) {
  if (!node.is_object() || !node.contains("$ref")) return node;
  const std::string ref = node["$ref"].get<std::string>();
  REQUIRE(ref.rfind("#/", 0) == 0);
  const json::json_pointer pointer(ref.substr(1));
  INFO(ref);
  REQUIRE(doc.contains(pointer));
  return resolve(doc, doc.at(pointer));
}

// Every "$ref" anywhere in the document.
void collect_refs(const json& node, std::vector<std::string>& refs) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (key == "$ref" && value.is_string())
        refs.push_back(value.get<std::string>());
      else
        collect_refs(value, refs);
    }
  } else if (node.is_array()) {
    for (const json& value : node)
      collect_refs(value, refs);
  }
}

// The {names} of a path template.
std::vector<std::string> template_names(const std::string& path) {
  std::vector<std::string> names;
  for (std::size_t open = path.find('{'); open != std::string::npos;
       open = path.find('{', open + 1))
    names.push_back(path.substr(open + 1, path.find('}', open) - open - 1));
  return names;
}

// The path parameters declared for an operation (on the path or on the operation).
std::set<std::string> path_parameters(const json& doc, const json& item, const json& operation) {
  std::set<std::string> names;
  for (const json* list : {&item, &operation}) {
    if (!list->contains("parameters")) continue;
    for (const json& entry : list->at("parameters")) {
      const json& parameter = resolve(doc, entry);
      if (parameter["in"] == "path") {
        CHECK(parameter["required"] == true);
        names.insert(parameter["name"].get<std::string>());
      }
    }
  }
  return names;
}

const std::vector<std::string> kMethods{"get",     "put",  "post",  "delete",
                                        "options", "head", "patch", "trace"};

std::string upper(std::string text) {
  for (char& c : text)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

http::verb verb_of(const std::string& method) {
  return http::string_to_verb(upper(method));
}

// The methods of an Allow header ("GET, POST, OPTIONS").
std::set<std::string> allowed(std::string_view allow) {
  std::set<std::string> methods;
  std::size_t start = 0;
  while (start < allow.size()) {
    const std::size_t comma = std::min(allow.find(',', start), allow.size());
    std::string method(allow.substr(start, comma - start));
    method.erase(0, method.find_first_not_of(' '));
    method.erase(method.find_last_not_of(' ') + 1);
    if (!method.empty()) methods.insert(method);
    start = comma + 1;
  }
  return methods;
}

// A documented media type matches the answer's Content-Type as it is, or without parameters.
bool media_type_documented(const json& content, const std::string& type) {
  return content.contains(type) || content.contains(type.substr(0, type.find(';')));
}

std::string substitute(const std::string& path, const std::map<std::string, std::string>& ids) {
  std::string out = path;
  for (const std::string& name : template_names(path)) {
    INFO(path << ": no test value for {" << name << "}");
    REQUIRE(ids.count(name));
    const std::string placeholder = "{" + name + "}";
    out.replace(out.find(placeholder), placeholder.size(), ids.at(name));
  }
  return out;
}

}  // namespace

TEST_CASE("GET /openapi.json is a valid OpenAPI 3.0 document") {
  const Fixture f;
  const auto answer = f.call(http::verb::get, "/openapi.json");
  REQUIRE(answer.result_int() == 200);
  CHECK(answer[http::field::content_type] == "application/vnd.oai.openapi+json;version=3.0");
  CHECK(answer[http::field::access_control_allow_origin] == "*");
  const json doc = body_of(answer);
  CHECK(doc == document());
  REQUIRE(doc["openapi"].is_string());
  CHECK(doc["openapi"].get<std::string>().rfind("3.0.", 0) == 0);
  CHECK(doc["info"]["title"] == "sunroute");
  const json info = body_of(f.call(http::verb::get, "/api/v1/info"));
  CHECK(doc["info"]["version"] == info["version"]);
  REQUIRE(doc["paths"].is_object());
  REQUIRE(doc["components"]["schemas"].is_object());

  SECTION("every $ref resolves") {
    std::vector<std::string> refs;
    collect_refs(doc, refs);
    CHECK(refs.size() > 100);
    for (const std::string& ref : refs) {
      INFO(ref);
      REQUIRE(ref.rfind("#/", 0) == 0);
      CHECK(doc.contains(json::json_pointer(ref.substr(1))));
    }
  }
  SECTION("every path parameter is declared, every operation has an id and responses") {
    std::set<std::string> ids;
    for (const auto& [path, item] : doc["paths"].items()) {
      const std::vector<std::string> names = template_names(path);
      for (const auto& [method, operation] : item.items()) {
        if (method == "parameters") continue;
        INFO(method << " " << path);
        REQUIRE(std::find(kMethods.begin(), kMethods.end(), method) != kMethods.end());
        CHECK(path_parameters(doc, item, operation) ==
              std::set<std::string>(names.begin(), names.end()));
        REQUIRE(operation["operationId"].is_string());
        CHECK(ids.insert(operation["operationId"].get<std::string>()).second);
        REQUIRE(operation["responses"].is_object());
        CHECK(operation["responses"].contains("default"));
      }
    }
  }
  SECTION("the problem codes are the API's") {
    const json& code = doc["components"]["schemas"]["Problem"]["properties"]["code"];
    std::set<std::string> codes;  // the table's problem codes, each once
    for (const ErrorInfo& row : kErrorTable)
      codes.emplace(row.problem);
    const std::set<std::string> documented = code["enum"].get<std::set<std::string>>();
    CHECK(documented == codes);
    CHECK(code["enum"].size() == documented.size());
    const json& required = doc["components"]["schemas"]["Problem"]["required"];
    CHECK(required == json({"type", "title", "status", "detail", "code"}));
  }
}

TEST_CASE("every documented path and method answers as documented") {
  const Fixture f;
  const json doc = document();
  // Real ids: the sample city is map 1; a route planned first; a place and feature it has.
  const auto created =
      f.call(http::verb::post, "/api/v1/maps/1/routes",
             R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00","charging":"static"})");
  REQUIRE(created.result_int() == 201);
  const std::string location(created[http::field::location]);
  REQUIRE(location.rfind("/api/v1/routes/", 0) == 0);
  // A mission and a simulation, for the paths that name one.
  const auto mission = f.call(http::verb::post, "/api/v1/maps/1/missions",
                              R"({"id":"first","to":"P0251","release":"2025-03-20T07:30:00"})");
  REQUIRE(mission.result_int() == 201);
  const std::string mission_location(mission[http::field::location]);
  const auto simulation = f.call(http::verb::post, "/api/v1/maps/1/simulations",
                                 R"({"generate":{"count":1},"charging":"static"})");
  REQUIRE(simulation.result_int() == 202);
  const std::string simulation_location(simulation[http::field::location]);
  const std::map<std::string, std::string> ids{
      {"map", "1"},
      {"place", "P0250"},
      {"route", location.substr(15)},
      {"collection", "map-1-landing-places"},
      {"feature", "P0001"},
      {"mission", mission_location.substr(mission_location.rfind('/') + 1)},
      {"simulation", simulation_location.substr(simulation_location.rfind('/') + 1)},
      {"profile", "x6"}};  // POST /api/v1/uav-profiles's example stores it, before its path

  struct Operation {
    std::string method, path, target;
    const json* spec;
  };
  std::vector<Operation> operations;
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, operation] : item.items())
      if (method != "parameters")
        operations.push_back({method, path, substitute(path, ids), &operation});
  // A DELETE removes what the other operations use: those go last.
  std::stable_partition(operations.begin(), operations.end(),
                        [](const Operation& op) { return op.method != "delete"; });
  REQUIRE(operations.size() >= 23);

  for (const Operation& op : operations) {
    INFO(upper(op.method) << " " << op.target << " (" << op.path << ")");
    // The documented JSON example when there is one (it must be accepted), else no body.
    std::string body;
    if (op.spec->contains("requestBody")) {
      const json& content = resolve(doc, (*op.spec)["requestBody"])["content"];
      if (content.contains("application/json") && content["application/json"].contains("example"))
        body = content["application/json"]["example"].dump();
    }
    const auto answer = f.call(verb_of(op.method), op.target, body);
    const unsigned status = answer.result_int();
    INFO("status " << status << ": " << answer.body().substr(0, 300));
    CHECK(status != 404);
    CHECK(status != 405);
    const json& responses = (*op.spec)["responses"];
    REQUIRE(responses.contains(std::to_string(status)));
    if (!body.empty()) CHECK(status / 100 == 2);
    const json& documented = resolve(doc, responses[std::to_string(status)]);
    const std::string type(answer[http::field::content_type]);
    if (documented.contains("content")) {
      INFO("Content-Type " << type);
      CHECK(media_type_documented(documented["content"], type));
    } else {
      CHECK(answer.body().empty());
    }
    if (documented.contains("headers") && documented["headers"].contains("Location"))
      CHECK(!answer[http::field::location].empty());
    if (status >= 400) {
      CHECK(type == "application/problem+json");
      const json problem = body_of(answer);
      const json& codes = doc["components"]["schemas"]["Problem"]["properties"]["code"]["enum"];
      CHECK(std::find(codes.begin(), codes.end(), problem["code"]) != codes.end());
      CHECK(problem["status"] == status);
    }
  }
}

TEST_CASE("each path's methods are the router's: Allow lists exactly the documented ones") {
  const Fixture f;
  const json doc = document();
  const std::map<std::string, std::string> ids{
      {"map", "1"},         {"place", "P0250"},
      {"route", "1"},       {"collection", "map-1-landing-places"},
      {"feature", "P0001"}, {"mission", "1"},
      {"simulation", "1"},  {"profile", "paper-2022"}};
  for (const auto& [path, item] : doc["paths"].items()) {
    INFO(path);
    std::set<std::string> methods{"OPTIONS"};
    for (const auto& [method, operation] : item.items())
      if (method != "parameters") methods.insert(upper(method));
    const auto preflight = f.call(http::verb::options, substitute(path, ids));
    CHECK(preflight.result_int() == 204);
    CHECK(allowed(api::to_std(preflight[http::field::allow])) == methods);
    // Another method on the path: 405 with the same Allow (as components/responses says).
    const auto wrong = f.call(http::verb::put, substitute(path, ids));
    if (!methods.count("PUT")) {
      CHECK(wrong.result_int() == 405);
      CHECK(allowed(api::to_std(wrong[http::field::allow])) == methods);
    }
  }
  CHECK(doc["components"]["responses"].contains("MethodNotAllowed"));
}

TEST_CASE("every route the router has is documented") {
  const Fixture f;
  const json doc = document();
  const std::vector<std::string> patterns = f.api.router().patterns();
  REQUIRE(patterns.size() >= 20);
  for (const std::string& pattern : patterns) {
    INFO(pattern);
    CHECK(doc["paths"].contains(pattern));
  }
  // and nothing else: every documented path is a pattern.
  for (const auto& [path, item] : doc["paths"].items()) {
    INFO(path);
    CHECK(std::find(patterns.begin(), patterns.end(), path) != patterns.end());
  }
}

}  // namespace sunroute::test
