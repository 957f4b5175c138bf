#include "geo/layer_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <cpl_string.h>

#include "geo/field_names.hpp"
#include "geo/text.hpp"

namespace sunroute::geo::detail {

LayerReader::LayerReader(OGRLayer& layer, const Location& where, const FieldMapping& mapping,
                         const OGRSpatialReference& source, std::size_t max_polygon_points)
    : layer_(layer), where_(where), mapping_(mapping), max_polygon_points_(max_polygon_points) {
  try {
    to_wgs84_ = detail::make_transform(source, detail::wgs84());
  } catch (const GeoError& error) {
    throw GeoError(ErrorCode::invalid_data, where, error.what());
  }
}

int LayerReader::field(const std::string& key) const {
  const OGRFeatureDefn* definition = layer_.GetLayerDefn();
  // The mapped name first; a layer without it (a mapping written for the places layer, read
  // on the stores layer) falls back to the default names.
  if (auto mapped = mapping_.fields.find(key); mapped != mapping_.fields.end())
    if (int index = definition->GetFieldIndex(mapped->second.c_str()); index >= 0) return index;
  for (const std::string& name : default_names().at(key))
    if (int index = definition->GetFieldIndex(name.c_str()); index >= 0) return index;
  return -1;
}

std::string LayerReader::field_name(const std::string& key) const {
  if (auto mapped = mapping_.fields.find(key); mapped != mapping_.fields.end())
    return mapped->second;
  return default_names().at(key).front();
}

bool LayerReader::id_is_fid() const {
  const char* fid = layer_.GetFIDColumn();
  return fid && *fid && lower(fid) == lower(field_name("id"));
}

Location LayerReader::at(const OGRFeature& feature, const std::string& key) const {
  Location where = where_;
  where.feature = feature.GetFID();
  if (!key.empty()) where.field = field_name(key);
  return where;
}

std::optional<std::string> LayerReader::text(const OGRFeature& feature,
                                             const std::string& key) const {
  const int index = field(key);
  if (index < 0 || !feature.IsFieldSetAndNotNull(index)) return std::nullopt;
  std::string value = feature.GetFieldAsString(index);
  if (value.empty()) return std::nullopt;
  // Ids and names go into JSON answers and the database: text that is not UTF-8 (a file saved
  // in Latin-1, say) is refused here, where its feature and field can still be named.
  if (!CPLIsUTF8(value.c_str(), -1))
    throw GeoError(ErrorCode::invalid_data, at(feature, key),
                   "is not UTF-8 text (save the file as UTF-8)");
  return value;
}

std::optional<std::string> LayerReader::time_text(const OGRFeature& feature,
                                                  const std::string& key) const {
  const int index = field(key);
  if (index < 0 || !feature.IsFieldSetAndNotNull(index)) return std::nullopt;
  if (feature.GetFieldDefnRef(index)->GetType() != OFTDateTime) return text(feature, key);
  int year, month, day, hour, minute, zone;
  float second;
  feature.GetFieldAsDateTime(index, &year, &month, &day, &hour, &minute, &second, &zone);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%06.3f", year, month, day, hour,
                minute, static_cast<double>(second));
  std::string out = buffer;
  if (zone >= 100) {  // OGR's TZ flag: 100 = UTC, each step 15 minutes
    const int offset = (zone - 100) * 15;
    std::snprintf(buffer, sizeof buffer, "%c%02d:%02d", offset < 0 ? '-' : '+',
                  std::abs(offset) / 60, std::abs(offset) % 60);
    out += buffer;
  }
  return out;
}

std::optional<double> LayerReader::number(const OGRFeature& feature, const std::string& key) const {
  const int index = field(key);
  if (index < 0 || !feature.IsFieldSetAndNotNull(index)) return std::nullopt;
  const OGRFieldType type = feature.GetFieldDefnRef(index)->GetType();
  double value = 0;
  if (type == OFTReal || type == OFTInteger || type == OFTInteger64) {
    value = feature.GetFieldAsDouble(index);
  } else {
    const std::string raw = feature.GetFieldAsString(index);
    if (raw.empty()) return std::nullopt;
    const char* end = raw.data() + raw.size();
    auto [stop, error] = std::from_chars(raw.data(), end, value);
    if (error != std::errc() || stop != end)
      throw GeoError(ErrorCode::invalid_data, at(feature, key), "\"" + raw + "\" is not a number");
  }
  if (!std::isfinite(value))
    throw GeoError(ErrorCode::invalid_data, at(feature, key), "is not a finite number");
  return value;
}

std::optional<int> LayerReader::integer(const OGRFeature& feature, const std::string& key,
                                        int lowest, int highest) const {
  const auto value = number(feature, key);
  if (!value) return std::nullopt;
  if (*value != std::floor(*value) || *value < lowest || *value > highest)
    throw GeoError(ErrorCode::invalid_data, at(feature, key),
                   "must be a whole number from " + std::to_string(lowest) + " to " +
                       std::to_string(highest) + ", not " + std::to_string(*value));
  return static_cast<int>(*value);
}

std::string LayerReader::id(const OGRFeature& feature) const {
  if (auto value = text(feature, "id")) return *value;
  if (id_is_fid() || field("id") < 0) return std::to_string(feature.GetFID());
  throw GeoError(ErrorCode::invalid_data, at(feature, "id"), "has no id");
}

