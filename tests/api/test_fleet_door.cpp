// The fleet's door (issue 14, defect 5): input the core cannot plan with is refused when it is
// posted (422, with the count and the bound), instead of being accepted and making every later
// request fail, across restarts. Weather zones count with those already in force; releases,
// `now` and arrivals may not move the fleet's clock far ahead; a log stored by an older build
// that breaks a bound is left out of the replay, and the fleet plans on.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "geo/clock.hpp"
#include "server/api/api.hpp"
#include "server/api/fleet_api.hpp"
#include "tests/api/api_fixture.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;
namespace http = boost::beast::http;

struct Server {
  TempDir dir;
  std::string path = dir.path("door.db");
  std::unique_ptr<db::Database> database;
  std::unique_ptr<api::Api> api;

  Server() {
    start();
    REQUIRE(insert_sample_city(*database) == 1);
  }
  void start() {
    database = std::make_unique<db::Database>(path);
    api = std::make_unique<api::Api>(*database, api::ApiConfig{});
  }
  void stop() {
    api.reset();
    database.reset();
  }
  api::Response post(const std::string& target, const std::string& body,
                     const std::string& type = "application/json") const {
    return (*api)(request_to(http::verb::post, target, body, type));
  }
  std::optional<double> clock() const { return api->fleet().service().clock(1); }
};

double utc(const std::string& text) {
  return geo::parse_iso8601(text, "UTC");
}

const std::string kTwo =
    R"({"missions":[{"id":"A1","to":"P0250","release":"2025-03-20T08:00:00"},
                    {"id":"A2","to":"P0251","release":"2025-03-20T08:10:00"}]})";

// A rain report of `parts` small squares north of the city (no route comes near), from the
// `first`-th square on, for 08:00 to 12:00 local on the sample day.
std::string rain_squares(std::size_t parts, std::size_t first = 0,
                         const std::string& id = "squall") {
  json coordinates = json::array();
  for (std::size_t k = first; k < first + parts; ++k) {
    const double lon = -112.15 + 0.002 * static_cast<double>(k % 50);
    const double lat = 33.62 + 0.002 * static_cast<double>(k / 50);
    coordinates.push_back(json::array({json::array({{lon, lat},
                                                    {lon + 0.001, lat},
                                                    {lon + 0.001, lat + 0.001},
                                                    {lon, lat + 0.001},
                                                    {lon, lat}})}));
  }
  return json{{"type", "Feature"},
              {"properties",
               {{"id", id},
                {"kind", "rain"},
                {"from", "2025-03-20T08:00:00"},
                {"to", "2025-03-20T12:00:00"}}},
              {"geometry", {{"type", "MultiPolygon"}, {"coordinates", coordinates}}}}
      .dump();
}

std::string one_mission(const std::string& id, const std::string& release,
                        const std::string& to = "P0252") {
  return json{{"missions", {{{"id", id}, {"to", to}, {"release", release}}}}}.dump();
}

std::string detail_of(const api::Response& response) {
  return body_of(response).value("detail", "");
}

}  // namespace

TEST_CASE("a weather MultiPolygon of 1,001 parts is refused, and missions in its window plan") {
  const Server s;
  REQUIRE(s.post("/api/v1/maps/1/missions", kTwo).result_int() == 201);
  const auto refused = s.post("/api/v1/maps/1/weather", rain_squares(1001), "application/geo+json");
  require_problem(refused, 422, "InvalidInput", "/geometry");
  CHECK_THAT(detail_of(refused), Catch::Contains("report squall (part 1001 of 1001)") &&
                                     Catch::Contains("1001 no-fly zones") &&
                                     Catch::Contains("at most 1000"));
  // Nothing was stored; a mission in the window is planned (it was a 500 when the report was in).
  CHECK(
      body_of((*s.api)(request_to(http::verb::get, "/api/v1/maps/1/weather")))["features"].empty());
  const auto planned = s.post("/api/v1/maps/1/missions", one_mission("A3", "2025-03-20T08:30:00"));
  INFO(planned.body());
  CHECK(planned.result_int() == 201);
}

TEST_CASE("weather zones count together with those already in force in their window") {
  const Server s;
  REQUIRE(s.post("/api/v1/maps/1/missions", kTwo).result_int() == 201);
  const auto first =
      s.post("/api/v1/maps/1/weather", rain_squares(600, 0, "first"), "application/geo+json");
  INFO(first.body());
  REQUIRE(first.result_int() == 200);
  // 401 more, each part alone far under the bound: 1,001 in force together.
  const auto more =
      s.post("/api/v1/maps/1/weather", rain_squares(401, 600, "second"), "application/geo+json");
  require_problem(more, 422, "InvalidInput", "/geometry");
  CHECK_THAT(detail_of(more), Catch::Contains("1001 no-fly zones"));
  REQUIRE(s.post("/api/v1/maps/1/weather", rain_squares(400, 600, "second"), "application/geo+json")
              .result_int() == 200);
  const auto planned = s.post("/api/v1/maps/1/missions", one_mission("A3", "2025-03-20T08:30:00"));
  INFO(planned.body());
  CHECK(planned.result_int() == 201);
}

