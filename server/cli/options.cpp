#include "server/cli/options.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace sunroute::cli {

namespace po = boost::program_options;

po::variables_map parse_options(const std::vector<std::string>& args,
                                const po::options_description& options,
                                const po::positional_options_description& positional) {
  po::variables_map values;
  try {
    po::store(po::command_line_parser(args).options(options).positional(positional).run(), values);
    po::notify(values);
  } catch (const po::error& error) {
    fail(ErrorCode::invalid_argument, error.what());
  }
  return values;
}

// The import options every GIS command takes.
po::options_description import_options() {
  po::options_description options("reading maps");
  options.add_options()("mapping", po::value<std::string>(),
                        "field and layer names: KEY=FIELD,...,layer:NAME=places|stores|regions|"
                        "ignore (keys: id name rho capacity store_id fleet_size closed_from "
                        "closed_to time_zone lon lat)")(
      "default-rho", po::value<double>(), "efficiency for places that have none (else an error)")(
      "time-zone", po::value<std::string>(), "IANA time zone of the map (else the data's)")(
      "source-crs", po::value<std::string>(), "CRS for files that have none, e.g. EPSG:26912")(
      "reject-invalid", "refuse invalid region polygons instead of repairing them")(
      "import-timeout", po::value<double>()->default_value(60),
      "seconds the import may take (then GDAL's reading is interrupted: too_big)")(
      "epsg", po::value<int>()->default_value(0),
      "projected CRS for the core's km (0 = UTM zone of the map's centroid)");
  return options;
}

geo::ImportOptions read_import_options(const po::variables_map& values) {
  geo::ImportOptions options;
  if (values.count("mapping"))
    options.mapping = geo::parse_field_mapping(values["mapping"].as<std::string>());
  if (values.count("default-rho")) {
    const double rho = values["default-rho"].as<double>();
    if (!rho_in_range(rho))
      fail(ErrorCode::invalid_argument, std::string("--default-rho must be in ") + kRhoRange,
           "--default-rho");
    options.default_rho = rho;
  }
  if (values.count("time-zone")) options.time_zone = values["time-zone"].as<std::string>();
  if (values.count("source-crs")) options.source_crs = values["source-crs"].as<std::string>();
  options.repair_polygons = !values.count("reject-invalid");
  if (values.count("import-timeout")) {
    const double seconds = values["import-timeout"].as<double>();
    if (!(seconds >= 0.001 && seconds <= 86400))
      fail(ErrorCode::invalid_argument, "--import-timeout is 0.001..86400 seconds",
           "--import-timeout");
    options.timeout = std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000));
  }
  return options;
}

po::options_description search_memory_option() {
  po::options_description options("search limits");
  options.add_options()(
      "search-memory", po::value<double>()->default_value(double(kDefaultSearchBytes >> 20)),
      "MiB one search may hold (labels, nodes, queues, edges); over it: search_too_big");
  return options;
}

std::uint64_t read_search_memory(const po::variables_map& values) {
  const double mib = values["search-memory"].as<double>();
  if (!(mib >= 1 && mib <= 1024.0 * 1024.0))
    fail(ErrorCode::invalid_argument, "--search-memory is from 1 to 1048576 MiB",
         "--search-memory");
  return static_cast<std::uint64_t>(mib * 1024.0 * 1024.0);
}

// Writes `bytes` to `path` through a temporary file and a rename, so that a failed run never
// leaves a half-written file; "-" or "" is standard output.
void write_output(const std::string& path, const std::string& bytes, std::ostream& out) {
  if (path.empty() || path == "-") {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return;
  }
  // A fresh file of our own (mkstemp: O_CREAT | O_EXCL, so no symlink is followed) in the target
  // directory, written, flushed to disk, then renamed over the target in one step.
  const std::filesystem::path target(path);
  std::string temporary =
      (target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path()) /
      ("." + target.filename().string() + ".XXXXXX");
  const int fd = ::mkstemp(temporary.data());
  auto give_up = [&](bool created) {
    if (created) ::unlink(temporary.c_str());
    sunroute::fail(ErrorCode::io_error, "cannot write \"" + path + "\"", "--output");
  };
  if (fd < 0) give_up(false);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n <= 0) {
      ::close(fd);
      give_up(true);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0 || ::close(fd) != 0) give_up(true);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) give_up(true);
}

std::vector<std::string> files_of(const po::variables_map& values, const char* key) {
  if (!values.count(key))
    fail(ErrorCode::invalid_argument, std::string("give at least one file with --") + key,
         std::string("--") + key);
  return values[key].as<std::vector<std::string>>();
}

}  // namespace sunroute::cli
