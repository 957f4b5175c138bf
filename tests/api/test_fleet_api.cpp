// The fleet endpoints (server/api/fleet_api.hpp) called as functions: missions and their
// plans and history, validation in two steps, weather rerouting, UAVs, reservations, a restart
// that resumes with the same state, and simulations in the background.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "geo/clock.hpp"
#include "server/api/api.hpp"
#include "server/api/fleet_api.hpp"
#include "server/db/sqlite.hpp"
#include "tests/api/api_fixture.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;
namespace http = boost::beast::http;

// A server over one database file that can be stopped and started again (a restart).
struct Server {
  TempDir dir;
  std::string path = dir.path("fleet.db");
  api::ApiConfig config;
  std::unique_ptr<db::Database> database;
  std::unique_ptr<api::Api> api;

  explicit Server(api::ApiConfig c = {}) : config(std::move(c)) {
    start();
    REQUIRE(insert_sample_city(*database) == 1);
  }
  void start() {
    database = std::make_unique<db::Database>(path);
    api = std::make_unique<api::Api>(*database, config);
  }
  void restart() {
    api.reset();
    database.reset();
    start();
  }
  api::Response call(http::verb method, const std::string& target, const std::string& body = "",
                     const std::string& type = "application/json") const {
    return (*api)(request_to(method, target, body, type));
  }
  json get(const std::string& target) const {
    const auto answer = call(http::verb::get, target);
    INFO(target << ": " << answer.body());
    REQUIRE(answer.result_int() == 200);
    return body_of(answer);
  }
};

const std::string kTwo =
    R"({"missions":[{"id":"A1","to":"P0250","release":"2025-03-20T08:00:00"},
                    {"id":"A2","to":"P0251","release":"2025-03-20T08:10:00"}]})";

// Rain across A2's first leg (S06 to P0251), 08:05 to 10:00 local.
const double kWest = -111.9875, kEast = -111.9825, kSouth = 33.4695, kNorth = 33.4725;
const std::string kRain =
    R"({"type":"Feature","properties":{"id":"storm-1","kind":"rain","from":"2025-03-20T08:05:00","to":"2025-03-20T10:00:00","arrival":"2025-03-20T08:05:00"},
        "geometry":{"type":"Polygon","coordinates":[[[-111.9875,33.4695],[-111.9825,33.4695],[-111.9825,33.4725],[-111.9875,33.4725],[-111.9875,33.4695]]]}})";

// Whether the segment a-b meets the box [west, east] x [south, north] (Liang-Barsky).
bool meets_box(double ax, double ay, double bx, double by, double west, double east, double south,
               double north) {
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dy = by - ay;
  const double p[] = {-dx, dx, -dy, dy};
  const double q[] = {ax - west, east - ax, ay - south, north - ay};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("missions: posted, planned, answered with their plan, state and history") {
  const Server s;
  const auto created = s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo);
  INFO(created.body());
  REQUIRE(created.result_int() == 201);
  CHECK(created[http::field::location] == "/api/v1/missions/1");
  const json answer = body_of(created);
  CHECK(answer["clock"] == "2025-03-20T15:00:00Z");  // the earliest release, 08:00 in Phoenix
  REQUIRE(answer["missions"].size() == 2);
  CHECK(answer["changed"].empty());
  const json& first = answer["missions"][0];
  CHECK(first["ref"] == "A1");
  CHECK(first["status"] == "planned");
  CHECK(first["store"] == "S06");
  CHECK(first["departure"] == "2025-03-20T15:00:00Z");

  const json mission = s.get("/api/v1/missions/2");
  CHECK(mission["ref"] == "A2");
  CHECK(mission["map"] == 1);
  CHECK(mission["state"] == "planned");  // the clock is before its departure
  CHECK(mission["plan"]["outbound"].front()["place"] == mission["store"]);
  CHECK(mission["plan"]["outbound"].back()["place"] == "P0251");
  CHECK(mission["plan"]["inbound"].back()["place"] == mission["store"]);
  REQUIRE(mission["history"].size() == 1);
  CHECK(mission["history"][0]["kind"] == "planned");

  const json list = s.get("/api/v1/maps/1/missions");
  CHECK(list["total"] == 2);
  CHECK(list["missions"][1]["ref"] == "A2");
  CHECK(s.get("/api/v1/maps/1/missions?limit=1&offset=1")["missions"][0]["ref"] == "A2");

  // One mission alone, to a point: it becomes a place of its own.
  const auto point =
      s.call(http::verb::post, "/api/v1/maps/1/missions",
             R"({"to":[-112.05,33.47],"release":"2025-03-20T09:00:00-07:00","weight":2})");
  INFO(point.body());
  REQUIRE(point.result_int() == 201);
  const json p = body_of(point)["missions"][0];
  CHECK(p["ref"] == "#3");
  CHECK(p["to"] == json({-112.05, 33.47}));
  const json plan = s.get(p["links"]["self"].get<std::string>())["plan"];
  CHECK(plan["destination"] == "@-112.0500000,33.4700000");
  bool reserved = false;
  const json reservations = s.get("/api/v1/maps/1/reservations");
  for (const json& r : reservations["reservations"])
    reserved = reserved || r["place"] == "@-112.0500000,33.4700000";
  CHECK(reserved);
}

