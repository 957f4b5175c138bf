#include "server/api/fleet_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <set>
#include <tuple>

#include "geo/geo_error.hpp"
#include "server/api/problem.hpp"
#include "server/io/fleet_results.hpp"
#include "server/io/fleet_snapshot.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Thrown from the dispatcher's progress callback when a write runs past its time limit.
struct TimeLimit {};

std::string ref_for(std::size_t index) {
  return "#" + std::to_string(index + 1);
}

}  // namespace

struct FleetService::Fleet {
  std::mutex mutex;
  std::int64_t map_id = 0;
  bool loaded = false;  // the members below say what the store says
  bool exists = false;  // the store has a fleet for the map
  std::int64_t map_version = 0;
  geo::FleetGeoMap map;
  dispatch::RoutingSettings settings;
  std::unique_ptr<dispatch::Dispatcher> dispatcher;
  std::vector<db::FleetInput> log;
  double clock_min = 0;
  std::vector<db::MissionRecord> records;  // per mission index, as stored
  std::set<std::string> refs;
  std::vector<std::string> uav_names;

  std::string snapshot() const {
    return ordered_json{{"map", io::fleet_map_json(map)}, {"settings", io::settings_json(settings)}}
        .dump();
  }
  void name_uavs() {
    uav_names.clear();
    for (dispatch::UavIndex u = 0; u < dispatcher->uav_count(); ++u)
      uav_names.push_back(dispatcher->uav_id(u));
  }
  Minutes to_core(double utc) const { return map.to_core(utc); }
  double to_utc(Minutes t) const { return map.to_utc(t); }
};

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

