#include "server/api/fleet_service.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <stdexcept>
#include <tuple>

#include "server/api/fleet_changes.hpp"
#include "server/api/fleet_state.hpp"
#include "server/io/fleet_checkpoint.hpp"
#include "server/io/fleet_results.hpp"
#include "server/io/fleet_snapshot.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// Thrown from the dispatcher's progress callback when a write runs past its time limit.
struct TimeLimit {};

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

FleetService::FleetService(db::Database& database, MapLoader maps, FleetConfig config)
    : database_(database), maps_(std::move(maps)), config_(std::move(config)) {}

FleetService::~FleetService() = default;

void FleetService::forget() {
  std::lock_guard lock(fleets_mutex_);
  fleets_.clear();
}

void FleetService::forget(std::int64_t map_id) {
  std::lock_guard lock(fleets_mutex_);
  fleets_.erase(map_id);
}

std::size_t FleetService::fleets_in_memory() const {
  std::lock_guard lock(fleets_mutex_);
  return fleets_.size();
}

std::shared_ptr<FleetService::Fleet> FleetService::fleet_of(std::int64_t map_id) {
  std::lock_guard lock(fleets_mutex_);
  auto& fleet = fleets_[map_id];
  if (!fleet) {
    fleet = std::make_shared<Fleet>();
    fleet->map_id = map_id;
  }
  return fleet;
}

std::optional<double> FleetService::clock(std::int64_t map_id) const {
  const auto info = database_.fleet(map_id);
  if (!info) return std::nullopt;
  return info->clock_utc_s;
}

void FleetService::replay(Fleet& fleet, std::size_t from) const {
  if (from == 0)
    fleet.dispatcher = std::make_unique<dispatch::Dispatcher>(fleet.map.fleet, fleet.settings);
  replayed_inputs_ += fleet.log.size() - std::min(from, fleet.log.size());
  for (std::size_t i = from; i < fleet.log.size(); ++i) {
    const db::FleetInput& input = fleet.log[i];
    const json payload = json::parse(input.payload_json);
    if (input.kind == "missions") {
      std::vector<dispatch::Mission> missions;
      for (const json& m : payload.at("missions"))
        missions.push_back(io::read_core_mission_json(m));
      fleet.dispatcher->add_missions(missions, input.now_min);
    } else if (input.kind == "weather") {
      std::vector<dispatch::WeatherReport> reports;
      for (const json& r : payload.at("reports"))
        reports.push_back(io::read_core_weather_json(r));
      if (const auto problem = fleet.dispatcher->weather_problem(reports)) {
        skip_input(fleet, input, reports.at(problem->index).id, problem->message);
        continue;
      }
      for (const dispatch::WeatherReport& report : reports)
        fleet.dispatcher->report_weather(report);
    } else if (input.kind == "closure") {
      std::vector<dispatch::ClosureReport> reports;
      for (const json& r : payload.at("closures"))
        reports.push_back(io::read_core_closure_json(r));
      if (const auto problem = fleet.dispatcher->closure_problem(reports)) {
        skip_input(fleet, input, reports.at(problem->index).id, problem->message);
        continue;
      }
      for (const dispatch::ClosureReport& report : reports)
        fleet.dispatcher->report_closure(report);
    }
  }
}

// A logged call the door refuses now (stored by an older build, which let every later search of
// the fleet fail): the replay leaves it out, says so, and the fleet plans on without it. Its
// report stays in the store and is listed as it was; its log entry stays too (the log's length
// is the store's check against a second writer), and every replay leaves it out again.
void FleetService::skip_input(Fleet& fleet, const db::FleetInput& input, const std::string& id,
                              const std::string& why) const {
  ++replay_skips_;
  std::cerr << ordered_json{{"level", "warning"},
                            {"message",
                             "a stored " + input.kind +
                                 " input is left out of the fleet's replay: the core cannot plan "
                                 "with it"},
                            {"map", fleet.map_id},
                            {"input", input.seq},
                            {"report", id},
                            {"reason", why}}
                   .dump()
            << "\n";
}

