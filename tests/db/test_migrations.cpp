// Schema migrations: PRAGMA user_version, one transaction per step, upgrades of older files,
// refusal of newer ones and of other programs' databases.
#include <catch2/catch.hpp>

#include <fstream>

#include "server/db/database.hpp"
#include "server/db/schema.hpp"
#include "tests/db/db_support.hpp"

using namespace sunroute;
using db::Database;
using db::DbError;

namespace {

std::int64_t tables(test::RawDb& raw, const std::string& name) {
  return raw.scalar("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = '" + name +
                    "'");
}

ErrorCode open_error(const std::string& path, std::string* message = nullptr) {
  try {
    Database db(path);
  } catch (const DbError& error) {
    if (message) *message = error.what();
    return error.code();
  }
  FAIL("the database opened");
  return ErrorCode::internal;
}

}  // namespace

TEST_CASE("the migration steps are numbered 1, 2, ... and the latest is the schema version") {
  const auto steps = db::migrations();
  REQUIRE(steps.size() >= 2);
  for (std::size_t i = 0; i < steps.size(); ++i)
    CHECK(steps[i].version == static_cast<int>(i) + 1);
  CHECK(db::schema_version() == steps.back().version);
}

TEST_CASE("a new file gets every step: user_version, application_id and every table") {
  test::TempDir dir;
  const std::string path = dir.path("new.db");
  { Database db(path); }
  test::RawDb raw(path);
  CHECK(raw.scalar("PRAGMA user_version") == db::schema_version());
  CHECK(raw.scalar("PRAGMA application_id") == db::kApplicationId);
  for (const char* table :
       {"maps", "map_warnings", "stores", "landing_places", "place_closures", "regions", "routes",
        "fleets", "fleet_inputs", "uavs", "missions", "mission_events", "reservations",
        "weather_reports", "simulations", "route_features", "fleet_checkpoints"}) {
    INFO(table);
    CHECK(tables(raw, table) == 1);
  }
  CHECK(raw.text("PRAGMA integrity_check") == "ok");
}

TEST_CASE("an empty file (zero bytes) is a new database") {
  test::TempDir dir;
  const std::string path = dir.path("empty.db");
  { std::ofstream touch(path); }
  Database db(path);
  CHECK(db.list_maps().empty());
}

TEST_CASE("a database at version 1 is upgraded to the latest and keeps its data") {
  test::TempDir dir;
  const std::string path = dir.path("v1.db");
  {
    db::Connection c(path, db::Connection::Role::writer, 1000);
    db::migrate(c, db::migrations().first(1));
    CHECK(c.query_int("PRAGMA user_version") == 1);
    CHECK(c.query_int("SELECT count(*) FROM sqlite_schema WHERE name = 'missions'") == 0);
    c.exec(
        "INSERT INTO maps (name, time_zone, created_utc_s, summary_json)"
        " VALUES ('old', 'UTC', 1700000000, '{}');"
        "INSERT INTO stores (map_id, id, seq, name, lon, lat, fleet_size, rho)"
        " VALUES (1, 'S1', 0, 'store', -112.07, 33.45, 2, 1.0);"
        "INSERT INTO routes (map_id, map_version, created_utc_s, request_json, geojson, "
        "totals_json) VALUES (1, 1, 1700000001, '{}', '{\"old\":true}', '{}');");
  }
  Database db(path);
  const auto maps = db.list_maps();
  REQUIRE(maps.size() == 1);
  CHECK(maps[0].name == "old");
  CHECK(maps[0].stores == 1);
  CHECK(maps[0].created_utc_s == 1700000000);
  const auto route = db.load_route(1);
  REQUIRE(route);
  CHECK(route->geojson == "{\"old\":true}");
  test::RawDb raw(path);
  CHECK(raw.scalar("PRAGMA user_version") == db::schema_version());
  CHECK(tables(raw, "missions") == 1);
  CHECK(tables(raw, "weather_reports") == 1);
}

