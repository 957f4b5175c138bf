#pragma once
// Writing features through GDAL: GeoJSON (RFC 7946), GeoPackage, KML, GPX and zipped Shapefile.
// A FeatureLayer is a plain table of WGS84 geometries and typed values, so that routes and map
// layers are described once and every format is written by the same code.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "geo/clock.hpp"
#include "geo/geo_map.hpp"

namespace sunroute::geo {

enum class FieldType { string, integer, real, date_time };
struct FieldDef {
  std::string name;  // at most 10 characters, so that Shapefiles keep it whole
  FieldType type;
};

struct UtcTime {
  UtcSeconds seconds = 0;
};
using FieldValue = std::variant<std::monostate, std::string, long long, double, UtcTime>;

// A layer of mixed kinds (GeoJSON only) has features of several of the others.
enum class GeometryKind { point, line, polygon, mixed };
struct Geometry {
  LonLat point;                   // kind point
  std::vector<LonLat> line;       // kind line
  std::vector<Polygon> polygons;  // kind polygon (a multipolygon)
};

struct Feature {
  GeometryKind kind = GeometryKind::point;  // point, line or polygon
  Geometry geometry;
  std::vector<FieldValue> values;  // one per field of the layer
};

struct FeatureLayer {
  std::string name;
  GeometryKind kind = GeometryKind::point;
  std::vector<FieldDef> fields;
  std::vector<Feature> features;
  // Fields that GPX and KML show as a feature's name and time ("" = none).
  std::string label_field;
  std::string time_field;
};

enum class ExportFormat { geojson, gpkg, kml, gpx, shp };
std::optional<ExportFormat> export_format(std::string_view name);  // "geojson", "gpkg", ...
std::string_view to_string(ExportFormat format);
std::string_view media_type(ExportFormat format);
std::string_view file_extension(ExportFormat format);  // ".geojson", ".gpkg", ".kml", ".gpx",
                                                       // ".shp.zip"

// What a file says about itself, where its format has a place for it: KML's top container
// (<name>, <description>), each GeoPackage layer's description in gpkg_contents and the
// `metadata` as the dataset's metadata items (gpkg_metadata), GPX's <desc> of every route and
// waypoint (GPX 1.1 has no file-level element GDAL 3.6 writes). GeoJSON and Shapefiles: nothing.
struct DatasetInfo {
  std::string name;
  std::string description;
  std::vector<std::pair<std::string, std::string>> metadata;  // key, value
};

// The bytes of a file holding `layers` in `format`. GeoJSON holds one FeatureCollection: give it
// one layer (merge_layers makes one of several). GPX takes at most one point and one line layer.
// Throws GeoError(io_error) with GDAL's message if GDAL cannot write it.
std::string write_layers(const std::vector<FeatureLayer>& layers, ExportFormat format,
                         const DatasetInfo& info = {});

// Where write_geojson wrote each feature: its text is [begin, end) of the output, and its
// coordinates, as written (7 decimals), span `box` (west, south, east, north; none without any).
struct WrittenFeature {
  std::size_t begin = 0, end = 0;
  std::optional<std::array<double, 4>> box;
};

// One layer as an RFC 7946 FeatureCollection (longitude, latitude in WGS84, at most 7
// decimals, no crs member, exterior rings counterclockwise; date-times as ISO 8601 UTC).
// `members` is extra JSON members for the collection, e.g. R"("totals":{...})", or "".
// write_layers(..., ExportFormat::geojson) is this. With `written`, one entry per feature.
std::string write_geojson(const FeatureLayer& layer, std::string_view members = "",
                          std::vector<WrittenFeature>* written = nullptr);

// A route's feature as the store indexes it for the OGC API's route layers (route_features):
// the feature's own text, its kind ("leg", "stop") and seq, its box as written and its time
// span as written (whole UTC seconds; none unless both start_time and end_time are set).
struct IndexedFeature {
  std::size_t position = 0;  // in the route's FeatureCollection
  std::string kind;
  long long seq = 0;
  std::optional<std::array<double, 4>> box;
  std::optional<std::pair<UtcSeconds, UtcSeconds>> span;
  std::string json;
};

// The features of a GeoJSON FeatureCollection read back through GDAL, with GDAL's field types
// (ISO 8601 strings become date_time). Throws GeoError(invalid_data) if GDAL cannot read it.
FeatureLayer read_geojson(std::string_view text, const std::string& name);

// The features of `layer` whose `field` holds one of the `names` keys, as one layer per value
// (named by the map's value), each with only the fields its features use. Geometry kinds come
// from the features.
std::vector<FeatureLayer> split_layer(
    const FeatureLayer& layer, const std::string& field,
    const std::vector<std::pair<std::string, std::string>>& names);

// One layer with the union of the fields of `layers` (by name; the first type wins) and all
// their features, for formats that hold one mixed layer (GeoJSON).
FeatureLayer merge_layers(const std::vector<FeatureLayer>& layers, const std::string& name);

}  // namespace sunroute::geo
