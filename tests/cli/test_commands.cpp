// `sunroute import`, `route` and `export` as a user runs them (without a process).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "server/cli/commands.hpp"
#include "tests/cli/cli_run.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {}  // namespace

TEST_CASE("sunroute import summarises the sample city") {
  const Run result = run({"import", sample_city("phoenix.gpkg")});
  REQUIRE(result.status == 0);
  const auto summary = nlohmann::json::parse(result.out);
  CHECK(summary["places"] == 465);
  CHECK(summary["stores"] == 15);
  CHECK(summary["regions"] == 15);
  CHECK(summary["regions_generated"] == false);
  CHECK(summary["time_zone"] == "America/Phoenix");
  CHECK(summary["frame"]["epsg"] == 32612);
  CHECK(summary["assigned"]["region"] == 465);
  CHECK(summary["unreachable"].empty());
  CHECK(summary["layers"].size() == 3);
}

TEST_CASE("sunroute import reports bad data with its place and exit status 2") {
  const TempDir dir;
  const auto bad =
      dir.file("places.geojson", point_collection({{"\"id\":\"P1\",\"rho\":2", kPhoenix}}));
  const Run result = run({"import", bad});
  CHECK(result.status == 2);
  const auto error = nlohmann::json::parse(result.err);
  CHECK(error["code"] == "invalid_data");
  CHECK(error["pointer"] == bad + ", layer places, feature 0, field rho");
  CHECK(run({"import", bad, "--mapping", "colour=red"}).status == 2);
  CHECK(run({"import"}).status == 2);
}

TEST_CASE("sunroute route writes the route file, and nothing when it fails") {
  const TempDir dir;
  const std::string out = dir.path("route.geojson");
  const Run ok =
      run({"route", "--map", sample_city("phoenix.gpkg"), "--from", "S01", "--to", "P0250",
           "--depart", "2026-06-21T08:00:00", "--charging", "dynamic", "-o", out});
  REQUIRE(ok.status == 0);
  const auto route = nlohmann::json::parse(read_file(out));
  CHECK(route["totals"]["status"] == "ok");
  CHECK(route["request"]["charging_model"] == "kaplanis");
  CHECK(route["request"]["depart"] == "2026-06-21T15:00:00Z");

  const std::string missing = dir.path("missing.geojson");
  const Run unknown = run({"route", "--map", sample_city("phoenix.gpkg"), "--from", "S01", "--to",
                           "P9999", "--depart", "2026-06-21T08:00:00", "-o", missing});
  CHECK(unknown.status == 2);
  CHECK(nlohmann::json::parse(unknown.err)["code"] == "unknown_place");
  CHECK(!std::filesystem::exists(missing));
  // No temporary file is left behind either: the directory holds the first route only.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path("")))
    ++files;
  CHECK(files == 1);
  const Run bad_time = run({"route", "--map", sample_city("phoenix.gpkg"), "--from", "S01", "--to",
                            "P0250", "--depart", "noon", "-o", missing});
  CHECK(bad_time.status == 2);
  CHECK_THAT(bad_time.err, Catch::Contains("not an ISO 8601 time"));
  CHECK(nlohmann::json::parse(bad_time.err)["pointer"] == "--depart");
  const Run goa = run({"route", "--map", sample_city("phoenix.gpkg"), "--from", "S01", "--to",
                       "P0250", "--depart", "2026-06-21T08:00:00", "--charging", "dynamic",
                       "--algorithm", "goa", "-o", missing});
  CHECK(goa.status == 2);
  // The API's reader, so the API's code and words, with the option as the pointer.
  CHECK(nlohmann::json::parse(goa.err) ==
        nlohmann::json{{"code", "invalid_value"},
                       {"message", "algorithm \"goa\" does not work with time-dependent charging"},
                       {"pointer", "--algorithm"}});
  const Run unknown_algorithm =
      run({"route", "--map", sample_city("phoenix.gpkg"), "--from", "S01", "--to", "P0250",
           "--depart", "2026-06-21T08:00:00", "--algorithm", "fastest", "-o", missing});
  CHECK(unknown_algorithm.status == 2);
  CHECK(nlohmann::json::parse(unknown_algorithm.err)["code"] == "unknown_algorithm");
  CHECK(nlohmann::json::parse(unknown_algorithm.err)["pointer"] == "--algorithm");
  const Run coarse =
      run({"route", "--map", sample_city("phoenix.gpkg"), "--from", "S01", "--to", "P0250",
           "--depart", "2026-06-21T08:00:00", "--time-step", "61", "-o", missing});
  CHECK(coarse.status == 2);
  CHECK(nlohmann::json::parse(coarse.err) ==
        nlohmann::json{{"code", "invalid_value"},
                       {"message", "\"time_step_min\" is from 0.01 to 60 minutes"},
                       {"pointer", "--time-step"}});
  CHECK(!std::filesystem::exists(missing));
}