void FleetService::replay(Fleet& fleet) const {
  fleet.dispatcher = std::make_unique<dispatch::Dispatcher>(fleet.map.fleet, fleet.settings);
  for (const db::FleetInput& input : fleet.log) {
    const json payload = json::parse(input.payload_json);
    if (input.kind == "missions") {
      std::vector<dispatch::Mission> missions;
      for (const json& m : payload.at("missions"))
        missions.push_back(io::read_core_mission_json(m));
      fleet.dispatcher->add_missions(missions, input.now_min);
    } else if (input.kind == "weather") {
      for (const json& r : payload.at("reports"))
        fleet.dispatcher->report_weather(io::read_core_weather_json(r));
    } else if (input.kind == "closure") {
      for (const json& r : payload.at("closures"))
        fleet.dispatcher->report_closure(io::read_core_closure_json(r));
    }
  }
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
  replay(fleet);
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

FleetOutcome FleetService::commit(Fleet& fleet, const db::FleetWrite& write) {
  db::FleetWritten written;
  try {
    written = database_.write_fleet(write);
  } catch (...) {
    fleet.loaded = false;  // the dispatcher ran ahead of the store: replay next time
    throw;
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
  outcome.clock_utc_s = write.clock_utc_s;
  return outcome;
}

namespace {

// The rows that a call changed, as the store's records, their history and reservations.
void collect_changes(const geo::FleetGeoMap& map, const dispatch::Dispatcher& dispatcher,
                     const std::vector<db::MissionRecord>& before,
                     const std::vector<std::string>& uav_names,
                     const std::vector<db::MissionRecord>& fresh, double at_utc_s,
                     db::FleetWrite& write) {
  std::set<dispatch::MissionIndex> touched;
  for (std::size_t m = 0; m < dispatcher.mission_count(); ++m) {
    const auto index = static_cast<dispatch::MissionIndex>(m);
    const dispatch::MissionResult& row = dispatcher.mission(index);
    const std::string plan = io::mission_row_json(map, row, uav_names).dump();
    const bool is_new = m >= before.size();
    if (!is_new && before[m].plan_json == plan) continue;
    db::MissionRecord record = is_new ? fresh.at(m - before.size()) : before[m];
    record.mission_index = static_cast<std::int64_t>(m);
    record.status = std::string(dispatch::to_string(row.status));
    record.plan_json = plan;
    const bool planned = row.status == dispatch::MissionStatus::planned;
    record.store_id = planned ? map.store_ids.at(row.store) : "";
    record.uav_index = planned ? std::optional<std::int64_t>(row.uav) : std::nullopt;
    record.departure_utc_s =
        planned ? std::optional<double>(map.to_utc(row.departure_min)) : std::nullopt;
    record.delivery_utc_s =
        planned ? std::optional<double>(map.to_utc(row.delivery_min)) : std::nullopt;
    record.return_utc_s =
        planned ? std::optional<double>(map.to_utc(row.return_min)) : std::nullopt;

    // History: what happened to the mission in this call.
    std::size_t known_reroutes = 0;
    std::string old_status;
    if (!is_new) {
      const json old = json::parse(before[m].plan_json);
      known_reroutes = old.contains("reroutes") ? old["reroutes"].size() : 0;
      old_status = old.value("status", "");
    }
    std::vector<db::MissionEvent> events;
    auto event = [&](double at, std::string kind, std::string reason, std::string detail) {
      db::MissionEvent e;
      e.mission_index = static_cast<std::int64_t>(m);
      e.at_utc_s = at;
      e.kind = std::move(kind);
      e.reason = std::move(reason);
      e.detail = std::move(detail);
      events.push_back(std::move(e));
    };
    if (is_new) {
      if (planned)
        event(at_utc_s, "planned", "",
              "from " + record.store_id + " with " + uav_names.at(row.uav) + ", delivery at " +
                  geo::format_iso8601_utc(map.to_utc(row.delivery_min)));
      if (planned && row.delay_days > 0)
        event(at_utc_s, "delayed", "delayed",
              std::to_string(row.delay_days) + " day(s) after its release");
    }
    for (std::size_t r = is_new ? 0 : known_reroutes; r < row.reroutes.size(); ++r) {
      const dispatch::Reroute& reroute = row.reroutes[r];
      event(map.to_utc(reroute.at_min),
            reroute.reason == dispatch::RerouteReason::delayed ? "delayed" : "rerouted",
            std::string(dispatch::to_string(reroute.reason)), reroute.detail);
    }
    // A plan that changed without a reroute of the dispatcher's own: the replay after a restart
    // differs from what the store had (a search that hit its wall-clock budget).
    if (!is_new && events.empty() && planned)
      event(at_utc_s, "replanned", "replay", "the replay of the fleet's log gave another plan");
    if (!planned && (is_new || old_status != record.status))
      event(at_utc_s, "undeliverable", "", row.reason);
    if (!events.empty()) events.back().plan_json = plan;
    for (db::MissionEvent& e : events)
      write.events.push_back(std::move(e));
    if (!is_new) write.replace_reservations_of.push_back(static_cast<std::int64_t>(m));
    touched.insert(index);
    write.missions.push_back(std::move(record));
  }
  if (touched.empty()) return;
  // The dispatcher joins a UAV's touching spans at a place into one stay.
  for (const dispatch::Reservation& r : dispatcher.reservations(-kInf, kInf)) {
    if (!touched.count(r.mission)) continue;
    db::ReservationRecord record;
    record.place_id = map.id(r.place);
    record.mission_index = r.mission;
    record.uav_index = r.uav;
    record.from_utc_s = map.to_utc(r.from_min);
    record.to_utc_s = map.to_utc(r.to_min);
    write.reservations.push_back(std::move(record));
  }
}

std::string at(const std::string& where, const std::string& field) {
  return where + "/" + field;
}

}  // namespace

void FleetService::within_time_limit(Fleet& fleet, const std::string& doing,
                                     const std::string& advice,
                                     const std::function<void()>& work) const {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double, std::milli>(config_.write_time_limit_ms);
  fleet.dispatcher->set_progress([deadline](const dispatch::Progress&) {
    if (std::chrono::steady_clock::now() > deadline) throw TimeLimit{};
  });
  try {
    work();
  } catch (const TimeLimit&) {
    fleet.dispatcher->set_progress({});
    fail(ErrorCode::too_big, doing + " took longer than " +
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

db::FleetWrite FleetService::write_for(const Fleet& fleet, bool creating) const {
  db::FleetWrite write;
  write.map_id = fleet.map_id;
  if (creating) {
    write.create_from_version = database_.map_version(fleet.map_id).value_or(0);
    for (dispatch::UavIndex u = 0; u < fleet.dispatcher->uav_count(); ++u)
      write.uavs.push_back(
          {0, u, fleet.map.store_ids.at(fleet.dispatcher->store_of(u)), fleet.uav_names[u]});
  }
  write.expected_inputs = static_cast<std::int64_t>(fleet.log.size());
  return write;
}

FleetOutcome FleetService::add_missions(std::int64_t map_id, const MissionsRequest& request) {
  const auto routing = maps_(map_id);
  if (request.missions.empty())
    fail(ErrorCode::invalid_value, "no missions", request.pointer_prefix);
  if (request.missions.size() > config_.max_missions_per_request)
    fail(ErrorCode::too_big, std::to_string(request.missions.size()) + " missions in one request; this server takes " +
             std::to_string(config_.max_missions_per_request) + " at a time", request.pointer_prefix);
  const auto fleet_ptr = fleet_of(map_id);
  Fleet& fleet = *fleet_ptr;
  std::lock_guard lock(fleet.mutex);
  if (!fleet.loaded) load(fleet);
  if (fleet.records.size() + request.missions.size() > config_.max_fleet_missions)
    fail(ErrorCode::too_big, "the fleet of map " + std::to_string(map_id) + " would hold more than " +
             std::to_string(config_.max_fleet_missions) + " missions");

  // A new fleet: the map as it is now, on the clock of the first release's day.
  const bool creating = !fleet.exists;
  geo::FleetGeoMap map = fleet.map;
  dispatch::RoutingSettings settings = fleet.settings;
  double clock_min = fleet.clock_min;
  if (creating) {
    double day = kInf;
    for (const geo::MissionSpec& spec : request.missions)
      day = std::min(day, spec.release);
    if (request.now) day = std::min(day, *request.now);
    std::tie(map, settings) = new_fleet(*routing, day);
    clock_min = 0;
  }

  // Meaning: ids, stores, times (JSON pointers into the request).
  std::set<std::string> batch_refs;
  std::vector<dispatch::Mission> missions;
  std::vector<db::MissionRecord> fresh;
  Minutes earliest = kInf;
  const std::size_t first_index = fleet.records.size();
  for (std::size_t i = 0; i < request.missions.size(); ++i) {
    const geo::MissionSpec& spec = request.missions[i];
    const std::string where = request.pointer_prefix.empty()
                                  ? std::string()
                                  : request.pointer_prefix + "/" + std::to_string(i);
    if (!spec.to.empty()) {
      const auto place = map.place(spec.to);
      if (!place || map.is_point[*place])
        fail(ErrorCode::unknown_place, "no landing place \"" + spec.to + "\" on map " + std::to_string(map_id), at(where, "to"));
      if (map.is_store[*place])
        fail(ErrorCode::invalid_value, "\"" + spec.to + "\" is a store, not a landing place to deliver to", at(where, "to"));
    }
    if (!spec.store.empty() && !map.store(spec.store))
      fail(ErrorCode::unknown_place, "no store \"" + spec.store + "\"", at(where, "store"));
    if (map.to_core(spec.release) < 0)
      fail(ErrorCode::invalid_value, "the release is before the fleet's first day (" +
              geo::format_iso8601_utc(map.clock.origin) + ", 06:00 local time)", at(where, "release"));
    const std::string ref = spec.id.empty() ? ref_for(first_index + i) : spec.id;
    if (fleet.refs.count(ref))
      fail(ErrorCode::conflict, "the map's fleet has a mission \"" + ref + "\" already", at(where, "id"));
    if (!batch_refs.insert(ref).second)
      fail(ErrorCode::duplicate_id, "mission id \"" + ref + "\" twice", at(where, "id"));
    geo::MissionSpec named = spec;
    named.id = ref;
    dispatch::Mission mission = geo::to_mission(map, named);  // a point becomes a place
    earliest = std::min(earliest, mission.release_min);
    db::MissionRecord record;
    record.client_ref = ref;
    if (spec.point)
      record.dest_point = spec.point;
    else
      record.dest_place_id = spec.to;
    record.release_utc_s = spec.release;
    record.weight = spec.weight;
    record.fixed_store_id = spec.store;
    fresh.push_back(std::move(record));
    missions.push_back(std::move(mission));
  }
  Minutes now = std::max(clock_min, earliest);
  if (request.now) {
    now = map.to_core(*request.now);
    if (now < clock_min)
      fail(ErrorCode::invalid_value, "the fleet's clock is at " + geo::format_iso8601_utc(map.to_utc(clock_min)) +
              " already: \"now\" cannot go back", "/now");
    if (now < 0)
      fail(ErrorCode::invalid_value, "\"now\" is before the fleet's first day", "/now");
  }

  // Plan. The live state runs ahead of the store until the commit; any failure on the way
  // leaves it to be replayed from the store.
  const std::size_t known_places = fleet.map.fleet.places.size();
  const bool new_places = !creating && map.fleet.places.size() != known_places;
  fleet.loaded = false;
  const std::vector<db::MissionRecord> before = fleet.records;
  fleet.map = map;
  fleet.settings = settings;
  if (creating) {
    replay(fleet);  // a new dispatcher: nothing to replay yet but the empty log
    fleet.name_uavs();
  }
  // Delivery points the missions brought: added to the dispatcher as they come, no other route
  // uses them, so the state is the one a replay on the grown map (the new snapshot) gives.
  for (std::size_t p = known_places; new_places && p < map.fleet.places.size(); ++p)
    fleet.dispatcher->add_place(map.fleet.places[p], map.fleet.region[p]);
  within_time_limit(fleet, "planning these missions", ": post fewer at a time",
                    [&] { fleet.dispatcher->add_missions(missions, now); });

  db::FleetWrite write = write_for(fleet, creating);
  if (creating || new_places) write.snapshot_json = fleet.snapshot();
  write.clock_utc_s = map.to_utc(now);
  ordered_json payload{{"missions", ordered_json::array()}};
  for (const dispatch::Mission& m : missions)
    payload["missions"].push_back(io::core_mission_json(m));
  write.input = {0, "missions", now, payload.dump()};
  collect_changes(fleet.map, *fleet.dispatcher, before, fleet.uav_names, fresh, map.to_utc(now),
                  write);
  FleetOutcome outcome = commit(fleet, write);
  fleet.clock_min = now;
  fleet.loaded = true;
  return outcome;
}

FleetOutcome FleetService::report_weather(std::int64_t map_id,
                                          std::vector<geo::WeatherArea> areas) {
  const auto routing = maps_(map_id);
  const auto fleet_ptr = fleet_of(map_id);
  Fleet& fleet = *fleet_ptr;
  std::lock_guard lock(fleet.mutex);
  if (!fleet.loaded) load(fleet);
  const bool creating = !fleet.exists;
  geo::FleetGeoMap map = fleet.map;
  dispatch::RoutingSettings settings = fleet.settings;
  double clock_min = fleet.clock_min;
  if (creating) {
    double day = kInf;
    for (const geo::WeatherArea& area : areas)
      day = std::min(day, area.arrival.value_or(area.from));
    std::tie(map, settings) = new_fleet(*routing, day);
    clock_min = std::max(0.0, map.to_core(day));
  }
  // Reports without an id are numbered after the map's stored ones (under the fleet's lock, so
  // two requests cannot both take the same number).
  const std::size_t stored = database_.weather_reports(map_id).size();
  for (std::size_t a = 0; a < areas.size(); ++a)
    if (!areas[a].id_given) areas[a].id = "W" + std::to_string(stored + a + 1);
  // Meaning against the fleet: arrivals at or after its clock, windows not over.
  std::vector<std::vector<dispatch::WeatherReport>> reports;
  Minutes latest = clock_min;
  for (geo::WeatherArea& area : areas) {
    const std::string where = area.where == "the report" ? "" : area.where;
    const std::string properties = where + "/properties";
    if (area.arrival) {
      if (map.to_core(*area.arrival) < clock_min)
        fail(ErrorCode::invalid_value, "the fleet's clock is at " + geo::format_iso8601_utc(map.to_utc(clock_min)) +
                " already: a report cannot arrive before it", properties + "/arrival");
    } else {
      area.arrival = map.to_utc(clock_min);
    }
    if (map.to_core(area.to) <= clock_min)
      fail(ErrorCode::invalid_value, "the window ends before the fleet's clock (" +
              geo::format_iso8601_utc(map.to_utc(clock_min)) + ")", properties + "/to");
    if (map.to_core(area.from) < -dispatch::kDayMin)
      fail(ErrorCode::invalid_value, "the window starts more than a day before the fleet's first day", properties + "/from");
    try {
      reports.push_back(geo::to_weather_reports(map, area));
    } catch (const geo::GeoError& error) {
      const std::string message = error.what();
      const auto colon = message.find(": ");
      fail(ErrorCode::invalid_value, colon == std::string::npos ? message : message.substr(colon + 2), where + "/" + error.where().field);
    }
    latest = std::max(latest, map.to_core(*area.arrival));
  }

  fleet.loaded = false;
  const std::vector<db::MissionRecord> before = fleet.records;
  fleet.map = map;
  fleet.settings = settings;
  if (creating) {
    replay(fleet);
    fleet.name_uavs();
  }
  std::vector<std::set<dispatch::MissionIndex>> changed(areas.size());
  ordered_json payload{{"reports", ordered_json::array()}};
  within_time_limit(fleet, "re-planning after this report", "", [&] {
    for (std::size_t a = 0; a < areas.size(); ++a)
      for (const dispatch::WeatherReport& report : reports[a]) {
        for (dispatch::MissionIndex m : fleet.dispatcher->report_weather(report))
          changed[a].insert(m);
        payload["reports"].push_back(io::core_weather_json(report));
      }
  });

  db::FleetWrite write = write_for(fleet, creating);
  if (creating) write.snapshot_json = fleet.snapshot();
  write.clock_utc_s = map.to_utc(latest);
  write.input = {0, "weather", latest, payload.dump()};
  collect_changes(fleet.map, *fleet.dispatcher, before, fleet.uav_names, {}, map.to_utc(latest),
                  write);
  for (std::size_t a = 0; a < areas.size(); ++a) {
    const geo::WeatherArea& area = areas[a];
    db::WeatherRecord record;
    record.client_ref = area.id;
    record.kind = std::string(dispatch::to_string(area.kind));
    if (area.kind == dispatch::WeatherKind::cloud) record.factor = area.factor;
    record.from_utc_s = area.from;
    record.to_utc_s = area.to;
    record.arrival_utc_s = *area.arrival;
    record.area = area.polygons;
    record.changed_mission_indices.assign(changed[a].begin(), changed[a].end());
    write.weather.push_back(std::move(record));
  }
  FleetOutcome outcome = commit(fleet, write);
  fleet.clock_min = latest;
  fleet.loaded = true;
  return outcome;
}

FleetOutcome FleetService::report_closures(std::int64_t map_id,
                                           std::vector<ClosureSpec>& closures) {
  maps_(map_id);  // 404 first
  if (closures.empty()) fail(ErrorCode::invalid_value, "no closures", "/closures");
  const auto fleet_ptr = fleet_of(map_id);
  Fleet& fleet = *fleet_ptr;
  std::lock_guard lock(fleet.mutex);
  if (!fleet.loaded) load(fleet);
  if (!fleet.exists)
    fail(ErrorCode::conflict, "map " + std::to_string(map_id) +
             " has no fleet yet: closures are reported to a running fleet (post missions first); "
             "the map's own closures are PATCH /api/v1/maps/" +
             std::to_string(map_id) + "/landing-places/{place}");
  const geo::FleetGeoMap& map = fleet.map;
  // Meaning against the fleet: landing places, windows not over, arrivals not before its clock.
  std::set<std::string> known_ids;
  for (const db::FleetInput& input : fleet.log)
    if (input.kind == "closure") {
      const json payload = json::parse(input.payload_json);
      for (const json& r : payload.at("closures"))
        known_ids.insert(r.at("id").get<std::string>());
    }
  const std::size_t known = known_ids.size();
  std::set<std::string> batch_ids;
  std::vector<dispatch::ClosureReport> reports;
  Minutes latest = fleet.clock_min;
  for (std::size_t i = 0; i < closures.size(); ++i) {
    ClosureSpec& c = closures[i];
    const auto place = map.place(c.place);
    if (!place || map.is_point[*place])
      fail(ErrorCode::unknown_place, "no landing place \"" + c.place + "\" on map " + std::to_string(map_id), at(c.where, "place"));
    if (map.is_store[*place])
      fail(ErrorCode::invalid_value, "\"" + c.place + "\" is a store; only landing places are closed", at(c.where, "place"));
    const std::string clock = geo::format_iso8601_utc(fleet.to_utc(fleet.clock_min));
    if (!c.arrival_utc_s) c.arrival_utc_s = fleet.to_utc(fleet.clock_min);
    if (map.to_core(*c.arrival_utc_s) < fleet.clock_min)
      fail(ErrorCode::invalid_value, "the fleet's clock is at " + clock + " already: a closure cannot arrive before it", at(c.where, "arrival"));
    if (map.to_core(c.to_utc_s) <= fleet.clock_min)
      fail(ErrorCode::invalid_value, "the closure ends before the fleet's clock (" + clock + ")", at(c.where, "to"));
    if (!(c.to_utc_s > *c.arrival_utc_s))
      fail(ErrorCode::invalid_value, "the closure ends before it arrives (" + geo::format_iso8601_utc(*c.arrival_utc_s) +
              "): it would change nothing", at(c.where, "to"));
    if (!c.id.empty()) {
      if (known_ids.count(c.id))
        fail(ErrorCode::conflict, "the map's fleet has a closure \"" + c.id + "\" already", at(c.where, "id"));
      if (!batch_ids.insert(c.id).second)
        fail(ErrorCode::duplicate_id, "closure id \"" + c.id + "\" twice", at(c.where, "id"));
    }
    dispatch::ClosureReport report;
    report.place = *place;
    report.window = {map.to_core(c.from_utc_s), map.to_core(c.to_utc_s)};
    report.arrival_min = map.to_core(*c.arrival_utc_s);
    latest = std::max(latest, report.arrival_min);
    reports.push_back(std::move(report));
  }
  // The dispatcher takes reports in the order they arrive.
  std::vector<std::size_t> order(reports.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return reports[a].arrival_min < reports[b].arrival_min;
  });
  // Default ids: "#n", n the closure's place in the fleet's closures (by arrival), unused.
  std::size_t next = known;
  for (const std::size_t i : order) {
    if (closures[i].id.empty()) {
      do
        closures[i].id = ref_for(next++);
      while (known_ids.count(closures[i].id) || batch_ids.count(closures[i].id));
      batch_ids.insert(closures[i].id);
    } else {
      ++next;
    }
    reports[i].id = closures[i].id;
  }

  fleet.loaded = false;
  const std::vector<db::MissionRecord> before = fleet.records;
  std::vector<std::set<dispatch::MissionIndex>> changed(reports.size());
  ordered_json payload{{"closures", ordered_json::array()}};
  within_time_limit(fleet, "re-planning after these closures", "", [&] {
    for (const std::size_t i : order) {
      for (const dispatch::MissionIndex m : fleet.dispatcher->report_closure(reports[i]))
        changed[i].insert(m);
      payload["closures"].push_back(io::core_closure_json(reports[i]));
    }
  });
  db::FleetWrite write = write_for(fleet, false);
  write.clock_utc_s = map.to_utc(latest);
  write.input = {0, "closure", latest, payload.dump()};
  collect_changes(fleet.map, *fleet.dispatcher, before, fleet.uav_names, {}, map.to_utc(latest),
                  write);
  FleetOutcome outcome = commit(fleet, write);
  for (const auto& missions : changed) {
    std::vector<std::int64_t> ids;
    for (const dispatch::MissionIndex m : missions)
      ids.push_back(fleet.records.at(m).id);
    outcome.changed_by.push_back(std::move(ids));
  }
  fleet.clock_min = latest;
  fleet.loaded = true;
  return outcome;
}

std::vector<ClosureSpec> FleetService::closures(std::int64_t map_id) const {
  maps_(map_id);
  // From the store (no replay): the log's closures, with place ids and times from the snapshot
  // (places only grow, so every logged index is in it).
  const auto info = database_.fleet(map_id);
  if (!info) return {};
  const geo::FleetGeoMap map = io::read_fleet_map_json(json::parse(info->snapshot_json).at("map"));
  std::vector<ClosureSpec> list;
  for (const db::FleetInput& input : database_.fleet_inputs(map_id)) {
    if (input.kind != "closure") continue;
    const json payload = json::parse(input.payload_json);  // kept: the loop reads into it
    for (const json& r : payload.at("closures")) {
      const dispatch::ClosureReport report = io::read_core_closure_json(r);
      ClosureSpec c;
      c.id = report.id;
      c.place = map.fleet.places.at(report.place).id;
      c.from_utc_s = map.to_utc(report.window.from_min);
      c.to_utc_s = map.to_utc(report.window.to_min);
      c.arrival_utc_s = map.to_utc(report.arrival_min);
      list.push_back(std::move(c));
    }
  }
  return list;
}

}  // namespace sunroute::api
