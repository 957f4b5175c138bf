#include "geo/import.hpp"

#include <filesystem>
#include <set>

#include "core/model.hpp"
#include "geo/clock.hpp"
#include "geo/field_names.hpp"
#include "geo/gdal_support.hpp"
#include "geo/import_watchdog.hpp"
#include "geo/layer_reader.hpp"
#include "geo/text.hpp"

namespace sunroute::geo {
namespace {

using detail::default_names;
using detail::ErrorCapture;
using detail::ImportWatchdog;
using detail::LayerReader;

// The vector drivers an import may use, chosen by file name: nothing else is ever tried.
struct Format {
  const char* driver;
  const char* fallback;      // a second driver for the same files, or nullptr
  bool wgs84_by_definition;  // GeoJSON (RFC 7946), KML and CSV lon/lat are WGS84 when unsaid
};
std::optional<Format> format_for(const std::string& path) {
  const std::string name = lower(path);
  if (name.ends_with(".geojson") || name.ends_with(".json"))
    return Format{"GeoJSON", nullptr, true};
  if (name.ends_with(".shp") || name.ends_with(".zip"))
    return Format{"ESRI Shapefile", nullptr, false};
  if (name.ends_with(".gpkg")) return Format{"GPKG", nullptr, false};
  if (name.ends_with(".csv")) return Format{"CSV", nullptr, true};
  if (name.ends_with(".kml")) return Format{"LIBKML", "KML", true};  // LIBKML reads ExtendedData
  return std::nullopt;
}

// Local paths only: anything GDAL would treat as a virtual or remote file system is refused.
void check_local_path(const std::string& path, const Location& where) {
  const std::string name = lower(path);
  if (name.rfind("/vsi", 0) == 0 || name.find("://") != std::string::npos ||
      name.find(":/") != std::string::npos)
    throw GeoError(ErrorCode::io_error, where,
                   "only local files can be imported (no /vsi paths or URLs)");
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw GeoError(ErrorCode::io_error, where, "no such file");
}

// Guesses what a layer holds from its name, then from its geometry type.
std::optional<LayerRole> role_of(OGRLayer& layer, const FieldMapping& mapping) {
  const std::string name = layer.GetName();
  for (const auto& [mapped, role] : mapping.layers)
    if (lower(mapped) == lower(name)) return role;
  const std::string key = lower(name);
  if (key.find("store") != std::string::npos || key.find("shop") != std::string::npos)
    return LayerRole::stores;
  if (key.find("region") != std::string::npos) return LayerRole::regions;
  if (key.find("place") != std::string::npos || key.find("landing") != std::string::npos)
    return LayerRole::places;
  const auto type = wkbFlatten(layer.GetGeomType());
  if (type == wkbPolygon || type == wkbMultiPolygon) return LayerRole::regions;
  if (type == wkbPoint || type == wkbMultiPoint) return LayerRole::places;
  return std::nullopt;
}

struct Importer {
  const ImportOptions& options;
  ImportWatchdog& watchdog;
  ImportResult result;
  std::size_t features = 0;
  std::set<std::string> data_time_zones;
  Location reading;  // the file and layer being read, for the deadline's error

  // Whatever GDAL or a check said once the deadline passed (or the import was cancelled), the
  // answer is the deadline's, naming the file and layer being read.
  void read_file(const std::string& path, const std::string& shown) {
    reading = {shown, "", -1, ""};
    try {
      read_file_checked(path, shown);
    } catch (const GeoError&) {
      watchdog.check(reading);
      throw;
    }
    watchdog.check(reading);
  }