void FleetService::load(Fleet& fleet) {
  fleet.loaded = false;
  fleet.dispatcher.reset();
  fleet.records.clear();
  fleet.refs.clear();
  fleet.log.clear();
  const auto info = database_.fleet(fleet.map_id);
  if (!info) {
    fleet.exists = false;
    fleet.loaded = true;
    return;
  }
  const json snapshot = json::parse(info->snapshot_json);
  fleet.map = io::read_fleet_map_json(snapshot.at("map"));
  fleet.settings = io::read_settings_json(snapshot.at("settings"));
  fleet.map_version = info->map_version;
  fleet.clock_min = fleet.to_core(info->clock_utc_s);
  fleet.log = database_.fleet_inputs(fleet.map_id);
  fleet.uav_names.clear();
  for (const db::UavRecord& uav : database_.fleet_uavs(fleet.map_id))
    fleet.uav_names.push_back(uav.name);
  const auto started = std::chrono::steady_clock::now();
  fleet.checkpoint_inputs = restore(fleet);
  replay(fleet, fleet.checkpoint_inputs);
  fleet.unsaved_ms = elapsed_ms(started);  // what the next restart would do again
  fleet.checkpoint_ms = 0;
  fleet.records = database_.list_missions(fleet.map_id);
  for (const db::MissionRecord& record : fleet.records)
    fleet.refs.insert(record.client_ref);
  // The replay must give what was stored: the dispatcher is deterministic (as long as no search
  // hit its wall-clock budget). A difference is logged; the next write stores the replay's.
  const std::size_t count = fleet.dispatcher->mission_count();
  std::size_t mismatches = count == fleet.records.size() ? 0 : 1;
  for (std::size_t m = 0; m < std::min(count, fleet.records.size()); ++m) {
    const auto row = fleet.dispatcher->mission(static_cast<dispatch::MissionIndex>(m));
    if (io::mission_row_json(fleet.map, row, fleet.uav_names).dump() != fleet.records[m].plan_json)
      ++mismatches;
  }
  if (mismatches > 0) {
    replay_mismatches_ += mismatches;
    std::cerr << ordered_json{{"level", "error"},
                              {"message", "the fleet's replay differs from the store"},
                              {"map", fleet.map_id},
                              {"missions", mismatches}}
                     .dump()
              << "\n";
  }
  fleet.exists = true;
  fleet.loaded = true;
}

// A checkpoint that does not parse, is of another format, does not fit together or does not fit
// the fleet's snapshot is left alone (the next one replaces it) and the whole log is replayed.
std::size_t FleetService::restore(Fleet& fleet) {
  const auto saved = database_.fleet_checkpoint(fleet.map_id);
  if (!saved) return 0;
  std::string why;
  try {
    if (saved->inputs < 1 || static_cast<std::size_t>(saved->inputs) > fleet.log.size())
      throw std::invalid_argument("it follows " + std::to_string(saved->inputs) +
                                  " calls, the log has " + std::to_string(fleet.log.size()));
    auto restored =
        dispatch::Dispatcher::restore(io::read_checkpoint_json(saved->state_json, fleet.settings));
    // The fleet's map is the checkpoint's with the delivery points that writes after it brought
    // (the snapshot grows with them); the dispatcher gets them as the live one did, and as a
    // replay on the grown map has them from the start (Dispatcher::add_place).
    const dispatch::FleetMap& has = restored.map();
    const dispatch::FleetMap& grown = fleet.map.fleet;
    const std::size_t known = has.places.size();
    bool fits =
        has.places.size() <= grown.places.size() && has.stores.size() == grown.stores.size();
    for (std::size_t p = 0; fits && p < has.places.size(); ++p)
      fits = has.places[p].id == grown.places[p].id;
    for (std::size_t p = has.places.size(); fits && p < grown.places.size(); ++p)
      fits = grown.places[p].destination_only;
    if (!fits)
      throw std::invalid_argument("its map (" + std::to_string(has.places.size()) +
                                  " places) is not the fleet's (" +
                                  std::to_string(grown.places.size()) + ")");
    for (std::size_t p = known; p < grown.places.size(); ++p)
      restored.add_place(grown.places[p], grown.region[p]);
    fleet.dispatcher = std::make_unique<dispatch::Dispatcher>(std::move(restored));
    return static_cast<std::size_t>(saved->inputs);
  } catch (const std::exception& e) {
    why = e.what();
  }
  ++checkpoints_refused_;
  std::cerr << ordered_json{{"level", "warning"},
                            {"message",
                             "the fleet's checkpoint is not used; the whole log is replayed"},
                            {"map", fleet.map_id},
                            {"reason", why}}
                   .dump()
            << "\n";
  return 0;
}

FleetOutcome FleetService::commit(Fleet& fleet, db::FleetWrite& write) {
  // Checkpoint when a restart would replay enough to matter, and not so often that writing the
  // checkpoints (which grow with the fleet) costs more than a quarter of the planning.
  const bool checkpoint =
      config_.checkpoint_after_ms == 0 ||
      fleet.unsaved_ms >= std::max(config_.checkpoint_after_ms, 4 * fleet.checkpoint_ms);
  double checkpoint_ms = 0;
  if (checkpoint) {
    const auto started = std::chrono::steady_clock::now();
    write.checkpoint_json = io::checkpoint_json(fleet.dispatcher->checkpoint());
    checkpoint_ms = elapsed_ms(started);
  }
  db::FleetWritten written;
  try {
    written = database_.write_fleet(write);
  } catch (...) {
    fleet.loaded = false;  // the dispatcher ran ahead of the store: replay next time
    throw;
  }
  if (checkpoint) {
    fleet.checkpoint_inputs = static_cast<std::size_t>(write.expected_inputs) + 1;
    fleet.unsaved_ms = 0;
    fleet.checkpoint_ms = checkpoint_ms;
  }
  FleetOutcome outcome;
  for (std::size_t i = 0; i < write.missions.size(); ++i) {
    db::MissionRecord record = write.missions[i];
    record.id = written.mission_ids[i];
    const auto index = static_cast<std::size_t>(record.mission_index);
    if (index >= fleet.records.size()) {
      fleet.records.resize(index + 1);
      outcome.added.push_back(record.id);
      fleet.refs.insert(record.client_ref);
    } else {
      outcome.changed.push_back(record.id);
    }
    fleet.records[index] = std::move(record);
  }
  outcome.reports = written.weather_ids;
  db::FleetInput input = write.input;
  input.seq = write.expected_inputs;
  fleet.log.push_back(std::move(input));
  fleet.exists = true;
  fleet.clock_min = write.input.now_min;
  fleet.loaded = true;
  outcome.clock_utc_s = write.clock_utc_s;
  return outcome;
}

