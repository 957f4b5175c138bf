// Failures: a write that fails changes nothing (constraints, a full disk, another process's
// lock), damaged files are refused as corrupt, and a write that returned survives SIGKILL.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "server/db/database.hpp"
#include "tests/db/db_support.hpp"

using namespace sunroute;
using db::Database;
using db::DbError;

namespace {

// The number of rows in every table that a map writes to.
std::int64_t all_rows(const std::string& path) {
  test::RawDb raw(path);
  return raw.scalar(
      "SELECT (SELECT count(*) FROM maps) + (SELECT count(*) FROM map_warnings) +"
      " (SELECT count(*) FROM stores) + (SELECT count(*) FROM landing_places) +"
      " (SELECT count(*) FROM place_closures) + (SELECT count(*) FROM regions)");
}

template <class F>
DbError error_of(F&& call) {
  try {
    call();
  } catch (const DbError& error) {
    return error;
  }
  FAIL("no DbError");
  return DbError(ErrorCode::internal, "");
}

}  // namespace

TEST_CASE("a map that breaks a constraint in its second place is not stored at all") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  Database db(path);
  db.insert_map(test::small_map(), "{}");
  const auto rows = all_rows(path);

  struct Case {
    const char* what;
    void (*spoil)(geo::GeoMap&);
    ErrorCode kind;
  };
  const Case cases[] = {
      {"rho above 1", [](geo::GeoMap& m) { m.places[1].rho = 1.5; }, ErrorCode::invalid_value},
      {"NaN longitude",
       [](geo::GeoMap& m) { m.places[1].position.lon = std::numeric_limits<double>::quiet_NaN(); },
       ErrorCode::invalid_value},
      {"latitude beyond the pole", [](geo::GeoMap& m) { m.places[1].position.lat = 90.5; },
       ErrorCode::invalid_value},
      {"capacity 0", [](geo::GeoMap& m) { m.places[1].capacity = 0; }, ErrorCode::invalid_value},
      {"a closure that ends before it starts",
       [](geo::GeoMap& m) {
         m.places[1].closed = {{100, 50}};
       },
       ErrorCode::invalid_value},
      {"a store that does not exist", [](geo::GeoMap& m) { m.places[1].store_id = "S9"; },
       ErrorCode::invalid_value},
      {"a region of a store that does not exist",
       [](geo::GeoMap& m) {
         m.regions.push_back({"S9", {}, false});
       },
       ErrorCode::invalid_value},
      {"a repeated place id", [](geo::GeoMap& m) { m.places[1].id = m.places[0].id; },
       ErrorCode::conflict},
      {"a repeated store id", [](geo::GeoMap& m) { m.stores.push_back(m.stores[0]); },
       ErrorCode::conflict},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    geo::GeoMap map = test::small_map();
    c.spoil(map);
    const DbError error = error_of([&] { db.insert_map(map, "{}"); });
    CHECK(error.code() == c.kind);
    CHECK(db.list_maps().size() == 1);
    CHECK(all_rows(path) == rows);
  }
  // The database is fine afterwards.
  CHECK(db.insert_map(test::small_map(), "{}") > 0);
  CHECK(db.list_maps().size() == 2);
}

TEST_CASE("a full disk fails the write with unavailable (SQLITE_FULL) and changes nothing") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  db::DatabaseOptions options;
  options.max_size_bytes = 512 * 1024;  // the schema takes ~150 KiB
  Database db(path, options);
  const auto small = db.insert_map(test::small_map(), "{}");
  const auto rows = all_rows(path);

  geo::GeoMap huge = test::small_map(4000);
  for (auto& place : huge.places)
    place.name = std::string(200, 'n');  // ~1 MB in all
  const DbError error = error_of([&] { db.insert_map(huge, "{}"); });
  CHECK(error.code() == ErrorCode::unavailable);
  CHECK((error.sqlite_code() & 0xff) == SQLITE_FULL);
  CHECK(db.list_maps().size() == 1);
  CHECK(all_rows(path) == rows);
  // What fits still goes in; reads were never affected.
  CHECK(db.insert_route(small, "{}", "{}", "{}") > 0);
  CHECK(db.load_map(small));
  CHECK(db.healthy());
  test::RawDb raw(path);
  CHECK(raw.text("PRAGMA integrity_check") == "ok");
}

TEST_CASE("a write waits out another process's lock for the busy timeout, then is unavailable") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  db::DatabaseOptions options;
  options.busy_timeout_ms = 300;
  Database db(path, options);
  const auto id = db.insert_map(test::small_map(), "{}");

  test::RawDb other(path);  // another process, as far as SQLite's locks go
  other.exec("BEGIN IMMEDIATE");
  const auto start = std::chrono::steady_clock::now();
  const DbError error = error_of([&] { db.insert_map(test::small_map(), "{}"); });
  const auto waited = std::chrono::steady_clock::now() - start;
  CHECK(error.code() == ErrorCode::unavailable);
  CHECK((error.sqlite_code() & 0xff) == SQLITE_BUSY);
  CHECK(waited >= std::chrono::milliseconds(250));
  // WAL: readers go on while someone holds the write lock.
  CHECK(db.load_map(id));
  CHECK(db.list_maps().size() == 1);
  CHECK(db.healthy());

  other.exec("ROLLBACK");
  CHECK(db.insert_map(test::small_map(), "{}") > id);
}