TEST_CASE("mission requests are checked in two steps, with JSON pointers") {
  const Server s;
  const std::string path = "/api/v1/maps/1/missions";
  require_problem(s.call(http::verb::post, path, "{\"to\":"), 400, "InvalidInput");
  require_problem(s.call(http::verb::post, path, kTwo, "text/plain"), 415, "Unsupported");
  require_problem(
      s.call(http::verb::post, path, R"({"missions":[{"to":"P1","release":"x","colour":1}]})"), 400,
      "InvalidInput", "/missions/0/colour");
  // Syntax comes first: mission 1's wrong type before mission 0's bad time.
  require_problem(
      s.call(http::verb::post, path,
             R"({"missions":[{"to":"P0250","release":"soon"},{"to":5,"release":"x"}]})"),
      400, "InvalidInput", "/missions/1/to");
  require_problem(
      s.call(http::verb::post, path, R"({"missions":[{"to":"P0250","release":"soon"}]})"), 422,
      "InvalidInput", "/missions/0/release");
  require_problem(s.call(http::verb::post, path,
                         R"({"missions":[{"to":"P9999","release":"2025-03-20T08:00:00"}]})"),
                  404, "NotFound", "/missions/0/to");
  require_problem(s.call(http::verb::post, path, R"({"to":"S01","release":"2025-03-20T08:00:00"})"),
                  422, "InvalidInput", "/to");
  require_problem(s.call(http::verb::post, path,
                         R"({"to":"P0250","release":"2025-03-20T08:00:00","store":"S99"})"),
                  404, "NotFound", "/store");
  require_problem(s.call(http::verb::post, path,
                         R"({"to":"P0250","release":"2025-03-20T08:00:00","weight":0})"),
                  422, "InvalidInput", "/weight");
  require_problem(s.call(http::verb::post, path,
                         R"({"missions":[{"id":"X","to":"P0250","release":"2025-03-20T08:00:00"},
                                         {"id":"X","to":"P0251","release":"2025-03-20T08:00:00"}]})"),
                  422, "InvalidInput", "/missions/1/id");
  require_problem(s.call(http::verb::post, "/api/v1/maps/7/missions", kTwo), 404, "NotFound");
  // Nothing of that was stored, then a fleet exists and its clock only moves on.
  CHECK(s.get("/api/v1/maps/1/missions")["total"] == 0);
  REQUIRE(s.call(http::verb::post, path, kTwo).result_int() == 201);
  require_problem(s.call(http::verb::post, path, kTwo), 409, "InvalidInput", "/missions/0/id");
  require_problem(s.call(http::verb::post, path,
                         R"({"missions":[{"to":"P0250","release":"2025-03-20T09:00:00"}],
                             "now":"2025-03-20T07:00:00"})"),
                  422, "InvalidInput", "/now");
  require_problem(
      s.call(http::verb::post, path, R"({"to":"P0250","release":"2025-03-19T12:00:00"})"), 422,
      "InvalidInput", "/release");
  CHECK(s.get("/api/v1/maps/1/missions")["total"] == 2);
}

