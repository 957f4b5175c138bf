// The region geometry encoding: ISO WKB as GDAL reads and writes it, bit-exact, and strict about
// what it accepts.
#include <catch2/catch.hpp>

#include <ogr_geometry.h>

#include <cmath>
#include <limits>

#include "server/db/db_error.hpp"
#include "server/db/wkb.hpp"
#include "tests/db/db_support.hpp"

using namespace sunroute;

namespace {

std::vector<geo::Polygon> two_polygons() {
  geo::Polygon square{{{{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}}, {{1, 1}, {2, 1}, {2, 2}, {1, 1}}}};
  geo::Polygon triangle{{{{10, 10}, {11, 10}, {10, 11}, {10, 10}}}};
  return {square, triangle};
}

bool same(const std::vector<geo::Polygon>& a, const std::vector<geo::Polygon>& b) {
  geo::GeoMap x, y;
  x.regions = {{"S", a, false}};
  y.regions = {{"S", b, false}};
  return test::first_difference(x, y).empty();
}

}  // namespace

TEST_CASE("WKB: GDAL reads what encode_wkb writes, and decode_wkb reads what GDAL writes") {
  const auto wkb = db::encode_wkb(two_polygons());
  OGRGeometry* geometry = nullptr;
  REQUIRE(OGRGeometryFactory::createFromWkb(wkb.data(), nullptr, &geometry, wkb.size()) ==
          OGRERR_NONE);
  REQUIRE(geometry);
  CHECK(geometry->exportToWkt() ==
        "MULTIPOLYGON (((0 0,4 0,4 4,0 4,0 0),(1 1,2 1,2 2,1 1)),((10 10,11 10,10 11,10 10)))");

  std::vector<unsigned char> from_gdal(static_cast<std::size_t>(geometry->WkbSize()));
  REQUIRE(geometry->exportToWkb(wkbNDR, from_gdal.data(), wkbVariantIso) == OGRERR_NONE);
  CHECK(from_gdal == wkb);
  CHECK(same(db::decode_wkb(from_gdal), two_polygons()));
  OGRGeometryFactory::destroyGeometry(geometry);
}

TEST_CASE("WKB keeps every double bit for bit, -0.0, infinities and NaN payloads included") {
  const double values[] = {-0.0,
                           0.1 + 0.2,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::infinity(),
                           std::bit_cast<double>(0x7ff8000000000123ULL),  // a NaN with a payload
                           std::nextafter(-112.074, 0.0)};
  geo::Ring ring;
  for (const double x : values)
    for (const double y : values)
      ring.push_back({x, y});
  const std::vector<geo::Polygon> polygons{geo::Polygon{{ring}}, geo::Polygon{}};
  const auto decoded = db::decode_wkb(db::encode_wkb(polygons));
  REQUIRE(decoded.size() == 2);
  REQUIRE(decoded[0].rings.size() == 1);
  REQUIRE(decoded[0].rings[0].size() == ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i) {
    CHECK(test::bits(decoded[0].rings[0][i].lon) == test::bits(ring[i].lon));
    CHECK(test::bits(decoded[0].rings[0][i].lat) == test::bits(ring[i].lat));
  }
  CHECK(decoded[1].rings.empty());
  CHECK(db::decode_wkb(db::encode_wkb({})).empty());
}

TEST_CASE("WKB that is not exactly what encode_wkb writes is corrupt") {
  const auto good = db::encode_wkb(two_polygons());
  auto check_corrupt = [](std::vector<unsigned char> bytes) {
    try {
      db::decode_wkb(bytes);
      FAIL("decoded");
    } catch (const db::DbError& error) {
      CHECK(error.code() == ErrorCode::database_corrupt);
    }
  };
  check_corrupt({});
  check_corrupt({good.begin(), good.end() - 1});  // truncated
  auto trailing = good;
  trailing.push_back(0);
  check_corrupt(trailing);
  auto big_endian = good;
  big_endian[0] = 0;
  check_corrupt(big_endian);
  auto polygon = good;
  polygon[1] = 3;  // a Polygon where a MultiPolygon belongs
  check_corrupt(polygon);
  auto huge_count = good;
  huge_count[5] = huge_count[6] = huge_count[7] = huge_count[8] = 0xff;  // 4 billion polygons
  check_corrupt(huge_count);
}
