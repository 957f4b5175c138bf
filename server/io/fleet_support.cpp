#include "server/io/fleet_support.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "geo/geo_error.hpp"

namespace sunroute::io::detail {

constexpr std::uintmax_t kMaxFileBytes = 100 * 1024 * 1024;  // as for GIS files

std::string read_text(const std::string& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) fail(ErrorCode::io_error, "cannot read \"" + path + "\": " + error.message(), path);
  if (size > kMaxFileBytes)
    fail(ErrorCode::too_big, "\"" + path + "\" is larger than 100 MiB", path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) fail(ErrorCode::io_error, "cannot read \"" + path + "\"", path);
  return text.str();
}

geo::UtcSeconds parse_time(const std::string& text, const std::string& time_zone,
                           const Where& where, const std::string& field) {
  try {
    const geo::UtcSeconds time = geo::parse_iso8601(text, time_zone);
    constexpr double kLatest = 4102444800;  // 2100-01-01T00:00:00Z, as for routes
    if (!(time >= 0 && time < kLatest))
      fail(meaning_code(where), "\"" + field + "\" must be from 1970 to 2099", where.at(field));
    return time;
  } catch (const geo::GeoError& error) {
    fail(meaning_code(where), error.what(), where.at(field));
  }
}

geo::LonLat position(double lon, double lat, const Where& where, const std::string& field) {
  if (!std::isfinite(lon) || !std::isfinite(lat) || std::abs(lon) > 180 || std::abs(lat) > 90)
    fail(meaning_code(where), "[lon, lat] must be a position on Earth", where.at(field));
  return {lon, lat};
}

std::string shortest(double value) {
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, value);
  return error == std::errc() ? std::string(text, end) : std::to_string(value);
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace sunroute::io::detail
