// `sunroute missions` and `sunroute simulate` as a user runs them (without a process): a small
// generated day of the sample city, checked from the outside. The totals must be the sums of
// the CSV rows, and no place may ever hold more UAVs than its capacity, counted here again from
// the stops in missions.json with code of its own.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "geo/import.hpp"
#include "server/cli/commands.hpp"
#include "tests/cli/cli_run.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;

// A CSV file with a header as rows of column -> text (no quoted commas in what we check).
std::vector<std::map<std::string, std::string>> csv_rows(const std::string& text) {
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : l) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        fields.push_back(field), field.clear();
      else
        field += c;
    }
    fields.push_back(field);
    return fields;
  };
  while (std::getline(lines, line)) {
    if (header.empty()) {
      header = split(line);
      continue;
    }
    const auto fields = split(line);
    REQUIRE(fields.size() == header.size());
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i)
      row[header[i]] = fields[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

// The most UAVs on the ground at once per place, from the rows' stops: a UAV is at a place over
// [arrive_min, depart_min] of each stop; it counts once however many of its spans meet there;
// a UAV at its own store does not count (the store holds its fleet).
std::map<std::string, int> occupancy_of(const json& missions) {
  struct Span {
    double from, to;
    std::string uav;
  };
  std::map<std::string, std::vector<Span>> spans;
  for (const json& row : missions) {
    if (row["status"] != "planned") continue;
    const std::string uav = row["uav"];
    const std::string home = uav.substr(0, uav.rfind('-'));
    for (const char* leg : {"outbound", "inbound"})
      for (const json& stop : row[leg]) {
        if (stop["place"] == home) continue;
        spans[stop["place"]].push_back({stop["arrive_min"], stop["depart_min"], uav});
      }
  }
  std::map<std::string, int> most;
  for (const auto& [place, list] : spans) {
    for (const Span& at : list)
      for (const double t : {at.from, at.to}) {
        std::set<std::string> present;
        for (const Span& s : list)
          if (s.from <= t && t <= s.to) present.insert(s.uav);
        most[place] = std::max(most[place], static_cast<int>(present.size()));
      }
  }
  return most;
}

// Every check of one simulation's output directory against the map's capacities.
void check_day(const std::string& dir, const std::map<std::string, int>& capacity,
               int uavs_per_store) {
  const json totals = json::parse(read_file(dir + "/totals.json"));
  const json missions = json::parse(read_file(dir + "/missions.json"))["missions"];
  const auto rows = csv_rows(read_file(dir + "/missions.csv"));
  REQUIRE(rows.size() == missions.size());
  REQUIRE(totals["missions"] == rows.size());
  CHECK(totals["capacity_violations"].empty());

  // Totals = sums of the CSV rows.
  double mission_min = 0, charge_min = 0, waiting_min = 0;
  std::vector<double> delivery;
  int planned = 0, delayed = 0, reroutes = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    CHECK(row.at("id") == missions[i]["id"]);
    reroutes += std::stoi(row.at("reroutes"));
    if (row.at("status") != "planned") continue;
    ++planned;
    mission_min += std::stod(row.at("mission_min"));
    charge_min += std::stod(row.at("charge_min"));
    waiting_min += std::stod(row.at("waiting_min"));
    delivery.push_back(std::stod(row.at("delivery_min")));
    if (std::stoi(row.at("delay_days")) > 0) ++delayed;
  }
  CHECK(totals["planned"] == planned);
  CHECK(totals["delayed"] == delayed);
  CHECK(totals["reroutes"] == reroutes);
  CHECK(totals["total_mission_min"].get<double>() == Approx(mission_min).epsilon(1e-12));
  CHECK(totals["total_charge_min"].get<double>() == Approx(charge_min).epsilon(1e-12));
  CHECK(totals["total_waiting_min"].get<double>() == Approx(waiting_min).epsilon(1e-12));
  REQUIRE(!delivery.empty());
  double sum = 0;
  for (double d : delivery)
    sum += d;
  CHECK(totals["mean_delivery_min"].get<double>() == Approx(sum / delivery.size()));
  std::sort(delivery.begin(), delivery.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * delivery.size()));
  CHECK(totals["p95_delivery_min"].get<double>() == Approx(delivery[rank - 1]));

  // No place over its capacity, counted independently; the totals' maxima agree.
  const auto occupancy = occupancy_of(missions);
  REQUIRE_FALSE(occupancy.empty());
  for (const auto& [place, most] : occupancy) {
    INFO(place);
    const auto found = capacity.find(place);
    const int limit =
        found != capacity.end() ? found->second : (place[0] == 'S' ? uavs_per_store : 1);
    CHECK(most <= limit);
    CHECK(totals["max_occupancy"].value(place, 0) == most);
  }
}

}  // namespace

