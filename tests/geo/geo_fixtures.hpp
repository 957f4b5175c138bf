#pragma once
// Small real-coordinate maps and temporary files for the GIS tests.
#include <filesystem>
#include <string>
#include <vector>

#include "geo/geo_map.hpp"
#include "geo/route.hpp"
#include "tests/temp_dir.hpp"

namespace sunroute::test {

// Downtown Phoenix; positions given in km east and north of it (geodesic, PROJ's geod).
inline constexpr geo::LonLat kPhoenix{-112.0740, 33.4484};
geo::LonLat km_from(geo::LonLat origin, double east_km, double north_km);

// A GeoJSON FeatureCollection of points: each ("id", lon, lat, extra properties JSON text).
struct PointFeature {
  std::string properties;  // JSON object body, e.g. "\"id\":\"P1\",\"rho\":0.5"
  geo::LonLat at;
};
std::string point_collection(const std::vector<PointFeature>& features);

// The whole content of a file ("" if it cannot be read).
std::string read_file(const std::string& path);

// The sample city in data/phoenix.
std::string sample_city(const std::string& relative);

// The sample city's GeoPackage as imported, read once: what the route tests plan on.
const geo::GeoMap& sample_city_map();

// A route from the store S01 downtown to `place`, leaving 2026-06-21 08:00 Phoenix time.
geo::RouteRequest downtown_to(const std::string& place, const std::string& model = "static");

// A reader of one file with GDAL (independent of geo/'s importer): layer name -> (feature
// count, field name -> OGR type name).
struct LayerInfo {
  std::string name;
  long long features = 0;
  std::vector<std::pair<std::string, std::string>> fields;  // name, "String"/"DateTime"/...
  std::string geometry;                                     // "Point", "Line String", ...
  std::string field_type(const std::string& field) const;
};
std::vector<LayerInfo> read_with_gdal(const std::string& path);

// The layer called `name`; fails the test when there is none.
const LayerInfo& layer_named(const std::vector<LayerInfo>& layers, const std::string& name);

}  // namespace sunroute::test
