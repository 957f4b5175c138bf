#pragma once
// Import of landing places, stores and service regions from OGR vector files: GeoJSON, ESRI
// Shapefile (plain or zipped), GeoPackage, CSV with lon/lat columns and KML. An import reads
// every file into memory and checks everything before it returns: it succeeds whole or throws a
// GeoError that names the file, layer, feature and field, and nothing is half-imported.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geo/geo_map.hpp"

namespace sunroute::geo {

// What a layer holds.
enum class LayerRole { places, stores, regions, ignore };

// Names in the files for the attributes sunroute reads. Defaults: id, name, rho (or
// peak_efficiency), capacity, store_id, fleet_size, closed_from, closed_to, time_zone; CSV
// positions in lon/lat (or longitude/latitude, x/y).
struct FieldMapping {
  std::map<std::string, std::string> fields;  // sunroute's name -> the file's field name
  std::map<std::string, LayerRole> layers;    // a layer's name -> what it holds
};

// "rho=eff,id=place_no,layer:Shops=stores": comma-separated KEY=VALUE pairs; a key of the form
// layer:NAME sets a layer's role (places, stores, regions or ignore). Throws
// GeoError(invalid_argument) for an unknown key or role.
FieldMapping parse_field_mapping(std::string_view text);

struct ImportOptions {
  FieldMapping mapping;
  std::optional<double> default_rho;   // for places without an efficiency; else they are errors
  std::string time_zone;               // IANA name; "" = the data's time_zone field, else UTC
  std::string source_crs;              // for files without a CRS (a .shp without .prj), e.g.
                                       // "EPSG:26912"; "" = such files are errors
  bool repair_polygons = true;         // invalid regions repaired with MakeValid, else errors
  std::size_t max_features = 200'000;  // over all files: a bound on memory and work
  std::uintmax_t max_file_bytes = 100 * 1024 * 1024;  // per file, before GDAL opens it
  std::size_t max_polygon_points = 20'000;            // per region (validity checks are O(n^2))
  // The whole import's deadline. A file can make GDAL work for ever in one call (a GeoPackage
  // layer that is a view over an endless recursive CTE): past the deadline its SQL is
  // interrupted (GDALDatasetAbortSQL) and the import fails with too_big, naming the file and
  // layer. Must be positive.
  std::chrono::milliseconds timeout = std::chrono::seconds(60);
  // Set (from any thread) to stop the import in flight the same way: it fails with unavailable.
  std::shared_ptr<const std::atomic<bool>> cancel;
};

// One layer that was read, for the import summary.
struct LayerSummary {
  std::string file;
  std::string layer;
  std::string driver;
  LayerRole role = LayerRole::ignore;
  std::size_t features = 0;
  std::string crs;  // the source CRS's name, e.g. "WGS 84" or "NAD83 / UTM zone 12N"
};

struct ImportResult {
  GeoMap map;
  std::vector<LayerSummary> layers;
};

// Reads `paths` (local files only: no /vsi paths, no URLs). `names` optionally gives the name of
// each file to use in messages (an upload's original file name instead of a temporary path).
ImportResult import_map(const std::vector<std::string>& paths, const ImportOptions& options,
                        const std::vector<std::string>& names = {});

std::string_view to_string(LayerRole role);

}  // namespace sunroute::geo