TEST_CASE("a rain report re-plans the missions that cross it, and only those") {
  const Server s;
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo).result_int() == 201);
  const json a1_before = s.get("/api/v1/missions/1")["plan"];
  const auto reported =
      s.call(http::verb::post, "/api/v1/maps/1/weather", kRain, "application/geo+json");
  INFO(reported.body());
  REQUIRE(reported.result_int() == 200);
  const json answer = body_of(reported);
  CHECK(answer["clock"] == "2025-03-20T15:05:00Z");
  REQUIRE(answer["reports"].size() == 1);
  CHECK(answer["reports"][0]["ref"] == "storm-1");
  REQUIRE(answer["changed"].size() == 1);
  CHECK(answer["changed"][0]["ref"] == "A2");
  CHECK(answer["changed"][0]["last_event"]["kind"] == "rerouted");
  CHECK(answer["changed"][0]["last_event"]["reason"] == "rain");
  CHECK(answer["reports"][0]["changed"] == json({2}));

  // A1 is as it was; A2 flies no leg through the rain while it lasts (the box shrunk by ~20 m:
  // the core tests in the local frame, whose grid is turned a little against lon/lat).
  CHECK(s.get("/api/v1/missions/1")["plan"] == a1_before);
  const json a2 = s.get("/api/v1/missions/2");
  CHECK(a2["history"].back()["kind"] == "rerouted");
  CHECK(a2["plan"]["reroutes"].size() == 1);
  const double from = geo::parse_iso8601("2025-03-20T15:05:00Z", "UTC");
  const double to = geo::parse_iso8601("2025-03-20T17:00:00Z", "UTC");
  const double m = 0.0002;
  for (const char* leg : {"outbound", "inbound"}) {
    const json& stops = a2["plan"][leg];
    for (std::size_t k = 0; k + 1 < stops.size(); ++k) {
      const double up = geo::parse_iso8601(stops[k]["depart"].get<std::string>(), "UTC");
      const double down = geo::parse_iso8601(stops[k + 1]["arrive"].get<std::string>(), "UTC");
      if (down < from || up > to) continue;
      INFO(leg << " leg " << k << ": " << stops[k]["place"] << " - " << stops[k + 1]["place"]);
      CHECK_FALSE(meets_box(stops[k]["position"][0], stops[k]["position"][1],
                            stops[k + 1]["position"][0], stops[k + 1]["position"][1], kWest + m,
                            kEast - m, kSouth + m, kNorth - m));
    }
  }
  // The report is kept, as GeoJSON.
  const auto listed = s.call(http::verb::get, "/api/v1/maps/1/weather");
  CHECK(listed[http::field::content_type] == "application/geo+json");
  const json reports = body_of(listed);
  REQUIRE(reports["features"].size() == 1);
  CHECK(reports["features"][0]["properties"]["kind"] == "rain");
  CHECK(reports["features"][0]["properties"]["changed"] == json({2}));
  // A report cannot arrive before the fleet's clock; a cloud needs its factor.
  std::string early = kRain;
  early.replace(early.find("\"arrival\":\"2025-03-20T08:05:00\""), 31,
                "\"arrival\":\"2025-03-20T07:00:00\"");
  require_problem(s.call(http::verb::post, "/api/v1/maps/1/weather", early), 422, "InvalidInput",
                  "/properties/arrival");
  std::string cloud = kRain;
  cloud.replace(cloud.find("\"rain\""), 6, "\"cloud\"");
  require_problem(s.call(http::verb::post, "/api/v1/maps/1/weather", cloud), 422, "InvalidInput",
                  "/properties/factor");
}

TEST_CASE("weather reports without an id are numbered across requests, not within each") {
  const Server s;
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo).result_int() == 201);
  std::string unnamed = kRain;
  unnamed.replace(unnamed.find("\"id\":\"storm-1\","), 15, "");
  for (const char* expected : {"W1", "W2"}) {
    const auto answer = s.call(http::verb::post, "/api/v1/maps/1/weather", unnamed);
    INFO(answer.body());
    REQUIRE(answer.result_int() == 200);
    CHECK(body_of(answer)["reports"][0]["ref"] == expected);
  }
  const json listed = s.get("/api/v1/maps/1/weather");
  REQUIRE(listed["features"].size() == 2);
  CHECK(listed["features"][1]["properties"]["id"] == "W2");
}

