// Round trips through the store: maps (hand-built and the Phoenix sample city), place updates
// and versions, routes, deletes with everything that belongs to a map, reopening.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "geo/frame.hpp"
#include "geo/import.hpp"
#include "geo/regions.hpp"
#include "server/db/database.hpp"
#include "server/db/schema.hpp"
#include "tests/db/db_support.hpp"

using namespace sunroute;
using db::Database;
using db::DbError;
using db::FleetWrite;
using db::MissionRecord;
using db::WeatherRecord;

namespace {

geo::GeoMap phoenix() {
  auto imported = geo::import_map({SUNROUTE_DATA_DIR "/phoenix/phoenix.gpkg"}, {});
  return std::move(imported.map);
}

}  // namespace

TEST_CASE("a hand-built map round-trips exactly: every field, closures, regions, bit-exact") {
  test::TempDir dir;
  Database db(dir.path("store.db"));
  const geo::GeoMap map = test::tricky_map();
  const auto id = db.insert_map(map, R"({"counts":{"places":3}})");
  const auto stored = db.load_map(id);
  REQUIRE(stored);
  CHECK(test::first_difference(stored->map, map) == "");
  CHECK(stored->info.id == id);
  CHECK(stored->info.name == map.name);
  CHECK(stored->info.summary_json == R"({"counts":{"places":3}})");
  CHECK(stored->info.places == 3);
  CHECK(stored->info.stores == 3);
  CHECK(stored->info.regions == 3);
  CHECK(stored->info.version == 1);
  // The ids full of SQL were values, never SQL: the tables are all still there.
  CHECK(db.list_maps().size() == 1);
  CHECK_FALSE(db.load_map(id + 1));
}

TEST_CASE("random full-precision coordinates and times round-trip bit for bit") {
  test::TempDir dir;
  Database db(dir.path("store.db"));
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> lon(-180, 180), lat(-90, 90), rho(1e-9, 1);
  std::uniform_real_distribution<double> time(-1e10, 1e10);
  geo::GeoMap map = test::small_map(0);
  for (int i = 0; i < 2000; ++i) {
    geo::LandingPlace place;
    place.id = "R" + std::to_string(i);
    place.position = {lon(random), lat(random)};
    place.rho = rho(random);
    const double from = time(random);
    place.closed = {{from, std::nextafter(from, 1e300)}};  // the shortest closure there is
    map.places.push_back(place);
  }
  const auto stored = db.load_map(db.insert_map(map, "{}"));
  REQUIRE(stored);
  CHECK(test::first_difference(stored->map, map) == "");
}

TEST_CASE("a REAL column turns -0.0 into +0.0 (SQLite stores whole REALs as integers)") {
  // The one double that does not keep its bits in a REAL column; the two compare equal. Region
  // coordinates (WKB, a BLOB) keep even that sign.
  test::TempDir dir;
  Database db(dir.path("store.db"));
  geo::GeoMap map = test::small_map(1);
  map.places[0].position = {-0.0, -0.0};
  map.regions[0].polygons[0].rings[0][0] = {-0.0, -0.0};
  const auto stored = db.load_map(db.insert_map(map, "{}"));
  REQUIRE(stored);
  CHECK(stored->map.places[0].position.lon == 0.0);
  CHECK(test::bits(stored->map.places[0].position.lon) == test::bits(0.0));
  CHECK(std::signbit(stored->map.regions[0].polygons[0].rings[0][0].lon));
}

TEST_CASE("the Phoenix sample city round-trips exactly, with its regions and as partitioned") {
  test::TempDir dir;
  Database db(dir.path("store.db"));
  geo::GeoMap map = phoenix();
  REQUIRE(map.places.size() == 465);
  REQUIRE(map.stores.size() == 15);
  REQUIRE_FALSE(map.regions.empty());
  geo::partition(map, geo::LocalFrame::for_map(map));  // fills every place's store_id
  REQUIRE(!map.places[0].store_id.empty());

  const auto id = db.insert_map(map, "{}");
  const auto stored = db.load_map(id);
  REQUIRE(stored);
  CHECK(test::first_difference(stored->map, map) == "");
  CHECK(stored->info.places == 465);
  CHECK(stored->info.stores == 15);
  CHECK(stored->info.regions == static_cast<std::int64_t>(map.regions.size()));

  SECTION("without its regions: Voronoi cells from GEOS, marked generated") {
    geo::GeoMap voronoi = phoenix();
    voronoi.regions.clear();
    geo::partition(voronoi, geo::LocalFrame::for_map(voronoi));
    REQUIRE(voronoi.regions.size() == 15);
    REQUIRE(voronoi.regions[0].generated);
    const auto again = db.load_map(db.insert_map(voronoi, "{}"));
    REQUIRE(again);
    CHECK(test::first_difference(again->map, voronoi) == "");
  }
}

