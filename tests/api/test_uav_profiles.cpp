// Drone profiles over HTTP (issue 16): CRUD with each error and its pointer, the built-in
// paper-2022, profiles surviving a reopen of the database, and routes planned for a stored or
// an inline profile and a payload, replayed against the drone's own numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/api/api_fixture.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;
namespace http = boost::beast::http;

// 6 km empty at 54 km/h (6.667 min), 90 min for a full charge, 4 km with 2.5 kg.
const std::string kX6 = R"({"id":"x6","name":"six km","max_range_km":6,"cruise_speed_kmh":54,)"
                        R"("full_charge_min":90,"max_payload_kg":2.5,"range_at_max_payload_km":4})";

std::string route_body(const std::string& extra) {
  return R"({"from":"S01","to":"P0250","depart":"2026-06-21T08:00:00")" + extra + "}";
}

}  // namespace

TEST_CASE("drone profiles: create, read, list, replace and delete, with the built-in one first") {
  const ApiFixture f;
  const json first = body_of(f.call(http::verb::get, "/api/v1/uav-profiles"));
  REQUIRE(first["profiles"].size() == 1);
  CHECK(first["profiles"][0]["id"] == "paper-2022");
  CHECK(first["profiles"][0]["built_in"] == true);
  CHECK(first["profiles"][0]["max_range_km"] == 1.5);
  CHECK(first["profiles"][0]["cruise_speed_kmh"] == 3.6);  // 1.5 km in 25 min, no residue

  const api::Response created = f.call(http::verb::post, "/api/v1/uav-profiles", kX6);
  REQUIRE(created.result_int() == 201);
  CHECK(created[http::field::location] == "/api/v1/uav-profiles/x6");
  const json x6 = body_of(created);
  CHECK(x6["max_flight_min"].get<double>() == Approx(6.0 / 54 * 60));  // 6.667 min
  CHECK(x6["built_in"] == false);
  CHECK(body_of(f.call(http::verb::get, "/api/v1/uav-profiles/x6")) == x6);
  CHECK(body_of(f.call(http::verb::get, "/api/v1/uav-profiles"))["profiles"].size() == 2);

  // PUT replaces (200) and creates (201); what GET serves can be sent back as it is.
  json changed = x6;
  changed["full_charge_min"] = 80;
  changed.erase("id");  // the path names it
  const api::Response replaced = f.call(http::verb::put, "/api/v1/uav-profiles/x6", changed.dump());
  REQUIRE(replaced.result_int() == 200);
  CHECK(body_of(replaced)["full_charge_min"] == 80.0);
  CHECK(body_of(replaced)["max_flight_min"] == x6["max_flight_min"]);
  const api::Response put_new =
      f.call(http::verb::put, "/api/v1/uav-profiles/small.1", R"({"max_range_km":2})");
  REQUIRE(put_new.result_int() == 201);
  CHECK(body_of(put_new)["id"] == "small.1");
  CHECK(body_of(put_new)["max_flight_min"] == 25.0);  // paper-2022's where not given

  CHECK(f.call(http::verb::delete_, "/api/v1/uav-profiles/x6").result_int() == 204);
  require_problem(f.call(http::verb::get, "/api/v1/uav-profiles/x6"), 404, "NotFound");
  require_problem(f.call(http::verb::delete_, "/api/v1/uav-profiles/x6"), 404, "NotFound");
}

TEST_CASE("drone profiles: every mistake is answered with its status and pointer") {
  const ApiFixture f;
  REQUIRE(f.call(http::verb::post, "/api/v1/uav-profiles", kX6).result_int() == 201);
  const auto post = [&f](const std::string& body) {
    return f.call(http::verb::post, "/api/v1/uav-profiles", body);
  };
  require_problem(post(kX6), 409, "InvalidInput");  // the id is taken
  require_problem(post(R"({"id":"paper-2022"})"), 409, "InvalidInput", "/id");
  require_problem(f.call(http::verb::put, "/api/v1/uav-profiles/paper-2022", "{}"), 409,
                  "InvalidInput");
  require_problem(f.call(http::verb::delete_, "/api/v1/uav-profiles/paper-2022"), 409,
                  "InvalidInput");
  require_problem(post(R"({"id":"a","max_range_km":0})"), 422, "InvalidInput", "/max_range_km");
  require_problem(post(R"({"id":"a","max_range_km":-2})"), 422, "InvalidInput", "/max_range_km");
  require_problem(post(R"({"id":"a","max_range_km":2,"range_at_max_payload_km":3})"), 422,
                  "InvalidInput", "/range_at_max_payload_km");
  require_problem(post(R"({"id":"a","max_payload_kg":-1})"), 422, "InvalidInput",
                  "/max_payload_kg");
  require_problem(post(R"({"id":"a","reserve":1})"), 422, "InvalidInput", "/reserve");
  require_problem(post(R"({"id":"a","cruise_speed_kmh":0})"), 422, "InvalidInput",
                  "/cruise_speed_kmh");
  require_problem(post(R"({"id":"a","cruise_speed_kmh":30,"max_flight_min":10})"), 422,
                  "InvalidInput", "/cruise_speed_kmh");
  require_problem(post(R"({"id":"a","max_range_km":"far"})"), 400, "InvalidInput", "/max_range_km");
  require_problem(post(R"({"id":"a","colour":"red"})"), 400, "InvalidInput", "/colour");
  require_problem(post(R"({"id":"Bad Id"})"), 422, "InvalidInput", "/id");
  require_problem(post(R"({"name":"no id"})"), 400, "InvalidInput", "/id");
  require_problem(post("[1]"), 400, "InvalidInput");
  require_problem(
      f.call(http::verb::put, "/api/v1/uav-profiles/x6", R"({"id":"other","max_range_km":3})"), 422,
      "InvalidInput", "/id");
  // Nothing of these was stored.
  CHECK(body_of(f.call(http::verb::get, "/api/v1/uav-profiles"))["profiles"].size() == 2);
}

