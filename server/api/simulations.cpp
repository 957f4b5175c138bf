#include "server/api/simulations.hpp"

#include <chrono>
#include <iostream>
#include <limits>
#include <set>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/dispatch/dispatcher.hpp"
#include "geo/clock.hpp"
#include "geo/geo_error.hpp"
#include "geo/missions.hpp"
#include "server/api/problem.hpp"
#include "server/io/fleet_json.hpp"
#include "server/io/fleet_results.hpp"
#include "server/io/route_export.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

const std::set<std::string> kFields{
    "missions",          "generate",  "weather",        "date",           "uavs_per_store",
    "planner",           "charging",  "charging_model", "algorithm",      "emergency_algorithm",
    "emergency_nop_max", "lookahead", "time_step_min",  "horizon_km",     "reserve",
    "night_flight",      "tau1",      "max_delay_days", "update_regions", "threads"};
const std::set<std::string> kGenerateFields{"count", "seed",        "date",         "open",
                                            "close", "point_share", "express_share"};

// Step one: the body's fields and their JSON types.
void check_syntax(const json& body) {
  if (!body.is_object()) fail(ErrorCode::wrong_type, "a simulation request is a JSON object");
  for (const auto& [key, value] : body.items())
    if (!kFields.count(key))
      fail(ErrorCode::unknown_field, "unknown field \"" + key + "\"", "/" + key);
  if (body.contains("missions") == body.contains("generate"))
    fail(ErrorCode::missing_field,
         "give the day's missions in \"missions\" or ask for them with \"generate\" (one of the "
         "two)",
         "/missions");
  auto expect = [&body](const json& object, const std::string& at, const char* key,
                        bool (json::*is)() const, const char* what) {
    (void)body;
    if (object.contains(key) && !(object[key].*is)())
      fail(ErrorCode::wrong_type, std::string("\"") + key + "\" must be " + what, at + "/" + key);
  };
  expect(body, "", "missions", &json::is_array, "an array of missions");
  expect(body, "", "generate", &json::is_object, "an object");
  expect(body, "", "weather", &json::is_object, "a GeoJSON Feature or FeatureCollection");
  for (const char* text : {"date", "planner", "charging", "charging_model", "algorithm",
                           "emergency_algorithm", "lookahead"})
    expect(body, "", text, &json::is_string, "a string");
  for (const char* whole : {"uavs_per_store", "emergency_nop_max", "max_delay_days", "threads"})
    expect(body, "", whole, &json::is_number_integer, "a whole number");
  for (const char* number : {"time_step_min", "horizon_km", "reserve", "tau1"})
    expect(body, "", number, &json::is_number, "a number");
  for (const char* flag : {"night_flight", "update_regions"})
    expect(body, "", flag, &json::is_boolean, "true or false");
  if (body.contains("missions"))
    for (std::size_t i = 0; i < body["missions"].size(); ++i)
      io::check_mission_syntax(body["missions"][i], {"", "/missions/" + std::to_string(i)}, false);
  if (body.contains("generate")) {
    const json& generate = body["generate"];
    for (const auto& [key, value] : generate.items())
      if (!kGenerateFields.count(key))
        fail(ErrorCode::unknown_field, "unknown field \"" + key + "\"", "/generate/" + key);
    if (!generate.contains("count"))
      fail(ErrorCode::missing_field, "\"count\" is required", "/generate/count");
    expect(generate, "/generate", "count", &json::is_number_integer, "a whole number");
    expect(generate, "/generate", "seed", &json::is_number_unsigned, "a whole number >= 0");
    expect(generate, "/generate", "date", &json::is_string, "a date YYYY-MM-DD");
    for (const char* number : {"open", "close", "point_share", "express_share"})
      expect(generate, "/generate", number, &json::is_number, "a number");
  }
}

std::int64_t whole(const json& body, const char* key, std::int64_t fallback, std::int64_t lo,
                   std::int64_t hi, const std::string& at = "") {
  const std::int64_t value = body.value(key, fallback);
  if (value < lo || value > hi)
    fail(ErrorCode::invalid_value,
         std::string("\"") + key + "\" is " + std::to_string(lo) + ".." + std::to_string(hi),
         at + "/" + key);
  return value;
}

// A date YYYY-MM-DD as noon of that local day.
double noon_of(const std::string& date, const std::string& zone, const std::string& pointer) {
  try {
    if (date.size() != 10 || date[4] != '-' || date[7] != '-') throw std::invalid_argument("");
    return geo::parse_iso8601(date + "T12:00:00", zone);
  } catch (const std::exception&) {
    fail(ErrorCode::invalid_value, "a date is YYYY-MM-DD, not \"" + date + "\"", pointer);
  }
}

