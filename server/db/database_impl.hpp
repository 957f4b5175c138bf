#pragma once
// Database's implementation (internal to the store): the writer with its group commit, the pool
// of readers, and the helpers the methods share. database.cpp has the map and route methods,
// fleet_tables.cpp the fleet's.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "server/db/database.hpp"
#include "server/db/schema.hpp"
#include "server/db/sqlite.hpp"

namespace sunroute::db {

// "" is SQL NULL: GeoMap's "" (not partitioned) and a mission's "" (no store yet), so that the
// foreign keys to stores apply only to a real store id; also the optional texts (a plan, an error).
inline std::optional<std::string_view> null_if_empty(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return text;
}

inline std::int64_t now_utc_s() {
  using namespace std::chrono;
  return duration_cast<seconds>(system_clock::now().time_since_epoch()).count();
}

inline std::string checked_path(const std::string& path) {
  // Every connection must open the same file: ":memory:" and "" give each connection a private
  // database, and a file: URI can turn off locking or journaling.
  if (path.empty() || path == ":memory:" || path.starts_with("file:"))
    throw DbError(ErrorCode::invalid_value,
                  "database path \"" + path +
                      "\": give a file name (not empty, \":memory:\" or a file: URI)");
  return path;
}

// Runs `open` and puts the file name in front of its DbError's message.
template <class F>
auto naming(const std::string& path, F&& open) {
  try {
    return open();
  } catch (const DbError& error) {
    throw DbError(error.code(), path + ": " + error.what(), error.sqlite_code());
  }
}

struct Database::Impl {
  Impl(const std::string& file, const DatabaseOptions& opts)
      : path(checked_path(file)), options(opts), writer(naming(path, [&] {
          return Connection(path, Connection::Role::writer, options.busy_timeout_ms);
        })) {
    naming(path, [&] {
      if (options.max_size_bytes > 0) {
        // PRAGMA takes no bound parameters; the number is computed, not a user's text.
        const auto pages = options.max_size_bytes / writer.query_int("PRAGMA page_size");
        writer.query_int(("PRAGMA max_page_count = " + std::to_string(pages)).c_str());
      }
      quick_check();
      migrate(writer);
      return 0;
    });
  }

  ~Impl() {
    idle_readers.clear();
    // Keeps the query planner's statistics fresh (SQLite's advice for long-lived connections).
    // Closing the writer, the last connection, then checkpoints the WAL into the file.
    try {
      writer.exec("PRAGMA optimize");
    } catch (const DbError&) {
      // Closing goes on; there is nobody to tell.
    }
  }

  // A damaged file is refused at start-up instead of failing later in the middle of requests.
  // quick_check is integrity_check without the index cross-checks: O(size of the file).
  void quick_check() {
    Statement check = writer.prepare("PRAGMA quick_check(5)");
    std::string problems;
    while (check.step()) {
      std::string line = check.text(0);
      if (line == "ok") continue;
      std::replace(line.begin(), line.end(), '\n', ' ');  // one line for the log
      problems += problems.empty() ? "" : "; ";
      problems += line;
    }
    if (!problems.empty())
      throw DbError(ErrorCode::database_corrupt, "PRAGMA quick_check failed: " + problems);
  }

  // Runs `body(writer)` in a BEGIN IMMEDIATE transaction and returns once that transaction has
  // committed, or rethrows: on any exception (SQLITE_FULL, an I/O error, a constraint, ...) none
  // of the body's changes remain.
  //
  // Group commit: writers that arrive while a transaction is committing queue up, and the next
  // one of them runs the whole queue in one transaction, so concurrent writes share one WAL
  // append and one fsync. Each body runs in its own SAVEPOINT: a body that throws undoes only its
  // own changes; a failed COMMIT fails every body of the batch. A leader runs one batch and hands
  // over, so no writer waits longer than the batch in progress and its own.
  template <class F>
  auto write(F&& body) {
    using Result = std::invoke_result_t<F&, Connection&>;
    std::optional<std::conditional_t<std::is_void_v<Result>, bool, Result>> result;
    PendingWrite pending;
    pending.body = [&](Connection& c) {
      if constexpr (std::is_void_v<Result>) {
        body(c);
        result = true;
      } else {
        result.emplace(body(c));
      }
    };
    submit(pending);
    if (pending.error) std::rethrow_exception(pending.error);
    if constexpr (!std::is_void_v<Result>) return std::move(*result);
  }

