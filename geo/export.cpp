#include "geo/export.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>

#include <cpl_vsi.h>

#include "geo/gdal_support.hpp"

namespace sunroute::geo {
namespace {

struct FormatInfo {
  ExportFormat format;
  std::string_view name, driver, extension, media_type;
};
constexpr FormatInfo kFormats[] = {
    {ExportFormat::geojson, "geojson", "GeoJSON", ".geojson", "application/geo+json"},
    {ExportFormat::gpkg, "gpkg", "GPKG", ".gpkg", "application/geopackage+sqlite3"},
    {ExportFormat::kml, "kml", "LIBKML", ".kml", "application/vnd.google-earth.kml+xml"},
    {ExportFormat::gpx, "gpx", "GPX", ".gpx", "application/gpx+xml"},
    {ExportFormat::shp, "shp", "ESRI Shapefile", ".shp.zip", "application/zip"},
};
const FormatInfo& info(ExportFormat format) {
  for (const FormatInfo& entry : kFormats)
    if (entry.format == format) return entry;
  return kFormats[0];
}

// Where a field's date-times are stored as such; elsewhere they are written as ISO 8601 text.
// GPX has one date-time, a waypoint's <time>: its extension fields would hold GDAL's own
// "2026/06/21 15:00:00+00" spelling, which readers take for text.
bool native_date_time(ExportFormat format, const std::string& field) {
  return format == ExportFormat::geojson || format == ExportFormat::gpkg ||
         (format == ExportFormat::gpx && field == "time");
}

OGRFieldType ogr_type(const FieldDef& field, ExportFormat format) {
  switch (field.type) {
    case FieldType::string:
      return OFTString;
    case FieldType::integer:
      return OFTInteger;  // counts and sequence numbers: 32 bits do
    case FieldType::real:
      return OFTReal;
    case FieldType::date_time:
      return native_date_time(format, field.name) ? OFTDateTime : OFTString;
  }
  return OFTString;
}

OGRwkbGeometryType ogr_type(GeometryKind kind) {
  switch (kind) {
    case GeometryKind::point:
      return wkbPoint;
    case GeometryKind::line:
      return wkbLineString;
    case GeometryKind::polygon:
      return wkbMultiPolygon;
    case GeometryKind::mixed:
      return wkbUnknown;
  }
  return wkbUnknown;
}

std::unique_ptr<OGRGeometry> ogr_geometry(const Geometry& geometry, GeometryKind kind) {
  switch (kind) {
    case GeometryKind::point:
      return std::make_unique<OGRPoint>(geometry.point.lon, geometry.point.lat);
    case GeometryKind::line: {
      auto line = std::make_unique<OGRLineString>();
      for (const LonLat& p : geometry.line)
        line->addPoint(p.lon, p.lat);
      return line;
    }
    case GeometryKind::polygon:
      return detail::to_ogr(geometry.polygons);
    case GeometryKind::mixed:
      break;
  }
  return nullptr;
}

void set_time(OGRFeature& feature, int index, UtcSeconds seconds) {
  using namespace std::chrono;
  const auto whole = sys_seconds(std::chrono::seconds(std::llround(seconds)));
  const auto day = floor<days>(whole);
  const year_month_day date(day);
  const hh_mm_ss clock(whole - day);
  feature.SetField(index, static_cast<int>(date.year()), static_cast<int>(unsigned(date.month())),
                   static_cast<int>(unsigned(date.day())), static_cast<int>(clock.hours().count()),
                   static_cast<int>(clock.minutes().count()),
                   static_cast<float>(clock.seconds().count()), 100);  // 100 = UTC
}

void set_value(OGRFeature& feature, int index, const FieldValue& value) {
  if (index < 0) return;
  if (const auto* text = std::get_if<std::string>(&value)) feature.SetField(index, text->c_str());
  if (const auto* integer = std::get_if<long long>(&value))
    feature.SetField(index, static_cast<GIntBig>(*integer));
  if (const auto* real = std::get_if<double>(&value)) feature.SetField(index, *real);
  if (const auto* time = std::get_if<UtcTime>(&value)) {
    if (feature.GetFieldDefnRef(index)->GetType() == OFTDateTime)
      set_time(feature, index, time->seconds);
    else
      feature.SetField(index, format_iso8601_utc(time->seconds).c_str());
  }
}

int field_index(const FeatureLayer& layer, const std::string& name) {
  for (std::size_t i = 0; i < layer.fields.size(); ++i)
    if (layer.fields[i].name == name) return static_cast<int>(i);
  return -1;
}

// A fresh /vsimem/ directory per call, removed on scope exit: exports never touch the disk.
class MemoryDirectory {
 public:
  MemoryDirectory() {
    static std::atomic<unsigned long> counter{0};
    path_ = "/vsimem/sunroute-export-" + std::to_string(++counter);
    VSIMkdir(path_.c_str(), 0755);
  }
  ~MemoryDirectory() { VSIRmdirRecursive(path_.c_str()); }
  MemoryDirectory(const MemoryDirectory&) = delete;
  MemoryDirectory& operator=(const MemoryDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

[[noreturn]] void fail(const std::string& what, const detail::ErrorCapture& capture) {
  const std::string why = capture.last_error();
  throw GeoError(ErrorCode::io_error, {}, what + (why.empty() ? "" : ": " + why));
}

void write_layer(GDALDataset& dataset, const FeatureLayer& layer, ExportFormat format,
                 const DatasetInfo& info, const detail::ErrorCapture& capture) {
  OGRSpatialReference wgs84 = detail::wgs84();  // GDAL 3.6 takes it non-const
  std::vector<std::string> options;
  if (format == ExportFormat::shp) options = {"ENCODING=UTF-8"};
  if (format == ExportFormat::gpkg && !info.description.empty())
    options.push_back("DESCRIPTION=" + info.description);
  std::vector<const char*> pointers;
  for (const auto& option : options)
    pointers.push_back(option.c_str());
  pointers.push_back(nullptr);
  // GPX names its layers by geometry (waypoints, routes); the others keep ours.
  OGRLayer* out = dataset.CreateLayer(layer.name.c_str(), &wgs84, ogr_type(layer.kind),
                                      const_cast<char**>(pointers.data()));
  if (!out) fail("cannot create layer " + layer.name, capture);

  // GPX and KML show a feature's "name" (and GPX its "time"): filled from the label fields.
  const bool named = format == ExportFormat::gpx || format == ExportFormat::kml;
  const int label = named ? field_index(layer, layer.label_field) : -1;
  const int time = format == ExportFormat::gpx && layer.kind == GeometryKind::point
                       ? field_index(layer, layer.time_field)
                       : -1;
  std::vector<FieldDef> fields = layer.fields;
  if (label >= 0) fields.push_back({"name", FieldType::string});
  if (time >= 0) fields.push_back({"time", FieldType::date_time});
  const bool described = format == ExportFormat::gpx && !info.description.empty();
  if (described) fields.push_back({"desc", FieldType::string});
  // Where each of `fields` is in the written layer: GPX layers come with fields of their own
  // (name, time, ...), and Shapefiles cut names to 10 characters, so look up after creating.
  std::vector<int> index;
  for (const FieldDef& field : fields) {
    int at = out->GetLayerDefn()->GetFieldIndex(field.name.c_str());
    if (at < 0) {
      OGRFieldDefn definition(field.name.c_str(), ogr_type(field, format));
      if (out->CreateField(&definition) != OGRERR_NONE)
        fail("cannot create field " + field.name + " in layer " + layer.name, capture);
      at = out->GetLayerDefn()->GetFieldCount() - 1;
    }
    index.push_back(at);
  }
  const OGRFeatureDefn* definition = out->GetLayerDefn();
  for (const Feature& feature : layer.features) {
    OGRFeatureUniquePtr ogr(OGRFeature::CreateFeature(const_cast<OGRFeatureDefn*>(definition)));
    for (std::size_t i = 0; i < layer.fields.size() && i < feature.values.size(); ++i)
      set_value(*ogr, index[i], feature.values[i]);
    std::size_t extra = layer.fields.size();
    if (label >= 0) set_value(*ogr, index[extra++], feature.values[label]);
    if (time >= 0) set_value(*ogr, index[extra++], feature.values[time]);
    if (described) set_value(*ogr, index[extra++], FieldValue{info.description});
    ogr->SetGeometryDirectly(ogr_geometry(feature.geometry, feature.kind).release());
    if (out->CreateFeature(ogr.get()) != OGRERR_NONE)
      fail("cannot write a feature of layer " + layer.name, capture);
  }
}

}  // namespace

std::optional<ExportFormat> export_format(std::string_view name) {
  for (const FormatInfo& entry : kFormats)
    if (entry.name == name) return entry.format;
  return std::nullopt;
}
std::string_view to_string(ExportFormat format) {
  return info(format).name;
}
std::string_view media_type(ExportFormat format) {
  return info(format).media_type;
}
std::string_view file_extension(ExportFormat format) {
  return info(format).extension;
}

std::string write_layers(const std::vector<FeatureLayer>& layers, ExportFormat format,
                         const DatasetInfo& about) {
  if (format == ExportFormat::geojson) {
    if (layers.size() != 1)
      throw GeoError(ErrorCode::io_error, {}, "a GeoJSON file holds exactly one layer");
    return write_geojson(layers.front());
  }
  detail::ensure_gdal();
  detail::ErrorCapture capture;
  const FormatInfo& entry = info(format);
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(std::string(entry.driver).c_str());
  if (!driver) fail("GDAL has no " + std::string(entry.driver) + " driver", capture);
  const MemoryDirectory directory;
  const std::string path = directory.path() + "/" +
                           (layers.empty() ? std::string("export") : layers.front().name) +
                           std::string(entry.extension);
  std::vector<std::string> option_text;
  if (format == ExportFormat::gpx) option_text.push_back("GPX_USE_EXTENSIONS=YES");
  if (format == ExportFormat::kml) {
    if (!about.name.empty()) option_text.push_back("NAME=" + about.name);
    if (!about.description.empty()) option_text.push_back("DESCRIPTION=" + about.description);
  }
  std::vector<const char*> options;
  for (const std::string& option : option_text)
    options.push_back(option.c_str());
  options.push_back(nullptr);
  {
    GDALDatasetUniquePtr dataset(
        driver->Create(path.c_str(), 0, 0, 0, GDT_Unknown, const_cast<char**>(options.data())));
    if (!dataset) fail("cannot create a " + std::string(entry.driver) + " file", capture);
    // GPX wants its waypoints before its routes.
    std::vector<const FeatureLayer*> order;
    for (const FeatureLayer& layer : layers)
      order.push_back(&layer);
    if (format == ExportFormat::gpx)
      std::stable_partition(order.begin(), order.end(), [](const FeatureLayer* layer) {
        return layer->kind == GeometryKind::point;
      });
    for (const FeatureLayer* layer : order)
      write_layer(*dataset, *layer, format, about, capture);
    if (format == ExportFormat::gpkg)
      for (const auto& [key, value] : about.metadata)
        if (dataset->SetMetadataItem(key.c_str(), value.c_str()) != CE_None)
          fail("cannot write the metadata item " + key, capture);
    dataset.reset();  // closing flushes: its failures show up in the capture
    if (!capture.last_error().empty()) fail("cannot finish the file", capture);
  }
  vsi_l_offset size = 0;
  GByte* bytes = VSIGetMemFileBuffer(path.c_str(), &size, FALSE);
  if (!bytes) fail("GDAL wrote no file", capture);
  return std::string(reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(size));
}

namespace {

FieldType field_type(OGRFieldType type) {
  switch (type) {
    case OFTInteger:
    case OFTInteger64:
      return FieldType::integer;
    case OFTReal:
      return FieldType::real;
    case OFTDateTime:
      return FieldType::date_time;
    default:
      return FieldType::string;
  }
}

FieldValue field_value(const OGRFeature& feature, int index, FieldType type) {
  if (!feature.IsFieldSetAndNotNull(index)) return std::monostate{};
  switch (type) {
    case FieldType::integer:
      return static_cast<long long>(feature.GetFieldAsInteger64(index));
    case FieldType::real:
      return feature.GetFieldAsDouble(index);
    case FieldType::string:
      return std::string(feature.GetFieldAsString(index));
    case FieldType::date_time: {
      int year, month, day, hour, minute, zone;
      float second;
      feature.GetFieldAsDateTime(index, &year, &month, &day, &hour, &minute, &second, &zone);
      using namespace std::chrono;
      const auto date = sys_days(std::chrono::year(year) / month / day);
      const double offset_s = zone >= 100 ? (zone - 100) * 15 * 60.0 : 0.0;
      return UtcTime{static_cast<double>(date.time_since_epoch().count()) * 86400.0 +
                     hour * 3600.0 + minute * 60.0 + static_cast<double>(second) - offset_s};
    }
  }
  return std::monostate{};
}

Feature feature_of(const OGRFeature& ogr, const std::vector<FieldDef>& fields) {
  Feature feature;
  for (std::size_t i = 0; i < fields.size(); ++i)
    feature.values.push_back(field_value(ogr, static_cast<int>(i), fields[i].type));
  const OGRGeometry* geometry = ogr.GetGeometryRef();
  if (!geometry) return feature;
  switch (wkbFlatten(geometry->getGeometryType())) {
    case wkbPoint:
      feature.kind = GeometryKind::point;
      feature.geometry.point = {geometry->toPoint()->getX(), geometry->toPoint()->getY()};
      break;
    case wkbLineString:
      feature.kind = GeometryKind::line;
      for (const OGRPoint& p : *geometry->toLineString())
        feature.geometry.line.push_back({p.getX(), p.getY()});
      break;
    default:
      feature.kind = GeometryKind::polygon;
      feature.geometry.polygons = detail::polygons_of(*geometry);
  }
  return feature;
}

}  // namespace

FeatureLayer read_geojson(std::string_view text, const std::string& name) {
  detail::ensure_gdal();
  detail::ErrorCapture capture;
  const MemoryDirectory directory;
  const std::string path = directory.path() + "/" + name + ".geojson";
  VSILFILE* file =
      VSIFileFromMemBuffer(path.c_str(), reinterpret_cast<GByte*>(const_cast<char*>(text.data())),
                           text.size(), FALSE);  // GDAL reads it in place
  if (!file) fail("cannot read the GeoJSON", capture);
  VSIFCloseL(file);
  const char* drivers[] = {"GeoJSON", nullptr};
  GDALDatasetUniquePtr dataset(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY,
                                                 drivers, nullptr, nullptr));
  if (!dataset || dataset->GetLayerCount() != 1)
    throw GeoError(ErrorCode::invalid_data, {},
                   "not a GeoJSON FeatureCollection: " + capture.last_error());
  OGRLayer& source = *dataset->GetLayer(0);
  FeatureLayer layer;
  layer.name = name;
  layer.kind = GeometryKind::mixed;
  const OGRFeatureDefn* definition = source.GetLayerDefn();
  for (int i = 0; i < definition->GetFieldCount(); ++i)
    layer.fields.push_back({definition->GetFieldDefn(i)->GetNameRef(),
                            field_type(definition->GetFieldDefn(i)->GetType())});
  for (const auto& feature : source)
    layer.features.push_back(feature_of(*feature, layer.fields));
  return layer;
}

std::vector<FeatureLayer> split_layer(
    const FeatureLayer& layer, const std::string& field,
    const std::vector<std::pair<std::string, std::string>>& names) {
  const int key = field_index(layer, field);
  std::vector<FeatureLayer> out;
  for (const auto& [value, name] : names) {
    FeatureLayer part{name, GeometryKind::point, {}, {}, layer.label_field, layer.time_field};
    std::vector<bool> used(layer.fields.size(), false);
    std::vector<const Feature*> members;
    for (const Feature& feature : layer.features) {
      const auto* text = key >= 0 ? std::get_if<std::string>(&feature.values[key]) : nullptr;
      if (!text || *text != value) continue;
      members.push_back(&feature);
      part.kind = feature.kind;
      for (std::size_t i = 0; i < feature.values.size(); ++i)
        if (!std::holds_alternative<std::monostate>(feature.values[i])) used[i] = true;
    }
    for (std::size_t i = 0; i < layer.fields.size(); ++i)
      if (used[i]) part.fields.push_back(layer.fields[i]);
    for (const Feature* feature : members) {
      Feature copy{feature->kind, feature->geometry, {}};
      for (std::size_t i = 0; i < layer.fields.size(); ++i)
        if (used[i]) copy.values.push_back(feature->values[i]);
      part.features.push_back(std::move(copy));
    }
    out.push_back(std::move(part));
  }
  return out;
}

FeatureLayer merge_layers(const std::vector<FeatureLayer>& layers, const std::string& name) {
  FeatureLayer merged;
  merged.name = name;
  if (!layers.empty()) merged.kind = layers.front().kind;
  std::map<std::string, std::size_t> position;
  for (const FeatureLayer& layer : layers)
    for (const FieldDef& field : layer.fields)
      if (position.emplace(field.name, merged.fields.size()).second) merged.fields.push_back(field);
  for (const FeatureLayer& layer : layers) {
    if (layer.kind != merged.kind) merged.kind = GeometryKind::mixed;
    for (const Feature& feature : layer.features) {
      Feature copy{feature.kind, feature.geometry, std::vector<FieldValue>(merged.fields.size())};
      for (std::size_t i = 0; i < layer.fields.size() && i < feature.values.size(); ++i)
        copy.values[position.at(layer.fields[i].name)] = feature.values[i];
      merged.features.push_back(std::move(copy));
    }
  }
  if (!layers.empty()) {
    merged.label_field = layers.front().label_field;
    merged.time_field = layers.front().time_field;
  }
  return merged;
}

}  // namespace sunroute::geo
