#pragma once
// sunroute's persistence: maps (landing places with their closures, stores, regions), planned
// routes and, for the fleet issue, missions, UAVs, reservations and weather reports, in one
// SQLite file. docs/STORE.md gives the schema and the guarantees.
//
// Thread-safe: any thread may call any method at any time. Writes go through one connection,
// one at a time (BEGIN IMMEDIATE); reads run on connections of their own, concurrently with each
// other and with the writer, each on one consistent snapshot. A write either commits entirely
// before it returns or throws DbError and changes nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geo/export.hpp"
#include "geo/geo_map.hpp"
#include "server/db/db_error.hpp"

namespace sunroute::db {

struct DatabaseOptions {
  int busy_timeout_ms = 5000;  // how long a write waits for another process's lock before
                               // failing with DbError(unavailable)
  // Reader connections kept open between reads. Enough for every thread that reads at once (the
  // server's work and quick lanes: six per core), since a read beyond it opens a connection and
  // closes it after (a file open, the schema read, the WAL index mapped): with 4, that churn
  // cost a third of the static routes' throughput at 64 connections.
  std::size_t max_idle_readers = 64;
  std::int64_t max_size_bytes = 0;  // 0: no limit; else a write that would grow the file past
                                    // it fails as on a full disk (SQLITE_FULL, unavailable)
};

struct MapInfo {
  std::int64_t id = 0;
  std::string name;
  std::string time_zone;
  std::int64_t created_utc_s = 0;  // UTC seconds since 1970
  std::int64_t version = 1;        // +1 on every update_place
  std::int64_t places = 0;
  std::int64_t stores = 0;
  std::int64_t regions = 0;
  std::string summary_json;  // as given to insert_map
};

struct StoredMap {
  MapInfo info;
  geo::GeoMap map;  // as given to insert_map, with the place updates since
};

struct RouteInfo {
  std::int64_t id = 0;
  std::int64_t map_id = 0;
  std::int64_t map_version = 0;  // the map's version when the route was stored
  std::int64_t created_utc_s = 0;
  std::string request_json;
  std::string totals_json;
};

struct StoredRoute {
  RouteInfo info;
  std::string geojson;
};

// A PATCH of one landing place: the fields that are set change, the others stay.
struct PlacePatch {
  std::optional<double> rho;                               // (0, 1]
  std::optional<int> capacity;                             // 1..1000
  std::optional<std::vector<geo::ClosedInterval>> closed;  // replaces the whole list
};

// ---- Fleet dispatch. Missions, events and reservations name the dispatcher's own
// indices (mission_index, uav_index); the store turns them into its ids. docs/STORE.md. ----

struct FleetInfo {
  std::int64_t map_id = 0;
  std::int64_t map_version = 0;  // the map's version the fleet was made from
  std::string snapshot_json;
  geo::UtcSeconds clock_utc_s = 0;
  std::int64_t inputs = 0;  // length of the input log
};

// A fleet's latest checkpoint: its dispatcher's state after the first `inputs` calls of its log.
struct FleetCheckpoint {
  std::int64_t inputs = 0;
  std::string state_json;
};

struct FleetInput {
  std::int64_t seq = 0;
  std::string kind;  // missions, weather, closure
  Minutes now_min = 0;
  std::string payload_json;
};

struct UavRecord {
  std::int64_t id = 0;  // the store's (0 when writing)
  std::int64_t uav_index = 0;
  std::string store_id;
  std::string name;
};

struct MissionRecord {
  std::int64_t id = 0;  // the store's; when writing, 0 for a new mission (else it is updated)
  std::int64_t mission_index = 0;
  std::string client_ref;                 // "" when writing: "m<id>" is made up
  std::string dest_place_id;              // or "" for a point
  std::optional<geo::LonLat> dest_point;  // a point destination
  geo::UtcSeconds release_utc_s = 0;
  double weight = 1;
  std::string fixed_store_id;  // "" = none
  std::string status;          // planned, undeliverable
  std::string store_id;        // "" until planned
  std::optional<std::int64_t> uav_index;
  std::string uav_name;  // read only
  std::optional<double> departure_utc_s, delivery_utc_s, return_utc_s;
  std::string plan_json;
  std::int64_t created_utc_s = 0, updated_utc_s = 0;  // read only
};

struct MissionEvent {
  std::int64_t mission_index = 0;  // when writing
  std::int64_t seq = 0;            // read only
  geo::UtcSeconds at_utc_s = 0;
  std::string kind;  // created, planned, rerouted, delayed, undeliverable, replanned
  std::string reason;
  std::string detail;
  std::string plan_json;  // "" = none
};

struct ReservationRecord {
  std::string place_id;
  std::int64_t mission_index = 0;  // writing; reading: the mission's id in mission_id
  std::int64_t uav_index = 0;
  geo::UtcSeconds from_utc_s = 0, to_utc_s = 0;
  // read only
  std::int64_t mission_id = 0;
  std::string mission_ref;
  std::string uav_name;
};

struct WeatherRecord {
  std::int64_t id = 0;  // the store's
  std::string client_ref;
  std::string kind;              // cloud, rain, wind
  std::optional<double> factor;  // cloud only
  geo::UtcSeconds from_utc_s = 0, to_utc_s = 0, arrival_utc_s = 0;
  std::vector<geo::Polygon> area;                     // lon/lat
  std::vector<std::int64_t> changed_mission_indices;  // writing
  std::string changed_json;                           // reading: the missions' ids, as JSON
  std::int64_t received_utc_s = 0;                    // read only
};

// Everything one dispatcher call changed, committed in one transaction with the call itself
// appended to the fleet's input log.
struct FleetWrite {
  std::int64_t map_id = 0;
  // The first write of a map's fleet makes it: from this map version, with these UAVs.
  std::optional<std::int64_t> create_from_version;
  std::vector<UavRecord> uavs;
  std::int64_t expected_inputs = 0;  // the log's length before this write: else conflict
  std::string snapshot_json;         // the fleet's snapshot after the call ("" = unchanged)
  // The dispatcher's state after the call (server/io/fleet_checkpoint.hpp), replacing the fleet's
  // checkpoint; "" = the fleet keeps the one it has.
  std::string checkpoint_json;
  geo::UtcSeconds clock_utc_s = 0;
  FleetInput input;                     // seq is expected_inputs
  std::vector<MissionRecord> missions;  // new (id 0) or changed (their id)
  std::vector<MissionEvent> events;     // appended to each mission's history
  // The missions whose reservations are replaced by those of `reservations` that name them.
  std::vector<std::int64_t> replace_reservations_of;
  std::vector<ReservationRecord> reservations;
  std::vector<WeatherRecord> weather;  // new reports
};

struct FleetWritten {
  std::vector<std::int64_t> mission_ids;  // per FleetWrite::missions
  std::vector<std::int64_t> weather_ids;  // per FleetWrite::weather
};

struct StoredMission {
  std::int64_t map_id = 0;
  MissionRecord mission;
  std::vector<MissionEvent> history;  // by seq
};

struct SimulationRecord {
  std::int64_t id = 0;
  std::int64_t map_id = 0;
  std::string state;  // queued, running, done, failed
  std::string request_json;
  std::string progress_json;
  std::string result_json;  // "" until done
  std::string geojson;
  std::string csv;
  std::string error;
  std::int64_t created_utc_s = 0;
  std::optional<std::int64_t> started_utc_s, finished_utc_s;
};

struct StoredUavProfile {
  std::string id;
  std::string profile_json;  // as written by io::write_uav_profile
  std::int64_t created_utc_s = 0, updated_utc_s = 0;
};

// One connection's settings as SQLite reports them (for /health details and tests).
struct ConnectionSettings {
  std::string journal_mode;  // "wal"
  int synchronous = 0;       // 2 = FULL
  bool foreign_keys = false;
  bool query_only = false;  // true on reader connections
  int busy_timeout_ms = 0;
};

// What a page of a route layer (the OGC API's map-N-route-legs and -route-stops) keeps.
struct RouteFeatureFilter {
  std::int64_t map_id = 0;
  std::string kind;                               // "leg" or "stop"
  std::optional<std::array<double, 4>> bbox;      // west, south, east, north (degrees): meets it;
                                                  // west > east crosses the antimeridian
  std::optional<std::pair<double, double>> span;  // UTC seconds: a time span that meets it (a
                                                  // feature without one always does)
};

struct FeaturePage {
  std::int64_t matched = 0;           // every feature the filter keeps
  std::vector<std::string> features;  // this page's GeoJSON Features (with id and route_id)
};

class Database {
 public:
  // Opens `path` (created if missing), checks it (PRAGMA quick_check) and brings its schema up
  // to date. Throws DbError: corrupt for a damaged file, incompatible for another program's
  // database or a newer schema, unavailable when it cannot be opened, invalid for ":memory:" or
  // a URI (each connection would see a database of its own, or lose WAL's guarantees).
  explicit Database(const std::string& path, const DatabaseOptions& options = {});
  ~Database();  // no call may be in flight
  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;  // a moved-from Database may only be destroyed

