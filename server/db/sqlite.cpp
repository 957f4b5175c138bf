#include "server/db/sqlite.hpp"

#include <mutex>

namespace sunroute::db {

ErrorCode kind_of(int sqlite_code) {
  switch (sqlite_code & 0xff) {  // the primary code; the extended one refines constraints
    case SQLITE_CONSTRAINT:
      return sqlite_code == SQLITE_CONSTRAINT_PRIMARYKEY || sqlite_code == SQLITE_CONSTRAINT_UNIQUE
                 ? ErrorCode::conflict
                 : ErrorCode::invalid_value;
    case SQLITE_TOOBIG:
    case SQLITE_MISMATCH:
    case SQLITE_RANGE:
      return ErrorCode::invalid_value;
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return ErrorCode::database_corrupt;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_NOMEM:
    case SQLITE_READONLY:
    case SQLITE_INTERRUPT:
    case SQLITE_IOERR:
    case SQLITE_FULL:
    case SQLITE_CANTOPEN:
    case SQLITE_PROTOCOL:
    case SQLITE_PERM:
    case SQLITE_NOLFS:
      return ErrorCode::unavailable;
    default:
      return ErrorCode::internal;
  }
}

void throw_sqlite(int sqlite_code, sqlite3* db, std::string_view doing) {
  std::string message(doing);
  message += ": ";
  // errmsg describes the last failure on this connection; without one, the code's own text.
  message += db ? sqlite3_errmsg(db) : sqlite3_errstr(sqlite_code);
  message += " (SQLite code " + std::to_string(sqlite_code) + ")";
  throw DbError(kind_of(sqlite_code), message, sqlite_code);
}

// --- Statement

Statement::~Statement() {
  reset();
  *in_use_ = false;
}

void Statement::reset() {
  // reset's result repeats the last step's error, which step() has already thrown.
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

void Statement::check(int rc) const {
  if (rc != SQLITE_OK) throw_sqlite(rc, sqlite3_db_handle(stmt_), "binding a parameter");
}

Statement& Statement::bind_int64(int index, std::int64_t value) {
  check(sqlite3_bind_int64(stmt_, index, value));
  return *this;
}

Statement& Statement::bind(int index, double value) {
  check(sqlite3_bind_double(stmt_, index, value));
  return *this;
}

Statement& Statement::bind(int index, std::string_view text) {
  // A null data pointer would bind SQL NULL, not an empty string.
  const char* data = text.data() ? text.data() : "";
  check(sqlite3_bind_text64(stmt_, index, data, text.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}

Statement& Statement::bind(int index, std::span<const unsigned char> blob) {
  // Likewise an empty blob: bind a zero-length blob explicitly.
  check(blob.empty()
            ? sqlite3_bind_zeroblob(stmt_, index, 0)
            : sqlite3_bind_blob64(stmt_, index, blob.data(), blob.size(), SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::bind(int index, std::nullopt_t) {
  check(sqlite3_bind_null(stmt_, index));
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // The statement's first words name the table for the log; the SQL holds no user data.
  std::string_view sql = sqlite3_sql(stmt_);
  if (sql.size() > 40) sql = sql.substr(0, 40);
  throw_sqlite(rc, sqlite3_db_handle(stmt_), std::string(sql) + "...");
}

void Statement::run() {
  if (step())
    throw DbError(
        ErrorCode::internal,
        std::string("a statement returned a row where none was expected: ") + sqlite3_sql(stmt_));
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::int64_t Statement::int64(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

double Statement::real(int column) const {
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::text(int column) const {
  const auto* data = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  // column_bytes after column_text: the length of the UTF-8 text (embedded NULs kept).
  return data ? std::string(data, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
              : std::string();
}

std::vector<unsigned char> Statement::blob(int column) const {
  const auto* data = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, column));
  if (!data) return {};
  return {data, data + sqlite3_column_bytes(stmt_, column)};
}

// --- Connection

Connection::Connection(const std::string& path, Role role, int busy_timeout_ms) {
  // SQLite counts every allocation under one process-wide mutex for sqlite3_memory_used, which
  // nothing here reads; with a dozen threads reading and writing that mutex was contended. Off
  // before the library initialises (the first open); a later call is refused and changes
  // nothing, so whoever opened SQLite first in the process decides.
  static std::once_flag configured;
  std::call_once(configured, [] { sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0); });
  // NOMUTEX (multi-thread mode): a connection is used by one thread at a time, which the
  // Database guarantees, so SQLite's per-connection mutex would only cost time.
  const int flags =
      (role == Role::writer ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READWRITE) |
      SQLITE_OPEN_NOMUTEX;
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  db_.reset(raw);  // even a failed open returns a handle that must be closed
  if (rc != SQLITE_OK) throw_sqlite(rc, raw, "opening " + path);
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, busy_timeout_ms);
  // Per-connection settings, so every connection sets them. The first statement to read the
  // file is here: a file that is not a database fails now, as corrupt (SQLITE_NOTADB).
  exec("PRAGMA foreign_keys = ON");
  exec("PRAGMA synchronous = FULL");
  if (role == Role::writer) {
    // WAL is a property of the file; it persists. Readers then never wait for the writer.
    const std::string mode = query_text("PRAGMA journal_mode = WAL");
    if (mode != "wal")
      throw DbError(ErrorCode::unavailable,
                    path + ": cannot use write-ahead logging (journal mode \"" + mode +
                        "\"); the file system must support shared memory");
  } else {
    exec("PRAGMA query_only = ON");
  }
}

void Connection::exec(const char* sql) {
  char* error = nullptr;
  const int rc = sqlite3_exec(db_.get(), sql, nullptr, nullptr, &error);
  sqlite3_free(error);  // sqlite3_errmsg still holds the message
  if (rc != SQLITE_OK) throw_sqlite(rc, db_.get(), "sqlite3_exec");
}

Statement Connection::prepare(const std::string& sql) {
  auto [it, added] = cache_.try_emplace(sql);
  Cached& cached = it->second;
  if (added) {
    sqlite3_stmt* raw = nullptr;
    const char* tail = nullptr;
    const int rc = sqlite3_prepare_v3(db_.get(), sql.c_str(), static_cast<int>(sql.size()) + 1,
                                      SQLITE_PREPARE_PERSISTENT, &raw, &tail);
    cached.stmt.reset(raw);
    if (rc != SQLITE_OK || !raw) {
      cache_.erase(it);
      if (rc != SQLITE_OK) throw_sqlite(rc, db_.get(), "preparing SQL");
      throw DbError(ErrorCode::internal, "empty SQL statement");
    }
    if (tail && std::string_view(tail).find_first_not_of(" \t\n;") != std::string_view::npos) {
      cache_.erase(it);
      throw DbError(ErrorCode::internal, "more than one SQL statement: " + sql);
    }
  }
  if (cached.in_use) throw DbError(ErrorCode::internal, "statement already in use: " + sql);
  cached.in_use = true;
  return Statement(cached.stmt.get(), &cached.in_use);
}

std::string Connection::query_text(const char* sql) {
  Statement statement = prepare(sql);
  return statement.step() ? statement.text(0) : std::string();
}

std::int64_t Connection::query_int(const char* sql) {
  Statement statement = prepare(sql);
  return statement.step() ? statement.int64(0) : 0;
}

void Connection::rollback_quietly() noexcept {
  if (in_transaction()) sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
}

}  // namespace sunroute::db