TEST_CASE("sunroute simulate on a generated day: totals are the rows' sums, no place overfull") {
  const TempDir dir;
  const std::string map = sample_city("phoenix.gpkg");
  std::map<std::string, int> capacity;
  for (const auto& place : geo::import_map({map}, {}).map.places)
    capacity[place.id] = place.capacity;

  const Run missions =
      run({"missions", "--map", map, "--count", "14", "--seed", "5", "--out", dir.path("day.csv")});
  REQUIRE(missions.status == 0);
  // The same seed, the same file.
  REQUIRE(run({"missions", "--map", map, "--count", "14", "--seed", "5", "--out",
               dir.path("again.csv")})
              .status == 0);
  CHECK(read_file(dir.path("day.csv")) == read_file(dir.path("again.csv")));

  // Rain over downtown at midday: some missions fly around it or wait.
  const std::string weather = dir.file(
      "rain.geojson",
      R"({"type":"Feature","properties":{"id":"storm","kind":"rain","from":"2025-03-20T11:00:00","to":"2025-03-20T13:00:00","arrival":"2025-03-20T10:30:00"},
          "geometry":{"type":"Polygon","coordinates":[[[-112.09,33.43],[-112.04,33.43],[-112.04,33.48],[-112.09,33.48],[-112.09,33.43]]]}})");

  SECTION("prioritized, with rain") {
    const Run sim = run({"simulate", "--map", map, "--missions", dir.path("day.csv"), "--weather",
                         weather, "--uavs-per-store", "1", "--out", dir.path("sim"), "--quiet"});
    INFO(sim.err);
    REQUIRE(sim.status == 0);
    check_day(dir.path("sim"), capacity, 1);
    const json totals = json::parse(sim.out);
    CHECK(totals["settings"]["planner"] == "prioritized");
    CHECK(totals["repair_rounds"] == 0);
    CHECK(totals["reroutes"].get<int>() >= 1);  // the storm moved someone
    // The day as GeoJSON: GDAL reads it, with date-times QGIS's Temporal Controller plays.
    const auto layers = read_with_gdal(dir.path("sim/day.geojson"));
    REQUIRE(layers.size() == 1);
    CHECK(layers[0].field_type("start_time") == "DateTime");
    CHECK(layers[0].field_type("end_time") == "DateTime");
    CHECK(read_file(dir.path("sim/events.csv")).find(",weather,") != std::string::npos);
  }
  SECTION("the rank protocol") {
    const Run sim =
        run({"simulate", "--map", map, "--missions", dir.path("day.csv"), "--uavs-per-store", "1",
             "--planner", "rank", "--out", dir.path("rank"), "--quiet"});
    INFO(sim.err);
    REQUIRE(sim.status == 0);
    check_day(dir.path("rank"), capacity, 1);
  }
}

TEST_CASE("sunroute simulate refuses bad input with the file, line and field, exit status 2") {
  const TempDir dir;
  const std::string map = sample_city("phoenix.gpkg");
  const std::string missions = dir.file(
      "m.csv", "id,to,release\nM1,P0250,2025-03-20T08:00:00\nM2,P9999,2025-03-20T08:00:00\n");
  Run sim = run({"simulate", "--map", map, "--missions", missions, "--quiet"});
  CHECK(sim.status == 2);
  json error = json::parse(sim.err);
  CHECK(error["code"] == "unknown_place");
  CHECK(error["pointer"] == "m.csv, line 3, field to");
  const std::string weather =
      dir.file("w.geojson", R"({"type":"Feature","properties":{"kind":"rain"},"geometry":null})");
  const std::string good = dir.file("g.csv", "id,to,release\nM1,P0250,2025-03-20T08:00:00\n");
  sim = run({"simulate", "--map", map, "--missions", good, "--weather", weather, "--quiet"});
  CHECK(sim.status == 2);
  error = json::parse(sim.err);
  CHECK(error["code"] == "invalid_data");
  CHECK_THAT(error["pointer"].get<std::string>(), Catch::StartsWith("w.geojson"));
  sim = run({"simulate", "--map", map, "--missions", good, "--planner", "fastest"});
  CHECK(sim.status == 2);
  CHECK(json::parse(sim.err)["pointer"] == "--planner");
  sim = run({"missions", "--map", map, "--count", "3", "--date", "2025-02-30"});
  CHECK(sim.status == 2);
}

}  // namespace sunroute::test