FleetOutcome FleetService::with_fleet(std::int64_t map_id, const Access& access,
                                      const std::function<FleetOutcome(Fleet&, Draft&)>& write) {
  const auto fleet_ptr = fleet_of(map_id);
  Fleet& fleet = *fleet_ptr;
  std::lock_guard lock(fleet.mutex);
  if (!fleet.loaded) load(fleet);
  if (access.adding_missions > 0 &&
      fleet.records.size() + access.adding_missions > config_.max_fleet_missions)
    fail(ErrorCode::too_big, "the fleet of map " + std::to_string(map_id) +
                                 " would hold more than " +
                                 std::to_string(config_.max_fleet_missions) + " missions");
  Draft draft{!fleet.exists, fleet.map, fleet.settings, fleet.clock_min, {}};
  if (draft.creating) {
    if (!access.routing)
      fail(ErrorCode::conflict,
           "map " + std::to_string(map_id) + " has no fleet yet: " + access.no_fleet);
    std::tie(draft.map, draft.settings) = new_fleet(*access.routing, access.day_utc_s);
    draft.clock_min =
        access.clock_from_day ? std::max(0.0, draft.map.to_core(access.day_utc_s)) : 0;
  }
  return write(fleet, draft);
}

void FleetService::adopt(Fleet& fleet, Draft& draft) const {
  fleet.loaded = false;
  draft.before = fleet.records;
  fleet.map = draft.map;
  fleet.settings = draft.settings;
  if (draft.creating) {
    replay(fleet);  // a new dispatcher: nothing to replay yet but the empty log
    fleet.name_uavs();
  }
}

void FleetService::within_time_limit(Fleet& fleet, const std::string& doing,
                                     const std::string& advice,
                                     const std::function<void()>& work) const {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double, std::milli>(config_.write_time_limit_ms);
  fleet.dispatcher->set_progress([deadline](const dispatch::Progress&) {
    if (std::chrono::steady_clock::now() > deadline) throw TimeLimit{};
  });
  const auto started = std::chrono::steady_clock::now();
  try {
    work();
    fleet.unsaved_ms += elapsed_ms(started);
  } catch (const TimeLimit&) {
    fleet.dispatcher->set_progress({});
    fail(ErrorCode::too_big,
         doing + " took longer than " +
             std::to_string(static_cast<long>(config_.write_time_limit_ms / 1000)) +
             " s; nothing was changed" + advice);
  }
  fleet.dispatcher->set_progress({});
}

std::pair<geo::FleetGeoMap, dispatch::RoutingSettings> FleetService::new_fleet(
    const geo::RoutingMap& routing, double day_utc_s) const {
  geo::FleetGeoMap map = geo::fleet_map(routing, day_utc_s, {config_.uavs_per_store});
  dispatch::RoutingSettings settings = config_.settings;
  if (settings.charging_model == "solar-position") settings.site = map.solar_site();
  const auto problems = dispatch::fleet_problems(map.fleet, settings);
  if (!problems.empty())
    fail(ErrorCode::invalid_value, "this map cannot have a fleet: " + problems.front());
  return {std::move(map), std::move(settings)};
}

db::FleetWrite FleetService::write_for(const Fleet& fleet, const Draft& draft,
                                       const std::string& kind, Minutes at_min,
                                       const std::string& payload_json,
                                       const std::vector<db::MissionRecord>& fresh) const {
  db::FleetWrite write;
  write.map_id = fleet.map_id;
  if (draft.creating) {
    write.create_from_version = database_.map_version(fleet.map_id).value_or(0);
    for (dispatch::UavIndex u = 0; u < fleet.dispatcher->uav_count(); ++u)
      write.uavs.push_back(
          {0, u, fleet.map.store_ids.at(fleet.dispatcher->store_of(u)), fleet.uav_names[u]});
    write.snapshot_json = fleet.snapshot();
  }
  write.expected_inputs = static_cast<std::int64_t>(fleet.log.size());
  write.clock_utc_s = fleet.to_utc(at_min);
  write.input = {0, kind, at_min, payload_json};
  collect_changes(fleet.map, *fleet.dispatcher, draft.before, fleet.uav_names, fresh,
                  fleet.to_utc(at_min), write);
  return write;
}

}  // namespace sunroute::api
