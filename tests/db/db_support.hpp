#pragma once
// Helpers for the store tests: temporary files, a hand-built map with awkward values, a
// bit-exact comparison of maps, and a plain sqlite3 connection that looks at the file without
// the code under test.
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "geo/geo_map.hpp"
#include "tests/temp_dir.hpp"

namespace sunroute::test {

// Every field set, closures, regions with holes and several polygons, an empty region, ids full
// of SQL, text with a NUL and UTF-8, and doubles that a decimal round trip would change.
geo::GeoMap tricky_map();

// A small valid map: `places` landing places P1.. around downtown Phoenix, one store S1.
geo::GeoMap small_map(int places = 3, const std::string& name = "small");

// "" when a and b are equal, doubles compared bit for bit; else the first difference.
std::string first_difference(const geo::GeoMap& a, const geo::GeoMap& b);

std::uint64_t bits(double value);

// A plain connection of the C API (its own, not the store's): for looking at what is in the file
// and for putting it into states the store would not.
class RawDb {
 public:
  explicit RawDb(const std::string& path);
  ~RawDb();
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;
  void exec(const std::string& sql);  // throws std::runtime_error with SQLite's message
  std::int64_t scalar(const std::string& sql);
  std::string text(const std::string& sql);
  sqlite3* get() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// Overwrites `count` bytes of `path` at `offset` with a fixed garbage pattern.
void scribble(const std::string& path, std::uintmax_t offset, std::size_t count);

}  // namespace sunroute::test
