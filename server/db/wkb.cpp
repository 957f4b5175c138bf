#include "server/db/wkb.hpp"

#include <bit>
#include <cstdint>
#include <string>

#include "server/db/db_error.hpp"

namespace sunroute::db {
namespace {

constexpr unsigned char kLittleEndian = 1;  // WKB's byte order flag (NDR)
constexpr std::uint32_t kPolygon = 3;
constexpr std::uint32_t kMultiPolygon = 6;

// Byte by byte, least significant first: the same bytes on any host.
void put_u32(std::vector<unsigned char>& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i)
    out.push_back(static_cast<unsigned char>(value >> (8 * i)));
}

void put_f64(std::vector<unsigned char>& out, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  for (int i = 0; i < 8; ++i)
    out.push_back(static_cast<unsigned char>(bits >> (8 * i)));
}

void put_header(std::vector<unsigned char>& out, std::uint32_t type) {
  out.push_back(kLittleEndian);
  put_u32(out, type);
}

class Reader {
 public:
  explicit Reader(std::span<const unsigned char> bytes) : bytes_(bytes) {}

  std::uint64_t unsigned_of(int size) {
    need(static_cast<std::size_t>(size));
    std::uint64_t value = 0;
    for (int i = 0; i < size; ++i)
      value |= static_cast<std::uint64_t>(bytes_[at_++]) << (8 * i);
    return value;
  }
  std::uint32_t u32() { return static_cast<std::uint32_t>(unsigned_of(4)); }
  double f64() { return std::bit_cast<double>(unsigned_of(8)); }

  void header(std::uint32_t type) {
    need(1);
    if (bytes_[at_++] != kLittleEndian) fail("not little-endian");
    if (u32() != type) fail("unexpected geometry type");
  }
  // A count of items of at least `item_size` bytes each: bounded by what is left, so a damaged
  // count cannot make us allocate gigabytes.
  std::uint32_t count(std::size_t item_size) {
    const std::uint32_t n = u32();
    if (n > (bytes_.size() - at_) / item_size) fail("count larger than the data");
    return n;
  }
  void finish() const {
    if (at_ != bytes_.size()) fail("bytes after the geometry");
  }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) fail("truncated");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw DbError(ErrorCode::database_corrupt,
                  "region geometry: invalid WKB at byte " + std::to_string(at_) + ": " + why);
  }

  std::span<const unsigned char> bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::vector<unsigned char> encode_wkb(const std::vector<geo::Polygon>& polygons) {
  std::vector<unsigned char> out;
  put_header(out, kMultiPolygon);
  put_u32(out, static_cast<std::uint32_t>(polygons.size()));
  for (const auto& polygon : polygons) {
    put_header(out, kPolygon);
    put_u32(out, static_cast<std::uint32_t>(polygon.rings.size()));
    for (const auto& ring : polygon.rings) {
      put_u32(out, static_cast<std::uint32_t>(ring.size()));
      for (const auto& position : ring) {
        put_f64(out, position.lon);  // x first: WKB's axis order is (x, y) = (lon, lat)
        put_f64(out, position.lat);
      }
    }
  }
  return out;
}

std::vector<geo::Polygon> decode_wkb(std::span<const unsigned char> wkb) {
  Reader in(wkb);
  in.header(kMultiPolygon);
  std::vector<geo::Polygon> polygons(in.count(9));  // a polygon is at least 9 bytes
  for (auto& polygon : polygons) {
    in.header(kPolygon);
    polygon.rings.resize(in.count(4));  // a ring is at least its 4-byte count
    for (auto& ring : polygon.rings) {
      ring.resize(in.count(16));  // a position is 16 bytes
      for (auto& position : ring) {
        position.lon = in.f64();
        position.lat = in.f64();
      }
    }
  }
  in.finish();
  return polygons;
}

}  // namespace sunroute::db
