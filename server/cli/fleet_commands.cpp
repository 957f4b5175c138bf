// `sunroute missions` and `sunroute simulate`: fleet dispatch on the command line
// (docs/FLEET.md).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "core/algorithms/registry.hpp"
#include "core/dispatch/dispatcher.hpp"
#include "core/dispatch/simulation.hpp"
#include "geo/fleet.hpp"
#include "geo/missions.hpp"
#include "geo/route.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/fleet_settings.hpp"
#include "server/cli/options.hpp"
#include "server/io/fleet_json.hpp"
#include "server/io/fleet_results.hpp"
#include "server/io/map_json.hpp"
#include "server/io/route_export.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;
using nlohmann::ordered_json;

[[noreturn]] void bad_option(const std::string& option, const std::string& message) {
  fail(ErrorCode::invalid_argument, message, option);
}

// The map of --map, partitioned (regions or the shortest mission), ready for routing.
geo::RoutingMap routing_map_of(const po::variables_map& values) {
  geo::ImportResult imported =
      geo::import_map(files_of(values, "map"), read_import_options(values));
  io::import_and_partition(imported, values["epsg"].as<int>());
  return geo::prepare_routing_map(std::move(imported.map), values["epsg"].as<int>());
}

// A date YYYY-MM-DD as an instant inside that local day (noon), for the fleet's clock.
geo::UtcSeconds noon_of(const std::string& date, const std::string& time_zone,
                        const std::string& option) {
  if (date.size() != 10 || date[4] != '-' || date[7] != '-')
    bad_option(option, option + " is a date YYYY-MM-DD, not \"" + date + "\"");
  try {
    return geo::parse_iso8601(date + "T12:00:00", time_zone);
  } catch (const geo::GeoError&) {
    bad_option(option, option + " is a date YYYY-MM-DD, not \"" + date + "\"");
  }
}

// Progress lines on standard error: at most one per second and per phase change, and the last.
class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& err, const geo::FleetGeoMap& map, bool quiet)
      : err_(err), map_(map), quiet_(quiet) {}
  void operator()(const dispatch::Progress& p) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool changed = p.phase != phase_;
    if (!changed && p.done != p.total && now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    phase_ = std::string(p.phase);
    err_ << "progress: " << p.phase << " " << p.done << "/" << p.total << ", clock "
         << geo::format_iso8601_local(map_.to_utc(p.clock_min), map_.time_zone) << "\n"
         << std::flush;
  }

 private:
  std::ostream& err_;
  const geo::FleetGeoMap& map_;
  bool quiet_;
  std::string phase_;
  std::chrono::steady_clock::time_point last_{};
};

std::string events_csv(const geo::FleetGeoMap& map, const dispatch::SimulationResult& result) {
  std::string out = "time,kind,mission,uav,place,detail\n";
  auto field = [](const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text)
      quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  };
  for (const dispatch::SimEvent& e : result.events) {
    out += geo::format_iso8601_utc(map.to_utc(e.t_min)) + "," +
           std::string(dispatch::to_string(e.kind)) + ",";
    out += (e.mission ? field(result.missions.at(*e.mission).id) : "") + ",";
    out += (e.uav && *e.uav < result.tracks.size() ? field(result.tracks[*e.uav].id) : "") + ",";
    out += (e.place ? field(map.id(*e.place)) : "") + "," + field(e.detail) + "\n";
  }
  return out;
}

}  // namespace

