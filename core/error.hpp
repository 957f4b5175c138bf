#pragma once
// The one table of error codes. Every layer raises an Error with a code from it: the JSON
// readers, the GIS layer (geo::GeoError adds the file/layer/feature/field), the database
// (db::DbError adds SQLite's code), the HTTP transport and the API. The edges read the row and
// nothing else: the HTTP API answers `problem` and `http_status` as problem+json, the command
// line prints `name` and exits with `exit_status`. The routing algorithms themselves do not
// raise these: their outcome is a Plan's Status, and a broken precondition is a bug
// (std::invalid_argument, answered as `internal`).
//
// Header only and standard library only, so that every layer (also the transport and the
// database, which link no other part of core) can include it.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sunroute {

enum class ErrorCode {
  invalid_json,            // not JSON at all (syntax, bad UTF-8, a number too large for a double)
  missing_field,           // a required field is absent
  wrong_type,              // a field has the wrong JSON type
  unknown_field,           // a field this version does not know (caught, not ignored: typos matter)
  invalid_value,           // right type, meaningless value (rho 0, negative range, NaN, ...)
  duplicate_id,            // two features or places with one id
  invalid_data,            // a GIS file's feature or field is wrong (the pointer names it)
  conflict,                // the request contradicts what is stored (an id taken, no fleet yet)
  unknown_place,           // an id in the request names no store or landing place
  not_found,               // the resource of the path does not exist (a map, a route)
  unknown_algorithm,       // no algorithm of that name
  invalid_argument,        // a command-line option or query parameter is wrong
  bad_request,             // a request the server cannot read (framing, an empty upload)
  io_error,                // a file cannot be read or written
  too_big,                 // over a bound on size (a body, a file, its features, the places)
  search_too_big,          // a search would need more memory than its bound (--search-memory)
  headers_too_large,       // the request's header block is over the server's bound
  unsupported_media_type,  // an upload in a format the server does not read
  method_not_allowed,      // the path exists, the method does not
  no_route,                // the request is valid but no schedule can deliver it
  unavailable,             // down for now (the database, too many connections): try again later
  busy,              // every worker is taken: the request could not start in time (Retry-After)
  database_corrupt,  // the database file is damaged or not a database
  database_incompatible,  // not a sunroute database, or its schema is newer than this build
  internal,               // a bug
};

struct ErrorInfo {
  ErrorCode code;
  std::string_view name;     // stable snake_case name: the command line's `code`, logs
  std::string_view problem;  // the API's problem+json `code`
  unsigned http_status;
  std::string_view title;  // problem+json `title`: the status phrase (type is about:blank)
  int exit_status;         // the command line's: 2 is the caller's mistake, 1 is ours
};

inline constexpr std::array kErrorTable{
    ErrorInfo{ErrorCode::invalid_json, "invalid_json", "InvalidInput", 400, "Bad Request", 2},
    ErrorInfo{ErrorCode::missing_field, "missing_field", "InvalidInput", 400, "Bad Request", 2},
    ErrorInfo{ErrorCode::wrong_type, "wrong_type", "InvalidInput", 400, "Bad Request", 2},
    ErrorInfo{ErrorCode::unknown_field, "unknown_field", "InvalidInput", 400, "Bad Request", 2},
    ErrorInfo{ErrorCode::invalid_value, "invalid_value", "InvalidInput", 422,
              "Unprocessable Entity", 2},
    ErrorInfo{ErrorCode::duplicate_id, "duplicate_id", "InvalidInput", 422, "Unprocessable Entity",
              2},
    ErrorInfo{ErrorCode::invalid_data, "invalid_data", "InvalidInput", 422, "Unprocessable Entity",
              2},
    ErrorInfo{ErrorCode::conflict, "conflict", "InvalidInput", 409, "Conflict", 2},
    ErrorInfo{ErrorCode::unknown_place, "unknown_place", "NotFound", 404, "Not Found", 2},
    ErrorInfo{ErrorCode::not_found, "not_found", "NotFound", 404, "Not Found", 2},
    ErrorInfo{ErrorCode::unknown_algorithm, "unknown_algorithm", "InvalidOptions", 422,
              "Unprocessable Entity", 2},
    ErrorInfo{ErrorCode::invalid_argument, "invalid_argument", "InvalidOptions", 400, "Bad Request",
              2},
    ErrorInfo{ErrorCode::bad_request, "bad_request", "InvalidInput", 400, "Bad Request", 2},
    ErrorInfo{ErrorCode::io_error, "io_error", "InvalidInput", 400, "Bad Request", 2},
    ErrorInfo{ErrorCode::too_big, "too_big", "TooBig", 413, "Payload Too Large", 2},
    // 422, not 413: the body is small and well-formed; what it asks for (places x time steps x
    // battery levels) is what exceeds the bound, so the answer is about its meaning, and the
    // fix is a value in it (a coarser time_step_min, fewer places, a larger reserve) or the
    // server's option, not a shorter body. 413 also lets the server close the connection.
    ErrorInfo{ErrorCode::search_too_big, "search_too_big", "TooBig", 422, "Unprocessable Entity",
              2},
    ErrorInfo{ErrorCode::headers_too_large, "headers_too_large", "InvalidInput", 431,
              "Request Header Fields Too Large", 2},
    ErrorInfo{ErrorCode::unsupported_media_type, "unsupported_media_type", "Unsupported", 415,
              "Unsupported Media Type", 2},
    ErrorInfo{ErrorCode::method_not_allowed, "method_not_allowed", "MethodNotAllowed", 405,
              "Method Not Allowed", 2},
    ErrorInfo{ErrorCode::no_route, "no_route", "NoRoute", 422, "Unprocessable Entity", 3},
    ErrorInfo{ErrorCode::unavailable, "unavailable", "Unavailable", 503, "Service Unavailable", 1},
    ErrorInfo{ErrorCode::busy, "busy", "Busy", 503, "Service Unavailable", 1},
    ErrorInfo{ErrorCode::database_corrupt, "database_corrupt", "Internal", 500,
              "Internal Server Error", 1},
    ErrorInfo{ErrorCode::database_incompatible, "database_incompatible", "Internal", 500,
              "Internal Server Error", 1},
    ErrorInfo{ErrorCode::internal, "internal_error", "Internal", 500, "Internal Server Error", 1},
};

// The row of `code`. Every code has one (tests/core/test_error_table.cpp checks the order).
constexpr const ErrorInfo& error_info(ErrorCode code) {
  return kErrorTable[static_cast<std::size_t>(code)];
}

// An error with a code from the table, a message for people, and where it is: a JSON pointer
// ("/places/3/rho"), an option ("--reserve"), a query parameter ("bbox"), or for GIS files
// "file, layer L, feature F, field X". Empty when the error is about the whole input.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message, std::string pointer = {})
      : std::runtime_error(message), code_(code), pointer_(std::move(pointer)) {}
  ErrorCode code() const { return code_; }
  const ErrorInfo& info() const { return error_info(code_); }
  const std::string& pointer() const { return pointer_; }

 private:
  ErrorCode code_;
  std::string pointer_;
};

// Throws Error(code, detail, pointer): the one way to raise an error that is not the GIS layer's
// or the database's (those add where the problem is in their own terms).
[[noreturn]] inline void fail(ErrorCode code, const std::string& detail, std::string pointer = {}) {
  throw Error(code, detail, std::move(pointer));
}

}  // namespace sunroute
