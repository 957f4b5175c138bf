// Mission files and weather reports (server/io/fleet_json.hpp): what they hold, and that bad
// input is refused with the file, line (or feature) and field.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "geo/clock.hpp"
#include "server/io/fleet_json.hpp"

namespace sunroute::test {
namespace {

const std::string kZone = "America/Phoenix";

// The error of reading `text` as the file `name`: "pointer | message".
std::string error_of(const std::string& text, const std::string& name) {
  try {
    io::read_missions(text, name, kZone);
  } catch (const Error& error) {
    return error.pointer() + " | " + error.what();
  }
  return "no error";
}

std::string weather_error(const std::string& text, const std::string& file = "weather.geojson") {
  try {
    io::read_weather(nlohmann::json::parse(text), {file, ""}, kZone);
  } catch (const Error& error) {
    return error.pointer() + " | " + error.what();
  }
  return "no error";
}

const std::string kSquare =
    R"({"type":"Polygon","coordinates":[[[-112.08,33.44],[-112.06,33.44],[-112.06,33.46],[-112.08,33.46],[-112.08,33.44]]]})";

}  // namespace

TEST_CASE("a CSV mission file: places or points, local times, weights and stores") {
  const auto missions = io::read_missions(
      "id,to,lon,lat,release,weight,store\n"
      "M1,P0250,,,2025-03-20T08:00:00,1,\n"
      "\"M,2\",,-112.05,33.47,2025-03-20T15:30:00Z,2,S01\r\n"
      "\n"
      "M3,P0001,,,2025-03-20 09:15,,\n",
      "missions.csv", kZone);
  REQUIRE(missions.size() == 3);
  CHECK(missions[0].to == "P0250");
  CHECK(missions[0].release == geo::parse_iso8601("2025-03-20T15:00:00Z", kZone));
  CHECK(missions[1].id == "M,2");
  REQUIRE(missions[1].point);
  CHECK(missions[1].point->lon == -112.05);
  CHECK(missions[1].weight == 2);
  CHECK(missions[1].store == "S01");
  CHECK(missions[2].weight == 1);
  CHECK(missions[2].where == "missions.csv, line 5");
  // Written and read again, the same missions.
  const auto again = io::read_missions(io::write_missions_csv(missions, kZone), "again.csv", kZone);
  REQUIRE(again.size() == 3);
  CHECK(again[1].id == "M,2");
  CHECK(again[1].point->lat == 33.47);
  CHECK(again[0].release == missions[0].release);
  const auto lines =
      io::read_missions(io::write_missions_jsonl(missions, kZone), "again.jsonl", kZone);
  CHECK(lines[1].point->lon == -112.05);
  CHECK(lines[2].release == missions[2].release);
}

TEST_CASE("bad mission files name the file, the line and the field") {
  const std::string header = "id,to,lon,lat,release,weight,store\n";
  CHECK(error_of(header + "M1,P1,,,tomorrow,1,\n", "m.csv") ==
        "m.csv, line 2, field release | \"tomorrow\" is not an ISO 8601 time (expected e.g. "
        "2026-06-21T09:30:00-07:00)");
  CHECK(error_of(header + "M1,P1,,,2025-03-20T08:00,0,\n", "m.csv") ==
        "m.csv, line 2, field weight | the weight is a number > 0");
  CHECK(error_of(header + "M1,,abc,33.4,2025-03-20T08:00,1,\n", "m.csv") ==
        "m.csv, line 2, field lon | lon is not a number");
  CHECK(error_of(header + "M1,,-112,95,2025-03-20T08:00,1,\n", "m.csv") ==
        "m.csv, line 2, field lon | [lon, lat] must be a position on Earth");
  CHECK(error_of(header + "M1,,,,2025-03-20T08:00,1,\n", "m.csv")
            .rfind("m.csv, line 2, field to", 0) == 0);
  CHECK(error_of(header + "M1,P1,,,2025-03-20T08:00,1\n", "m.csv") ==
        "m.csv, line 2 | the row has 6 fields, the header 7");
  CHECK(error_of(header + "M1,P1,,,2025-03-20T08:00,1,\nM1,P2,,,2025-03-20T08:00,1,\n", "m.csv") ==
        "m.csv, line 3, field id | mission id \"M1\" is used twice (also m.csv, line 2)");
  CHECK(error_of("id,to,colour,release\n", "m.csv") ==
        "m.csv, line 1, field colour | unknown column \"colour\" (id, to, lon, lat, release, "
        "weight, store)");
  CHECK(error_of("id,to\n", "m.csv") == "m.csv, line 1 | the header needs a column \"release\"");
  CHECK(error_of(header + "\"M1,P1\n", "m.csv") == "m.csv, line 2 | a quoted field is not closed");
  CHECK(error_of("", "m.csv") == "m.csv | m.csv is empty (expected a header)");
  // JSON Lines: the same checks, by line.
  CHECK(error_of(R"({"id":"M1","to":"P1","release":"2025-03-20T08:00"})"
                 "\n"
                 R"({"id":"M2","to":7,"release":"2025-03-20T08:00"})"
                 "\n",
                 "m.jsonl") ==
        "m.jsonl, line 2, field to | \"to\" is a landing place id or [lon, lat]");
  CHECK(
      error_of(R"({"id":"M1","to":"P1","release":"2025-03-20T08:00","colour":"red"})", "m.jsonl") ==
      "m.jsonl, line 1, field colour | unknown field \"colour\" (id, to, release, weight, store)");
  CHECK(error_of(R"({"to":"P1","release":"2025-03-20T08:00"})", "m.jsonl") ==
        "m.jsonl, line 1, field id | \"id\" is required");
  CHECK(error_of("{\"id\": ", "m.jsonl").rfind("m.jsonl, line 1 | not valid JSON", 0) == 0);
  CHECK(error_of(R"([{"id":"M1","to":"P1","release":"x"}])", "m.json") ==
        "m.json, /0, field release | \"x\" is not an ISO 8601 time (expected e.g. "
        "2026-06-21T09:30:00-07:00)");
  CHECK(error_of("", "m.txt").find("a mission file is .csv") != std::string::npos);
  try {
    io::read_mission_file("/nonexistent/missions.csv", kZone);
    FAIL("no error");
  } catch (const Error& error) {
    CHECK(error.code() == ErrorCode::io_error);
  }
}

TEST_CASE("weather reports from GeoJSON: kinds, windows, factors, and the errors") {
  const auto areas =
      io::read_weather(nlohmann::json::parse(
                           R"({"type":"FeatureCollection","features":[
            {"type":"Feature","properties":{"id":"c1","kind":"cloud","factor":0.3,"from":"2025-03-20T09:00","to":"2025-03-20T12:00"},"geometry":)" +
                           kSquare + R"(},
            {"type":"Feature","properties":{"kind":"rain","from":"2025-03-20T10:00","to":"2025-03-20T11:00","arrival":"2025-03-20T09:30"},"geometry":{"type":"MultiPolygon","coordinates":[)" +
                           nlohmann::json::parse(kSquare)["coordinates"].dump() + "]}}]}"),
                       {"w.geojson", ""}, kZone);
  REQUIRE(areas.size() == 2);
  CHECK(areas[0].id == "c1");
  CHECK(areas[0].kind == dispatch::WeatherKind::cloud);
  CHECK(areas[0].factor == 0.3);
  CHECK_FALSE(areas[0].arrival);
  CHECK(areas[1].id == "W2");
  CHECK(areas[1].kind == dispatch::WeatherKind::rain);
  REQUIRE(areas[1].arrival);
  CHECK(*areas[1].arrival == geo::parse_iso8601("2025-03-20T16:30:00Z", kZone));
  CHECK(areas[1].polygons.size() == 1);
  CHECK(areas[1].where == "w.geojson, feature 1");

  auto feature = [](const std::string& properties, const std::string& geometry = kSquare) {
    return R"({"type":"Feature","properties":{)" + properties + R"(},"geometry":)" + geometry + "}";
  };
  CHECK(weather_error(
            feature(R"("kind":"hail","from":"2025-03-20T09:00","to":"2025-03-20T10:00")")) ==
        "weather.geojson, field kind | \"kind\" is cloud, rain or wind, not \"hail\"");
  CHECK(weather_error(
            feature(R"("kind":"cloud","from":"2025-03-20T09:00","to":"2025-03-20T10:00")")) ==
        "weather.geojson, field factor | a cloud report needs \"factor\": the charging rate's "
        "factor in [0, 1]");
  CHECK(weather_error(
            feature(
                R"("kind":"rain","factor":0.5,"from":"2025-03-20T09:00","to":"2025-03-20T10:00")"))
            .find("for cloud reports only") != std::string::npos);
  CHECK(weather_error(
            feature(R"("kind":"rain","from":"2025-03-20T11:00","to":"2025-03-20T10:00")")) ==
        "weather.geojson, field to | the window must end after it starts");
  CHECK(
      weather_error(feature(
          R"("kind":"rain","from":"2025-03-20T09:00","to":"2025-03-20T10:00","arrival":"2025-03-20T10:30")")) ==
      "weather.geojson, field arrival | a report cannot arrive after its window ends");
  CHECK(weather_error(feature(R"("kind":"rain","to":"2025-03-20T10:00")")) ==
        "weather.geojson, field from | \"from\" is required");
  CHECK(weather_error(feature(R"("kind":"rain","from":"2025-03-20T09:00","to":"2025-03-20T10:00")",
                              R"({"type":"Point","coordinates":[-112.07,33.45]})")) ==
        "weather.geojson, field geometry/type | a weather area is a Polygon or MultiPolygon, "
        "not Point");
  // Fuzz finding F6: a feature whose "type" is an object threw nlohmann's type_error.
  CHECK(weather_error(R"({"type":"FeatureCollection","features":[{"type":{"kind":"cloud"}}]})") ==
        "weather.geojson, feature 0 | each feature is a GeoJSON Feature");
  CHECK(weather_error(R"({"type":"Topology"})") ==
        "weather.geojson, field type | a weather report is a GeoJSON Feature or FeatureCollection");
  // In a request body, the same errors carry JSON pointers.
  try {
    io::read_weather(nlohmann::json::parse(
                         R"({"type":"FeatureCollection","features":[)" +
                         feature(R"("kind":"rain","from":"2025-03-20T09:00","to":"soon")") + "]}"),
                     {"", ""}, kZone);
    FAIL("no error");
  } catch (const Error& error) {
    CHECK(error.pointer() == "/features/0/properties/to");
    CHECK(error.code() == ErrorCode::invalid_value);
  }
}

}  // namespace sunroute::test