TEST_CASE("list_maps and map_info give id, name, zone, creation time, counts and summary") {
  test::TempDir dir;
  Database db(dir.path("store.db"));
  CHECK(db.list_maps().empty());
  const auto before = std::chrono::duration_cast<std::chrono::seconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  const auto a = db.insert_map(test::small_map(3, "a"), R"({"a":1})");
  const auto b = db.insert_map(test::small_map(5, "b"), R"({"b":2})");
  const auto maps = db.list_maps();
  REQUIRE(maps.size() == 2);
  CHECK(maps[0].id == a);
  CHECK(maps[1].id == b);
  CHECK(maps[1].name == "b");
  CHECK(maps[1].time_zone == "America/Phoenix");
  CHECK(maps[1].places == 5);
  CHECK(maps[1].stores == 1);
  CHECK(maps[1].regions == 1);
  CHECK(maps[1].summary_json == R"({"b":2})");
  CHECK(maps[1].created_utc_s >= before);
  CHECK(maps[1].created_utc_s <= before + 60);
  const auto info = db.map_info(a);
  REQUIRE(info);
  CHECK(info->name == "a");
  CHECK(info->places == 3);
  CHECK_FALSE(db.map_info(b + 100));
}

TEST_CASE("update_place patches rho, capacity and closures, and bumps the map's version") {
  test::TempDir dir;
  Database db(dir.path("store.db"));
  const geo::GeoMap original = test::tricky_map();
  const auto id = db.insert_map(original, "{}");
  const auto other = db.insert_map(test::small_map(), "{}");
  CHECK(db.map_version(id) == 1);

  db::PlacePatch rho;
  rho.rho = 0.25;
  REQUIRE(db.update_place(id, "P1", rho));
  CHECK(db.map_version(id) == 2);
  auto stored = db.load_map(id);
  REQUIRE(stored);
  CHECK(stored->info.version == 2);
  CHECK(stored->map.places[0].rho == 0.25);
  CHECK(stored->map.places[0].capacity == 2);                  // unchanged
  CHECK(stored->map.places[0].closed.size() == 2);             // unchanged
  CHECK(stored->map.places[1].rho == original.places[1].rho);  // other places unchanged

  db::PlacePatch both;
  both.capacity = 7;
  both.closed = std::vector<geo::ClosedInterval>{{100.5, 200.25}};
  REQUIRE(db.update_place(id, "ü-P3", both));
  CHECK(db.map_version(id) == 3);
  stored = db.load_map(id);
  REQUIRE(stored);
  CHECK(stored->map.places[2].capacity == 7);
  CHECK(stored->map.places[2].rho == 1.0);
  REQUIRE(stored->map.places[2].closed.size() == 1);
  CHECK(stored->map.places[2].closed[0].from_utc_s == 100.5);
  CHECK(stored->map.places[2].closed[0].to_utc_s == 200.25);
  CHECK(stored->map.places[0].closed.size() == 2);  // another place's closures stay

  db::PlacePatch reopen;
  reopen.closed = std::vector<geo::ClosedInterval>{};  // an empty list: open all the time
  REQUIRE(db.update_place(id, "P1", reopen));
  stored = db.load_map(id);
  REQUIRE(stored);
  CHECK(stored->map.places[0].closed.empty());
  CHECK(stored->map.places[0].rho == 0.25);

  db::PlacePatch nothing;  // an empty patch still counts as an update
  REQUIRE(db.update_place(id, "P2", nothing));
  CHECK(db.map_version(id) == 5);

  SECTION("an unknown map or place changes nothing and answers false") {
    CHECK_FALSE(db.update_place(id, "nope", both));
    CHECK_FALSE(db.update_place(id + other + 1, "P1", both));
    CHECK_FALSE(db.update_place(other, "ü-P3", both));  // a place of another map
    CHECK(db.map_version(id) == 5);
    CHECK(db.map_version(other) == 1);
    CHECK_FALSE(db.map_version(id + other + 1));
  }

  SECTION("invalid values throw DbError(invalid) and change nothing") {
    const auto before = db.load_map(id);
    REQUIRE(before);
    db::PlacePatch bad;
    for (int which = 0; which < 6; ++which) {
      bad = {};
      if (which == 0) bad.rho = 0.0;
      if (which == 1) bad.rho = 1.5;
      if (which == 2) bad.rho = std::numeric_limits<double>::quiet_NaN();
      if (which == 3) bad.capacity = 0;
      if (which == 4) bad.capacity = 1001;
      if (which == 5) {  // a valid rho with a closure that ends as it starts: all or nothing
        bad.rho = 0.5;
        bad.closed = std::vector<geo::ClosedInterval>{{10, 20}, {30, 30}};
      }
      INFO("case " << which);
      try {
        db.update_place(id, "P1", bad);
        FAIL("no DbError");
      } catch (const DbError& error) {
        CHECK(error.code() == ErrorCode::invalid_value);
      }
    }
    const auto after = db.load_map(id);
    REQUIRE(after);
    CHECK(test::first_difference(after->map, before->map) == "");
    CHECK(after->info.version == before->info.version);
  }
}