TEST_CASE("a stored report that breaks the bound (an older build's) is left out of the replay") {
  Server s;
  REQUIRE(s.post("/api/v1/maps/1/missions", kTwo).result_int() == 201);
  REQUIRE(s.post("/api/v1/maps/1/weather", rain_squares(2, 0, "old"), "application/geo+json")
              .result_int() == 200);
  s.stop();
  // What an older build stored for a report of 1,001 parts: one logged call with 1,001 zones.
  {
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open(s.path.c_str(), &db) == SQLITE_OK);
    sqlite3_stmt* read = nullptr;
    REQUIRE(sqlite3_prepare_v2(db,
                               "SELECT payload_json FROM fleet_inputs WHERE map_id = 1 AND kind = "
                               "'weather'",
                               -1, &read, nullptr) == SQLITE_OK);
    REQUIRE(sqlite3_step(read) == SQLITE_ROW);
    json payload = json::parse(reinterpret_cast<const char*>(sqlite3_column_text(read, 0)));
    sqlite3_finalize(read);
    const json part = payload["reports"][0];
    payload["reports"] = json::array();
    for (int k = 0; k < 1001; ++k) {
      json copy = part;
      copy["id"] = "old#" + std::to_string(k + 1);
      payload["reports"].push_back(copy);
    }
    sqlite3_stmt* write = nullptr;
    REQUIRE(sqlite3_prepare_v2(db,
                               "UPDATE fleet_inputs SET payload_json = ?1 WHERE map_id = 1 AND "
                               "kind = 'weather'",
                               -1, &write, nullptr) == SQLITE_OK);
    const std::string text = payload.dump();
    sqlite3_bind_text(write, 1, text.c_str(), -1, SQLITE_TRANSIENT);
    REQUIRE(sqlite3_step(write) == SQLITE_DONE);
    sqlite3_finalize(write);
    sqlite3_close(db);
  }
  s.start();
  // The server answers, reads as before, and the next write (which replays the log) plans.
  CHECK((*s.api)(request_to(http::verb::get, "/api/v1/maps/1/weather")).result_int() == 200);
  const auto planned = s.post("/api/v1/maps/1/missions", one_mission("A3", "2025-03-20T08:30:00"));
  INFO(planned.body());
  CHECK(planned.result_int() == 201);
  CHECK(s.api->fleet().service().replay_skips() == 1);
  // And again after another restart: the log is as it was, and left out the same way.
  s.stop();
  s.start();
  CHECK(s.post("/api/v1/maps/1/missions", one_mission("A4", "2025-03-20T08:40:00")).result_int() ==
        201);
  CHECK(s.api->fleet().service().replay_skips() == 1);
}

TEST_CASE("a release far ahead is refused and does not move the fleet's clock") {
  const Server s;
  // A new fleet: its batch may not reach beyond the horizon either.
  const auto both = s.post("/api/v1/maps/1/missions",
                           R"({"missions":[{"id":"A1","to":"P0250","release":"2025-03-20T08:00:00"},
                      {"id":"Z","to":"P0251","release":"2099-12-31T08:00:00"}]})");
  require_problem(both, 422, "InvalidInput", "/missions/1/release");
  CHECK_THAT(detail_of(both), Catch::Contains("more than 3 days after the fleet's clock"));
  CHECK_FALSE(s.clock());  // no fleet was made

  REQUIRE(s.post("/api/v1/maps/1/missions", kTwo).result_int() == 201);
  REQUIRE(s.clock() == utc("2025-03-20T15:00:00Z"));
  require_problem(s.post("/api/v1/maps/1/missions", one_mission("Z", "2099-12-31T08:00:00")), 422,
                  "InvalidInput", "/missions/0/release");
  require_problem(s.post("/api/v1/maps/1/missions",
                         R"({"now":"2025-04-20T08:00:00","missions":[{"id":"Z","to":"P0252",
                             "release":"2025-03-20T09:00:00"}]})"),
                  422, "InvalidInput", "/now");
  json far_rain = json::parse(rain_squares(1));
  far_rain["properties"]["from"] = "2025-03-25T08:00:00";
  far_rain["properties"]["to"] = "2025-03-25T12:00:00";
  far_rain["properties"]["arrival"] = "2025-03-25T08:00:00";
  const auto far = s.post("/api/v1/maps/1/weather", far_rain.dump(), "application/geo+json");
  require_problem(far, 422, "InvalidInput", "/properties/arrival");
  CHECK_THAT(detail_of(far), Catch::Contains("arrives more than 3 days after the fleet's clock"));
  require_problem(
      s.post("/api/v1/maps/1/closures",
             R"({"place":"P0250","from":"2025-03-20T09:00:00","to":"2099-01-01T00:00:00",
                             "arrival":"2098-12-31T00:00:00"})"),
      422, "InvalidInput", "/arrival");
  CHECK(s.clock() == utc("2025-03-20T15:00:00Z"));  // today's closures and weather still fit
  REQUIRE(s.post("/api/v1/maps/1/weather", rain_squares(1), "application/geo+json").result_int() ==
          200);

  // Within the horizon: accepted, and the clock moves there.
  REQUIRE(
      s.post("/api/v1/maps/1/missions", one_mission("B1", "2025-03-22T08:00:00")).result_int() ==
      201);
  REQUIRE(s.post("/api/v1/maps/1/missions", one_mission("B2", "2025-03-24T08:00:00", "P0253"))
              .result_int() == 201);
  CHECK(s.clock() == utc("2025-03-24T15:00:00Z"));
  // A release far in the past: more days before the clock than a mission may wait (3).
  const auto late = s.post("/api/v1/maps/1/missions", one_mission("L0", "2025-03-20T09:00:00"));
  require_problem(late, 422, "InvalidInput", "/missions/0/release");
  CHECK_THAT(detail_of(late), Catch::Contains("could only be undeliverable"));
  const auto recent = s.post("/api/v1/maps/1/missions", one_mission("L1", "2025-03-21T09:00:00"));
  INFO(recent.body());
  CHECK(recent.result_int() == 201);
}

}  // namespace sunroute::test
