#include "tests/api/api_fixture.hpp"

#include <catch2/catch.hpp>

#include "geo/import.hpp"
#include "server/io/map_json.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {

namespace http = boost::beast::http;

std::int64_t insert_sample_city(db::Database& database) {
  geo::ImportResult imported = geo::import_map({sample_city("phoenix.gpkg")}, {});
  const auto summary = io::import_and_partition(imported);
  return database.insert_map(imported.map, summary.dump());
}

api::Request request_to(http::verb method, const std::string& target, const std::string& body,
                        const std::string& content_type) {
  api::Request request{method, target, 11};
  request.set(http::field::host, "test");
  if (!body.empty()) request.set(http::field::content_type, content_type);
  request.body() = body;
  request.prepare_payload();
  return request;
}

nlohmann::json body_of(const api::Response& response) {
  return nlohmann::json::parse(response.body());
}

void require_problem(const api::Response& response, unsigned status, const std::string& code,
                     const std::string& pointer) {
  INFO(response.body());
  REQUIRE(response.result_int() == status);
  CHECK(response[http::field::content_type] == "application/problem+json");
  CHECK(response[http::field::access_control_allow_origin] == "*");
  const nlohmann::json problem = body_of(response);
  CHECK(problem["status"] == status);
  CHECK(problem["code"] == code);
  CHECK(problem.contains("title"));
  CHECK(problem.contains("detail"));
  if (!pointer.empty()) CHECK(problem["pointer"] == pointer);
}

ApiFixture::ApiFixture() : city(insert_sample_city(database)) {}

api::Response ApiFixture::call(http::verb method, const std::string& target,
                               const std::string& body, const std::string& content_type) const {
  return api(request_to(method, target, body, content_type));
}

}  // namespace sunroute::test
