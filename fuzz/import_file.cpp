// Fuzz targets import_geojson, import_shapefile, import_gpkg, import_csv and import_kml (this
// file, built once per format with SUNROUTE_FUZZ_FORMAT): the GIS import of an upload
// (POST /api/v1/maps, `sunroute import`). The bytes are written as a file and read by
// geo::import_map, then partitioned and summarised by io::import_and_partition, as
// Api::upload_map does. import_map refuses /vsi paths by design (only local files are
// imported), so the file is a real one, in a directory on /dev/shm (no disk I/O per input),
// which is also the way an upload takes.
//
// import_shapefile reads two shapes of input: a zip (it starts with "PK"), as an upload sends
// a Shapefile; otherwise the parts of a plain Shapefile, .shp, .shx, .dbf and .prj in that
// order, separated by kPartSeparator (fuzz/dict/shapefile.dict has it), as `sunroute import
// places.shp` reads them beside each other.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "geo/import.hpp"
#include "server/io/map_json.hpp"

#ifndef SUNROUTE_FUZZ_FORMAT
#error "SUNROUTE_FUZZ_FORMAT is the file extension: .geojson, .shp, .gpkg, .csv or .kml"
#endif

namespace {

using namespace sunroute;

constexpr std::string_view kFormat = SUNROUTE_FUZZ_FORMAT;
constexpr std::string_view kPartSeparator = "\n--sunroute-fuzz-part--\n";

// The name of the target, for findings.
const char* target_name() {
  if (kFormat == ".geojson") return "import_geojson";
  if (kFormat == ".shp") return "import_shapefile";
  if (kFormat == ".gpkg") return "import_gpkg";
  if (kFormat == ".csv") return "import_csv";
  return "import_kml";
}

// A fresh directory per input, so that nothing of the last input (a .prj, a GeoPackage's -wal)
// is read with this one.
std::string fresh_dir() {
  const std::string dir = fuzz::scratch_dir() + "/input";
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
  std::filesystem::create_directories(dir);
  return dir;
}

void write(const std::string& path, std::string_view bytes) {
  const std::string relative = path.substr(fuzz::scratch_dir().size() + 1);
  (void)fuzz::write_scratch(relative, bytes);
}

// Writes the input as the file(s) of the format; returns the path to import.
std::string write_input(std::string_view bytes) {
  const std::string dir = fresh_dir();
  if (kFormat != ".shp") {
    const std::string path = dir + "/upload" + std::string(kFormat);
    write(path, bytes);
    return path;
  }
  if (bytes.substr(0, 2) == "PK") {
    const std::string path = dir + "/upload.zip";
    write(path, bytes);
    return path;
  }
  const char* extensions[] = {".shp", ".shx", ".dbf", ".prj"};
  for (const char* extension : extensions) {
    const std::size_t end = bytes.find(kPartSeparator);
    write(dir + "/upload" + extension, bytes.substr(0, end));
    if (end == std::string_view::npos) break;
    bytes.remove_prefix(end + kPartSeparator.size());
  }
  return dir + "/upload.shp";
}

void one_input(std::string_view bytes) {
  const std::string path = write_input(bytes);
  const std::string name = std::filesystem::path(path).filename().string();
  geo::ImportOptions options;  // an upload's defaults
  geo::ImportResult imported = geo::import_map({path}, options, {name});
  (void)io::import_and_partition(imported).dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run_input(target_name(), [&] { one_input(fuzz::as_text(data, size)); });
  return 0;
}