TEST_CASE(
    "a database at version 2 gets the dispatch tables of version 3 and the rest, and keeps its "
    "maps") {
  test::TempDir dir;
  const std::string path = dir.path("v2.db");
  {
    db::Connection c(path, db::Connection::Role::writer, 1000);
    db::migrate(c, db::migrations().first(2));
    c.exec(
        "INSERT INTO maps (name, time_zone, created_utc_s, summary_json)"
        " VALUES ('old', 'UTC', 1700000000, '{}')");
  }
  Database db(path);
  CHECK(db.list_maps().size() == 1);
  test::RawDb raw(path);
  CHECK(raw.scalar("PRAGMA user_version") == db::schema_version());
  for (const char* table : {"fleets", "fleet_inputs", "missions", "reservations", "simulations"})
    CHECK(tables(raw, table) == 1);
  CHECK(raw.text("PRAGMA foreign_key_check") == "");
}

TEST_CASE("opening an up-to-date database again changes nothing") {
  test::TempDir dir;
  const std::string path = dir.path("twice.db");
  { Database db(path); }
  std::string schema;
  {
    test::RawDb raw(path);
    schema = raw.text("SELECT group_concat(sql, ';') FROM sqlite_schema");
  }
  { Database db(path); }
  test::RawDb raw(path);
  CHECK(raw.text("SELECT group_concat(sql, ';') FROM sqlite_schema") == schema);
  CHECK(raw.scalar("PRAGMA user_version") == db::schema_version());
}

TEST_CASE("a database newer than this build is refused with a clear error, and left alone") {
  test::TempDir dir;
  const std::string path = dir.path("newer.db");
  { Database db(path); }
  {
    test::RawDb raw(path);
    raw.exec("PRAGMA user_version = 99");
  }
  std::string message;
  CHECK(open_error(path, &message) == ErrorCode::database_incompatible);
  CHECK(message.find("99") != std::string::npos);
  CHECK(message.find("newer") != std::string::npos);
  CHECK(message.find(path) != std::string::npos);
  test::RawDb raw(path);
  CHECK(raw.scalar("PRAGMA user_version") == 99);
}

TEST_CASE("another program's SQLite file is refused, not migrated") {
  test::TempDir dir;
  SECTION("tables but no sunroute schema") {
    const std::string path = dir.path("other.db");
    {
      test::RawDb raw(path);
      raw.exec("CREATE TABLE maps (anything TEXT)");
    }
    std::string message;
    CHECK(open_error(path, &message) == ErrorCode::database_incompatible);
    CHECK(message.find("not a sunroute database") != std::string::npos);
  }
  SECTION("another application_id") {
    const std::string path = dir.path("other.gpkg");
    {
      test::RawDb raw(path);
      raw.exec("PRAGMA application_id = 1196444487");  // GeoPackage's "GPKG"
    }
    CHECK(open_error(path) == ErrorCode::database_incompatible);
  }
}

TEST_CASE("a failing migration step is rolled back whole, and the steps before it stay") {
  test::TempDir dir;
  const std::string path = dir.path("failing.db");
  const db::Migration steps[] = {
      db::migrations()[0],
      {2, "a broken step", "CREATE TABLE half (x INTEGER); INSERT INTO nowhere VALUES (1);"},
  };
  db::Connection c(path, db::Connection::Role::writer, 1000);
  try {
    db::migrate(c, steps);
    FAIL("no DbError");
  } catch (const DbError& error) {
    CHECK(error.code() == ErrorCode::internal);  // "no such table": a bug in the step
    CHECK(std::string(error.what()).find("schema version 2 (a broken step)") != std::string::npos);
  }
  CHECK(c.query_int("PRAGMA user_version") == 1);
  CHECK(c.query_int("SELECT count(*) FROM sqlite_schema WHERE name = 'half'") == 0);
  CHECK(c.query_int("SELECT count(*) FROM sqlite_schema WHERE name = 'maps'") == 1);
  CHECK_FALSE(c.in_transaction());
}