  struct PendingWrite {
    std::function<void(Connection&)> body;
    std::exception_ptr error;  // the body's, or the COMMIT's
    bool done = false;         // guarded by queue_mutex
  };

  void submit(PendingWrite& pending) {
    std::unique_lock lock(queue_mutex);
    queue.push_back(&pending);
    queue_changed.wait(lock, [&] { return pending.done || !leading; });
    if (pending.done) return;
    leading = true;
    std::vector<PendingWrite*> batch;
    batch.swap(queue);  // holds `pending`: it was queued and is not done
    lock.unlock();
    run_batch(batch);
    lock.lock();
    for (PendingWrite* write : batch)
      write->done = true;
    leading = false;
    queue_changed.notify_all();  // the done return; one of the rest leads the next batch
  }

  void run_batch(const std::vector<PendingWrite*>& batch) {
    std::lock_guard lock(write_mutex);
    std::vector<PendingWrite*> kept;  // bodies whose changes are in the transaction
    auto fail_all = [&](std::exception_ptr error) {
      writer.rollback_quietly();  // SQLite may already have rolled back (e.g. on SQLITE_FULL)
      for (PendingWrite* write : batch)
        if (!write->error) write->error = error;
    };
    try {
      writer.exec("BEGIN IMMEDIATE");
      for (PendingWrite* write : batch) {
        writer.exec("SAVEPOINT one_write");
        try {
          write->body(writer);
          writer.exec("RELEASE one_write");
          kept.push_back(write);
        } catch (...) {
          write->error = std::current_exception();
          // Some errors roll the whole transaction back: then the kept writes are gone too.
          if (!writer.in_transaction()) return fail_all(write->error);
          writer.exec("ROLLBACK TO one_write");
          writer.exec("RELEASE one_write");
        }
      }
      writer.exec("COMMIT");
      ++commits;
    } catch (...) {
      fail_all(std::current_exception());
    }
  }

  // Runs `body(reader)` in one read transaction on a pooled reader connection: every query of
  // the body sees the same snapshot, whatever the writer commits meanwhile.
  template <class F>
  auto read(F&& body) {
    std::unique_ptr<Connection> reader = take_reader();
    struct GiveBack {
      Impl& impl;
      std::unique_ptr<Connection>& reader;
      ~GiveBack() { impl.give_back(std::move(reader)); }
    } give_back{*this, reader};
    reader->exec("BEGIN");
    try {
      auto result = body(*reader);
      reader->exec("COMMIT");
      return result;
    } catch (...) {
      reader->rollback_quietly();
      throw;
    }
  }

  std::unique_ptr<Connection> take_reader() {
    {
      std::lock_guard lock(pool_mutex);
      if (!idle_readers.empty()) {
        auto reader = std::move(idle_readers.back());
        idle_readers.pop_back();
        return reader;
      }
    }
    return naming(path, [&] {
      return std::make_unique<Connection>(path, Connection::Role::reader, options.busy_timeout_ms);
    });
  }

  void give_back(std::unique_ptr<Connection> reader) {
    if (!reader || reader->in_transaction()) return;  // a failed rollback: close it
    std::lock_guard lock(pool_mutex);
    if (idle_readers.size() < options.max_idle_readers) idle_readers.push_back(std::move(reader));
  }  // a reader not kept closes here

  std::string path;
  DatabaseOptions options;
  std::mutex queue_mutex;
  std::condition_variable queue_changed;
  std::vector<PendingWrite*> queue;  // guarded by queue_mutex
  bool leading = false;              // a writer is running a batch; guarded by queue_mutex
  std::mutex write_mutex;
  std::atomic<std::uint64_t> commits{0};
  Connection writer;  // guarded by write_mutex; declared before the readers, so closed last
  std::mutex pool_mutex;
  std::vector<std::unique_ptr<Connection>> idle_readers;  // guarded by pool_mutex
};

}  // namespace sunroute::db