  void read_file_checked(const std::string& path, const std::string& shown) {
    Location where{shown, "", -1, ""};
    check_local_path(path, where);
    std::error_code error;
    const auto bytes = std::filesystem::file_size(path, error);
    if (!error && bytes > options.max_file_bytes)
      throw GeoError(ErrorCode::too_big, where,
                     "is " + std::to_string(bytes) + " bytes; at most " +
                         std::to_string(options.max_file_bytes) + " are read");
    const auto format = format_for(path);
    if (!format)
      throw GeoError(ErrorCode::io_error, where,
                     "unsupported file type (GeoJSON, Shapefile, zipped Shapefile, GeoPackage, "
                     "CSV or KML)");
    std::string open_path = path;
    if (lower(path).ends_with(".zip"))
      open_path = "/vsizip/" + std::filesystem::absolute(path).string();
    const char* drivers[] = {format->driver, format->fallback, nullptr};
    std::vector<std::string> open_options;
    if (std::string(format->driver) == "CSV") {
      auto names = [&](const char* key) {
        if (auto mapped = options.mapping.fields.find(key); mapped != options.mapping.fields.end())
          return mapped->second;
        std::string joined;
        for (const auto& name : default_names().at(key))
          joined += (joined.empty() ? "" : ",") + name;
        return joined;
      };
      open_options = {"X_POSSIBLE_NAMES=" + names("lon"), "Y_POSSIBLE_NAMES=" + names("lat"),
                      "KEEP_GEOM_COLUMNS=YES"};  // all text: ids keep leading zeros
    }
    std::vector<const char*> option_pointers;
    for (const auto& option : open_options)
      option_pointers.push_back(option.c_str());
    option_pointers.push_back(nullptr);

    // GDAL's open cannot be interrupted (there is no dataset yet): a GeoPackage whose metadata
    // are views that never end is refused before it.
    if (std::string(format->driver) == "GPKG")
      detail::check_geopackage_tables(path, where, watchdog);
    watchdog.check(where);
    ErrorCapture capture;
    GDALDatasetUniquePtr dataset(GDALDataset::Open(open_path.c_str(),
                                                   GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers,
                                                   option_pointers.data(), nullptr));
    if (!dataset) {
      const std::string why = capture.last_error();
      throw GeoError(
          ErrorCode::io_error, where,
          std::string("cannot be read as ") + format->driver + (why.empty() ? "" : ": " + why));
    }
    // From here on the deadline interrupts the dataset's SQL (destroyed before the dataset).
    const ImportWatchdog::Watch watch(watchdog, dataset.get());
    // A file that names a remote resource (a GeoJSON "crs" link, say) was not fetched: it is
    // refused rather than read without what it asked for.
    if (capture.last_error().find("network access is off") != std::string::npos)
      throw GeoError(
          ErrorCode::invalid_data, where,
          "refers to a remote resource, and network access is off: " + capture.last_error());
    // A CRS that GDAL refused to resolve (a GeoJSON "crs" that names a file or a /vsi path:
    // "Cannot import /etc/passwd due to ALLOW_FILE_ACCESS=NO") leaves the layer in WGS 84 with
    // only a logged error: refused too, since the coordinates may be in something else.
    if (capture.last_error().rfind("Cannot import ", 0) == 0)
      throw GeoError(ErrorCode::invalid_data, Location{where.file, "", -1, "crs"},
                     "names a CRS that cannot be used (" + capture.last_error() +
                         "): give it as EPSG:code, or leave it out for WGS 84");
    if (dataset->GetLayerCount() == 0)
      throw GeoError(ErrorCode::invalid_data, where, "holds no vector layer");
    for (OGRLayer* layer : dataset->GetLayers())
      read_layer(*layer, *format, where, *dataset);
  }

  OGRSpatialReference source_crs(OGRLayer& layer, const Format& format, const Location& where) {
    // A GeoPackage's "Undefined geographic/Cartesian SRS" (srs_id 0 and -1) says nothing.
    const OGRSpatialReference* declared = layer.GetSpatialRef();
    const bool undefined =
        declared &&
        (declared->IsEmpty() ||
         std::string(declared->GetName() ? declared->GetName() : "").rfind("Undefined", 0) == 0);
    if (declared && !undefined) return *declared;
    if (!options.source_crs.empty()) {
      OGRSpatialReference srs;
      // Limited: no file or network access from the option's text (no "+nadgrids=/etc/...").
      if (srs.SetFromUserInput(options.source_crs.c_str(),
                               OGRSpatialReference::SET_FROM_USER_INPUT_LIMITATIONS_get()) !=
          OGRERR_NONE)
        throw GeoError(ErrorCode::invalid_argument, {},
                       "--source-crs \"" + options.source_crs + "\" is not a CRS");
      return srs;
    }
    if (format.wgs84_by_definition) return detail::wgs84();
    throw GeoError(ErrorCode::invalid_data, where,
                   "has no CRS (a Shapefile needs its .prj file, a GeoPackage layer an SRS); "
                   "give the CRS with --source-crs");
  }

  void count_feature(const Location& where) {
    if (++features > options.max_features)
      throw GeoError(ErrorCode::too_big, where,
                     "more than " + std::to_string(options.max_features) + " features");
  }

