// Several threads at once, as the server's thread pool calls the store: readers on their own
// connections, writers one at a time, every read one consistent snapshot.
#include <catch2/catch.hpp>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

#include "server/db/database.hpp"
#include "tests/db/db_support.hpp"

using namespace sunroute;
using db::Database;
using db::DbError;

TEST_CASE("readers and writers on several threads: no errors, and every read is a snapshot") {
  test::TempDir dir;
  db::DatabaseOptions options;
  options.max_idle_readers = 2;  // fewer than the readers: connections are opened and closed too
  Database db(dir.path("store.db"), options);
  const auto main_map = db.insert_map(test::small_map(50, "main"), "{}");

  std::mutex errors_mutex;
  std::vector<std::string> errors;  // Catch's assertions are not thread-safe: collect, then check
  auto record = [&](const std::string& what) {
    std::lock_guard lock(errors_mutex);
    errors.push_back(what);
  };
  std::atomic<bool> writing{true};
  std::atomic<int> updates{0}, routes{0}, reads{0};

  // Writer 1: place P7 always has as many closures as its capacity, in one transaction.
  std::thread updater([&] {
    try {
      for (int k = 1; k <= 120; ++k) {
        db::PlacePatch patch;
        patch.capacity = k;
        patch.closed = std::vector<geo::ClosedInterval>();
        for (int i = 0; i < k; ++i)
          patch.closed->push_back({1000.0 * i, 1000.0 * i + 500});
        if (!db.update_place(main_map, "P7", patch)) record("update_place returned false");
        ++updates;
      }
    } catch (const std::exception& error) {
      record(std::string("updater: ") + error.what());
    }
  });
  // Writer 2: routes on the main map, and maps that come and go.
  std::thread churner([&] {
    try {
      for (int k = 0; k < 60; ++k) {
        db.insert_route(main_map, "{}", std::string(10000, 'g'), "{}");
        ++routes;
        const auto temporary = db.insert_map(test::small_map(30, "temp"), "{}");
        if (!db.delete_map(temporary)) record("delete_map returned false");
      }
    } catch (const std::exception& error) {
      record(std::string("churner: ") + error.what());
    }
  });
  std::vector<std::thread> readers;
  for (int r = 0; r < 4; ++r)
    readers.emplace_back([&] {
      try {
        std::int64_t last_version = 0;
        while (writing) {
          const auto stored = db.load_map(main_map);
          if (!stored) {
            record("main map missing");
            continue;
          }
          const auto& p7 = stored->map.places[6];
          if (p7.id != "P7") record("places out of order");
          // Capacity, closures and version change together: after k updates, capacity k, k
          // closures and version 1 + k; before the first, capacity 1, none, version 1.
          const auto version = stored->info.version;
          const bool consistent = version == 1
                                      ? p7.capacity == 1 && p7.closed.empty()
                                      : p7.closed.size() == static_cast<std::size_t>(p7.capacity) &&
                                            version == p7.capacity + 1;
          if (!consistent)
            record("torn read: version " + std::to_string(version) + ", capacity " +
                   std::to_string(p7.capacity) + ", closures " + std::to_string(p7.closed.size()));
          if (stored->info.version < last_version) record("version went back");
          last_version = stored->info.version;
          for (const auto& info : db.list_maps())
            if (info.places != 50 && info.places != 30) record("a map half there");
          const auto listed = db.list_routes(main_map);
          if (!listed.empty() && !db.load_route(listed.back().id)) record("listed route missing");
          if (!db.healthy()) record("not healthy");
          ++reads;
        }
      } catch (const std::exception& error) {
        record(std::string("reader: ") + error.what());
      }
    });
  updater.join();
  churner.join();
  writing = false;
  for (auto& reader : readers)
    reader.join();

  for (const auto& error : errors)
    UNSCOPED_INFO(error);
  CHECK(errors.empty());
  CHECK(reads > 0);
  CHECK(db.map_version(main_map) == 1 + updates);
  CHECK(db.list_routes(main_map).size() == static_cast<std::size_t>(routes));
  CHECK(db.list_maps().size() == 1);
  const auto stored = db.load_map(main_map);
  REQUIRE(stored);
  CHECK(stored->map.places[6].capacity == 120);
  CHECK(stored->map.places[6].closed.size() == 120);
}

TEST_CASE("concurrent writes share commits, and a failing one undoes only itself") {
  test::TempDir dir;
  Database db(dir.path("store.db"));
  const auto map_id = db.insert_map(test::small_map(5, "main"), "{}");
  const auto commits_before = db.commits();
  // A large map keeps the writer busy while the route writers queue up behind it.
  std::thread slow([&] { db.insert_map(test::small_map(20000, "slow"), "{}"); });
  constexpr int kWriters = 16;
  std::vector<std::int64_t> ids(kWriters, 0);
  std::vector<std::string> failures(kWriters);
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w)
    writers.emplace_back([&, w] {
      // Every third writer names a map that does not exist: it must fail alone.
      const std::int64_t target = w % 3 == 0 ? map_id + 1000 : map_id;
      try {
        ids[w] = db.insert_route(target, "{\"w\":" + std::to_string(w) + "}", "{}", "{}");
      } catch (const DbError& error) {
        failures[w] = error.what();
      }
    });
  slow.join();
  for (auto& writer : writers)
    writer.join();

  std::set<std::int64_t> distinct;
  for (int w = 0; w < kWriters; ++w) {
    INFO("writer " << w);
    if (w % 3 == 0) {
      CHECK(ids[w] == 0);
      CHECK(failures[w].find("no map") != std::string::npos);
    } else {
      REQUIRE(failures[w].empty());
      const auto route = db.load_route(ids[w]);
      REQUIRE(route);
      CHECK(route->info.request_json == "{\"w\":" + std::to_string(w) + "}");
      distinct.insert(ids[w]);
    }
  }
  CHECK(distinct.size() == 10);  // 16 writers, 6 of them failing
  CHECK(db.list_routes(map_id).size() == 10);
  CHECK(db.list_maps().size() == 2);
  // 17 writes; with 16 of them queued behind the slow one, far fewer commits.
  const auto commits = db.commits() - commits_before;
  CHECK(commits >= 2);
  CHECK(commits < 17);
}