  // Maps. Invalid values (rho outside (0, 1], NaN, a closure that does not end after it starts,
  // a store_id that names no store) throw DbError(invalid), a repeated place or store id
  // DbError(conflict); nothing is stored then.
  std::int64_t insert_map(const geo::GeoMap& map, const std::string& summary_json);
  std::vector<MapInfo> list_maps() const;  // by id
  std::optional<MapInfo> map_info(std::int64_t id) const;
  std::optional<StoredMap> load_map(std::int64_t id) const;
  std::optional<std::int64_t> map_version(std::int64_t id) const;  // for caching loaded maps
  bool delete_map(std::int64_t id);  // with its places, stores, regions, routes and fleet rows

  // Applies `patch` to one landing place and bumps the map's version. False (and nothing
  // changed) when the map or the place does not exist.
  bool update_place(std::int64_t map_id, const std::string& place_id, const PlacePatch& patch);

  // Routes. insert_route throws DbError(not_found) for an unknown map. `features` is the
  // GeoJSON's index for the OGC API's route layers (io::index_features): the store does not
  // parse the GeoJSON.
  std::int64_t insert_route(std::int64_t map_id, const std::string& request_json,
                            const std::string& geojson, const std::string& totals_json,
                            const std::vector<geo::IndexedFeature>& features = {});
  std::optional<StoredRoute> load_route(std::int64_t id) const;
  // By id, `limit` of them (-1: all) from `offset`; empty if no map.
  std::vector<RouteInfo> list_routes(std::int64_t map_id, std::int64_t limit = -1,
                                     std::int64_t offset = 0) const;
  std::int64_t count_routes(std::int64_t map_id) const;
  // A page of a map's route layer, by route id and then in each route's order; counted and
  // filtered in SQL.
  FeaturePage route_features(const RouteFeatureFilter& filter, std::size_t limit,
                             std::size_t offset) const;
  // One feature of it: the route's feature of `kind` with properties.seq `seq`.
  std::optional<std::string> route_feature(std::int64_t map_id, const std::string& kind,
                                           std::int64_t route_id, std::int64_t seq) const;

