#pragma once
// Errors of the persistence layer. The kind tells the server how to answer (see docs/STORE.md):
// unavailable is a 503 (try again later), not_found a 404, conflict a 409, invalid a 422;
// corrupt, incompatible and internal are 500s, and at start-up a reason not to serve at all.
#include <stdexcept>
#include <string>
#include <string_view>

namespace sunroute::db {

enum class DbErrorKind {
  unavailable,   // busy past the timeout, disk full, I/O error, cannot open: nothing was written
  not_found,     // a row the call needs does not exist (a route's map)
  conflict,      // a unique key is taken (two places of one map with the same id)
  invalid,       // a value breaks a constraint (rho outside (0, 1], NaN, capacity 0, ...)
  corrupt,       // the file is damaged or not a database (quick_check, SQLITE_CORRUPT)
  incompatible,  // not a sunroute database, or its schema is newer than this build
  internal,      // a bug: SQL that does not prepare, misuse of the API
};

std::string_view to_string(DbErrorKind kind);

class DbError : public std::runtime_error {
 public:
  // sqlite_code is SQLite's extended result code, 0 when the error is not SQLite's own.
  DbError(DbErrorKind kind, const std::string& message, int sqlite_code = 0);
  DbErrorKind kind() const { return kind_; }
  int sqlite_code() const { return sqlite_code_; }

 private:
  DbErrorKind kind_;
  int sqlite_code_;
};

}  // namespace sunroute::db