TEST_CASE("UAVs and reservations at a time, from the store") {
  const Server s;
  CHECK(s.get("/api/v1/maps/1/uavs")["uavs"].empty());  // no fleet yet
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo).result_int() == 201);
  const json uavs = s.get("/api/v1/maps/1/uavs?at=2025-03-20T15:05:00Z");
  CHECK(uavs["at"] == "2025-03-20T15:05:00Z");
  std::size_t flying = 0, idle = 0;
  for (const json& uav : uavs["uavs"]) {
    if (uav["state"] == "flying") {
      ++flying;
      CHECK(uav["mission_ref"] == "A1");
      CHECK(uav["energy"].get<double>() < 1);
    }
    if (uav["state"] == "idle") ++idle;
  }
  CHECK(flying == 1);
  CHECK(idle == uavs["uavs"].size() - 1);
  const json all = s.get("/api/v1/maps/1/reservations");
  REQUIRE_FALSE(all["reservations"].empty());
  const json& r = all["reservations"][0];
  const json one =
      s.get("/api/v1/maps/1/reservations?from=" + r["from"].get<std::string>() +
            "&to=" + r["from"].get<std::string>() + "&place=" + r["place"].get<std::string>());
  REQUIRE_FALSE(one["reservations"].empty());
  CHECK(one["reservations"][0]["place"] == r["place"]);
  CHECK(s.get("/api/v1/maps/1/reservations?from=2030-01-01T00:00:00Z")["reservations"].empty());
  require_problem(s.call(http::verb::get, "/api/v1/maps/1/reservations?from=yesterday"), 400,
                  "InvalidOptions", "from");
}

TEST_CASE("a restart resumes with the same missions, reservations and reports") {
  Server s;
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo).result_int() == 201);
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions",
                 R"({"id":"P","to":[-112.05,33.47],"release":"2025-03-20T08:05:00"})")
              .result_int() == 201);
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/weather", kRain).result_int() == 200);
  const json missions = s.get("/api/v1/maps/1/missions");
  const json reservations = s.get("/api/v1/maps/1/reservations");
  const json a2 = s.get("/api/v1/missions/2");
  s.restart();
  CHECK(s.get("/api/v1/maps/1/missions") == missions);
  CHECK(s.get("/api/v1/maps/1/reservations") == reservations);
  CHECK(s.get("/api/v1/missions/2") == a2);
  // The next write replays the log first: the replay gives what the store has.
  const auto next = s.call(http::verb::post, "/api/v1/maps/1/missions",
                           R"({"id":"A3","to":"P0252","release":"2025-03-20T09:30:00"})");
  INFO(next.body());
  REQUIRE(next.result_int() == 201);
  CHECK(s.api->fleet().service().replay_mismatches() == 0);
  CHECK(s.get("/api/v1/missions/2")["plan"] == a2["plan"]);
  CHECK(s.get("/api/v1/maps/1/missions")["total"] == 4);
}