  // Fleets. write_fleet throws DbError(not_found) for an unknown map, conflict when the
  // fleet's log is not `expected_inputs` long (another writer got there first) or a
  // client_ref repeats, invalid for a value out of range; nothing is stored then.
  FleetWritten write_fleet(const FleetWrite& write);
  std::optional<FleetInfo> fleet(std::int64_t map_id) const;
  std::vector<FleetInput> fleet_inputs(std::int64_t map_id) const;  // by seq
  std::optional<FleetCheckpoint> fleet_checkpoint(std::int64_t map_id) const;
  std::vector<UavRecord> fleet_uavs(std::int64_t map_id) const;  // by uav_index
  // A mission by the store's id, with its history.
  std::optional<StoredMission> load_mission(std::int64_t id) const;
  // A map's missions by mission_index, without history: `limit` from `offset`.
  std::vector<MissionRecord> list_missions(std::int64_t map_id, std::int64_t limit = -1,
                                           std::int64_t offset = 0) const;
  std::int64_t count_missions(std::int64_t map_id) const;
  // The planned missions whose [departure, return] meets [from, to], by UAV then departure.
  std::vector<MissionRecord> active_missions(std::int64_t map_id, geo::UtcSeconds from_utc_s,
                                             geo::UtcSeconds to_utc_s) const;
  // Ground spans meeting [from, to], by place then time.
  std::vector<ReservationRecord> reservations(std::int64_t map_id, geo::UtcSeconds from_utc_s,
                                              geo::UtcSeconds to_utc_s) const;
  std::vector<WeatherRecord> weather_reports(std::int64_t map_id) const;  // by id

  // Simulations (run apart from fleets). update_simulation changes the given fields.
  std::int64_t insert_simulation(std::int64_t map_id, const std::string& request_json);
  void update_simulation(const SimulationRecord& record);
  std::optional<SimulationRecord> load_simulation(std::int64_t id, bool with_result = true) const;
  // Queued and running ones, oldest first (to run again after a restart).
  std::vector<SimulationRecord> unfinished_simulations() const;

  // Drone profiles (uav_profiles.cpp). insert_uav_profile throws DbError(conflict) when the id
  // is taken; put_uav_profile creates or replaces and says whether it created.
  std::vector<StoredUavProfile> list_uav_profiles() const;  // by id
  std::optional<StoredUavProfile> load_uav_profile(const std::string& id) const;
  void insert_uav_profile(const std::string& id, const std::string& profile_json);
  bool put_uav_profile(const std::string& id, const std::string& profile_json);
  bool delete_uav_profile(const std::string& id);  // false when there is none

  // A trivial query on a reader connection: false (never a throw) if it fails.
  bool healthy() const;
  ConnectionSettings writer_settings() const;
  // Write transactions committed since open. Concurrent writes share transactions (group
  // commit), so under load this grows slower than the number of writes.
  std::uint64_t commits() const;
  ConnectionSettings reader_settings() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunroute::db