int missions_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options(
      "sunroute missions --map FILE --count N --seed S [--date D] --out FILE: a day of "
      "deliveries");
  options.add_options()("help,h", "show this help")(
      "map", po::value<std::vector<std::string>>()->composing(), "GIS file(s) of the map")(
      "count", po::value<std::uint32_t>()->default_value(200), "missions")(
      "seed", po::value<std::uint64_t>()->default_value(1), "random seed (same seed, same day)")(
      "date", po::value<std::string>()->default_value("2025-03-20"), "the local day, YYYY-MM-DD")(
      "open", po::value<double>()->default_value(7), "first release hour, local time")(
      "close", po::value<double>()->default_value(19), "releases before this hour")(
      "point-share", po::value<double>()->default_value(0),
      "fraction of destinations given as [lon, lat] near a place")(
      "express-share", po::value<double>()->default_value(0.1),
      "fraction of missions with weight 2")("out,o", po::value<std::string>()->default_value("-"),
                                            "file: .csv or .jsonl (- = CSV on standard output)");
  options.add(import_options());
  return run_command(args, options, out, err, [&](const po::variables_map& values) {
    geo::ImportResult imported =
        geo::import_map(files_of(values, "map"), read_import_options(values));
    io::import_and_partition(imported, values["epsg"].as<int>());
    geo::MissionGenerator spec;
    spec.count = values["count"].as<std::uint32_t>();
    spec.seed = values["seed"].as<std::uint64_t>();
    spec.date = values["date"].as<std::string>();
    spec.open_hour = values["open"].as<double>();
    spec.close_hour = values["close"].as<double>();
    spec.point_share = values["point-share"].as<double>();
    spec.express_share = values["express-share"].as<double>();
    if (spec.count == 0 || spec.count > 1'000'000) bad_option("--count", "--count is 1..1000000");
    const auto missions = geo::generate_missions(imported.map, spec);
    const std::string path = values["out"].as<std::string>();
    const std::string extension = std::filesystem::path(path).extension().string();
    if (path != "-" && extension != ".csv" && extension != ".jsonl" && extension != ".ndjson")
      bad_option("--out", "--out is a .csv or .jsonl file (or - for CSV on standard output)");
    const std::string& zone = imported.map.time_zone;
    write_output(path,
                 extension == ".jsonl" || extension == ".ndjson"
                     ? io::write_missions_jsonl(missions, zone)
                     : io::write_missions_csv(missions, zone),
                 out);
    return 0;
  });
}

