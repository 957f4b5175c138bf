#pragma once
// RAII for the sqlite3 C API and a small Statement helper. Internal to the store (the public
// header database.hpp does not include sqlite3.h); tests use it too.
//
// Every value reaches SQL through a bound parameter: the only SQL text is the string constants
// of this library, so nothing a user sends can change a statement.
#include <sqlite3.h>

#include <concepts>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "server/db/db_error.hpp"

namespace sunroute::db {

struct SqliteCloser {
  // close_v2: a statement still alive (a bug) defers the close instead of leaking the handle.
  void operator()(sqlite3* db) const noexcept { sqlite3_close_v2(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* stmt) const noexcept { sqlite3_finalize(stmt); }
};
using SqlitePtr = std::unique_ptr<sqlite3, SqliteCloser>;
using StatementPtr = std::unique_ptr<sqlite3_stmt, StatementFinalizer>;

// The kind of DbError for an (extended) SQLite result code.
ErrorCode kind_of(int sqlite_code);

// Throws the DbError for a failed call on `db` (its message is sqlite3_errmsg's).
[[noreturn]] void throw_sqlite(int sqlite_code, sqlite3* db, std::string_view doing);

// One use of a prepared statement: bind, step, read columns. Bind indexes start at 1 (?1, ?2, as
// in SQL); column indexes start at 0 (as sqlite3_column_*). The destructor resets the statement
// and clears its bindings, so a cached statement holds no read lock and no stale value.
class Statement {
 public:
  Statement(sqlite3_stmt* stmt, bool* in_use) : stmt_(stmt), in_use_(in_use) {}
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  template <std::integral T>
  Statement& bind(int index, T value) {
    return bind_int64(index, static_cast<std::int64_t>(value));
  }
  Statement& bind(int index, double value);  // NaN binds as NULL (SQLite's rule): NOT NULL fails
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const std::string& text) {
    return bind(index, std::string_view(text));
  }
  Statement& bind(int index, std::span<const unsigned char> blob);
  Statement& bind(int index, std::nullopt_t);
  template <class T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind(index, std::nullopt);
  }
  // Binds ?1, ?2, ... in order.
  template <class... T>
  Statement& bind_all(const T&... values) {
    int index = 0;
    (bind(++index, values), ...);
    return *this;
  }

  bool step();   // true: a row is ready; false: done. Throws DbError.
  void run();    // steps a statement that returns no row (an INSERT, UPDATE, DELETE)
  void reset();  // ready to bind and step again (a loop of INSERTs)

  bool is_null(int column) const;
  std::int64_t int64(int column) const;
  double real(int column) const;
  std::string text(int column) const;  // "" for NULL
  std::vector<unsigned char> blob(int column) const;

 private:
  Statement& bind_int64(int index, std::int64_t value);
  void check(int rc) const;

  sqlite3_stmt* stmt_;
  bool* in_use_;
};

// One connection with its cache of prepared statements. Not thread-safe: one thread at a time
// (the Database guards the writer with a mutex and lends readers from a pool).
class Connection {
 public:
  enum class Role {
    writer,  // creates the file if needed and switches it to WAL
    reader,  // the file must exist; PRAGMA query_only, so it can never write
  };
  // Opens `path` with the store's settings: extended result codes, foreign keys on, synchronous
  // FULL, a busy timeout. (Debian's SQLite reads "file:..." as a URI: Database refuses those.)
  Connection(const std::string& path, Role role, int busy_timeout_ms);

  sqlite3* get() const { return db_.get(); }

  // Runs constant SQL of this library (schema, PRAGMAs, BEGIN/COMMIT): never text from a user.
  void exec(const char* sql);
  // The cached statement for `sql` (one statement; prepared on first use). Only one Statement per
  // SQL text may be alive at a time.
  Statement prepare(const std::string& sql);
  // The first column of the first row of a constant query (a PRAGMA), as text / integer.
  std::string query_text(const char* sql);
  std::int64_t query_int(const char* sql);

  std::int64_t changes() const { return sqlite3_changes64(db_.get()); }
  std::int64_t last_insert_rowid() const { return sqlite3_last_insert_rowid(db_.get()); }
  bool in_transaction() const { return sqlite3_get_autocommit(db_.get()) == 0; }
  // ROLLBACK if a transaction is open; errors are ignored (used on the way out of a failure).
  void rollback_quietly() noexcept;

 private:
  struct Cached {
    StatementPtr stmt;
    bool in_use = false;
  };
  SqlitePtr db_;  // declared first, so closed after the statements are finalized
  std::unordered_map<std::string, Cached> cache_;
};

}  // namespace sunroute::db
