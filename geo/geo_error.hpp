#pragma once
// Errors of the GIS layer, with codes from the one table (core/error.hpp). Each names where the
// problem is (file, layer, feature, field) so that a user can find it in QGIS: the Error's
// pointer is that place in words, and where() keeps its parts.
#include <string>

#include "core/error.hpp"

namespace sunroute::geo {

// Where in a dataset an error is. Empty parts are left out of the message.
struct Location {
  std::string file;
  std::string layer;
  long long feature = -1;  // OGR feature id (FID), -1 when not about one feature
  std::string field;
};

// "file.gpkg, layer stores, feature 12, field rho" (the parts that are set).
std::string describe(const Location& where);

class GeoError : public Error {
 public:
  // Codes used here: io_error (unreadable, or an export that cannot be written), invalid_data,
  // duplicate_id, unknown_place (an id or layer the request names), invalid_argument (a
  // mapping, CRS or time zone option), too_big (file size, features, polygon vertices).
  GeoError(ErrorCode code, const Location& where, const std::string& message);
  const Location& where() const { return where_; }

 private:
  Location where_;
};

}  // namespace sunroute::geo