TEST_CASE("a restart restores the fleet's latest checkpoint and replays only the writes after it") {
  api::ApiConfig every_write;
  every_write.fleet.checkpoint_after_ms = 0;
  api::ApiConfig never;
  never.fleet.checkpoint_after_ms = std::numeric_limits<double>::infinity();
  Server s(every_write);
  Server twin(never);  // the same writes, every restart replaying the whole log
  const std::vector<std::pair<std::string, std::string>> writes{
      {"/api/v1/maps/1/missions", kTwo},
      {"/api/v1/maps/1/weather", kRain},
      {"/api/v1/maps/1/missions",  // a delivery point after the checkpoint
       R"({"id":"P","to":[-112.05,33.47],"release":"2025-03-20T08:05:00"})"},
      {"/api/v1/maps/1/missions", R"({"id":"A3","to":"P0252","release":"2025-03-20T08:20:00"})"},
      {"/api/v1/maps/1/missions", R"({"id":"A4","to":"P0253","release":"2025-03-20T08:30:00"})"},
      {"/api/v1/maps/1/missions", R"({"id":"A5","to":"P0254","release":"2025-03-20T09:00:00"})"}};
  const auto post = [](Server& server, const std::pair<std::string, std::string>& write) {
    const auto answer = server.call(http::verb::post, write.first, write.second);
    INFO(write.first << " " << write.second << ": " << answer.body());
    REQUIRE(answer.result_int() / 100 == 2);
    return body_of(answer);
  };
  const auto plans = [](const Server& server) {
    json out = json::array();
    for (const json& m : server.get("/api/v1/maps/1/missions")["missions"])
      out.push_back(
          {m["ref"], m["status"], server.get("/api/v1/missions/" + m["id"].dump())["plan"]});
    return out;
  };
  // Two writes with checkpoints, two without (the checkpoint stays at the second), then a restart.
  for (std::size_t i = 0; i < 2; ++i)
    CHECK(post(s, writes[i]) == post(twin, writes[i]));
  s.config = never;
  s.restart();
  twin.restart();
  for (std::size_t i = 2; i < 4; ++i)
    CHECK(post(s, writes[i]) == post(twin, writes[i]));
  CHECK(s.api->fleet().service().replayed_inputs() == 0);  // the fleet was restored from the
                                                           // checkpoint after write 2
  s.config = every_write;
  s.restart();
  twin.restart();
  CHECK(plans(s) == plans(twin));
  CHECK(post(s, writes[4]) == post(twin, writes[4]));
  const auto& restored = s.api->fleet().service();
  CHECK(restored.replayed_inputs() == 2);  // writes 3 and 4, on from the checkpoint after write 2
  CHECK(restored.replay_mismatches() == 0);
  CHECK(restored.checkpoints_refused() == 0);
  CHECK(twin.api->fleet().service().replayed_inputs() == 4);
  // Write 5 stored a checkpoint again: the next restart replays nothing.
  s.restart();
  twin.restart();
  CHECK(post(s, writes[5]) == post(twin, writes[5]));
  CHECK(s.api->fleet().service().replayed_inputs() == 0);
  CHECK(s.api->fleet().service().replay_mismatches() == 0);
  CHECK(plans(s) == plans(twin));
}

TEST_CASE("a checkpoint that does not fit the fleet is left out: the whole log is replayed") {
  api::ApiConfig every_write;
  every_write.fleet.checkpoint_after_ms = 0;
  for (const char* spoiled :
       {"UPDATE fleet_checkpoints SET state_json = '{\"format\":1}'",
        "UPDATE fleet_checkpoints SET state_json = replace(state_json, '\"format\":1', "
        "'\"format\":9')",
        "UPDATE fleet_checkpoints SET inputs = 7"}) {
    INFO(spoiled);
    Server s(every_write);
    REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo).result_int() == 201);
    REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/weather", kRain).result_int() == 200);
    const json missions = s.get("/api/v1/maps/1/missions");
    s.api.reset();
    s.database.reset();
    {
      db::Connection c(s.path, db::Connection::Role::writer, 1000);
      c.exec(spoiled);
    }
    s.start();
    CHECK(s.get("/api/v1/maps/1/missions") == missions);
    const auto next = s.call(http::verb::post, "/api/v1/maps/1/missions",
                             R"({"id":"A3","to":"P0252","release":"2025-03-20T09:30:00"})");
    INFO(next.body());
    REQUIRE(next.result_int() == 201);
    const auto& service = s.api->fleet().service();
    CHECK(service.checkpoints_refused() == 1);
    CHECK(service.replayed_inputs() == 2);  // the whole log: missions, weather
    CHECK(service.replay_mismatches() == 0);
    // That write stored a good checkpoint: a restart uses it.
    s.restart();
    REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions",
                   R"({"id":"A4","to":"P0253","release":"2025-03-20T09:40:00"})")
                .result_int() == 201);
    CHECK(s.api->fleet().service().replayed_inputs() == 0);
    CHECK(s.api->fleet().service().checkpoints_refused() == 0);
    CHECK(s.api->fleet().service().replay_mismatches() == 0);
  }
}

