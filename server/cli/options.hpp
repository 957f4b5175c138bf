#pragma once
// Command-line parsing and error reporting shared by the subcommands (Boost.Program_options).
#include <ostream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "core/error.hpp"
#include "geo/geo_error.hpp"
#include "geo/import.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/json_text.hpp"
#include "server/io/route_export.hpp"

namespace sunroute::cli {

// Parses `args` (without the subcommand name) against `options`; a bad option becomes an
// Error(invalid_argument) naming it.
// `positional` names the options given without a name (none by default).
boost::program_options::variables_map parse_options(
    const std::vector<std::string>& args,
    const boost::program_options::options_description& options,
    const boost::program_options::positional_options_description& positional = {});

// The import options every GIS command takes (--mapping, --default-rho, --time-zone,
// --source-crs, --reject-invalid, --epsg), and what they say.
boost::program_options::options_description import_options();
geo::ImportOptions read_import_options(const boost::program_options::variables_map& values);

// --search-memory MIB, the memory bound of one search (SearchBudget::max_bytes; default 1024),
// for `serve`, `solve` and `route`, and its value in bytes (1 MiB to 1 TiB, else
// invalid_argument).
boost::program_options::options_description search_memory_option();
std::uint64_t read_search_memory(const boost::program_options::variables_map& values);

// Writes `bytes` to `path` through a temporary file and a rename, so that a failed run never
// leaves a half-written file; "-" or "" is standard output.
void write_output(const std::string& path, const std::string& bytes, std::ostream& out);

// The files of a repeatable option (--map a.gpkg --map b.geojson); at least one.
std::vector<std::string> files_of(const boost::program_options::variables_map& values,
                                  const char* key);

// Runs a command body, turning an Error of any layer into one JSON line on `err` and its row's
// exit status (2 for the caller's mistakes): the command line's edge, nothing deeper catches.
template <class Body>
int guarded(std::ostream& err, Body body) {
  try {
    return body();
  } catch (const Error& error) {
    err << io::json_text(io::write_error(error)) << "\n";
    return error.info().exit_status;
  }
}

// A subcommand's body: parses `args` against `options`, answers --help with them, else runs
// `body(values)`; all of it guarded.
template <class Body>
int run_command(const std::vector<std::string>& args,
                const boost::program_options::options_description& options, std::ostream& out,
                std::ostream& err, Body body) {
  return guarded(err, [&]() -> int {
    const boost::program_options::variables_map values = parse_options(args, options);
    if (values.count("help")) {
      out << options;
      return 0;
    }
    return body(values);
  });
}

}  // namespace sunroute::cli
