#include <iostream>

#include "server/cli/commands.hpp"

namespace sunroute::cli {

namespace {

constexpr const char* kUsage =
    "usage: sunroute COMMAND [OPTIONS]\n"
    "\n"
    "commands:\n"
    "  solve   plan one delivery flight, or a JSON Lines batch (sunroute solve --help)\n"
    "  bench   time the algorithms on paper-style and dense maps (sunroute bench --help)\n"
    "  experiment  the paper's Section 8 experiments as CSV (sunroute experiment --help)\n"
    "  import  check and summarise a GIS dataset (sunroute import --help)\n"
    "  route   plan a delivery on a GIS map and export it (sunroute route --help)\n"
    "  export  export a map's layers, with service regions (sunroute export --help)\n"
    "  missions  generate a day of deliveries for a map (sunroute missions --help)\n"
    "  simulate  simulate a day of fleet dispatch (sunroute simulate --help)\n"
    "  serve   the HTTP API and map page (sunroute serve --help)\n"
    "  load    closed-loop HTTP load against a server (sunroute load --help)\n";

}  // namespace

int main_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                 std::ostream& err) {
  if (args.empty()) {
    err << kUsage;
    return 2;
  }
  const std::string& command = args.front();
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "solve") return solve_command(rest, in, out, err);
  if (command == "bench") return bench_command(rest, out, err);
  if (command == "experiment") return experiment_command(rest, out, err);
  if (command == "import") return import_command(rest, out, err);
  if (command == "route") return route_command(rest, out, err);
  if (command == "export") return export_command(rest, out, err);
  if (command == "missions") return missions_command(rest, out, err);
  if (command == "simulate") return simulate_command(rest, out, err);
  if (command == "serve") return serve_command(rest, out, err);
  if (command == "load") return load_command(rest, out, err);
  if (command == "--help" || command == "-h" || command == "help") {
    out << kUsage;
    return 0;
  }
  err << "sunroute: unknown command \"" << command << "\"\n\n" << kUsage;
  return 2;
}

}  // namespace sunroute::cli
