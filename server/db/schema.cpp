#include "server/db/schema.hpp"

#include <array>
#include <string>

namespace sunroute::db {
namespace {

// Conventions: STRICT tables (a value of the wrong type is an error, not converted); ids that
// clients see are AUTOINCREMENT, so a deleted map's or route's id is never given out again (a
// cache keyed by (id, version) cannot mistake a new map for an old one); times are UTC seconds
// since 1970; positions are WGS84 degrees (lon, lat); *_json columns hold text the server wrote,
// stored and returned as given. Child rows name their map and go with it (ON DELETE CASCADE).
constexpr const char* kMapsAndRoutes = R"sql(
PRAGMA application_id = 1397900354;  -- kApplicationId, "SRDB"

CREATE TABLE maps (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  name          TEXT    NOT NULL,
  time_zone     TEXT    NOT NULL,  -- IANA name
  created_utc_s INTEGER NOT NULL,
  version       INTEGER NOT NULL DEFAULT 1 CHECK (version >= 1),  -- +1 on every place update
  summary_json  TEXT    NOT NULL   -- the import summary, as the server wrote it
) STRICT;

CREATE TABLE map_warnings (
  map_id INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  seq    INTEGER NOT NULL,  -- position in GeoMap::warnings
  text   TEXT    NOT NULL,
  PRIMARY KEY (map_id, seq)
) STRICT, WITHOUT ROWID;

CREATE TABLE stores (
  map_id     INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  id         TEXT    NOT NULL,
  seq        INTEGER NOT NULL,  -- position in GeoMap::stores
  name       TEXT    NOT NULL,
  lon        REAL    NOT NULL CHECK (lon BETWEEN -180 AND 180),
  lat        REAL    NOT NULL CHECK (lat BETWEEN -90 AND 90),
  fleet_size INTEGER NOT NULL CHECK (fleet_size BETWEEN 0 AND 2147483647),
  rho        REAL    NOT NULL CHECK (rho > 0 AND rho <= 1),
  PRIMARY KEY (map_id, id),
  UNIQUE (map_id, seq)
) STRICT;

CREATE TABLE landing_places (
  map_id   INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  id       TEXT    NOT NULL,
  seq      INTEGER NOT NULL,  -- position in GeoMap::places
  name     TEXT    NOT NULL,
  lon      REAL    NOT NULL CHECK (lon BETWEEN -180 AND 180),
  lat      REAL    NOT NULL CHECK (lat BETWEEN -90 AND 90),
  rho      REAL    NOT NULL CHECK (rho > 0 AND rho <= 1),
  capacity INTEGER NOT NULL CHECK (capacity BETWEEN 1 AND 1000),  -- UAVs on the ground at once
  store_id TEXT,              -- the serving store; NULL until partitioned (GeoMap's "")
  PRIMARY KEY (map_id, id),
  UNIQUE (map_id, seq),
  FOREIGN KEY (map_id, store_id) REFERENCES stores (map_id, id)
) STRICT;
CREATE INDEX landing_places_by_store ON landing_places (map_id, store_id);

-- Availability: the spans [from, to) during which a place takes no UAV.
CREATE TABLE place_closures (
  map_id     INTEGER NOT NULL,
  place_id   TEXT    NOT NULL,
  seq        INTEGER NOT NULL,  -- position in LandingPlace::closed
  from_utc_s REAL    NOT NULL,
  to_utc_s   REAL    NOT NULL,
  CHECK (to_utc_s > from_utc_s),
  PRIMARY KEY (map_id, place_id, seq),
  FOREIGN KEY (map_id, place_id) REFERENCES landing_places (map_id, id) ON DELETE CASCADE
) STRICT, WITHOUT ROWID;

CREATE TABLE regions (
  map_id       INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  seq          INTEGER NOT NULL,  -- position in GeoMap::regions
  store_id     TEXT    NOT NULL,
  generated    INTEGER NOT NULL CHECK (generated IN (0, 1)),  -- a Voronoi cell, not from data
  polygons_wkb BLOB    NOT NULL,  -- ISO WKB MultiPolygon, little-endian, lon/lat (wkb.hpp)
  PRIMARY KEY (map_id, seq),
  FOREIGN KEY (map_id, store_id) REFERENCES stores (map_id, id) ON DELETE CASCADE
) STRICT;
CREATE INDEX regions_by_store ON regions (map_id, store_id);

-- A planned route: the request and the full result, as the server wrote them.
CREATE TABLE routes (
  id            INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id        INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  map_version   INTEGER NOT NULL,  -- maps.version the route was planned on
  created_utc_s INTEGER NOT NULL,
  request_json  TEXT    NOT NULL,
  geojson       TEXT    NOT NULL,  -- the FeatureCollection of legs and stops
  totals_json   TEXT    NOT NULL
) STRICT;
CREATE INDEX routes_by_map ON routes (map_id, id);
)sql";

// The fleet issue (7): UAVs, missions with their history, reservations of landing places, and
// weather reports. Columns only; the fleet code adds the queries. States are free text (the
// dispatcher's names), so that a new state needs no table rebuild.
constexpr const char* kFleet = R"sql(
CREATE TABLE uavs (
  id               INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id           INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  store_id         TEXT    NOT NULL,  -- home store
  name             TEXT    NOT NULL,  -- e.g. "S01-3", unique in the map
  state            TEXT    NOT NULL DEFAULT 'idle',  -- idle, flying, grounded, ...
  busy_until_utc_s REAL,              -- NULL when free
  UNIQUE (map_id, name),
  FOREIGN KEY (map_id, store_id) REFERENCES stores (map_id, id) ON DELETE CASCADE
) STRICT;
CREATE INDEX uavs_by_store ON uavs (map_id, store_id);

CREATE TABLE missions (
  id             INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id         INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  client_ref     TEXT,              -- the client's own id, unique in the map when given
  dest_place_id  TEXT,              -- a landing place, or NULL for a point
  dest_lon       REAL CHECK (dest_lon BETWEEN -180 AND 180),
  dest_lat       REAL CHECK (dest_lat BETWEEN -90 AND 90),
  release_utc_s  REAL    NOT NULL,
  weight_kg      REAL    NOT NULL CHECK (weight_kg >= 0),
  fixed_store_id TEXT,              -- a store the mission must start from; NULL: any
  store_id       TEXT,              -- the store dispatch chose
  uav_id         INTEGER REFERENCES uavs (id) ON DELETE SET NULL,
  state          TEXT    NOT NULL DEFAULT 'pending',  -- pending, planned, flying, delivered, ...
  plan_json      TEXT,              -- the current plan, as the server wrote it
  created_utc_s  INTEGER NOT NULL,
  updated_utc_s  INTEGER NOT NULL,
  CHECK ((dest_place_id IS NULL) <> (dest_lon IS NULL)),  -- a place or a point, not both
  CHECK ((dest_lon IS NULL) = (dest_lat IS NULL)),
  UNIQUE (map_id, client_ref),
  FOREIGN KEY (map_id, dest_place_id) REFERENCES landing_places (map_id, id),
  FOREIGN KEY (map_id, fixed_store_id) REFERENCES stores (map_id, id),
  FOREIGN KEY (map_id, store_id) REFERENCES stores (map_id, id)
) STRICT;
CREATE INDEX missions_by_release ON missions (map_id, release_utc_s);
CREATE INDEX missions_by_uav ON missions (uav_id);
CREATE INDEX missions_by_place ON missions (map_id, dest_place_id);
CREATE INDEX missions_by_fixed_store ON missions (map_id, fixed_store_id);
CREATE INDEX missions_by_store ON missions (map_id, store_id);

-- A mission's history: planned, rerouted (with the reason), delayed to the next day, delivered.
CREATE TABLE mission_events (
  mission_id INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
  seq        INTEGER NOT NULL,
  at_utc_s   REAL    NOT NULL,
  kind       TEXT    NOT NULL,
  reason     TEXT    NOT NULL DEFAULT '',
  plan_json  TEXT,                  -- the plan the event put in place, if any
  PRIMARY KEY (mission_id, seq)
) STRICT, WITHOUT ROWID;

-- A slot of a landing place's capacity taken by one UAV over [from, to).
CREATE TABLE reservations (
  id         INTEGER PRIMARY KEY,
  map_id     INTEGER NOT NULL,
  place_id   TEXT    NOT NULL,
  mission_id INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
  uav_id     INTEGER REFERENCES uavs (id) ON DELETE CASCADE,
  from_utc_s REAL    NOT NULL,
  to_utc_s   REAL    NOT NULL,
  CHECK (to_utc_s >= from_utc_s),
  FOREIGN KEY (map_id, place_id) REFERENCES landing_places (map_id, id) ON DELETE CASCADE
) STRICT;
CREATE INDEX reservations_by_place ON reservations (map_id, place_id, from_utc_s);
CREATE INDEX reservations_by_mission ON reservations (mission_id);
CREATE INDEX reservations_by_uav ON reservations (uav_id);

-- Cloud scales charging inside the area by charging_factor; rain and wind forbid flying in it.
CREATE TABLE weather_reports (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id          INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  kind            TEXT    NOT NULL CHECK (kind IN ('cloud', 'rain', 'wind')),
  charging_factor REAL CHECK (charging_factor BETWEEN 0 AND 1),
  from_utc_s      REAL    NOT NULL,
  to_utc_s        REAL    NOT NULL,
  area_wkb        BLOB    NOT NULL,  -- MultiPolygon, lon/lat, encoded as regions.polygons_wkb
  received_utc_s  INTEGER NOT NULL,
  CHECK (to_utc_s > from_utc_s),
  CHECK ((kind = 'cloud') = (charging_factor IS NOT NULL))
) STRICT;
CREATE INDEX weather_by_map ON weather_reports (map_id, from_utc_s);
)sql";

// The fleet as the dispatcher (core/dispatch) persists it. The v2 fleet tables had no
// writer (no code ever inserted into them), so they are replaced by tables that fit: a fleet per
// map with its snapshot (the map in km on the fleet's clock, the settings) and the log of every
// call made to its dispatcher, replayed in order at start-up; the missions with their plans and
// history, the reservations and the weather reports as they came out of those calls, so that
// reads answer from here. Simulations run apart from the fleets and keep their results.
constexpr const char* kDispatch = R"sql(
DROP TABLE reservations;
DROP TABLE mission_events;
DROP TABLE missions;
DROP TABLE uavs;
DROP TABLE weather_reports;

CREATE TABLE fleets (
  map_id        INTEGER PRIMARY KEY REFERENCES maps (id) ON DELETE CASCADE,
  map_version   INTEGER NOT NULL,  -- maps.version when the fleet began (its snapshot's source)
  snapshot_json TEXT    NOT NULL,  -- places in km, stores, regions, clock, settings
  clock_utc_s   REAL    NOT NULL,  -- the fleet's clock: the latest instant any write was at
  created_utc_s INTEGER NOT NULL,
  updated_utc_s INTEGER NOT NULL
) STRICT;

-- Every call made to a fleet's dispatcher, in order; replaying them rebuilds its state.
CREATE TABLE fleet_inputs (
  map_id        INTEGER NOT NULL REFERENCES fleets (map_id) ON DELETE CASCADE,
  seq           INTEGER NOT NULL,  -- 0, 1, ...
  kind          TEXT    NOT NULL CHECK (kind IN ('missions', 'weather', 'closure')),
  now_min       REAL    NOT NULL,  -- the call's clock (minutes of the fleet's clock)
  payload_json  TEXT    NOT NULL,  -- the call's arguments in core terms (km, minutes)
  received_utc_s INTEGER NOT NULL,
  PRIMARY KEY (map_id, seq)
) STRICT, WITHOUT ROWID;

CREATE TABLE uavs (
  id        INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id    INTEGER NOT NULL REFERENCES fleets (map_id) ON DELETE CASCADE,
  uav_index INTEGER NOT NULL CHECK (uav_index >= 0),  -- the dispatcher's index
  store_id  TEXT    NOT NULL,  -- home store
  name      TEXT    NOT NULL,  -- "S01-3"
  UNIQUE (map_id, uav_index),
  UNIQUE (map_id, name),
  FOREIGN KEY (map_id, store_id) REFERENCES stores (map_id, id) ON DELETE CASCADE
) STRICT;

CREATE TABLE missions (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id          INTEGER NOT NULL REFERENCES fleets (map_id) ON DELETE CASCADE,
  mission_index   INTEGER NOT NULL CHECK (mission_index >= 0),  -- the dispatcher's index
  client_ref      TEXT    NOT NULL,  -- the client's id, or one made up ("m<id>")
  dest_place_id   TEXT,              -- a landing place, or NULL for a point
  dest_lon        REAL CHECK (dest_lon BETWEEN -180 AND 180),
  dest_lat        REAL CHECK (dest_lat BETWEEN -90 AND 90),
  release_utc_s   REAL    NOT NULL,
  weight          REAL    NOT NULL CHECK (weight > 0),  -- Equation 27's factor
  fixed_store_id  TEXT,              -- the store it must start from; NULL: dispatch chooses
  status          TEXT    NOT NULL,  -- planned, undeliverable (the dispatcher's)
  store_id        TEXT,              -- the store dispatch chose
  uav_id          INTEGER REFERENCES uavs (id),
  departure_utc_s REAL,              -- NULL unless planned
  delivery_utc_s  REAL,
  return_utc_s    REAL,
  plan_json       TEXT    NOT NULL,  -- the current row (times, stops, reroutes), as written
  created_utc_s   INTEGER NOT NULL,
  updated_utc_s   INTEGER NOT NULL,
  CHECK ((dest_place_id IS NULL) <> (dest_lon IS NULL)),
  CHECK ((dest_lon IS NULL) = (dest_lat IS NULL)),
  UNIQUE (map_id, mission_index),
  UNIQUE (map_id, client_ref),
  FOREIGN KEY (map_id, dest_place_id) REFERENCES landing_places (map_id, id),
  FOREIGN KEY (map_id, fixed_store_id) REFERENCES stores (map_id, id),
  FOREIGN KEY (map_id, store_id) REFERENCES stores (map_id, id)
) STRICT;
CREATE INDEX missions_by_uav ON missions (uav_id, departure_utc_s);
CREATE INDEX missions_by_departure ON missions (map_id, departure_utc_s);
CREATE INDEX missions_by_release ON missions (map_id, release_utc_s);
CREATE INDEX missions_by_place ON missions (map_id, dest_place_id);
CREATE INDEX missions_by_fixed_store ON missions (map_id, fixed_store_id);
CREATE INDEX missions_by_store ON missions (map_id, store_id);

-- A mission's history: created, planned, rerouted (with the reason), delayed, undeliverable.
CREATE TABLE mission_events (
  mission_id INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
  seq        INTEGER NOT NULL,
  at_utc_s   REAL    NOT NULL,
  kind       TEXT    NOT NULL,
  reason     TEXT    NOT NULL DEFAULT '',
  detail     TEXT    NOT NULL DEFAULT '',
  plan_json  TEXT,                  -- the plan the event put in place, if any
  PRIMARY KEY (mission_id, seq)
) STRICT, WITHOUT ROWID;

-- A UAV on the ground at a place over [from, to] (closed: an arrival is an instant): a slot of
-- the place's capacity. place_id is a landing place, a store, or a point destination "@lon,lat".
CREATE TABLE reservations (
  id         INTEGER PRIMARY KEY,
  map_id     INTEGER NOT NULL REFERENCES fleets (map_id) ON DELETE CASCADE,
  place_id   TEXT    NOT NULL,
  mission_id INTEGER NOT NULL REFERENCES missions (id) ON DELETE CASCADE,
  uav_id     INTEGER NOT NULL REFERENCES uavs (id) ON DELETE CASCADE,
  from_utc_s REAL    NOT NULL,
  to_utc_s   REAL    NOT NULL,
  CHECK (to_utc_s >= from_utc_s)
) STRICT;
CREATE INDEX reservations_by_time ON reservations (map_id, from_utc_s);
CREATE INDEX reservations_by_mission ON reservations (mission_id);
CREATE INDEX reservations_by_uav ON reservations (uav_id);

-- Cloud scales charging inside the area by charging_factor; rain and wind forbid flying in it.
CREATE TABLE weather_reports (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id          INTEGER NOT NULL REFERENCES fleets (map_id) ON DELETE CASCADE,
  client_ref      TEXT    NOT NULL,  -- the report's own id
  kind            TEXT    NOT NULL CHECK (kind IN ('cloud', 'rain', 'wind')),
  charging_factor REAL CHECK (charging_factor BETWEEN 0 AND 1),
  from_utc_s      REAL    NOT NULL,
  to_utc_s        REAL    NOT NULL,
  arrival_utc_s   REAL    NOT NULL,  -- when the dispatcher heard of it
  area_wkb        BLOB    NOT NULL,  -- MultiPolygon, lon/lat, encoded as regions.polygons_wkb
  changed_json    TEXT    NOT NULL,  -- the ids of the missions it re-planned
  received_utc_s  INTEGER NOT NULL,
  CHECK (to_utc_s > from_utc_s),
  CHECK ((kind = 'cloud') = (charging_factor IS NOT NULL))
) STRICT;
CREATE INDEX weather_by_map ON weather_reports (map_id, from_utc_s);

-- A day simulated apart from any fleet: queued, running, then done with its result or failed.
CREATE TABLE simulations (
  id              INTEGER PRIMARY KEY AUTOINCREMENT,
  map_id          INTEGER NOT NULL REFERENCES maps (id) ON DELETE CASCADE,
  state           TEXT    NOT NULL CHECK (state IN ('queued', 'running', 'done', 'failed')),
  request_json    TEXT    NOT NULL,  -- the request as it was understood
  progress_json   TEXT    NOT NULL DEFAULT '{}',
  result_json     TEXT,              -- rows and totals, when done
  geojson         TEXT,              -- the day, when done
  csv             TEXT,              -- the rows as CSV, when done
  error           TEXT,              -- why it failed
  created_utc_s   INTEGER NOT NULL,
  started_utc_s   INTEGER,
  finished_utc_s  INTEGER
) STRICT;
CREATE INDEX simulations_by_state ON simulations (state, id);
)sql";

// Issue 14: the OGC API's route layers are paged, filtered and counted in SQL instead of by
// parsing every stored route per request (4.0 s a page once routes piled up). One row per
// feature of a route's FeatureCollection, with its bounding box and time span; the view says
// how a route's rows are derived, once, for this backfill and for every insert_route.
constexpr const char* kRouteFeatures = R"sql(
CREATE VIEW route_feature_rows AS
SELECT r.id AS route_id,
       CAST(f.key AS INTEGER) AS position,
       r.map_id AS map_id,
       coalesce(json_extract(f.value, '$.properties.kind'), '') AS kind,
       coalesce(json_extract(f.value, '$.properties.seq'), 0) AS seq,
       (SELECT min(c.value) FROM json_tree(f.value, '$.geometry.coordinates') AS c
         WHERE c.key = 0 AND c.type IN ('integer', 'real')) AS west,
       (SELECT min(c.value) FROM json_tree(f.value, '$.geometry.coordinates') AS c
         WHERE c.key = 1 AND c.type IN ('integer', 'real')) AS south,
       (SELECT max(c.value) FROM json_tree(f.value, '$.geometry.coordinates') AS c
         WHERE c.key = 0 AND c.type IN ('integer', 'real')) AS east,
       (SELECT max(c.value) FROM json_tree(f.value, '$.geometry.coordinates') AS c
         WHERE c.key = 1 AND c.type IN ('integer', 'real')) AS north,
       -- UTC seconds of start_time and end_time (ISO 8601; no offset is UTC), when both are text
       CASE WHEN json_type(f.value, '$.properties.start_time') = 'text'
             AND json_type(f.value, '$.properties.end_time') = 'text'
            THEN (julianday(json_extract(f.value, '$.properties.start_time')) - 2440587.5) * 86400.0
       END AS start_utc_s,
       CASE WHEN json_type(f.value, '$.properties.start_time') = 'text'
             AND json_type(f.value, '$.properties.end_time') = 'text'
            THEN (julianday(json_extract(f.value, '$.properties.end_time')) - 2440587.5) * 86400.0
       END AS end_utc_s,
       -- the feature as the OGC API serves it: its id "route-seq", and the route's id
       json_set(f.value,
                '$.id', r.id || '-' || coalesce(json_extract(f.value, '$.properties.seq'), 0),
                '$.properties.route_id', r.id) AS feature_json
  FROM routes AS r, json_each(r.geojson, '$.features') AS f
 WHERE json_valid(r.geojson);  -- (always, as the server writes it; a bad row must not stop this)

CREATE TABLE route_features (
  route_id     INTEGER NOT NULL REFERENCES routes (id) ON DELETE CASCADE,
  position     INTEGER NOT NULL,  -- in the route's FeatureCollection
  map_id       INTEGER NOT NULL,  -- the route's, so that a layer's page is one index range
  kind         TEXT    NOT NULL,  -- leg, stop
  seq          INTEGER NOT NULL,
  west REAL, south REAL, east REAL, north REAL,  -- degrees; NULL without coordinates
  start_utc_s  REAL,              -- NULL: no time span (then every datetime filter matches)
  end_utc_s    REAL,
  feature_json TEXT    NOT NULL,
  PRIMARY KEY (route_id, position)
) STRICT;
CREATE INDEX route_features_by_layer ON route_features (map_id, kind, route_id, position);
INSERT INTO route_features SELECT * FROM route_feature_rows;
)sql";

