#pragma once
// Reading one layer's features for an import (internal to geo/; includes GDAL): sunroute's
// attributes by the field mapping, times, numbers, ids, points and region polygons in WGS84,
// each checked, with errors naming the file, layer, feature and field.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "geo/gdal_support.hpp"
#include "geo/import.hpp"

namespace sunroute::geo::detail {

class LayerReader {
 public:
  LayerReader(OGRLayer& layer, const Location& where, const FieldMapping& mapping,
              const OGRSpatialReference& source, std::size_t max_polygon_points);

  // The index of sunroute attribute `key` in this layer, or -1 when the layer has none.
  int field(const std::string& key) const;
  std::string field_name(const std::string& key) const;
  // True when the layer's FID column is what the id mapping names (GeoJSON integer ids).
  bool id_is_fid() const;

  Location at(const OGRFeature& feature, const std::string& key = "") const;

  std::optional<std::string> text(const OGRFeature& feature, const std::string& key) const;

  // A time field as ISO 8601 text: DateTime fields (GeoPackage, GeoJSON) are spelled out with
  // their offset; strings are returned as they are.
  std::optional<std::string> time_text(const OGRFeature& feature, const std::string& key) const;

  std::optional<double> number(const OGRFeature& feature, const std::string& key) const;

  std::optional<int> integer(const OGRFeature& feature, const std::string& key, int lowest,
                             int highest) const;

  std::string id(const OGRFeature& feature) const;

  // A point feature's position in WGS84, checked.
  LonLat point(const OGRFeature& feature, const char* what) const;

  // A region's polygons in WGS84: repaired with MakeValid if invalid (and reported), or refused.
  std::vector<Polygon> polygons(const OGRFeature& feature, bool repair,
                                std::vector<std::string>& warnings) const;

 private:
  void check_lon_lat(const OGRFeature& feature, double lon, double lat) const;

  static std::size_t count_points(const OGRGeometry& geometry);

  OGRLayer& layer_;
  Location where_;
  const FieldMapping& mapping_;
  std::size_t max_polygon_points_;
  detail::TransformPtr to_wgs84_;
};

}  // namespace sunroute::geo::detail
