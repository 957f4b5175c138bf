#include "tests/db/db_support.hpp"

#include <bit>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sunroute::test {

std::uint64_t bits(double value) {
  return std::bit_cast<std::uint64_t>(value);
}

geo::GeoMap tricky_map() {
  const double lon = -112.0740, lat = 33.4484;
  const auto up = [](double x) { return std::nextafter(x, 1e300); };
  geo::GeoMap map;
  map.name = "Phoenix – Zentrum ☀ \"quoted\"";
  map.time_zone = "America/Phoenix";
  map.warnings = {"region of S1 repaired: Self-intersection at or near point -112.07 33.45",
                  "two\nlines", ""};

  map.stores = {
      {"S1", "First store", {lon, lat}, 3, 1.0},
      {"S2", "", {up(lon), up(up(lat))}, 0, 0.1 + 0.2},  // 0.30000000000000004
      {"S'3\"; DROP TABLE maps; --",
       "Robert'); DROP TABLE stores;--",
       {-180.0, 90.0},
       100000,
       std::numeric_limits<double>::denorm_min()},
  };

  geo::LandingPlace p1;
  p1.id = "P1";
  p1.name = "roof of the library";
  p1.position = {lon + 1.0 / 3.0, lat - 1.0 / 7.0};
  p1.rho = 0.8123456789012345;
  p1.capacity = 2;
  p1.closed = {{1782021600.0, 1782025200.5}, {1782030000.123456789, 1e15}};
  p1.store_id = "S1";

  geo::LandingPlace p2;
  p2.id = "P2";
  p2.name = std::string("nul\0inside", 10);
  p2.position = {180.0, -90.0};
  p2.rho = std::numeric_limits<double>::denorm_min();
  p2.capacity = 1000;
  p2.store_id = "";  // not partitioned

  geo::LandingPlace p3;
  p3.id = "ü-P3";
  p3.position = {std::nextafter(-180.0, 0.0), std::nextafter(90.0, 0.0)};
  p3.rho = 1.0;
  p3.capacity = 1;
  p3.closed = {{-86400.25, -0.5}};  // before 1970
  p3.store_id = "S'3\"; DROP TABLE maps; --";

  map.places = {p1, p2, p3};

  geo::Polygon with_hole;
  with_hole.rings = {
      {{lon, lat}, {lon + 0.1, lat}, {lon + 0.1, lat + 0.1}, {lon, lat + 0.1}, {lon, lat}},
      {{lon + 0.03, lat + 0.03},
       {lon + 0.06, lat + 0.03},
       {up(lon + 0.06), lat + 0.06},
       {lon + 0.03, lat + 0.03}},
  };
  geo::Polygon triangle;
  triangle.rings = {{{1e-300, -1e-300}, {2.5, 0.0}, {0.0, 2.5}, {1e-300, -1e-300}}};
  map.regions = {
      {"S1", {with_hole, triangle}, false},
      {"S2", {}, true},                                        // an empty multipolygon
      {"S'3\"; DROP TABLE maps; --", {geo::Polygon{}}, true},  // a polygon without rings
  };
  return map;
}

geo::GeoMap small_map(int places, const std::string& name) {
  geo::GeoMap map;
  map.name = name;
  map.time_zone = "America/Phoenix";
  map.stores = {{"S1", "store", {-112.07, 33.45}, 2, 1.0}};
  for (int i = 1; i <= places; ++i) {
    geo::LandingPlace place;
    place.id = "P" + std::to_string(i);
    place.name = "place " + std::to_string(i);
    place.position = {-112.07 + 0.001 * i, 33.45 - 0.001 * i};
    place.rho = 0.5;
    place.store_id = "S1";
    map.places.push_back(place);
  }
  map.regions = {{"S1", {geo::Polygon{{{{-113, 33}, {-111, 33}, {-111, 34}, {-113, 33}}}}}, false}};
  return map;
}

namespace {

std::string show(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value << " (bits " << std::hex << bits(value) << ")";
  return out.str();
}

bool same(double a, double b) {
  return bits(a) == bits(b);
}

bool same(const geo::LonLat& a, const geo::LonLat& b) {
  return same(a.lon, b.lon) && same(a.lat, b.lat);
}

}  // namespace