TEST_CASE("routes round-trip with their map and map version, and list_routes leaves out GeoJSON") {
  test::TempDir dir;
  Database db(dir.path("store.db"));
  const auto map = db.insert_map(test::small_map(), "{}");
  const auto other = db.insert_map(test::small_map(), "{}");
  const std::string big(3 << 20, 'x');  // 3 MiB: larger than SQLite's pages by far
  const auto r1 = db.insert_route(map, R"({"from":"S1","to":"P2"})", big, R"({"arrival":1})");
  db::PlacePatch patch;
  patch.capacity = 3;
  REQUIRE(db.update_place(map, "P1", patch));
  const auto r2 = db.insert_route(map, "{}", "{\"type\":\"FeatureCollection\"}", "{}");
  const auto r3 = db.insert_route(other, "{}", "{}", "{}");
  CHECK(r2 > r1);

  const auto route = db.load_route(r1);
  REQUIRE(route);
  CHECK(route->info.id == r1);
  CHECK(route->info.map_id == map);
  CHECK(route->info.map_version == 1);
  CHECK(route->info.request_json == R"({"from":"S1","to":"P2"})");
  CHECK(route->info.totals_json == R"({"arrival":1})");
  CHECK(route->geojson == big);
  CHECK(route->info.created_utc_s > 1'600'000'000);
  CHECK(db.load_route(r2)->info.map_version == 2);  // planned after the update

  const auto routes = db.list_routes(map);
  REQUIRE(routes.size() == 2);
  CHECK(routes[0].id == r1);
  CHECK(routes[1].id == r2);
  CHECK(routes[0].request_json == R"({"from":"S1","to":"P2"})");
  CHECK(db.list_routes(other).size() == 1);
  CHECK(db.list_routes(other)[0].id == r3);
  CHECK(db.list_routes(other + 1).empty());
  CHECK_FALSE(db.load_route(r3 + 1));

  try {
    db.insert_route(other + 1, "{}", "{}", "{}");
    FAIL("no DbError");
  } catch (const DbError& error) {
    CHECK(error.code() == ErrorCode::not_found);
  }
}

TEST_CASE("a route's index rows are stored as given, and reads add the ids") {
  test::TempDir dir;
  const std::string file = dir.path("store.db");
  Database db(file);
  const auto map = db.insert_map(test::small_map(), "{}");
  std::vector<geo::IndexedFeature> features(3);
  features[0] = {0,
                 "leg",
                 1,
                 std::array<double, 4>{-112.09, 33.44, -112.05, 33.47},
                 std::pair{1782054000.0, 1782054750.0},
                 R"({"type":"Feature","properties":{"kind":"leg","seq":1},"geometry":null})"};
  features[1] = {1,
                 "stop",
                 2,
                 std::array<double, 4>{-112.05, 33.47, -112.05, 33.47},
                 std::nullopt,
                 R"({"type":"Feature","properties":{"kind":"stop","seq":2}})"};
  features[2] = {2,
                 "stop",
                 3,
                 std::nullopt,
                 std::nullopt,
                 R"({"type":"Feature","properties":{"kind":"stop","seq":3}})"};
  const auto id = db.insert_route(map, "{}", "{}", "{}", features);

  test::RawDb raw(file);
  const std::string where = " FROM route_features WHERE route_id = " + std::to_string(id);
  CHECK(raw.scalar("SELECT count(*)" + where) == 3);
  CHECK(raw.scalar("SELECT west = -112.09 AND south = 33.44 AND east = -112.05 AND north = 33.47"
                   " AND start_utc_s = 1782054000 AND end_utc_s = 1782054750 AND kind = 'leg'"
                   " AND seq = 1 AND map_id = " +
                   std::to_string(map) + where + " AND position = 0") == 1);
  CHECK(raw.scalar("SELECT start_utc_s IS NULL AND west = -112.05" + where + " AND position = 1") ==
        1);
  CHECK(raw.scalar("SELECT west IS NULL AND north IS NULL" + where + " AND position = 2") == 1);

  db::RouteFeatureFilter filter;
  filter.map_id = map;
  filter.kind = "stop";
  const auto page = db.route_features(filter, 10, 0);
  CHECK(page.matched == 2);
  REQUIRE(page.features.size() == 2);
  CHECK(page.features[0] == R"({"type":"Feature","properties":{"kind":"stop","seq":2,"route_id":)" +
                                std::to_string(id) + R"(},"id":")" + std::to_string(id) + "-2\"}");
  const auto one = db.route_feature(map, "stop", id, 3);
  REQUIRE(one);
  CHECK(*one == page.features[1]);
  // The box filter uses the stored boxes: only the stop at (-112.05, 33.47) is in this one.
  filter.bbox = std::array<double, 4>{-112.06, 33.46, -112.04, 33.48};
  CHECK(db.route_features(filter, 10, 0).matched == 1);
}

