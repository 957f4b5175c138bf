#pragma once
// Region polygons in a BLOB column as ISO WKB (well-known binary): one MultiPolygon, 2D,
// little-endian, positions as (lon, lat) doubles in degrees. Doubles are copied bit for bit, so a
// region reads back exactly as it was written, and GDAL, GEOS or SpatiaLite read the same bytes
// (e.g. SELECT ST_AsText(polygons_wkb) with SpatiaLite's GeomFromWKB).
#include <span>
#include <vector>

#include "geo/geo_map.hpp"

namespace sunroute::db {

std::vector<unsigned char> encode_wkb(const std::vector<geo::Polygon>& polygons);

// The inverse of encode_wkb. Accepts exactly what it writes (little-endian MultiPolygon of
// Polygons, nothing after); anything else throws DbError(corrupt).
std::vector<geo::Polygon> decode_wkb(std::span<const unsigned char> wkb);

}  // namespace sunroute::db