  void read_layer(OGRLayer& layer, const Format& format, const Location& file,
                  GDALDataset& dataset) {
    Location where = file;
    where.layer = detail::utf8_name(layer.GetName());
    reading = where;
    const auto role = role_of(layer, options.mapping);
    if (!role)
      throw GeoError(ErrorCode::invalid_data, where,
                     "cannot tell whether it holds landing places, stores or regions; say so "
                     "with --mapping layer:" +
                         where.layer + "=places|stores|regions|ignore");
    LayerSummary summary{file.file, where.layer, dataset.GetDriver()->GetDescription(),
                         *role,     0,           ""};
    if (*role == LayerRole::ignore) {
      result.layers.push_back(summary);
      return;
    }
    const OGRSpatialReference source = source_crs(layer, format, where);
    summary.crs = detail::utf8_name(source.GetName());
    LayerReader reader(layer, where, options.mapping, source, options.max_polygon_points);
    // A mapped field that neither this layer nor the defaults supply is likely a typo.
    for (const auto& key : {"id", "rho"}) {
      const auto mapped = options.mapping.fields.find(key);
      if (mapped != options.mapping.fields.end() && reader.field(key) < 0 &&
          !(std::string(key) == "id" && reader.id_is_fid()) && *role == LayerRole::places)
        throw GeoError(ErrorCode::invalid_argument, where,
                       "the mapping names field \"" + mapped->second + "\" for " + key +
                           ", which this layer does not have");
    }
    layer.ResetReading();
    ErrorCapture capture;
    for (auto& feature : layer) {
      watchdog.check(where);
      count_feature(where);
      ++summary.features;
      if (*role == LayerRole::places) read_place(reader, *feature);
      if (*role == LayerRole::stores) read_store(reader, *feature);
      if (*role == LayerRole::regions) read_region(reader, *feature);
    }
    watchdog.check(where);  // an interrupted read ends like the layer's end, with an error
    if (!capture.last_error().empty())
      throw GeoError(ErrorCode::invalid_data, where, "reading failed: " + capture.last_error());
    result.layers.push_back(summary);
  }

  double rho(const LayerReader& reader, const OGRFeature& feature, std::optional<double> fallback) {
    auto value = reader.number(feature, "rho");
    if (!value) value = fallback;
    if (!value)
      throw GeoError(ErrorCode::invalid_data, reader.at(feature, "rho"),
                     "has no charging efficiency (rho); give one, or a default with "
                     "--default-rho");
    if (!rho_in_range(*value))  // the solvers' range (core/model.hpp)
      throw GeoError(
          ErrorCode::invalid_data, reader.at(feature, "rho"),
          std::string("rho must be in ") + kRhoRange + ", not " + std::to_string(*value));
    return *value;
  }

  void read_place(const LayerReader& reader, const OGRFeature& feature) {
    LandingPlace place;
    place.id = reader.id(feature);
    place.name = reader.text(feature, "name").value_or("");
    place.position = reader.point(feature, "landing place");
    place.rho = rho(reader, feature, options.default_rho);
    place.capacity = reader.integer(feature, "capacity", 1, 1000).value_or(1);
    place.store_id = reader.text(feature, "store_id").value_or("");
    const auto from = reader.time_text(feature, "closed_from");
    const auto to = reader.time_text(feature, "closed_to");
    if (from.has_value() != to.has_value())
      throw GeoError(ErrorCode::invalid_data,
                     reader.at(feature, from ? "closed_to" : "closed_from"),
                     "a closure needs both closed_from and closed_to");
    PendingPlace pending{std::move(place), reader.at(feature, "id"), {}};
    // Times without an offset are wall times of the map's zone, known only after all files.
    if (from)
      pending.closures.push_back(
          {{*from, reader.at(feature, "closed_from")}, {*to, reader.at(feature, "closed_to")}});
    pending_places.push_back(std::move(pending));
  }

  void read_store(const LayerReader& reader, const OGRFeature& feature) {
    Store store;
    store.id = reader.id(feature);
    store.name = reader.text(feature, "name").value_or("");
    store.position = reader.point(feature, "store");
    store.rho = rho(reader, feature, options.default_rho.value_or(1.0));
    store.fleet_size = reader.integer(feature, "fleet_size", 0, 100000).value_or(1);
    if (auto zone = reader.text(feature, "time_zone")) data_time_zones.insert(*zone);
    pending_stores.push_back({std::move(store), reader.at(feature, "id")});
  }