TEST_CASE("delete_map removes the map and every row that belongs to it, and nothing else") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  Database db(path);
  const auto doomed = db.insert_map(test::tricky_map(), "{}");
  const auto kept = db.insert_map(test::tricky_map(), "{}");
  db.insert_route(doomed, "{}", "{}", "{}");
  db.insert_route(kept, "{}", "{}", "{}");
  // Fleet rows: a fleet with its log, a UAV, a mission with its history and a reservation, a
  // report, and a simulation.
  test::RawDb raw(path);
  for (const auto map : {doomed, kept}) {
    FleetWrite write;
    write.map_id = map;
    write.create_from_version = 1;
    write.uavs = {{0, 0, "S1", "S1-1"}};
    write.snapshot_json = "{}";
    write.input = {0, "missions", 0.0, "{}"};
    MissionRecord mission;
    mission.client_ref = "M1";
    mission.dest_place_id = "P1";
    mission.status = "planned";
    mission.store_id = "S1";
    mission.uav_index = 0;
    mission.plan_json = "{}";
    write.missions = {mission};
    write.events = {{0, 0, 0.0, "planned", "", "", ""}};
    write.reservations = {{"P1", 0, 0, 10.0, 20.0, 0, "", ""}};
    WeatherRecord report;
    report.client_ref = "W1";
    report.kind = "rain";
    report.from_utc_s = 0;
    report.to_utc_s = 3600;
    report.area = {geo::Polygon{{{{0, 0}, {1, 0}, {1, 1}, {0, 0}}}}};
    write.weather = {report};
    db.write_fleet(write);
    db.insert_simulation(map, "{}");
  }
  const char* tables[] = {"landing_places", "stores",   "regions",      "map_warnings",
                          "place_closures", "routes",   "fleets",       "fleet_inputs",
                          "uavs",           "missions", "reservations", "weather_reports",
                          "simulations"};
  auto rows = [&](const std::string& table, std::int64_t map) {
    return raw.scalar("SELECT count(*) FROM " + table + " WHERE map_id = " + std::to_string(map));
  };
  for (const std::string table : tables)
    REQUIRE(rows(table, doomed) > 0);

  REQUIRE(db.delete_map(doomed));
  CHECK_FALSE(db.load_map(doomed));
  CHECK_FALSE(db.map_version(doomed));
  CHECK(db.list_routes(doomed).empty());
  for (const std::string table : tables) {
    INFO(table);
    CHECK(rows(table, doomed) == 0);
    CHECK(rows(table, kept) > 0);
  }
  CHECK(raw.scalar("SELECT count(*) FROM mission_events") == 1);
  CHECK(raw.text("PRAGMA foreign_key_check") == "");
  const auto survivor = db.load_map(kept);
  REQUIRE(survivor);
  CHECK(test::first_difference(survivor->map, test::tricky_map()) == "");
  CHECK_FALSE(db.delete_map(doomed));  // already gone
}