LonLat LayerReader::point(const OGRFeature& feature, const char* what) const {
  const OGRGeometry* geometry = feature.GetGeometryRef();
  if (!geometry || geometry->IsEmpty()) {
    // A CSV row gets no geometry when its lon/lat columns are not finite numbers: say which.
    for (const char* key : {"lon", "lat"}) {
      const int index = field(key);
      if (index < 0) continue;
      const std::string raw = feature.GetFieldAsString(index);
      char* end = nullptr;
      const double value = std::strtod(raw.c_str(), &end);
      if (raw.empty() || *end != '\0' || !std::isfinite(value))
        throw GeoError(ErrorCode::invalid_data, at(feature, key),
                       raw.empty() ? std::string("is empty or not a number (a coordinate)")
                                   : "\"" + raw + "\" is not a finite coordinate");
    }
    throw GeoError(ErrorCode::invalid_data, at(feature),
                   std::string("has no geometry (a ") + what + " needs a Point)");
  }
  const auto type = wkbFlatten(geometry->getGeometryType());
  const OGRPoint* point = nullptr;
  if (type == wkbPoint)
    point = geometry->toPoint();
  else if (type == wkbMultiPoint && geometry->toMultiPoint()->getNumGeometries() == 1)
    point = geometry->toMultiPoint()->getGeometryRef(0);
  if (!point)
    throw GeoError(
        ErrorCode::invalid_data, at(feature),
        std::string("is a ") + geometry->getGeometryName() + " where a " + what + " needs a Point");
  double x = point->getX(), y = point->getY();
  if (!std::isfinite(x) || !std::isfinite(y))
    throw GeoError(ErrorCode::invalid_data, at(feature), "has a NaN or infinite coordinate");
  if (!to_wgs84_->Transform(1, &x, &y))
    throw GeoError(ErrorCode::invalid_data, at(feature),
                   "has coordinates outside what its CRS can express");
  check_lon_lat(feature, x, y);
  return {x, y};
}

std::vector<Polygon> LayerReader::polygons(const OGRFeature& feature, bool repair,
                                           std::vector<std::string>& warnings) const {
  const OGRGeometry* geometry = feature.GetGeometryRef();
  if (!geometry || geometry->IsEmpty())
    throw GeoError(ErrorCode::invalid_data, at(feature),
                   "has no geometry (a region needs a Polygon)");
  const auto type = wkbFlatten(geometry->getGeometryType());
  if (type != wkbPolygon && type != wkbMultiPolygon)
    throw GeoError(ErrorCode::invalid_data, at(feature),
                   std::string("is a ") + geometry->getGeometryName() +
                       " where a region needs a Polygon or MultiPolygon");
  // GEOS's validity check is quadratic in the worst case: bound the vertices first.
  const std::size_t points = count_points(*geometry);
  if (points > max_polygon_points_)
    throw GeoError(ErrorCode::too_big, at(feature),
                   "has " + std::to_string(points) + " vertices; a region may have at most " +
                       std::to_string(max_polygon_points_));
  std::unique_ptr<OGRGeometry> copy(geometry->clone());
  if (copy->transform(to_wgs84_.get()) != OGRERR_NONE)
    throw GeoError(ErrorCode::invalid_data, at(feature),
                   "has coordinates outside what its CRS can express");
  OGREnvelope envelope;
  copy->getEnvelope(&envelope);
  check_lon_lat(feature, envelope.MinX, envelope.MinY);
  check_lon_lat(feature, envelope.MaxX, envelope.MaxY);
  ErrorCapture capture;
  if (!copy->IsValid()) {
    const auto notes = capture.warnings();
    const std::string why = notes.empty() ? "" : " (" + notes.back() + ")";
    if (!repair)
      throw GeoError(ErrorCode::invalid_data, at(feature), "is an invalid polygon" + why);
    std::unique_ptr<OGRGeometry> valid(copy->MakeValid());
    std::vector<Polygon> repaired = valid ? detail::polygons_of(*valid) : std::vector<Polygon>{};
    if (repaired.empty())
      throw GeoError(ErrorCode::invalid_data, at(feature),
                     "is an invalid polygon that MakeValid could not repair" + why);
    warnings.push_back(describe(at(feature)) + ": invalid polygon" + why +
                       " repaired with MakeValid");
    return repaired;
  }
  return detail::polygons_of(*copy);
}

void LayerReader::check_lon_lat(const OGRFeature& feature, double lon, double lat) const {
  if (!std::isfinite(lon) || !std::isfinite(lat))
    throw GeoError(ErrorCode::invalid_data, at(feature), "has a NaN or infinite coordinate");
  if (lon < -180 || lon > 180 || lat < -90 || lat > 90)
    throw GeoError(ErrorCode::invalid_data, at(feature),
                   "has a position outside the world (longitude " + std::to_string(lon) +
                       ", latitude " + std::to_string(lat) + "); is the CRS right?");
}

std::size_t LayerReader::count_points(const OGRGeometry& geometry) {
  const auto type = wkbFlatten(geometry.getGeometryType());
  if (type == wkbPolygon) {
    const OGRPolygon& polygon = *geometry.toPolygon();
    std::size_t points = 0;
    for (const OGRLinearRing* ring : polygon)
      points += static_cast<std::size_t>(ring->getNumPoints());
    return points;
  }
  std::size_t points = 0;
  if (type == wkbMultiPolygon || type == wkbGeometryCollection)
    for (const OGRGeometry* part : *geometry.toGeometryCollection())
      points += count_points(*part);
  return points;
}

}  // namespace sunroute::geo::detail
