// Every import has a deadline and an interrupt (geo/import_watchdog.hpp): a GeoPackage whose
// layer is a view that never ends, which GDAL would read for ever in a single call, is stopped
// and refused naming the file and layer.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "geo/geo_error.hpp"
#include "geo/import.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

using Clock = std::chrono::steady_clock;

void exec(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  INFO(sql << ": " << (message ? message : ""));
  sqlite3_free(message);
  REQUIRE(rc == SQLITE_OK);
}

// The sample city's GeoPackage with `sql` run on it (a copy in `dir`).
std::string city_with(const TempDir& dir, const std::string& sql) {
  const std::string path = dir.path("endless.gpkg");
  std::filesystem::copy_file(sample_city("phoenix.gpkg"), path,
                             std::filesystem::copy_options::overwrite_existing);
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  exec(db, sql);
  sqlite3_close(db);
  return path;
}

// A features layer `endless_places` (a landing places layer by its name) that is a view over an
// endless recursive CTE, registered in gpkg_contents and gpkg_geometry_columns. `select` is what
// it makes of the counter n (each row a point at the first landing place).
std::string endless_view(const TempDir& dir, const std::string& select) {
  return city_with(
      dir,
      "CREATE VIEW endless_places AS WITH RECURSIVE c(n) AS (SELECT 1 UNION ALL SELECT n + 1 FROM "
      "c) " +
          select +
          ";"
          "INSERT INTO gpkg_contents (table_name, data_type, identifier, srs_id) "
          "VALUES ('endless_places', 'features', 'endless_places', 4326);"
          "INSERT INTO gpkg_geometry_columns VALUES ('endless_places', 'geom', 'POINT', 4326, 0, "
          "0);");
}

// Runs the import on a thread of its own and gives up waiting after `patience`: an import that
// never returns fails the test (its thread is left behind) instead of hanging it.
struct Outcome {
  bool returned = false;
  std::optional<geo::GeoError> error;
  double seconds = 0;
};
Outcome import_within(const std::string& path, const geo::ImportOptions& options,
                      std::chrono::seconds patience = std::chrono::seconds(30)) {
  struct Shared {
    std::mutex mutex;
    std::condition_variable done;
    Outcome outcome;
  };
  auto shared = std::make_shared<Shared>();
  const auto started = Clock::now();
  std::thread([shared, path, options, started] {
    std::optional<geo::GeoError> error;
    try {
      geo::import_map({path}, options, {"endless.gpkg"});
    } catch (const geo::GeoError& e) {
      error = e;
    }
    std::lock_guard lock(shared->mutex);
    shared->outcome.returned = true;
    shared->outcome.error = error;
    shared->outcome.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    shared->done.notify_all();
  }).detach();
  std::unique_lock lock(shared->mutex);
  shared->done.wait_for(lock, patience, [&] { return shared->outcome.returned; });
  return shared->outcome;
}

}  // namespace

TEST_CASE("an endless GeoPackage view is interrupted at the import's deadline") {
  const TempDir dir;
  geo::ImportOptions options;
  options.timeout = std::chrono::milliseconds(1500);
  // GDAL reads each of these in one call that never returns: the first feature of a view that
  // filters every row out, of one that aggregates them, and the feature count.
  for (const std::string select :
       {"SELECT n AS fid, p.geom AS geom, 'X' || n AS id, 0.5 AS rho FROM c, (SELECT geom FROM "
        "landing_places LIMIT 1) AS p WHERE n < 0",
        "SELECT max(n) AS fid, (SELECT geom FROM landing_places LIMIT 1) AS geom, 'X' AS id, 0.5 "
        "AS rho FROM c"}) {
    INFO(select);
    const Outcome outcome = import_within(endless_view(dir, select), options);
    REQUIRE(outcome.returned);
    REQUIRE(outcome.error);
    CHECK(outcome.error->code() == ErrorCode::too_big);
    CHECK(outcome.error->where().file == "endless.gpkg");
    CHECK(outcome.error->where().layer == "endless_places");
    CHECK_THAT(outcome.error->what(),
               Catch::Contains("endless.gpkg, layer endless_places") &&
                   Catch::Contains("longer than the import's limit of 1.5 s"));
    CHECK(outcome.seconds < 1.5 + 5);  // the deadline, and the interrupt's repeat
  }
  // The issue's own view streams rows for ever: the bound on features or the deadline ends it.
  const Outcome streaming = import_within(
      endless_view(dir,
                   "SELECT n AS fid, (SELECT geom FROM landing_places LIMIT 1) AS geom, 'X' || n "
                   "AS id, 0.5 AS rho FROM c"),
      options);
  REQUIRE(streaming.returned);
  REQUIRE(streaming.error);
  CHECK(streaming.error->code() == ErrorCode::too_big);
  CHECK(streaming.error->where().layer == "endless_places");
}

TEST_CASE("an import in flight is cancelled from another thread") {
  const TempDir dir;
  geo::ImportOptions options;
  options.timeout = std::chrono::minutes(10);
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  options.cancel = cancel;
  std::thread canceller([cancel] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    cancel->store(true);
  });
  const Outcome outcome = import_within(
      endless_view(dir,
                   "SELECT max(n) AS fid, (SELECT geom FROM landing_places LIMIT 1) AS geom, 'X' "
                   "AS id, 0.5 AS rho FROM c"),
      options);
  canceller.join();
  REQUIRE(outcome.returned);
  REQUIRE(outcome.error);
  CHECK(outcome.error->code() == ErrorCode::unavailable);
  CHECK_THAT(outcome.error->what(), Catch::Contains("cancelled"));
  CHECK(outcome.seconds < 10);

  // Cancelled before it starts: it does not start.
  const Outcome again = import_within(sample_city("phoenix.gpkg"), options);
  REQUIRE(again.error);
  CHECK(again.error->code() == ErrorCode::unavailable);
}

TEST_CASE("a GeoPackage whose metadata are views is refused before GDAL opens it") {
  // GDAL's open reads gpkg_contents, and an open cannot be interrupted (there is no dataset to
  // abort yet): a view there is refused first.
  const TempDir dir;
  const std::string path = city_with(
      dir,
      "ALTER TABLE gpkg_contents RENAME TO contents_table;"
      "CREATE VIEW gpkg_contents AS WITH RECURSIVE c(n) AS (SELECT 1 UNION ALL SELECT n + 1 FROM "
      "c) SELECT t.* FROM contents_table AS t, c WHERE n < 0;");
  geo::ImportOptions options;
  options.timeout = std::chrono::milliseconds(1500);
  const Outcome outcome = import_within(path, options);
  REQUIRE(outcome.returned);
  REQUIRE(outcome.error);
  CHECK(outcome.error->code() == ErrorCode::invalid_data);
  CHECK_THAT(outcome.error->what(), Catch::Contains("gpkg_contents is a view"));
  CHECK(outcome.seconds < 1.5);
}

TEST_CASE("an ordinary import is not held up by its deadline") {
  geo::ImportOptions options;
  options.timeout = std::chrono::seconds(30);
  const auto started = Clock::now();
  const auto imported = geo::import_map({sample_city("phoenix.gpkg")}, options);
  CHECK(imported.map.places.size() == 465);
  CHECK(std::chrono::duration<double>(Clock::now() - started).count() < 10);
  options.timeout = std::chrono::milliseconds(0);
  CHECK_THROWS_AS(geo::import_map({sample_city("phoenix.gpkg")}, options), geo::GeoError);
}

}  // namespace sunroute::test