ordered_json read_settings(const json& body, dispatch::RoutingSettings& s,
                           dispatch::Lookahead& lookahead) {
  const auto planner = dispatch::planner_from_string(body.value("planner", "prioritized"));
  if (!planner) fail(ErrorCode::invalid_value, "\"planner\" is rank or prioritized", "/planner");
  s.planner = *planner;
  const std::string charging = body.value("charging", "dynamic");
  if (charging != "static" && charging != "dynamic")
    fail(ErrorCode::invalid_value, "\"charging\" is static or dynamic", "/charging");
  const bool dynamic = charging == "dynamic";
  s.charging_model = body.value("charging_model", dynamic ? "kaplanis" : "static");
  bool known = false;
  for (std::string_view model : charging_model_names())
    known = known || model == s.charging_model;
  if (!known || (s.charging_model == "static") == dynamic)
    fail(ErrorCode::invalid_value,
         "charging model \"" + s.charging_model + "\" does not go with " + charging + " charging",
         "/charging_model");
  s.algorithm = body.value("algorithm", "exact");
  const AlgorithmInfo* algorithm = find_algorithm(s.algorithm);
  if (!algorithm)
    fail(ErrorCode::unknown_algorithm, "unknown algorithm \"" + s.algorithm + "\"", "/algorithm");
  if (dynamic ? !algorithm->dynamic_charging : !algorithm->static_charging)
    fail(ErrorCode::invalid_value,
         "algorithm \"" + s.algorithm + "\" does not work with " + charging + " charging",
         "/algorithm");
  s.emergency_algorithm = body.value("emergency_algorithm", dynamic ? "heuristic" : "exact");
  if (s.emergency_algorithm != "heuristic" && s.emergency_algorithm != "exact")
    fail(ErrorCode::invalid_value, "\"emergency_algorithm\" is heuristic or exact",
         "/emergency_algorithm");
  if (!dynamic && s.emergency_algorithm == "heuristic")
    fail(ErrorCode::invalid_value, "the heuristic works with dynamic charging only",
         "/emergency_algorithm");
  s.emergency_nop_max = static_cast<std::uint32_t>(whole(body, "emergency_nop_max", 5, 1, 1000));
  const std::string ahead = body.value("lookahead", "day");
  if (ahead == "day")
    lookahead = dispatch::Lookahead::day;
  else if (ahead == "release")
    lookahead = dispatch::Lookahead::release;
  else
    fail(ErrorCode::invalid_value, "\"lookahead\" is day or release", "/lookahead");
  s.time_step_min = body.value("time_step_min", 0.5);
  if (!(s.time_step_min >= 0.05 && s.time_step_min <= 10))
    fail(ErrorCode::invalid_value, "\"time_step_min\" is 0.05 to 10 minutes", "/time_step_min");
  s.horizon_km = body.value("horizon_km", 1.5);
  if (!(s.horizon_km >= 0 && s.horizon_km <= 100))
    fail(ErrorCode::invalid_value, "\"horizon_km\" is 0 to 100", "/horizon_km");
  s.uav.reserve = body.value("reserve", 0.0);
  if (!(s.uav.reserve >= 0 && s.uav.reserve < 1))
    fail(ErrorCode::invalid_value, "\"reserve\" is in [0, 1)", "/reserve");
  s.night_flight = body.value("night_flight", false);
  s.tau1 = body.value("tau1", 0.5);
  if (!(s.tau1 >= 0 && s.tau1 <= 1))
    fail(ErrorCode::invalid_value, "\"tau1\" is in [0, 1]", "/tau1");
  s.max_delay_days = static_cast<std::uint32_t>(whole(body, "max_delay_days", 3, 0, 30));
  s.threads = static_cast<unsigned>(whole(body, "threads", 1, 1, 4));
  return io::settings_summary_json(s, lookahead);
}

// Stops a simulation from its progress callback.
struct Stopped {
  std::string why;
};

}  // namespace

