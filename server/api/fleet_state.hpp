#pragma once
// FleetService's state (internal to it): a map's fleet in memory, and a write's view of it.
// fleet_service.cpp keeps the fleets (load, replay, commit) and fleet_writes.cpp has the writes.
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/api/fleet_service.hpp"
#include "server/io/fleet_snapshot.hpp"

namespace sunroute::api {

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
  // Checkpoints: the log's calls the stored one has made, the planning time of the calls since
  // (replayed or made; what a restart would replay), and what the last one took to write.
  std::size_t checkpoint_inputs = 0;
  double unsaved_ms = 0;
  double checkpoint_ms = 0;
  double clock_min = 0;
  std::vector<db::MissionRecord> records;  // per mission index, as stored
  std::set<std::string> refs;
  std::vector<std::string> uav_names;

  std::string snapshot() const {
    return nlohmann::ordered_json{{"map", io::fleet_map_json(map)},
                                  {"settings", io::settings_json(settings)}}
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

struct FleetService::Access {
  std::size_t adding_missions = 0;  // the fleet may not hold more than max_fleet_missions then
  // A map without a fleet gets one from `routing` (the map as it is now) on the clock of the day
  // of `day_utc_s`; its clock starts at that day's start, or with `clock_from_day` at day_utc_s
  // itself (not before the day's start). Without `routing` the write is refused (409) with the
  // advice `no_fleet`.
  const geo::RoutingMap* routing = nullptr;
  double day_utc_s = 0;
  bool clock_from_day = false;
  std::string no_fleet;
};

struct FleetService::Draft {
  bool creating = false;  // the map has no fleet yet: map, settings and clock are a new one's
  geo::FleetGeoMap map;
  dispatch::RoutingSettings settings;
  Minutes clock_min = 0;
  std::vector<db::MissionRecord> before;  // the fleet's records when the draft was adopted
};

}  // namespace sunroute::api