// A fleet's dispatcher state after the first `inputs` calls of its log (server/io/fleet_checkpoint
// .hpp): a restart restores it and replays only the calls after it, instead of the whole log,
// which took longer as the fleet grew (2.3 s before the first write at 160 missions). The
// latest one per fleet; written in the transaction of the write whose call it follows.
constexpr const char* kFleetCheckpoints = R"sql(
CREATE TABLE fleet_checkpoints (
  map_id        INTEGER PRIMARY KEY REFERENCES fleets (map_id) ON DELETE CASCADE,
  inputs        INTEGER NOT NULL CHECK (inputs >= 1),  -- the log's calls it has made
  state_json    TEXT    NOT NULL,
  written_utc_s INTEGER NOT NULL
) STRICT;
)sql";

// Drone profiles (issue 16): the operators' own UAV models, as the API's JSON (the io layer
// reads and checks it; the store keeps it). The built-in paper-2022 is not stored.
constexpr const char* kUavProfiles = R"sql(
CREATE TABLE uav_profiles (
  id            TEXT    PRIMARY KEY,
  profile_json  TEXT    NOT NULL CHECK (json_valid(profile_json)),
  created_utc_s INTEGER NOT NULL,
  updated_utc_s INTEGER NOT NULL
) STRICT;
)sql";