PreparedSimulation prepare_simulation(const json& body, const geo::RoutingMap& routing,
                                      const FleetConfig& config) {
  check_syntax(body);
  const std::string& zone = routing.map.time_zone;
  PreparedSimulation out;
  // The missions: given, or generated for the map (the same seed, the same day).
  std::vector<geo::MissionSpec> specs;
  if (body.contains("missions")) {
    const json& list = body["missions"];
    if (list.empty()) fail(ErrorCode::invalid_value, "no missions", "/missions");
    if (list.size() > config.max_simulation_missions)
      fail(ErrorCode::too_big,
           std::to_string(list.size()) + " missions; this server simulates at most " +
               std::to_string(config.max_simulation_missions),
           "/missions");
    for (std::size_t i = 0; i < list.size(); ++i) {
      geo::MissionSpec spec =
          io::read_mission(list[i], {"", "/missions/" + std::to_string(i)}, zone);
      if (spec.id.empty()) spec.id = "#" + std::to_string(i + 1);
      specs.push_back(std::move(spec));
    }
  } else {
    const json& generate = body["generate"];
    const std::int64_t count = generate["count"].get<std::int64_t>();
    if (count > static_cast<std::int64_t>(config.max_simulation_missions))
      fail(ErrorCode::too_big,
           std::to_string(count) + " missions; this server simulates at most " +
               std::to_string(config.max_simulation_missions),
           "/generate/count");
    geo::MissionGenerator spec;
    spec.count = static_cast<std::uint32_t>(whole(generate, "count", 1, 1, 1'000'000, "/generate"));
    spec.seed = generate.value("seed", std::uint64_t{1});
    spec.date = generate.value("date", spec.date);
    spec.open_hour = generate.value("open", spec.open_hour);
    spec.close_hour = generate.value("close", spec.close_hour);
    spec.point_share = generate.value("point_share", spec.point_share);
    spec.express_share = generate.value("express_share", spec.express_share);
    try {
      specs = geo::generate_missions(routing.map, spec);
    } catch (const geo::GeoError& error) {
      fail(ErrorCode::invalid_value, error.what(), "/generate");
    }
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (!ids.insert(specs[i].id).second)
      fail(ErrorCode::duplicate_id, "mission id \"" + specs[i].id + "\" twice",
           "/missions/" + std::to_string(i) + "/id");

  geo::UtcSeconds day = std::numeric_limits<double>::infinity();
  for (const geo::MissionSpec& spec : specs)
    day = std::min(day, spec.release);
  if (body.contains("date")) day = noon_of(body["date"], zone, "/date");
  geo::FleetOptions options;
  if (body.contains("uavs_per_store"))
    options.uavs_per_store = static_cast<std::uint32_t>(whole(body, "uavs_per_store", 1, 1, 1000));
  out.map = geo::fleet_map(routing, day, options);

  dispatch::SimulationInput& input = out.input;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const geo::MissionSpec& spec = specs[i];
    const std::string where =
        body.contains("missions") ? "/missions/" + std::to_string(i) : "/generate";
    if (!spec.to.empty()) {
      const auto place = out.map.place(spec.to);
      if (!place)
        fail(ErrorCode::unknown_place, "no landing place \"" + spec.to + "\"", where + "/to");
      if (out.map.is_store[*place])
        fail(ErrorCode::invalid_value, "\"" + spec.to + "\" is a store", where + "/to");
    }
    if (!spec.store.empty() && !out.map.store(spec.store))
      fail(ErrorCode::unknown_place, "no store \"" + spec.store + "\"", where + "/store");
    if (out.map.to_core(spec.release) < 0)
      fail(ErrorCode::invalid_value, "the release is before \"date\"'s 06:00", where + "/release");
    input.missions.push_back(geo::to_mission(out.map, spec));
  }
  if (body.contains("weather")) {
    for (const geo::WeatherArea& area : io::read_weather(body["weather"], {"", "/weather"}, zone)) {
      try {
        for (dispatch::WeatherReport& report : geo::to_weather_reports(out.map, area))
          input.weather.push_back(std::move(report));
      } catch (const geo::GeoError& error) {
        const std::string message = error.what();
        const auto colon = message.find(": ");
        fail(ErrorCode::invalid_value,
             colon == std::string::npos ? message : message.substr(colon + 2),
             (area.where == "the report" ? "/weather" : area.where) + "/" + error.where().field);
      }
    }
  }
  out.settings = read_settings(body, input.settings, input.lookahead);
  if (input.settings.charging_model == "solar-position") input.settings.site = out.map.solar_site();
  input.update_regions = body.value("update_regions", false);
  input.map = out.map.fleet;
  const auto problems = dispatch::fleet_problems(input.map, input.settings);
  if (!problems.empty()) fail(ErrorCode::invalid_value, problems.front());
  return out;
}

SimulationRunner::SimulationRunner(db::Database& database, MapLoader maps, FleetConfig config)
    : database_(database), maps_(std::move(maps)), config_(std::move(config)) {
  for (const db::SimulationRecord& record : database_.unfinished_simulations())
    queue_.push_back(record.id);
  worker_ = std::thread([this] { work(); });
}

SimulationRunner::~SimulationRunner() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

std::int64_t SimulationRunner::submit(std::int64_t map_id, const json& body) {
  const auto routing = maps_(map_id);
  prepare_simulation(body, *routing, config_);  // every error now, not in the background
  {
    std::lock_guard lock(mutex_);
    if (queue_.size() >= config_.max_queued_simulations)
      fail(ErrorCode::unavailable,
           std::to_string(queue_.size()) + " simulations are waiting already; try again later");
  }
  const std::int64_t id = database_.insert_simulation(map_id, body.dump());
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(id);
  }
  changed_.notify_all();
  return id;
}