TEST_CASE("deleting a map drops its fleet, in the store and in memory") {
  const Server s;
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo).result_int() == 201);
  CHECK(s.api->fleet().service().fleets_in_memory() == 1);
  REQUIRE(s.call(http::verb::delete_, "/api/v1/maps/1").result_int() == 204);
  CHECK(s.api->fleet().service().fleets_in_memory() == 0);
  require_problem(s.call(http::verb::get, "/api/v1/missions/1"), 404, "NotFound");
  require_problem(s.call(http::verb::get, "/api/v1/maps/1/missions"), 404, "NotFound");
}

TEST_CASE("bounds: missions per request, and a write's planning time") {
  api::ApiConfig config;
  config.fleet.max_missions_per_request = 1;
  const Server s(config);
  require_problem(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo), 413, "TooBig");
  CHECK(s.get("/api/v1/maps/1/missions")["total"] == 0);
  api::ApiConfig slow;
  slow.fleet.write_time_limit_ms = 0;
  const Server t(slow);
  require_problem(t.call(http::verb::post, "/api/v1/maps/1/missions", kTwo), 413, "TooBig");
  CHECK(t.get("/api/v1/maps/1/missions")["total"] == 0);
}

TEST_CASE("a simulation runs in the background: 202, progress, then its result") {
  const Server s;
  const auto accepted = s.call(http::verb::post, "/api/v1/maps/1/simulations",
                               R"({"generate":{"count":4,"seed":2},"uavs_per_store":1,
                                   "charging":"static","planner":"rank"})");
  INFO(accepted.body());
  REQUIRE(accepted.result_int() == 202);
  const std::string location(accepted[http::field::location]);
  CHECK(location == "/api/v1/simulations/1");
  const json state = s.get(location);
  CHECK((state["state"] == "queued" || state["state"] == "running" || state["state"] == "done"));
  s.api->fleet().simulations().wait_idle();
  const json done = s.get(location);
  REQUIRE(done["state"] == "done");
  CHECK(done["totals"]["missions"] == 4);
  CHECK(done["totals"]["capacity_violations"].empty());
  CHECK(done["settings"]["planner"] == "rank");
  CHECK(done["missions"].size() == 4);
  const auto geojson = s.call(http::verb::get, location + "?f=geojson");
  CHECK(geojson[http::field::content_type] == "application/geo+json");
  CHECK(body_of(geojson)["type"] == "FeatureCollection");
  const auto csv = s.call(http::verb::get, location + "?f=csv");
  CHECK(csv[http::field::content_type] == "text/csv");
  CHECK(csv.body().rfind("id,status,", 0) == 0);

  // Checked before it is queued.
  require_problem(s.call(http::verb::post, "/api/v1/maps/1/simulations", R"({"generate":{}})"), 400,
                  "InvalidInput", "/generate/count");
  require_problem(s.call(http::verb::post, "/api/v1/maps/1/simulations",
                         R"({"missions":[{"to":"P0250","release":"2025-03-20T08:00"}],
                             "generate":{"count":1}})"),
                  400, "InvalidInput", "/missions");
  require_problem(s.call(http::verb::post, "/api/v1/maps/1/simulations",
                         R"({"missions":[{"to":"P0000","release":"2025-03-20T08:00"}]})"),
                  404, "NotFound", "/missions/0/to");
  require_problem(
      s.call(http::verb::post, "/api/v1/maps/1/simulations", R"({"generate":{"count":100000}})"),
      413, "TooBig", "/generate/count");
  require_problem(s.call(http::verb::post, "/api/v1/maps/1/simulations",
                         R"({"generate":{"count":1},"planner":"fast"})"),
                  422, "InvalidInput", "/planner");
  require_problem(s.call(http::verb::get, "/api/v1/simulations/99"), 404, "NotFound");
}

