#pragma once
// What the fleet's readers and writers share (internal to server/io): fleet_json.cpp and
// fleet_weather.cpp read requests and files, fleet_json.cpp and fleet_results.cpp write CSV.
#include <string>

#include "core/error.hpp"
#include "geo/clock.hpp"
#include "geo/geo_map.hpp"
#include "server/io/fleet_json.hpp"

namespace sunroute::io::detail {

// Errors in a file are invalid_data (as GIS files'), in a request body by the two steps' codes:
// the syntax step's own (wrong_type, missing_field, ...), invalid_value for the meaning step.
inline ErrorCode syntax_code(const Where& where, ErrorCode code) {
  return where.file.empty() ? code : ErrorCode::invalid_data;
}
inline ErrorCode meaning_code(const Where& where) {
  return where.file.empty() ? ErrorCode::invalid_value : ErrorCode::invalid_data;
}

// A whole file of at most 100 MiB (as for GIS files). Throws Error(io_error) or (too_big).
std::string read_text(const std::string& path);

// `field`'s ISO 8601 time (local time in `time_zone` without an offset), from 1970 to 2099.
geo::UtcSeconds parse_time(const std::string& text, const std::string& time_zone,
                           const Where& where, const std::string& field);

// [lon, lat] checked to be on Earth.
geo::LonLat position(double lon, double lat, const Where& where, const std::string& field);

// The shortest text that reads back as the same double.
std::string shortest(double value);

// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text);

}  // namespace sunroute::io::detail