TEST_CASE("reopening keeps every map, route and version, and ids are never given out twice") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  std::int64_t a = 0, b = 0, route = 0;
  {
    Database db(path);
    a = db.insert_map(test::tricky_map(), R"({"x":1})");
    b = db.insert_map(test::small_map(), "{}");
    db::PlacePatch patch;
    patch.rho = 0.125;
    REQUIRE(db.update_place(a, "P2", patch));
    route = db.insert_route(a, "{\"r\":1}", "{\"g\":1}", "{\"t\":1}");
    REQUIRE(db.delete_map(b));  // the latest id, so a plain rowid would hand it out again
  }
  {
    Database db(path);
    const auto maps = db.list_maps();
    REQUIRE(maps.size() == 1);
    CHECK(maps[0].id == a);
    CHECK(maps[0].version == 2);
    CHECK(maps[0].summary_json == R"({"x":1})");
    geo::GeoMap expected = test::tricky_map();
    expected.places[1].rho = 0.125;
    const auto stored = db.load_map(a);
    REQUIRE(stored);
    CHECK(test::first_difference(stored->map, expected) == "");
    const auto loaded = db.load_route(route);
    REQUIRE(loaded);
    CHECK(loaded->geojson == "{\"g\":1}");
    CHECK(loaded->info.totals_json == "{\"t\":1}");
    CHECK(db.insert_map(test::small_map(), "{}") > b);
    CHECK(db.insert_route(a, "{}", "{}", "{}") > route);
  }
}

TEST_CASE("every connection uses WAL, synchronous FULL, foreign keys and the busy timeout") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  db::DatabaseOptions options;
  options.busy_timeout_ms = 1234;
  Database db(path, options);
  for (const auto& settings : {db.writer_settings(), db.reader_settings()}) {
    CHECK(settings.journal_mode == "wal");
    CHECK(settings.synchronous == 2);  // FULL
    CHECK(settings.foreign_keys);
    CHECK(settings.busy_timeout_ms == 1234);
  }
  CHECK_FALSE(db.writer_settings().query_only);
  CHECK(db.reader_settings().query_only);
  CHECK(db.healthy());
  // WAL is a property of the file: another connection sees it too.
  test::RawDb raw(path);
  CHECK(raw.text("PRAGMA journal_mode") == "wal");
  CHECK(raw.scalar("PRAGMA application_id") == db::kApplicationId);
}

TEST_CASE("paths that would give each connection a database of its own are refused") {
  for (const std::string path : {"", ":memory:", "file:x.db?mode=memory"}) {
    INFO(path);
    try {
      Database db(path);
      FAIL("no DbError");
    } catch (const DbError& error) {
      CHECK(error.code() == ErrorCode::invalid_value);
    }
  }
}

TEST_CASE("a Database can be moved, and a missing directory is unavailable") {
  test::TempDir dir;
  Database first(dir.path("store.db"));
  const auto id = first.insert_map(test::small_map(), "{}");
  Database second = std::move(first);
  CHECK(second.load_map(id));
  CHECK(second.path() == dir.path("store.db"));
  try {
    Database db(dir.path("no/such/dir/store.db"));
    FAIL("no DbError");
  } catch (const DbError& error) {
    CHECK(error.code() == ErrorCode::unavailable);
    CHECK(std::string(error.what()).find("no/such/dir") != std::string::npos);
  }
}

namespace {

// A fleet's first write: one UAV, one mission planned with it, one reservation.
FleetWrite first_fleet_write(std::int64_t map) {
  FleetWrite write;
  write.map_id = map;
  write.create_from_version = 1;
  write.uavs = {{0, 0, "S1", "S1-1"}, {0, 1, "S1", "S1-2"}};
  write.snapshot_json = R"({"snapshot":1})";
  write.clock_utc_s = 100;
  write.input = {0, "missions", 0.0, R"({"missions":[]})"};
  MissionRecord mission;
  mission.client_ref = "M1";
  mission.dest_place_id = "P1";
  mission.release_utc_s = 100;
  mission.status = "planned";
  mission.store_id = "S1";
  mission.uav_index = 1;
  mission.departure_utc_s = 100;
  mission.delivery_utc_s = 200;
  mission.return_utc_s = 300;
  mission.plan_json = R"({"id":"M1"})";
  write.missions = {mission};
  write.events = {{0, 0, 100.0, "planned", "", "from S1", R"({"id":"M1"})"}};
  write.reservations = {{"P1", 0, 1, 200.0, 250.0, 0, "", ""}};
  return write;
}

}  // namespace

