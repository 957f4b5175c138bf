#include "server/db/database.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "server/db/database_impl.hpp"
#include "server/db/schema.hpp"
#include "server/db/sqlite.hpp"
#include "server/db/wkb.hpp"

namespace sunroute::db {
namespace {

// The columns of MapInfo, in its order; the counts use the (map_id, ...) primary keys.
constexpr const char* kSelectMapInfo =
    "SELECT id, name, time_zone, created_utc_s, version, summary_json,"
    " (SELECT count(*) FROM landing_places p WHERE p.map_id = maps.id),"
    " (SELECT count(*) FROM stores s WHERE s.map_id = maps.id),"
    " (SELECT count(*) FROM regions r WHERE r.map_id = maps.id)"
    " FROM maps";

MapInfo map_info_of(const Statement& row) {
  MapInfo info;
  info.id = row.int64(0);
  info.name = row.text(1);
  info.time_zone = row.text(2);
  info.created_utc_s = row.int64(3);
  info.version = row.int64(4);
  info.summary_json = row.text(5);
  info.places = row.int64(6);
  info.stores = row.int64(7);
  info.regions = row.int64(8);
  return info;
}

// The columns of RouteInfo, in its order, then the GeoJSON.
constexpr const char* kSelectRoute =
    "SELECT id, map_id, map_version, created_utc_s, request_json, totals_json";

RouteInfo route_info_of(const Statement& row) {
  return {row.int64(0), row.int64(1), row.int64(2), row.int64(3), row.text(4), row.text(5)};
}

void insert_closures(Connection& c, std::int64_t map_id, const std::string& place_id,
                     const std::vector<geo::ClosedInterval>& closed) {
  Statement insert = c.prepare(
      "INSERT INTO place_closures (map_id, place_id, seq, from_utc_s, to_utc_s)"
      " VALUES (?1, ?2, ?3, ?4, ?5)");
  for (std::size_t i = 0; i < closed.size(); ++i) {
    insert.bind_all(map_id, place_id, i, closed[i].from_utc_s, closed[i].to_utc_s).run();
    insert.reset();
  }
}

ConnectionSettings settings_of(Connection& c) {
  ConnectionSettings settings;
  settings.journal_mode = c.query_text("PRAGMA journal_mode");
  settings.synchronous = static_cast<int>(c.query_int("PRAGMA synchronous"));
  settings.foreign_keys = c.query_int("PRAGMA foreign_keys") == 1;
  settings.query_only = c.query_int("PRAGMA query_only") == 1;
  settings.busy_timeout_ms = static_cast<int>(c.query_int("PRAGMA busy_timeout"));
  return settings;
}

}  // namespace

Database::Database(const std::string& path, const DatabaseOptions& options)
    : impl_(std::make_unique<Impl>(path, options)) {}
Database::~Database() = default;
Database::Database(Database&&) noexcept = default;
Database& Database::operator=(Database&&) noexcept = default;

const std::string& Database::path() const {
  return impl_->path;
}

std::int64_t Database::insert_map(const geo::GeoMap& map, const std::string& summary_json) {
  return impl_->write([&](Connection& c) {
    c.prepare(
         "INSERT INTO maps (name, time_zone, created_utc_s, summary_json) VALUES (?1, ?2, ?3, ?4)")
        .bind_all(map.name, map.time_zone, now_utc_s(), summary_json)
        .run();
    const std::int64_t map_id = c.last_insert_rowid();

    Statement warning =
        c.prepare("INSERT INTO map_warnings (map_id, seq, text) VALUES (?1, ?2, ?3)");
    for (std::size_t i = 0; i < map.warnings.size(); ++i) {
      warning.bind_all(map_id, i, map.warnings[i]).run();
      warning.reset();
    }
    // Stores first: places and regions refer to them.
    Statement store = c.prepare(
        "INSERT INTO stores (map_id, id, seq, name, lon, lat, fleet_size, rho)"
        " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    for (std::size_t i = 0; i < map.stores.size(); ++i) {
      const geo::Store& s = map.stores[i];
      store.bind_all(map_id, s.id, i, s.name, s.position.lon, s.position.lat, s.fleet_size, s.rho)
          .run();
      store.reset();
    }
    Statement place = c.prepare(
        "INSERT INTO landing_places (map_id, id, seq, name, lon, lat, rho, capacity, store_id)"
        " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
    for (std::size_t i = 0; i < map.places.size(); ++i) {
      const geo::LandingPlace& p = map.places[i];
      place
          .bind_all(map_id, p.id, i, p.name, p.position.lon, p.position.lat, p.rho, p.capacity,
                    null_if_empty(p.store_id))
          .run();
      place.reset();
      insert_closures(c, map_id, p.id, p.closed);
    }
    Statement region = c.prepare(
        "INSERT INTO regions (map_id, seq, store_id, generated, polygons_wkb)"
        " VALUES (?1, ?2, ?3, ?4, ?5)");
    for (std::size_t i = 0; i < map.regions.size(); ++i) {
      const geo::Region& r = map.regions[i];
      region.bind_all(map_id, i, r.store_id, r.generated, encode_wkb(r.polygons)).run();
      region.reset();
    }
    return map_id;
  });
}

std::vector<MapInfo> Database::list_maps() const {
  return impl_->read([](Connection& c) {
    std::vector<MapInfo> maps;
    Statement rows = c.prepare(std::string(kSelectMapInfo) + " ORDER BY id");
    while (rows.step())
      maps.push_back(map_info_of(rows));
    return maps;
  });
}

std::optional<MapInfo> Database::map_info(std::int64_t id) const {
  return impl_->read([id](Connection& c) -> std::optional<MapInfo> {
    Statement row = c.prepare(std::string(kSelectMapInfo) + " WHERE id = ?1");
    if (!row.bind(1, id).step()) return std::nullopt;
    return map_info_of(row);
  });
}

std::optional<StoredMap> Database::load_map(std::int64_t id) const {
  return impl_->read([id](Connection& c) -> std::optional<StoredMap> {
    StoredMap stored;
    {
      Statement row = c.prepare(std::string(kSelectMapInfo) + " WHERE id = ?1");
      if (!row.bind(1, id).step()) return std::nullopt;
      stored.info = map_info_of(row);
    }
    geo::GeoMap& map = stored.map;
    map.name = stored.info.name;
    map.time_zone = stored.info.time_zone;

    Statement warnings = c.prepare("SELECT text FROM map_warnings WHERE map_id = ?1 ORDER BY seq");
    warnings.bind(1, id);
    while (warnings.step())
      map.warnings.push_back(warnings.text(0));

    Statement stores = c.prepare(
        "SELECT id, name, lon, lat, fleet_size, rho FROM stores WHERE map_id = ?1 ORDER BY seq");
    stores.bind(1, id);
    while (stores.step())
      map.stores.push_back({stores.text(0),
                            stores.text(1),
                            {stores.real(2), stores.real(3)},
                            static_cast<int>(stores.int64(4)),  // CHECKed to fit an int
                            stores.real(5)});

    Statement places = c.prepare(
        "SELECT id, name, lon, lat, rho, capacity, store_id FROM landing_places"
        " WHERE map_id = ?1 ORDER BY seq");
    places.bind(1, id);
    std::unordered_map<std::string, std::size_t> place_index;
    while (places.step()) {
      geo::LandingPlace place;
      place.id = places.text(0);
      place.name = places.text(1);
      place.position = {places.real(2), places.real(3)};
      place.rho = places.real(4);
      place.capacity = static_cast<int>(places.int64(5));  // CHECKed: 1..1000
      place.store_id = places.text(6);                     // NULL reads as ""
      place_index.emplace(place.id, map.places.size());
      map.places.push_back(std::move(place));
    }

    Statement closures = c.prepare(
        "SELECT place_id, from_utc_s, to_utc_s FROM place_closures WHERE map_id = ?1"
        " ORDER BY place_id, seq");
    closures.bind(1, id);
    while (closures.step()) {
      const auto at = place_index.find(closures.text(0));
      if (at == place_index.end())  // the foreign key makes this impossible in a sound file
        throw DbError(ErrorCode::database_corrupt, "a closure of an unknown place");
      map.places[at->second].closed.push_back({closures.real(1), closures.real(2)});
    }

    Statement regions = c.prepare(
        "SELECT store_id, generated, polygons_wkb FROM regions WHERE map_id = ?1 ORDER BY seq");
    regions.bind(1, id);
    while (regions.step())
      map.regions.push_back({regions.text(0), decode_wkb(regions.blob(2)), regions.int64(1) != 0});
    return stored;
  });
}

std::optional<std::int64_t> Database::map_version(std::int64_t id) const {
  return impl_->read([id](Connection& c) -> std::optional<std::int64_t> {
    Statement row = c.prepare("SELECT version FROM maps WHERE id = ?1");
    if (!row.bind(1, id).step()) return std::nullopt;
    return row.int64(0);
  });
}

bool Database::delete_map(std::int64_t id) {
  return impl_->write([id](Connection& c) {
    // The foreign keys' ON DELETE CASCADE removes every row that belongs to the map.
    c.prepare("DELETE FROM maps WHERE id = ?1").bind(1, id).run();
    return c.changes() > 0;
  });
}

bool Database::update_place(std::int64_t map_id, const std::string& place_id,
                            const PlacePatch& patch) {
  return impl_->write([&](Connection& c) {
    // A flag per field rather than coalesce(?, rho): a NaN rho binds as NULL and must fail the
    // NOT NULL constraint, not be taken for "unchanged".
    c.prepare(
         "UPDATE landing_places"
         " SET rho = CASE WHEN ?3 THEN ?4 ELSE rho END,"
         " capacity = CASE WHEN ?5 THEN ?6 ELSE capacity END"
         " WHERE map_id = ?1 AND id = ?2")
        .bind_all(map_id, place_id, patch.rho.has_value(), patch.rho.value_or(0),
                  patch.capacity.has_value(), patch.capacity.value_or(0))
        .run();
    if (c.changes() == 0) return false;  // no such map or place (the UPDATE matched no row)
    if (patch.closed) {
      c.prepare("DELETE FROM place_closures WHERE map_id = ?1 AND place_id = ?2")
          .bind_all(map_id, place_id)
          .run();
      insert_closures(c, map_id, place_id, *patch.closed);
    }
    c.prepare("UPDATE maps SET version = version + 1 WHERE id = ?1").bind(1, map_id).run();
    return true;
  });
}

namespace {

// A stored feature as the OGC API serves it: its id "route-seq", and the route's id. Rows
// written by insert_route hold the feature as the GeoJSON writer wrote it; rows of migration 4's
// backfill have them already (json_set replaces what is there).
constexpr const char* kServedFeature =
    "json_set(feature_json, '$.id', route_id || '-' || seq, '$.properties.route_id', route_id)";

}  // namespace

std::int64_t Database::insert_route(std::int64_t map_id, const std::string& request_json,
                                    const std::string& geojson, const std::string& totals_json,
                                    const std::vector<geo::IndexedFeature>& features) {
  return impl_->write([&](Connection& c) {
    std::int64_t version = 0;
    {
      Statement row = c.prepare("SELECT version FROM maps WHERE id = ?1");
      if (!row.bind(1, map_id).step())
        throw DbError(ErrorCode::not_found, "no map " + std::to_string(map_id));
      version = row.int64(0);
    }
    c.prepare(
         "INSERT INTO routes (map_id, map_version, created_utc_s, request_json, geojson,"
         " totals_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6)")
        .bind_all(map_id, version, now_utc_s(), request_json, geojson, totals_json)
        .run();
    const std::int64_t id = c.last_insert_rowid();
    // The index the caller made while writing the GeoJSON (io::index_features): deriving it
    // here in SQL (json_each, four json_trees a feature, migration 4's view) held the writer's
    // serial section and halved the static routes' throughput.
    Statement insert = c.prepare(
        "INSERT INTO route_features (route_id, position, map_id, kind, seq, west, south, east,"
        " north, start_utc_s, end_utc_s, feature_json)"
        " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)");
    for (const geo::IndexedFeature& feature : features) {
      insert.bind_all(id, static_cast<std::int64_t>(feature.position), map_id, feature.kind,
                      static_cast<std::int64_t>(feature.seq));
      for (int i = 0; i < 4; ++i)
        if (feature.box)
          insert.bind(6 + i, (*feature.box)[static_cast<std::size_t>(i)]);
        else
          insert.bind(6 + i, std::nullopt);
      if (feature.span)
        insert.bind(10, feature.span->first).bind(11, feature.span->second);
      else
        insert.bind(10, std::nullopt).bind(11, std::nullopt);
      insert.bind(12, feature.json);
      insert.run();
      insert.reset();
    }
    return id;
  });
}

std::optional<StoredRoute> Database::load_route(std::int64_t id) const {
  return impl_->read([id](Connection& c) -> std::optional<StoredRoute> {
    Statement row = c.prepare(std::string(kSelectRoute) + ", geojson FROM routes WHERE id = ?1");
    if (!row.bind(1, id).step()) return std::nullopt;
    return StoredRoute{route_info_of(row), row.text(6)};
  });
}

std::vector<RouteInfo> Database::list_routes(std::int64_t map_id, std::int64_t limit,
                                             std::int64_t offset) const {
  return impl_->read([&](Connection& c) {
    std::vector<RouteInfo> routes;
    Statement rows = c.prepare(std::string(kSelectRoute) +
                               " FROM routes WHERE map_id = ?1 ORDER BY id LIMIT ?2 OFFSET ?3");
    rows.bind_all(map_id, limit, offset);
    while (rows.step())
      routes.push_back(route_info_of(rows));
    return routes;
  });
}

std::int64_t Database::count_routes(std::int64_t map_id) const {
  return impl_->read([map_id](Connection& c) {
    Statement row = c.prepare("SELECT count(*) FROM routes WHERE map_id = ?1");
    row.bind(1, map_id).step();
    return row.int64(0);
  });
}

namespace {

// The rows of a route layer that `filter` keeps; ?1 map, ?2 kind, ?3..?6 the box, ?7 ?8 the span.
constexpr const char* kRouteLayerWhere =
    " FROM route_features WHERE map_id = ?1 AND kind = ?2"
    // The box meets [west, east]; one whose west is above its east crosses the antimeridian and
    // is [west, 180] with [-180, east].
    " AND (?3 IS NULL OR (south <= ?6 AND north >= ?4 AND"
    "      (CASE WHEN ?3 <= ?5 THEN west <= ?5 AND east >= ?3 ELSE east >= ?3 OR west <= ?5 END)))"
    " AND (?7 IS NULL OR start_utc_s IS NULL OR end_utc_s IS NULL"
    "      OR NOT (end_utc_s < ?7 OR start_utc_s > ?8))";

void bind_filter(Statement& statement, const RouteFeatureFilter& filter) {
  statement.bind(1, filter.map_id).bind(2, filter.kind);
  for (int i = 0; i < 4; ++i) {
    if (filter.bbox) {
      statement.bind(3 + i, (*filter.bbox)[static_cast<std::size_t>(i)]);
    } else {
      statement.bind(3 + i, std::nullopt);
    }
  }
  if (filter.span) {
    statement.bind(7, filter.span->first).bind(8, filter.span->second);
  } else {
    statement.bind(7, std::nullopt).bind(8, std::nullopt);
  }
}

}  // namespace

FeaturePage Database::route_features(const RouteFeatureFilter& filter, std::size_t limit,
                                     std::size_t offset) const {
  return impl_->read([&](Connection& c) {
    FeaturePage page;
    {
      Statement count = c.prepare(std::string("SELECT count(*)") + kRouteLayerWhere);
      bind_filter(count, filter);
      count.step();
      page.matched = count.int64(0);
    }
    Statement rows = c.prepare(std::string("SELECT ") + kServedFeature + kRouteLayerWhere +
                               " ORDER BY route_id, position LIMIT ?9 OFFSET ?10");
    bind_filter(rows, filter);
    // SQLite's integers are signed: an offset past every row is as good as the largest one.
    constexpr auto kMax = static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max());
    rows.bind(9, static_cast<std::int64_t>(std::min(limit, kMax)))
        .bind(10, static_cast<std::int64_t>(std::min(offset, kMax)));
    while (rows.step())
      page.features.push_back(rows.text(0));
    return page;
  });
}

std::optional<std::string> Database::route_feature(std::int64_t map_id, const std::string& kind,
                                                   std::int64_t route_id, std::int64_t seq) const {
  return impl_->read([&](Connection& c) -> std::optional<std::string> {
    Statement row = c.prepare(std::string("SELECT ") + kServedFeature +
                              " FROM route_features WHERE route_id = ?1 AND map_id = ?2"
                              " AND kind = ?3 AND seq = ?4 ORDER BY position LIMIT 1");
    if (!row.bind_all(route_id, map_id, kind, seq).step()) return std::nullopt;
    return row.text(0);
  });
}

bool Database::healthy() const {
  try {
    // Reads page 1 of the file through a reader connection (SELECT 1 alone would not).
    return impl_->read(
        [](Connection& c) { return c.query_int("SELECT count(*) FROM sqlite_schema") > 0; });
  } catch (const std::exception&) {
    return false;
  }
}

ConnectionSettings Database::writer_settings() const {
  std::lock_guard lock(impl_->write_mutex);
  return settings_of(impl_->writer);
}

std::uint64_t Database::commits() const {
  return impl_->commits;
}

ConnectionSettings Database::reader_settings() const {
  return impl_->read([](Connection& c) { return settings_of(c); });
}

}  // namespace sunroute::db
