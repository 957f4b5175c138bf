// `sunroute solve`: one instance (or JSON Lines of them) in, one result per instance out.
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/algorithms/registry.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/options.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/json_text.hpp"
#include "server/io/solve.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;
using nlohmann::json;

struct Overrides {
  std::string algorithm;  // empty: the instance's own
  std::string path;       // comma-separated ids; empty: the instance's own
  std::uint64_t max_search_bytes = kDefaultSearchBytes;  // --search-memory
};

nlohmann::ordered_json solve_text(std::string_view text, const Overrides& overrides) {
  json document = io::parse_json(text);
  if (document.is_object()) {
    if (!overrides.algorithm.empty()) document["algorithm"] = overrides.algorithm;
    if (!overrides.path.empty()) {
      json ids = json::array();
      std::istringstream list(overrides.path);
      for (std::string id; std::getline(list, id, ',');)
        ids.push_back(id);
      document["path"] = std::move(ids);
    }
  }
  io::SolveRequest request = io::read_solve_request(document);
  request.instance.budget.max_bytes = overrides.max_search_bytes;
  return io::run_solve(request);
}

std::string read_all(std::istream& in) {
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int solve_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                  std::ostream& err) {
  po::options_description options("sunroute solve: plan one delivery flight (docs/CLI.md)");
  options.add_options()("help,h", "show this help")("instance,i", po::value<std::string>(),
                                                    "instance JSON file, or - for standard input")(
      "algorithm,a", po::value<std::string>(), "algorithm, overriding the instance's")(
      "path", po::value<std::string>(), "fixed path for cta and dg-cta: ID,ID,... (source first)")(
      "batch", "JSON Lines: one instance per line in, one result per line out")(
      "pretty", "indent the output (not with --batch)");
  options.add(search_memory_option());
  const int indent = -1;
  try {
    const po::variables_map values = parse_options(args, options);
    if (values.count("help")) {
      out << options << "\nalgorithms:\n";
      for (const AlgorithmInfo& algorithm : algorithms())
        out << "  " << algorithm.name << ": " << algorithm.summary << "\n";
      return 0;
    }
    if (!values.count("instance"))
      fail(ErrorCode::invalid_argument, "--instance FILE (or - for standard input) is required",
           "--instance");
    Overrides overrides;
    if (values.count("algorithm")) {
      overrides.algorithm = values["algorithm"].as<std::string>();
      if (!find_algorithm(overrides.algorithm))
        fail(ErrorCode::unknown_algorithm,
             "unknown algorithm \"" + overrides.algorithm + "\" (sunroute solve --help lists them)",
             "--algorithm");
    }
    if (values.count("path")) overrides.path = values["path"].as<std::string>();
    overrides.max_search_bytes = read_search_memory(values);
    const std::string file = values["instance"].as<std::string>();
    std::ifstream opened;
    if (file != "-") {
      opened.open(file, std::ios::binary);
      if (!opened)
        fail(ErrorCode::io_error, "cannot open instance file \"" + file + "\"", "--instance");
    }
    std::istream& input = file == "-" ? in : opened;
    const int pretty = values.count("pretty") ? 2 : indent;

    if (!values.count("batch")) {
      out << io::json_text(solve_text(read_all(input), overrides), pretty) << "\n";
      return 0;
    }
    // Batch: a bad line answers with an error object on its own line, and the run goes on.
    int status = 0;
    std::size_t number = 0;
    for (std::string line; std::getline(input, line);) {
      ++number;
      try {
        out << io::json_text(solve_text(line, overrides)) << "\n";
      } catch (const Error& error) {
        status = 2;
        out << io::json_text(nlohmann::ordered_json{
                   {"status", "error"}, {"line", number}, {"error", io::write_error(error)}})
            << "\n";
      }
    }
    return status;
  } catch (const Error& error) {
    err << io::json_text(io::write_error(error)) << "\n";
    return error.info().exit_status;
  }
}

}  // namespace sunroute::cli