TEST_CASE("write_fleet commits a dispatcher call whole: log, missions, history, reservations") {
  test::TempDir dir;
  Database db(dir.path("fleet.db"));
  const auto map = db.insert_map(test::tricky_map(), "{}");
  CHECK_FALSE(db.fleet(map));
  const auto written = db.write_fleet(first_fleet_write(map));
  REQUIRE(written.mission_ids.size() == 1);
  const auto fleet = db.fleet(map);
  REQUIRE(fleet);
  CHECK(fleet->snapshot_json == R"({"snapshot":1})");
  CHECK(fleet->inputs == 1);
  CHECK(db.fleet_uavs(map).size() == 2);
  const auto mission = db.load_mission(written.mission_ids[0]);
  REQUIRE(mission);
  CHECK(mission->map_id == map);
  CHECK(mission->mission.uav_name == "S1-2");
  CHECK(mission->history.size() == 1);
  const auto reservations = db.reservations(map, 0, 1000);
  REQUIRE(reservations.size() == 1);
  CHECK(reservations[0].uav_name == "S1-2");
  CHECK(reservations[0].mission_id == written.mission_ids[0]);
  CHECK(db.reservations(map, 251, 1000).empty());
  CHECK(db.active_missions(map, 150, 150).size() == 1);
  CHECK(db.active_missions(map, 301, 400).empty());

  SECTION("the next call changes the mission in place and keeps the snapshot") {
    FleetWrite next;
    next.map_id = map;
    next.expected_inputs = 1;
    next.clock_utc_s = 150;
    next.input = {0, "weather", 50.0, R"({"reports":[]})"};
    MissionRecord changed = first_fleet_write(map).missions[0];
    changed.id = written.mission_ids[0];
    changed.delivery_utc_s = 220;
    changed.plan_json = R"({"id":"M1","rerouted":true})";
    next.missions = {changed};
    next.events = {{0, 0, 150.0, "rerouted", "rain", "storm", ""}};
    next.replace_reservations_of = {0};
    next.reservations = {{"P2", 0, 1, 210.0, 215.0, 0, "", ""}};
    CHECK(db.write_fleet(next).mission_ids == written.mission_ids);
    CHECK(db.fleet(map)->snapshot_json == R"({"snapshot":1})");
    CHECK(db.fleet(map)->clock_utc_s == 150);
    CHECK(db.fleet_inputs(map).size() == 2);
    const auto after = db.load_mission(written.mission_ids[0]);
    CHECK(after->history.size() == 2);
    CHECK(after->history[1].reason == "rain");
    CHECK(*after->mission.delivery_utc_s == 220);
    const auto moved = db.reservations(map, 0, 1000);
    REQUIRE(moved.size() == 1);
    CHECK(moved[0].place_id == "P2");
  }
  SECTION("a write that does not follow the log it expects changes nothing") {
    FleetWrite stale = first_fleet_write(map);
    stale.create_from_version.reset();
    stale.expected_inputs = 0;  // the log has one entry already
    stale.missions[0].client_ref = "M2";
    stale.missions[0].mission_index = 1;
    try {
      db.write_fleet(stale);
      FAIL("no DbError");
    } catch (const DbError& error) {
      CHECK(error.code() == ErrorCode::conflict);
    }
    CHECK(db.fleet_inputs(map).size() == 1);
    CHECK(db.count_missions(map) == 1);
  }
  SECTION("a repeated client id is a conflict, and nothing of that write stays") {
    FleetWrite again = first_fleet_write(map);
    again.create_from_version.reset();
    again.expected_inputs = 1;
    again.missions[0].mission_index = 1;
    again.events.clear();
    again.reservations.clear();
    try {
      db.write_fleet(again);
      FAIL("no DbError");
    } catch (const DbError& error) {
      CHECK(error.code() == ErrorCode::conflict);
    }
    CHECK(db.fleet_inputs(map).size() == 1);
  }
}

TEST_CASE("simulations are queued, updated and listed until they finish") {
  test::TempDir dir;
  Database db(dir.path("simulations.db"));
  const auto map = db.insert_map(test::tricky_map(), "{}");
  const auto id = db.insert_simulation(map, R"({"generate":{"count":1}})");
  CHECK(db.unfinished_simulations().size() == 1);
  auto record = db.load_simulation(id);
  REQUIRE(record);
  CHECK(record->state == "queued");
  record->state = "done";
  record->result_json = R"({"totals":{}})";
  record->geojson = "{}";
  record->finished_utc_s = 5;
  db.update_simulation(*record);
  CHECK(db.unfinished_simulations().empty());
  CHECK(db.load_simulation(id)->result_json == R"({"totals":{}})");
  CHECK(db.load_simulation(id, false)->result_json.empty());
}
