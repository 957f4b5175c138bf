#pragma once
// Errors of the persistence layer, with codes from the one table (core/error.hpp; see
// docs/STORE.md): unavailable (busy past the timeout, disk full, I/O error, cannot open: nothing
// was written) is a 503, try again later; not_found a row the call needs does not exist (a
// route's map); conflict a unique key is taken; invalid_value a value breaks a constraint (rho
// outside (0, 1], NaN, capacity 0, ...); database_corrupt (quick_check, SQLITE_CORRUPT),
// database_incompatible (not a sunroute database, or a newer schema) and internal (SQL that does
// not prepare, misuse of the API) are 500s, and at start-up a reason not to serve at all.
#include <string>

#include "core/error.hpp"

namespace sunroute::db {

class DbError : public Error {
 public:
  // sqlite_code is SQLite's extended result code, 0 when the error is not SQLite's own.
  DbError(ErrorCode code, const std::string& message, int sqlite_code = 0)
      : Error(code, message), sqlite_code_(sqlite_code) {}
  int sqlite_code() const { return sqlite_code_; }

 private:
  int sqlite_code_;
};

}  // namespace sunroute::db