void SimulationRunner::wait_idle() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return (queue_.empty() && !busy_) || stopping_; });
}

void SimulationRunner::work() {
  for (;;) {
    std::int64_t id = 0;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      id = queue_.front();
      queue_.pop_front();
      busy_ = true;
    }
    try {
      execute(id);
    } catch (const std::exception& error) {
      // The store failed under us: the simulation stays as it was, to be run at the next start.
      std::cerr << ordered_json{{"level", "error"},
                                {"message", std::string("simulation ") + std::to_string(id) + ": " +
                                                error.what()}}
                       .dump()
                << "\n";
    }
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
    }
    changed_.notify_all();
  }
}

void SimulationRunner::execute(std::int64_t id) {
  auto record = database_.load_simulation(id, false);
  if (!record) return;  // its map was deleted
  record->state = "running";
  record->started_utc_s =
      static_cast<std::int64_t>(std::chrono::duration_cast<std::chrono::seconds>(
                                    std::chrono::system_clock::now().time_since_epoch())
                                    .count());
  record->progress_json = "{}";
  database_.update_simulation(*record);
  auto finish = [&](const std::string& state, const std::string& error) {
    record->state = state;
    record->error = error;
    record->finished_utc_s =
        static_cast<std::int64_t>(std::chrono::duration_cast<std::chrono::seconds>(
                                      std::chrono::system_clock::now().time_since_epoch())
                                      .count());
    database_.update_simulation(*record);
  };
  PreparedSimulation prepared;
  try {
    const auto routing = maps_(record->map_id);
    prepared = prepare_simulation(json::parse(record->request_json), *routing, config_);
  } catch (const std::exception& error) {
    // The map changed since the request was accepted (a place patched away, say).
    return finish("failed", std::string("the request no longer fits its map: ") + error.what());
  }
  const geo::FleetGeoMap& map = prepared.map;
  const auto started = std::chrono::steady_clock::now();
  const auto deadline = started + std::chrono::duration<double>(config_.simulation_time_limit_s);
  auto last_write = started;
  auto progress = [&](const dispatch::Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    {
      std::lock_guard lock(mutex_);
      if (stopping_) throw Stopped{"the server is stopping"};
    }
    if (now > deadline)
      throw Stopped{"the simulation ran longer than " +
                    std::to_string(static_cast<long>(config_.simulation_time_limit_s)) +
                    " s (the server's limit): simulate fewer missions or UAVs"};
    if (now - last_write < std::chrono::seconds(1)) return;
    last_write = now;
    record->progress_json =
        ordered_json{{"phase", p.phase},
                     {"done", p.done},
                     {"total", p.total},
                     {"clock", geo::format_iso8601_utc(map.to_utc(p.clock_min))}}
            .dump();
    database_.update_simulation(*record);
  };
  dispatch::SimulationResult result;
  try {
    result = dispatch::simulate(prepared.input, progress);
  } catch (const Stopped& stopped) {
    bool stopping = false;
    {
      std::lock_guard lock(mutex_);
      stopping = stopping_;
    }
    if (stopping) return;  // left running: the next start runs it again
    return finish("failed", stopped.why);
  } catch (const std::exception& error) {
    return finish("failed", std::string("the simulation failed: ") + error.what());
  }
  const double run_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  std::vector<std::string> uav_ids;
  for (const dispatch::UavTrack& track : result.tracks)
    uav_ids.push_back(track.id);
  ordered_json rows = ordered_json::array();
  for (const dispatch::MissionResult& row : result.missions)
    rows.push_back(io::mission_row_json(map, row, uav_ids));
  ordered_json totals = io::totals_json(map, result.totals);
  totals["capacity_violations"] = result.capacity_violations;
  totals["uavs"] = result.tracks.size();
  totals["run_ms"] = run_ms;
  Minutes end = 0;
  for (const dispatch::SimEvent& e : result.events)
    end = std::max(end, e.t_min);
  record->result_json = ordered_json{
      {"settings", prepared.settings},
      {"clock",
       {{"origin", geo::format_iso8601_utc(map.clock.origin)}, {"time_zone", map.time_zone}}},
      {"totals", totals},
      {"missions", rows}}.dump();
  record->geojson =
      geo::write_geojson(geo::fleet_day_layer(map, result, end), "\"totals\":" + totals.dump());
  record->csv = io::mission_rows_csv(map, result.missions, uav_ids);
  record->progress_json =
      ordered_json{
          {"phase", "done"}, {"done", result.missions.size()}, {"total", result.missions.size()}}
          .dump();
  finish("done", "");
}

}  // namespace sunroute::api