TEST_CASE("a simulation over its time limit fails, and says why") {
  api::ApiConfig config;
  config.fleet.simulation_time_limit_s = 1e-6;
  const Server s(config);
  const auto accepted = s.call(http::verb::post, "/api/v1/maps/1/simulations",
                               R"({"generate":{"count":3},"charging":"static"})");
  REQUIRE(accepted.result_int() == 202);
  s.api->fleet().simulations().wait_idle();
  const json failed = s.get("/api/v1/simulations/1");
  CHECK(failed["state"] == "failed");
  CHECK_THAT(failed["error"].get<std::string>(), Catch::Contains("limit"));
  require_problem(s.call(http::verb::get, "/api/v1/simulations/1?f=geojson"), 404, "NotFound");
}

namespace {

// The ground spans [arrive, depart] of a plan at `place` (UTC seconds); the destination's stay
// runs from the delivery to the take-off home.
std::vector<std::pair<double, double>> stays_at(const json& plan, const std::string& place) {
  std::vector<std::pair<double, double>> spans;
  auto utc = [](const json& text) { return geo::parse_iso8601(text.get<std::string>(), "UTC"); };
  const json& out = plan["outbound"];
  const json& in = plan["inbound"];
  for (std::size_t k = 1; k < out.size(); ++k) {
    if (out[k]["place"] != place) continue;
    const bool last = k + 1 == out.size();
    spans.emplace_back(utc(out[k]["arrive"]),
                       last && !in.empty() ? utc(in[0]["depart"]) : utc(out[k]["depart"]));
  }
  for (std::size_t k = 1; k + 1 < in.size(); ++k)
    if (in[k]["place"] == place) spans.emplace_back(utc(in[k]["arrive"]), utc(in[k]["depart"]));
  return spans;
}

}  // namespace