constexpr std::array kMigrations{
    Migration{1, "maps, places, closures, stores, regions, routes", kMapsAndRoutes},
    Migration{2, "fleet: UAVs, missions, reservations, weather reports", kFleet},
    Migration{3, "dispatch: fleets and their input logs, missions, reservations, simulations",
              kDispatch},
    Migration{4, "route features: the OGC API's route layers paged in SQL", kRouteFeatures},
    Migration{5, "fleet checkpoints: a restart replays only the log after the latest",
              kFleetCheckpoints},
    Migration{6, "drone profiles", kUavProfiles},
};

// The version of `db`, after checking that it is a sunroute database this build can use.
int checked_version(Connection& db, int latest) {
  const auto version = db.query_int("PRAGMA user_version");
  const auto application = db.query_int("PRAGMA application_id");
  if (application != kApplicationId) {
    // A new database (no tables at all) becomes ours; anything else belongs to someone else.
    const bool empty = db.query_int("SELECT count(*) FROM sqlite_schema") == 0;
    if (application != 0 || version != 0 || !empty)
      throw DbError(ErrorCode::database_incompatible,
                    "not a sunroute database (application_id " + std::to_string(application) +
                        ", user_version " + std::to_string(version) + ")");
  }
  if (version > latest)
    throw DbError(ErrorCode::database_incompatible,
                  "the database has schema version " + std::to_string(version) +
                      ", newer than this build of sunroute (which knows versions up to " +
                      std::to_string(latest) + "): use a newer sunroute or another file");
  return static_cast<int>(version);
}

}  // namespace

