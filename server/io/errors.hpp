#pragma once
// The one table of input error codes, shared by the command line and the HTTP API.
// An InputError names what is wrong and where: a JSON pointer into the request, or an option.
#include <stdexcept>
#include <string>
#include <string_view>

namespace sunroute::io {

enum class ErrorCode {
  invalid_json,       // not JSON at all (syntax, or a number too large for a double)
  missing_field,      // a required field is absent
  wrong_type,         // a field has the wrong JSON type
  unknown_field,      // a field this version does not know (caught, not ignored: typos matter)
  invalid_value,      // right type, meaningless value (rho 0, negative range, NaN, ...)
  unknown_place,      // an id that names no place
  duplicate_id,       // two places with one id
  unknown_algorithm,  // no algorithm of that name
  invalid_argument,   // a command-line option is wrong
  io_error,           // a file cannot be read or written
  invalid_data,       // a GIS file's feature or field is wrong (the pointer names it)
  too_big,            // over a bound on work or memory (a file, its features, a polygon)
};

struct ErrorInfo {
  ErrorCode code;
  std::string_view name;
  int http_status;
};

const ErrorInfo& info(ErrorCode code);

class InputError : public std::runtime_error {
 public:
  // For GIS files, `pointer` is "file, layer L, feature F, field X" rather than a JSON pointer.
  InputError(ErrorCode code, std::string pointer, const std::string& message)
      : std::runtime_error(message), code_(code), pointer_(std::move(pointer)) {}
  ErrorCode code() const { return code_; }
  const std::string& pointer() const { return pointer_; }

 private:
  ErrorCode code_;
  std::string pointer_;
};

}  // namespace sunroute::io