TEST_CASE("a closure reported to the fleet re-plans the missions on the ground there") {
  Server s;
  const std::string path = "/api/v1/maps/1/closures";
  const std::string closure_of_p =
      R"({"place":"P0250","from":"2025-03-20T08:00:00","to":"2025-03-20T09:00:00"})";
  require_problem(s.call(http::verb::post, path, closure_of_p), 409, "InvalidInput");
  REQUIRE(s.call(http::verb::post, "/api/v1/maps/1/missions", kTwo).result_int() == 201);
  const json a1_before = s.get("/api/v1/missions/1")["plan"];
  const json a2_before = s.get("/api/v1/missions/2")["plan"];
  // The first place A2 lands on after its store, closed from 1 min before it lands for 45 min.
  const json& first = a2_before["outbound"][1];
  const std::string place = first["place"];
  const double lands = geo::parse_iso8601(first["arrive"].get<std::string>(), "UTC");
  const double from = lands - 60, to = lands + 45 * 60;
  REQUIRE_FALSE(stays_at(a2_before, place).empty());
  const json request{{"closures",
                      {{{"id", "roof-1"},
                        {"place", place},
                        {"from", geo::format_iso8601_utc(from)},
                        {"to", geo::format_iso8601_utc(to)}}}}};
  const auto reported = s.call(http::verb::post, path, request.dump());
  INFO(reported.body());
  REQUIRE(reported.result_int() == 200);
  const json answer = body_of(reported);
  CHECK(answer["clock"] == "2025-03-20T15:00:00Z");  // arrived at the fleet's clock
  REQUIRE(answer["closures"].size() == 1);
  CHECK(answer["closures"][0]["id"] == "roof-1");
  CHECK(answer["closures"][0]["place"] == place);
  CHECK(answer["closures"][0]["arrival"] == "2025-03-20T15:00:00Z");
  const json changed = answer["closures"][0]["changed"];
  CHECK(std::find(changed.begin(), changed.end(), json(2)) != changed.end());
  bool a2_listed = false;
  for (const json& m : answer["changed"])
    if (m["ref"] == "A2") {
      a2_listed = true;
      CHECK(m["last_event"]["kind"] == "rerouted");
      CHECK(m["last_event"]["reason"] == "closure");
    }
  CHECK(a2_listed);

  // No mission is on the ground at the place while it is closed; A1 only changed if it was.
  for (const int id : {1, 2}) {
    const json plan = s.get("/api/v1/missions/" + std::to_string(id))["plan"];
    for (const auto& [down, up] : stays_at(plan, place)) {
      INFO("mission " << id << " at " << place);
      CHECK((up < from || down >= to));  // a closure is [from, to)
    }
  }
  if (stays_at(a1_before, place).empty()) CHECK(s.get("/api/v1/missions/1")["plan"] == a1_before);

  // Listed, and the same after a restart; the next write's replay gives what the store has.
  const json listed = s.get(path);
  REQUIRE(listed["closures"].size() == 1);
  CHECK(listed["closures"][0]["id"] == "roof-1");
  CHECK(listed["closures"][0]["from"] == geo::format_iso8601_utc(from));
  const json a2 = s.get("/api/v1/missions/2");
  s.restart();
  CHECK(s.get(path) == listed);
  const auto next = s.call(http::verb::post, path, closure_of_p);  // an id of its own: #2
  INFO(next.body());
  REQUIRE(next.result_int() == 200);
  CHECK(body_of(next)["closures"][0]["id"] == "#2");
  CHECK(s.api->fleet().service().replay_mismatches() == 0);
  CHECK(s.get(path)["closures"].size() == 2);

  // Default ids follow the arrival order; ids are unique in the fleet.
  const auto pair = s.call(http::verb::post, path, R"({"closures":[
      {"place":"P0252","from":"2025-03-20T09:00:00","to":"2025-03-20T10:00:00","arrival":"2025-03-20T08:20:00"},
      {"place":"P0253","from":"2025-03-20T09:00:00","to":"2025-03-20T10:00:00","arrival":"2025-03-20T08:10:00"}]})");
  INFO(pair.body());
  REQUIRE(pair.result_int() == 200);
  CHECK(body_of(pair)["closures"][0]["id"] == "#4");
  CHECK(body_of(pair)["closures"][1]["id"] == "#3");
  CHECK(s.get(path)["closures"][2]["id"] == "#3");  // listed as reported: by arrival
  require_problem(
      s.call(
          http::verb::post, path,
          R"({"id":"roof-1","place":"P0250","from":"2025-03-20T09:00:00","to":"2025-03-20T10:00:00"})"),
      409, "InvalidInput", "/id");
  require_problem(s.call(http::verb::post, path, R"({"closures":[
      {"id":"x","place":"P0250","from":"2025-03-20T09:00:00","to":"2025-03-20T10:00:00"},
      {"id":"x","place":"P0251","from":"2025-03-20T09:00:00","to":"2025-03-20T10:00:00"}]})"),
                  422, "InvalidInput", "/closures/1/id");
  require_problem(
      s.call(
          http::verb::post, path,
          R"({"place":"P0250","from":"2025-03-20T08:30:00","to":"2025-03-20T08:40:00","arrival":"2025-03-20T08:50:00"})"),
      422, "InvalidInput", "/to");

  // Bad closures name their field; nothing is stored.
  require_problem(s.call(http::verb::post, path, "{\"place\":"), 400, "InvalidInput");
  require_problem(
      s.call(
          http::verb::post, path,
          R"({"place":"P0250","from":"2025-03-20T08:00:00","to":"2025-03-20T09:00:00","why":"x"})"),
      400, "InvalidInput", "/why");
  require_problem(
      s.call(http::verb::post, path, R"({"place":"P0250","from":"2025-03-20T08:00:00"})"), 400,
      "InvalidInput", "/to");
  require_problem(
      s.call(
          http::verb::post, path,
          R"({"closures":[{"place":"P0250","from":"2025-03-20T10:00:00","to":"2025-03-20T09:00:00"}]})"),
      422, "InvalidInput", "/closures/0/to");
  require_problem(
      s.call(http::verb::post, path,
             R"({"place":"P9999","from":"2025-03-20T08:00:00","to":"2025-03-20T09:00:00"})"),
      404, "NotFound", "/place");
  require_problem(
      s.call(http::verb::post, path,
             R"({"place":"S01","from":"2025-03-20T08:00:00","to":"2025-03-20T09:00:00"})"),
      422, "InvalidInput", "/place");
  require_problem(
      s.call(http::verb::post, path,
             R"({"place":"P0250","from":"2025-03-20T06:00:00","to":"2025-03-20T07:00:00"})"),
      422, "InvalidInput", "/to");
  CHECK(s.get(path)["closures"].size() == 4);
}
}  // namespace sunroute::test