TEST_CASE("a damaged file is refused as corrupt when it is opened (quick_check)") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  {
    Database db(path);
    for (int i = 0; i < 5; ++i)
      db.insert_map(test::small_map(300), "{}");
  }  // closed: the WAL is checkpointed into the file
  const auto size = std::filesystem::file_size(path);
  REQUIRE(size > 100 * 1024);
  const std::string copy = dir.path("damaged.db");
  std::filesystem::copy_file(path, copy);

  SECTION("garbage over four pages in the middle of the tables") {
    test::scribble(copy, size / 2, 16 * 1024);
    const DbError error = error_of([&] { Database db(copy); });
    CHECK(error.code() == ErrorCode::database_corrupt);
    CHECK(std::string(error.what()).find(copy) != std::string::npos);
  }
  SECTION("the cell pointers of the last page: quick_check reports it") {
    const auto page = static_cast<std::uintmax_t>(test::RawDb(path).scalar("PRAGMA page_size"));
    test::scribble(copy, size - page + 12, 48);  // after the page header's first 12 bytes
    const DbError error = error_of([&] { Database db(copy); });
    CHECK(error.code() == ErrorCode::database_corrupt);
    CHECK(std::string(error.what()).find("quick_check failed") != std::string::npos);
    CHECK(std::string(error.what()).find('\n') == std::string::npos);
  }
  // The original is fine.
  Database db(path);
  CHECK(db.list_maps().size() == 5);
}

TEST_CASE("a file that is not a database is refused as corrupt") {
  test::TempDir dir;
  const std::string path = dir.path("garbage.db");
  { std::ofstream(path, std::ios::binary) << std::string(8192, 'G'); }
  const DbError error = error_of([&] { Database db(path); });
  CHECK(error.code() == ErrorCode::database_corrupt);
  CHECK((error.sqlite_code() & 0xff) == SQLITE_NOTADB);
}

TEST_CASE("a region whose stored geometry is damaged reads as corrupt, and other maps still load") {
  test::TempDir dir;
  const std::string path = dir.path("store.db");
  Database db(path);
  const auto bad = db.insert_map(test::small_map(), "{}");
  const auto good = db.insert_map(test::small_map(), "{}");
  {
    test::RawDb raw(path);
    raw.exec("UPDATE regions SET polygons_wkb = x'0106000000ffffff7f' WHERE map_id = " +
             std::to_string(bad));
  }
  CHECK(error_of([&] { db.load_map(bad); }).code() == ErrorCode::database_corrupt);
  CHECK(db.load_map(good));
  CHECK(db.list_maps().size() == 2);
}

TEST_CASE("a write that returned survives SIGKILL of the process at any moment") {
  // A child process writes maps and reports each id once insert_map has returned; the parent
  // kills it in the middle of its writes. Every reported map must be there, whole.
  test::TempDir dir;
  for (int round = 0; round < 5; ++round) {
    INFO("round " << round);
    const std::string path = dir.path("killed" + std::to_string(round) + ".db");
    int pipe_fds[2];
    REQUIRE(pipe(pipe_fds) == 0);
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      close(pipe_fds[0]);
      try {
        Database db(path);
        for (int i = 0;; ++i) {
          const std::int64_t id = db.insert_map(test::small_map(40, std::to_string(i)), "{}");
          if (write(pipe_fds[1], &id, sizeof id) != sizeof id) break;
        }
      } catch (...) {
      }
      _exit(1);
    }
    close(pipe_fds[1]);
    std::set<std::int64_t> acknowledged;
    std::int64_t id = 0;
    const std::size_t kill_after = 10 + 7 * static_cast<std::size_t>(round);
    while (read(pipe_fds[0], &id, sizeof id) == sizeof id) {
      acknowledged.insert(id);
      if (acknowledged.size() == kill_after) kill(child, SIGKILL);
    }
    close(pipe_fds[0]);
    int status = 0;
    waitpid(child, &status, 0);
    REQUIRE(WIFSIGNALED(status));
    REQUIRE(acknowledged.size() >= kill_after);

    Database db(path);
    const auto maps = db.list_maps();
    std::set<std::int64_t> present;
    for (const auto& map : maps) {
      present.insert(map.id);
      CHECK(map.places == 40);  // no half-written map
    }
    for (const auto acked : acknowledged)
      CHECK(present.count(acked) == 1);
    CHECK(present.size() <= acknowledged.size() + 1);  // at most the one in flight, committed
    test::RawDb raw(path);
    CHECK(raw.text("PRAGMA integrity_check") == "ok");
  }
}
