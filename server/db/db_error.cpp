#include "server/db/db_error.hpp"

namespace sunroute::db {

std::string_view to_string(DbErrorKind kind) {
  switch (kind) {
    case DbErrorKind::unavailable:
      return "unavailable";
    case DbErrorKind::not_found:
      return "not_found";
    case DbErrorKind::conflict:
      return "conflict";
    case DbErrorKind::invalid:
      return "invalid";
    case DbErrorKind::corrupt:
      return "corrupt";
    case DbErrorKind::incompatible:
      return "incompatible";
    case DbErrorKind::internal:
      return "internal";
  }
  return "internal";
}

DbError::DbError(DbErrorKind kind, const std::string& message, int sqlite_code)
    : std::runtime_error(message), kind_(kind), sqlite_code_(sqlite_code) {}

}  // namespace sunroute::db
