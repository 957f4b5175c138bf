#pragma once
// sunroute's persistence: maps (landing places with their closures, stores, regions), planned
// routes and, for the fleet issue, missions, UAVs, reservations and weather reports, in one
// SQLite file. docs/STORE.md gives the schema and the guarantees.
//
// Thread-safe: any thread may call any method at any time. Writes go through one connection,
// one at a time (BEGIN IMMEDIATE); reads run on connections of their own, concurrently with each
// other and with the writer, each on one consistent snapshot. A write either commits entirely
// before it returns or throws StoreError and changes nothing.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geo/geo_map.hpp"
#include "server/store/store_error.hpp"

namespace sunroute::store {

struct DatabaseOptions {
  int busy_timeout_ms = 5000;        // how long a write waits for another process's lock before
                                     // failing with StoreError(unavailable)
  std::size_t max_idle_readers = 4;  // reader connections kept open between reads
  std::int64_t max_size_bytes = 0;   // 0: no limit; else a write that would grow the file past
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

// One connection's settings as SQLite reports them (for /health details and tests).
struct ConnectionSettings {
  std::string journal_mode;  // "wal"
  int synchronous = 0;       // 2 = FULL
  bool foreign_keys = false;
  bool query_only = false;  // true on reader connections
  int busy_timeout_ms = 0;
};

class Database {
 public:
  // Opens `path` (created if missing), checks it (PRAGMA quick_check) and brings its schema up
  // to date. Throws StoreError: corrupt for a damaged file, incompatible for another program's
  // database or a newer schema, unavailable when it cannot be opened, invalid for ":memory:" or
  // a URI (each connection would see a database of its own, or lose WAL's guarantees).
  explicit Database(const std::string& path, const DatabaseOptions& options = {});
  ~Database();  // no call may be in flight
  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;  // a moved-from Database may only be destroyed

  // Maps. Invalid values (rho outside (0, 1], NaN, a closure that does not end after it starts,
  // a store_id that names no store) throw StoreError(invalid), a repeated place or store id
  // StoreError(conflict); nothing is stored then.
  std::int64_t insert_map(const geo::GeoMap& map, const std::string& summary_json);
  std::vector<MapInfo> list_maps() const;  // by id
  std::optional<MapInfo> map_info(std::int64_t id) const;
  std::optional<StoredMap> load_map(std::int64_t id) const;
  std::optional<std::int64_t> map_version(std::int64_t id) const;  // for caching loaded maps
  bool delete_map(std::int64_t id);  // with its places, stores, regions, routes and fleet rows

  // Applies `patch` to one landing place and bumps the map's version. False (and nothing
  // changed) when the map or the place does not exist.
  bool update_place(std::int64_t map_id, const std::string& place_id, const PlacePatch& patch);

  // Routes. insert_route throws StoreError(not_found) for an unknown map.
  std::int64_t insert_route(std::int64_t map_id, const std::string& request_json,
                            const std::string& geojson, const std::string& totals_json);
  std::optional<StoredRoute> load_route(std::int64_t id) const;
  std::vector<RouteInfo> list_routes(std::int64_t map_id) const;  // by id; empty if no map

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

}  // namespace sunroute::store