TEST_CASE("sunroute route flies a drone profile from a file with a payload") {
  const TempDir dir;
  const std::string profile = dir.path("x3.json");
  {
    std::ofstream file(profile);
    file << R"({"id":"x3","max_range_km":3,"max_flight_min":50,"full_charge_min":120,)"
            R"("max_payload_kg":2,"range_at_max_payload_km":2})";
  }
  auto route = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"route",  "--map",    sample_city("phoenix.gpkg"),
                                  "--from", "S01",      "--to",
                                  "P0250",  "--depart", "2026-06-21T08:00:00"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  const Run paper = route({});
  const Run empty = route({"--uav", profile});
  const Run heavy = route({"--uav", profile, "--payload", "1"});
  REQUIRE(paper.status == 0);
  REQUIRE(empty.status == 0);
  REQUIRE(heavy.status == 0);
  const auto p = nlohmann::json::parse(paper.out), e = nlohmann::json::parse(empty.out),
             h = nlohmann::json::parse(heavy.out);
  CHECK(p["request"]["uav"] == "paper-2022");
  CHECK(e["request"]["uav"] == "x3");
  CHECK(e["request"]["max_range_km"] == 3.0);
  CHECK(h["request"]["payload_kg"] == 1.0);
  CHECK(h["request"]["max_range_km"].get<double>() == Approx(2.5));  // halfway to 2 km
  CHECK(h["request"]["max_flight_min"].get<double>() == Approx(2.5 / 3 * 50));
  CHECK(e["totals"]["total_min"] < p["totals"]["total_min"]);
  CHECK(h["totals"]["total_min"] >= e["totals"]["total_min"]);
  // The .plan flies the profile's speed (MAV_CMD_DO_CHANGE_SPEED, param 2 in m/s): 3 km in 50
  // min is 1 m/s; paper-2022's 1.5 km in 25 min too, so a 6 km, 50 min drone tells them apart.
  {
    std::ofstream file(profile);
    file << R"({"id":"x6","max_range_km":6,"max_flight_min":50})";
  }
  const Run plan = route({"--uav", profile, "--format", "plan"});
  REQUIRE(plan.status == 0);
  std::vector<double> speeds;
  const auto plan_file = nlohmann::json::parse(plan.out);
  for (const auto& item : plan_file["mission"]["items"])
    if (item["command"] == 178) speeds.push_back(item["params"][1].get<double>());
  REQUIRE(!speeds.empty());
  for (const double speed : speeds)
    CHECK(speed == Approx(2.0));  // 6000 m / 3000 s
  const Run over = route({"--uav", profile, "--payload", "2.5"});
  CHECK(over.status == 2);
  CHECK(nlohmann::json::parse(over.err)["pointer"] == "--payload");
  const Run missing = route({"--uav", dir.path("none.json")});
  CHECK(missing.status == 2);
  CHECK(nlohmann::json::parse(missing.err)["pointer"] == "--uav");
  const std::string bad = dir.path("bad.json");
  {
    std::ofstream file(bad);
    file << R"({"max_range_km":2,"range_at_max_payload_km":2.5})";
  }
  const Run invalid = route({"--uav", bad});
  CHECK(invalid.status == 2);
  CHECK(nlohmann::json::parse(invalid.err)["pointer"] == "--uav /range_at_max_payload_km");
  const Run paper_payload = route({"--payload", "0.5"});  // paper-2022 carries nothing
  CHECK(paper_payload.status == 2);
}

TEST_CASE("sunroute export writes map layers that import again") {
  const TempDir dir;
  for (const char* format : {"gpkg", "kml", "shp"}) {
    INFO(format);
    const std::string out =
        dir.path(std::string("city.") + (std::string(format) == "shp" ? "zip" : format));
    REQUIRE(run({"export", "--map", sample_city("phoenix.gpkg"), "--format", format, "-o", out})
                .status == 0);
    const auto again = nlohmann::json::parse(run({"import", out}).out);
    CHECK(again["places"] == 465);
    CHECK(again["stores"] == 15);
  }
  const std::string regions = dir.path("regions.geojson");
  REQUIRE(run({"export", "--map", sample_city("geojson/landing_places.geojson"), "--map",
               sample_city("geojson/stores.geojson"), "--layer", "regions", "--format", "geojson",
               "-o", regions})
              .status == 0);
  const auto generated = read_with_gdal(regions);
  REQUIRE(generated.size() == 1);
  CHECK(generated[0].features == 15);  // one Voronoi cell per store
  const std::string gpx = dir.path("places.gpx");
  REQUIRE(
      run({"export", "--map", sample_city("phoenix.gpkg"), "--format", "gpx", "-o", gpx}).status ==
      0);
  CHECK(read_with_gdal(gpx).at(0).features == 465 + 15);  // waypoints
  CHECK(run({"export", "--map", sample_city("phoenix.gpkg"), "--format", "geojson"}).status == 2);
}

}  // namespace sunroute::test