std::string first_difference(const geo::GeoMap& a, const geo::GeoMap& b) {
  if (a.name != b.name) return "name: " + a.name + " vs " + b.name;
  if (a.time_zone != b.time_zone) return "time_zone: " + a.time_zone + " vs " + b.time_zone;
  if (a.warnings != b.warnings) return "warnings differ";
  if (a.stores.size() != b.stores.size()) return "number of stores";
  for (std::size_t i = 0; i < a.stores.size(); ++i) {
    const auto &x = a.stores[i], &y = b.stores[i];
    const std::string at = "store " + std::to_string(i) + " (" + x.id + "): ";
    if (x.id != y.id || x.name != y.name) return at + "id or name";
    if (!same(x.position, y.position))
      return at + "position " + show(x.position.lon) + " vs " + show(y.position.lon);
    if (x.fleet_size != y.fleet_size) return at + "fleet_size";
    if (!same(x.rho, y.rho)) return at + "rho " + show(x.rho) + " vs " + show(y.rho);
  }
  if (a.places.size() != b.places.size()) return "number of places";
  for (std::size_t i = 0; i < a.places.size(); ++i) {
    const auto &x = a.places[i], &y = b.places[i];
    const std::string at = "place " + std::to_string(i) + " (" + x.id + "): ";
    if (x.id != y.id || x.name != y.name) return at + "id or name";
    if (!same(x.position, y.position))
      return at + "position " + show(x.position.lon) + " vs " + show(y.position.lon);
    if (!same(x.rho, y.rho)) return at + "rho " + show(x.rho) + " vs " + show(y.rho);
    if (x.capacity != y.capacity) return at + "capacity";
    if (x.store_id != y.store_id) return at + "store_id " + x.store_id + " vs " + y.store_id;
    if (x.closed.size() != y.closed.size()) return at + "number of closures";
    for (std::size_t k = 0; k < x.closed.size(); ++k)
      if (!same(x.closed[k].from_utc_s, y.closed[k].from_utc_s) ||
          !same(x.closed[k].to_utc_s, y.closed[k].to_utc_s))
        return at + "closure " + std::to_string(k) + " " + show(x.closed[k].from_utc_s) + " vs " +
               show(y.closed[k].from_utc_s);
  }
  if (a.regions.size() != b.regions.size()) return "number of regions";
  for (std::size_t i = 0; i < a.regions.size(); ++i) {
    const auto &x = a.regions[i], &y = b.regions[i];
    const std::string at = "region " + std::to_string(i) + " (" + x.store_id + "): ";
    if (x.store_id != y.store_id || x.generated != y.generated) return at + "store or generated";
    if (x.polygons.size() != y.polygons.size()) return at + "number of polygons";
    for (std::size_t p = 0; p < x.polygons.size(); ++p) {
      const auto &rx = x.polygons[p].rings, &ry = y.polygons[p].rings;
      if (rx.size() != ry.size()) return at + "number of rings";
      for (std::size_t r = 0; r < rx.size(); ++r) {
        if (rx[r].size() != ry[r].size()) return at + "ring length";
        for (std::size_t k = 0; k < rx[r].size(); ++k)
          if (!same(rx[r][k], ry[r][k]))
            return at + "position " + std::to_string(k) + " " + show(rx[r][k].lon) + " vs " +
                   show(ry[r][k].lon);
      }
    }
  }
  return "";
}

RawDb::RawDb(const std::string& path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    throw std::runtime_error(message);
  }
  sqlite3_busy_timeout(db_, 5000);
}

RawDb::~RawDb() {
  sqlite3_close_v2(db_);
}

void RawDb::exec(const std::string& sql) {
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK)
    throw std::runtime_error(sqlite3_errmsg(db_) + (": " + sql));
}

std::string RawDb::text(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK)
    throw std::runtime_error(sqlite3_errmsg(db_) + (": " + sql));
  std::string value;
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW && sqlite3_column_text(stmt, 0))
    value = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE)
    throw std::runtime_error(sqlite3_errmsg(db_) + (": " + sql));
  return value;
}

std::int64_t RawDb::scalar(const std::string& sql) {
  const std::string value = text(sql);
  return value.empty() ? 0 : std::stoll(value);
}

void scribble(const std::string& path, std::uintmax_t offset, std::size_t count) {
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(static_cast<std::streamoff>(offset));
  for (std::size_t i = 0; i < count; ++i)
    file.put(static_cast<char>(0xA5 ^ (i * 37)));
}

}  // namespace sunroute::test