std::span<const Migration> migrations() {
  return kMigrations;
}

int schema_version() {
  return kMigrations.back().version;
}

void migrate(Connection& db, std::span<const Migration> steps) {
  const int latest = steps.empty() ? 0 : steps.back().version;
  if (checked_version(db, latest) == latest) return;  // the usual case: no write lock needed
  for (const auto& step : steps) {
    // BEGIN IMMEDIATE, then read the version again: another process may have migrated since.
    db.exec("BEGIN IMMEDIATE");
    try {
      const int current = checked_version(db, latest);
      if (current < step.version) {
        if (current != step.version - 1)
          throw DbError(ErrorCode::internal, "migration steps are not numbered 1, 2, ...");
        db.exec(step.sql);
        // PRAGMA takes no bound parameters; the number is this library's constant.
        db.exec(("PRAGMA user_version = " + std::to_string(step.version)).c_str());
      }
      db.exec("COMMIT");
    } catch (const DbError& error) {
      db.rollback_quietly();
      throw DbError(error.code(),
                    "migrating to schema version " + std::to_string(step.version) + " (" +
                        std::string(step.what) + "): " + error.what(),
                    error.sqlite_code());
    } catch (...) {
      db.rollback_quietly();
      throw;
    }
  }
}

}  // namespace sunroute::db