TEST_CASE("drone profiles survive a restart of the server") {
  TempDir dir;
  const std::string path = dir.path("profiles.db");
  {
    db::Database database(path);
    insert_sample_city(database);
    api::Api api{database, {}};
    REQUIRE(api(request_to(http::verb::post, "/api/v1/uav-profiles", kX6)).result_int() == 201);
  }
  db::Database database(path);
  api::Api api{database, {}};
  const json x6 = body_of(api(request_to(http::verb::get, "/api/v1/uav-profiles/x6")));
  CHECK(x6["range_at_max_payload_km"] == 4.0);
  CHECK(x6["name"] == "six km");
}

TEST_CASE("routes fly the profile and payload they name, and say so") {
  const ApiFixture f;
  REQUIRE(f.call(http::verb::post, "/api/v1/uav-profiles", kX6).result_int() == 201);
  const auto plan = [&f](const std::string& extra) {
    const api::Response answer =
        f.call(http::verb::post, "/api/v1/maps/1/routes", route_body(extra));
    INFO(answer.body());
    REQUIRE(answer.result_int() == 201);
    return body_of(answer);
  };
  const json paper = plan("");
  CHECK(paper["request"]["uav"] == "paper-2022");
  CHECK(paper["request"]["max_range_km"] == 1.5);
  const json empty = plan(R"(,"uav":"x6")");
  const json heavy = plan(R"(,"uav":"x6","payload_kg":2.5)");
  CHECK(empty["request"]["uav"] == "x6");
  CHECK(empty["request"]["payload_kg"] == 0.0);
  CHECK(heavy["request"]["payload_kg"] == 2.5);
  CHECK(heavy["request"]["max_range_km"] == 4.0);  // range at the full payload
  // The same speed: 4 km at 54 km/h is 4.444 min.
  CHECK(heavy["request"]["max_flight_min"].get<double>() == Approx(4.0 / 54 * 60));
  // A 6 km drone needs fewer stops than the paper's 1.5 km one, and a heavy parcel no fewer
  // than an empty one.
  CHECK(empty["totals"]["stops"] < paper["totals"]["stops"]);
  CHECK(heavy["totals"]["stops"] >= empty["totals"]["stops"]);
  CHECK(empty["totals"]["total_min"] < paper["totals"]["total_min"]);
  // Every leg is within the range flown and takes its length at the cruise speed.
  for (const json& plan_json : {empty, heavy}) {
    const double range = plan_json["request"]["max_range_km"];
    for (const json& feature : plan_json["features"]) {
      if (feature["properties"]["kind"] != "leg") continue;
      const double km = feature["properties"]["dist_km"];
      CHECK(km <= range + 1e-9);
      CHECK(feature["properties"]["flight_min"].get<double>() == Approx(km / 54 * 60));
      CHECK(feature["properties"]["energy"].get<double>() == Approx(km / range));
    }
  }
  // Inline, with night flight from the profile.
  const json inline_plan =
      plan(R"(,"uav":{"max_range_km":3,"max_flight_min":50,"night_flight":true})");
  CHECK(inline_plan["request"]["uav"] == "inline");
  CHECK(inline_plan["request"]["night_flight"] == true);
  CHECK(inline_plan["request"]["max_range_km"] == 3.0);

  const auto refused = [&f](const std::string& extra) {
    return f.call(http::verb::post, "/api/v1/maps/1/routes", route_body(extra));
  };
  require_problem(refused(R"(,"uav":"x6","payload_kg":3)"), 422, "InvalidInput", "/payload_kg");
  require_problem(refused(R"(,"uav":"x6","payload_kg":-1)"), 422, "InvalidInput", "/payload_kg");
  require_problem(refused(R"(,"payload_kg":0.5)"), 422, "InvalidInput", "/payload_kg");
  require_problem(refused(R"(,"uav":"nope")"), 422, "InvalidInput", "/uav");
  require_problem(refused(R"(,"uav":7)"), 400, "InvalidInput", "/uav");
  require_problem(refused(R"(,"uav":{"max_range_km":-3})"), 422, "InvalidInput",
                  "/uav/max_range_km");
  require_problem(refused(R"(,"payload_kg":"heavy")"), 400, "InvalidInput", "/payload_kg");
}

}  // namespace sunroute::test