int simulate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options(
      "sunroute simulate --map FILE --missions FILE [--weather FILE] [--out DIR]: a day of fleet "
      "dispatch");
  options.add_options()("help,h", "show this help")(
      "map", po::value<std::vector<std::string>>()->composing(), "GIS file(s) of the map")(
      "missions", po::value<std::string>(), "mission file: .csv, .jsonl or .json")(
      "weather", po::value<std::string>(), "weather reports: GeoJSON polygons")(
      "date", po::value<std::string>(),
      "day 0 of the clock, YYYY-MM-DD (default: the day of the first release)")(
      "uavs-per-store", po::value<std::uint32_t>(), "UAVs at every store (default: fleet_size)")(
      "update-regions", "move places to the store that serves them soonest first (Section 6.2)")(
      "out,o", po::value<std::string>(),
      "directory for missions.csv, missions.json, totals.json, events.csv, day.geojson")(
      "quiet,q", "no progress on standard error");
  options.add(fleet_settings_options());
  options.add(import_options());
  return run_command(args, options, out, err, [&](const po::variables_map& values) {
    if (!values.count("missions")) bad_option("--missions", "--missions FILE is required");
    const geo::RoutingMap routing = routing_map_of(values);
    const std::string& zone = routing.map.time_zone;
    const auto specs = io::read_mission_file(values["missions"].as<std::string>(), zone);
    if (specs.empty()) bad_option("--missions", "the mission file holds no mission");
    geo::UtcSeconds day = specs.front().release;
    for (const geo::MissionSpec& spec : specs)
      day = std::min(day, spec.release);
    if (values.count("date")) day = noon_of(values["date"].as<std::string>(), zone, "--date");
    geo::FleetOptions fleet_options;
    if (values.count("uavs-per-store")) {
      fleet_options.uavs_per_store = values["uavs-per-store"].as<std::uint32_t>();
      if (*fleet_options.uavs_per_store == 0 || *fleet_options.uavs_per_store > 1000)
        bad_option("--uavs-per-store", "--uavs-per-store is 1..1000");
    }
    geo::FleetGeoMap map = geo::fleet_map(routing, day, fleet_options);
    for (const std::string& warning : map.warnings)
      err << ordered_json{{"warning", warning}}.dump() << "\n";

    dispatch::SimulationInput input;
    for (const geo::MissionSpec& spec : specs)
      input.missions.push_back(geo::to_mission(map, spec));  // points become places here
    if (values.count("weather"))
      for (const geo::WeatherArea& area :
           io::read_weather_file(values["weather"].as<std::string>(), zone))
        for (dispatch::WeatherReport& report : geo::to_weather_reports(map, area))
          input.weather.push_back(std::move(report));
    const FleetSettings settings = read_fleet_settings(values);
    input.settings = settings.routing;
    if (input.settings.charging_model == "solar-position") input.settings.site = map.solar_site();
    input.lookahead = settings.lookahead;
    input.update_regions = values.count("update-regions") > 0;
    input.map = map.fleet;
    const auto problems = dispatch::fleet_problems(input.map, input.settings);
    if (!problems.empty()) bad_option("", problems.front());

    ProgressPrinter printer(err, map, values.count("quiet") > 0);
    const auto started = std::chrono::steady_clock::now();
    const dispatch::SimulationResult result =
        dispatch::simulate(input, [&printer](const dispatch::Progress& p) { printer(p); });
    const double run_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();

    std::vector<std::string> uav_ids;
    for (const dispatch::UavTrack& track : result.tracks)
      uav_ids.push_back(track.id);
    Minutes end = 0;
    for (const dispatch::SimEvent& e : result.events)
      end = std::max(end, e.t_min);
    ordered_json totals = io::totals_json(map, result.totals);
    totals["capacity_violations"] = result.capacity_violations;
    ordered_json moved = ordered_json::array();
    for (const dispatch::RegionChange& change : result.region_changes)
      moved.push_back({{"place", map.id(change.place)},
                       {"from", map.store_ids.at(change.from)},
                       {"to", map.store_ids.at(change.to)},
                       {"mission_min", change.mission_min}});
    totals["region_changes"] = moved;
    totals["run_ms"] = run_ms;
    totals["uavs"] = result.tracks.size();
    totals["clock"] = {{"origin", geo::format_iso8601_utc(map.clock.origin)},
                       {"time_zone", map.time_zone}};
    totals["settings"] = settings_summary(settings);

    if (values.count("out")) {
      const std::filesystem::path dir(values["out"].as<std::string>());
      std::error_code error;
      std::filesystem::create_directories(dir, error);
      if (error)
        fail(ErrorCode::io_error, "cannot create \"" + dir.string() + "\": " + error.message(),
             "--out");
      ordered_json rows = ordered_json::array();
      for (const dispatch::MissionResult& row : result.missions)
        rows.push_back(io::mission_row_json(map, row, uav_ids));
      write_output((dir / "missions.csv").string(),
                   io::mission_rows_csv(map, result.missions, uav_ids), out);
      write_output((dir / "missions.json").string(),
                   ordered_json{{"missions", rows}}.dump(1) + "\n", out);
      write_output((dir / "events.csv").string(), events_csv(map, result), out);
      const geo::FeatureLayer day_layer = geo::fleet_day_layer(map, result, end);
      write_output(
          (dir / "day.geojson").string(),
          geo::write_geojson(day_layer, "\"totals\":" + io::totals_json(map, result.totals).dump()),
          out);
      write_output((dir / "totals.json").string(), totals.dump(2) + "\n", out);
    }
    out << totals.dump(2) << "\n";
    if (!result.capacity_violations.empty()) {
      err << ordered_json{{"error", "the final plans break a capacity or closure"},
                          {"violations", result.capacity_violations}}
                 .dump()
          << "\n";
      return 1;  // a bug: both planners must end without any
    }
    return 0;
  });
}

}  // namespace sunroute::cli