  void read_region(const LayerReader& reader, const OGRFeature& feature) {
    Region region;
    const auto store = reader.text(feature, "store_id");
    if (!store)
      throw GeoError(ErrorCode::invalid_data, reader.at(feature, "store_id"),
                     "a region needs the id of its store");
    region.store_id = *store;
    region.polygons = reader.polygons(feature, options.repair_polygons, result.map.warnings);
    pending_regions.push_back({std::move(region), reader.at(feature, "store_id")});
  }

  // Cross-file checks: unique ids, regions and places naming stores that exist, the time zone.
  void finish() {
    std::set<std::string> ids;
    auto unique = [&ids](const std::string& id, const Location& where) {
      if (!ids.insert(id).second)
        throw GeoError(ErrorCode::duplicate_id, where, "duplicate id \"" + id + "\"");
    };
    for (auto& [store, where] : pending_stores)
      unique(store.id, where);
    for (auto& pending : pending_places)
      unique(pending.place.id, pending.where);
    std::set<std::string> store_ids;
    for (auto& [store, where] : pending_stores)
      store_ids.insert(store.id);
    for (auto& [region, where] : pending_regions)
      if (!store_ids.count(region.store_id))
        throw GeoError(ErrorCode::invalid_data, where,
                       "names store \"" + region.store_id + "\", which no stores layer has");
    for (auto& pending : pending_places) {
      Location field = pending.where;
      field.field = "store_id";
      if (!pending.place.store_id.empty() && !store_ids.count(pending.place.store_id))
        throw GeoError(ErrorCode::invalid_data, field,
                       "names store \"" + pending.place.store_id + "\", which no stores layer has");
    }

    GeoMap& map = result.map;
    if (!options.time_zone.empty()) {
      check_time_zone(options.time_zone);
      map.time_zone = options.time_zone;
    } else if (data_time_zones.size() == 1) {
      map.time_zone = *data_time_zones.begin();
      check_time_zone(map.time_zone);
    } else if (data_time_zones.size() > 1) {
      throw GeoError(ErrorCode::invalid_data, {},
                     "the stores name " + std::to_string(data_time_zones.size()) +
                         " different time zones; give one with --time-zone");
    } else {
      map.time_zone = "UTC";
      map.warnings.push_back("no time zone in the data or options: times are UTC");
    }
    for (auto& [place, where, closures] : pending_places) {
      for (const auto& [from, to] : closures) {
        ClosedInterval closed{time_at(from, map.time_zone), time_at(to, map.time_zone)};
        if (!(closed.to_utc_s > closed.from_utc_s))
          throw GeoError(ErrorCode::invalid_data, to.second,
                         "the closure must end after it starts");
        place.closed.push_back(closed);
      }
      map.places.push_back(std::move(place));
    }
    for (auto& [store, where] : pending_stores)
      map.stores.push_back(std::move(store));
    for (auto& [region, where] : pending_regions)
      map.regions.push_back(std::move(region));
    if (map.places.empty() && map.stores.empty())
      throw GeoError(ErrorCode::invalid_data, {}, "no landing places or stores in the files");
  }

  static UtcSeconds time_at(const std::pair<std::string, Location>& text, const std::string& zone) {
    try {
      return parse_iso8601(text.first, zone);
    } catch (const GeoError& error) {
      throw GeoError(ErrorCode::invalid_data, text.second, error.what());
    }
  }

  using TimeText = std::pair<std::string, Location>;
  struct PendingPlace {
    LandingPlace place;
    Location where;
    std::vector<std::pair<TimeText, TimeText>> closures;
  };
  std::vector<PendingPlace> pending_places;
  std::vector<std::pair<Store, Location>> pending_stores;
  std::vector<std::pair<Region, Location>> pending_regions;
};

}  // namespace

ImportResult import_map(const std::vector<std::string>& paths, const ImportOptions& options,
                        const std::vector<std::string>& names) {
  detail::ensure_gdal();
  if (paths.empty()) throw GeoError(ErrorCode::invalid_argument, {}, "no files to import");
  if (options.timeout.count() <= 0)
    throw GeoError(ErrorCode::invalid_argument, {}, "the import's time limit must be positive");
  ImportWatchdog watchdog(options.timeout, options.cancel);
  Importer importer{options, watchdog, {}, 0, {}, {}, {}, {}, {}};
  for (std::size_t i = 0; i < paths.size(); ++i)
    importer.read_file(paths[i], i < names.size() ? names[i] : paths[i]);
  importer.finish();
  if (importer.result.map.name.empty())
    importer.result.map.name = std::filesystem::path(names.empty() ? paths[0] : names[0]).stem();
  return std::move(importer.result);
}

}  // namespace sunroute::geo
