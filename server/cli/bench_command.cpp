// `sunroute bench`: median time per query of each algorithm on paper-style maps (Section 8) and
// on denser maps, with the ratios goa-unpruned/goa (the paper's Fig. 11) and goa/exact measured
// in the same run. Every query is a fresh random map; a query's time includes building its graph.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "core/algorithms/registry.hpp"
#include "core/generator.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/options.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;

const std::vector<std::string> kColumns{"d-dij", "w-dij", "cta", "goa-unpruned", "goa", "exact"};

struct Row {
  std::uint32_t places;
  bool monotone;
  std::vector<std::string> algorithms;  // the ones that finish on such maps
};

struct Timing {
  std::vector<double> finished_ms;  // runs that completed (ok or no_route)
  std::size_t runs = 0;
};

std::optional<double> median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : (values[mid - 1] + values[mid]) / 2;
}

std::string format_ms(double ms) {
  std::ostringstream text;
  text << std::setprecision(ms < 10 ? 3 : 4) << ms;
  return text.str();
}

std::string format_ratio(std::optional<double> a, std::optional<double> b) {
  if (!a || !b || *b <= 0) return "-";
  std::ostringstream text;
  text << std::fixed << std::setprecision(*a / *b < 10 ? 2 : 0) << *a / *b;
  return text.str();
}

}  // namespace

int bench_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options("sunroute bench: time the algorithms (docs/PERFORMANCE.md)");
  options.add_options()("help,h", "show this help")(
      "queries,n", po::value<std::uint32_t>()->default_value(15), "random maps per row")(
      "seed", po::value<std::uint64_t>()->default_value(1), "seed of the first map")(
      "mce", po::value<double>()->default_value(0.1), "minimum charging efficiency, in (0, 1]")(
      "quick", "3 maps per row, no 10,000-place row");
  try {
    const po::variables_map values = parse_options(args, options);
    if (values.count("help")) {
      out << options;
      return 0;
    }
    const bool quick = values.count("quick") > 0;
    const std::uint32_t queries = quick ? 3 : values["queries"].as<std::uint32_t>();
    const std::uint64_t seed = values["seed"].as<std::uint64_t>();
    const double mce = values["mce"].as<double>();
    if (!(mce > 0 && mce <= 1) || queries == 0)
      throw io::InputError(io::ErrorCode::invalid_argument, "--mce",
                           "--mce must be in (0, 1] and --queries at least 1");

    const std::vector<std::string> polynomial{"d-dij", "w-dij", "cta", "exact"};
    std::vector<Row> rows{{40, true, kColumns}, {60, true, kColumns}, {80, true, kColumns},
                          {80, false, {"d-dij", "w-dij", "cta", "goa", "exact"}},
                          {500, true, polynomial},  {500, false, polynomial},
                          {2000, true, polynomial}, {2000, false, polynomial}};
    if (!quick) rows.insert(rows.end(), {{10000, true, polynomial}, {10000, false, polynomial}});

    out << "sunroute bench: median ms per query, " << queries << " random maps per row (seed "
        << seed << "), 7 km square, rho uniform in [" << mce << ", 1]\n\n"
        << "| places | monotone |";
    for (const std::string& column : kColumns) out << " " << column << " |";
    out << " unpruned/goa | goa/exact | exact never worse |\n|---|---|";
    for (std::size_t i = 0; i < kColumns.size() + 3; ++i) out << "---|";
    out << "\n";

    for (const Row& row : rows) {
      std::map<std::string, Timing> timings;
      bool exact_never_worse = true;
      for (std::uint32_t q = 0; q < queries; ++q) {
        const Instance instance = paper_map({.side_km = 7,
                                             .landing_places = row.places,
                                             .min_efficiency = mce,
                                             .seed = seed + q,
                                             .monotone = row.monotone});
        std::map<std::string, Plan> plans;
        for (const std::string& name : row.algorithms) {
          const auto started = std::chrono::steady_clock::now();
          Plan plan = solve(instance, name);
          const double ms = std::chrono::duration<double, std::milli>(
                                std::chrono::steady_clock::now() - started)
                                .count();
          Timing& timing = timings[name];
          ++timing.runs;
          if (plan.status != Status::budget_exceeded) timing.finished_ms.push_back(ms);
          plans.emplace(name, std::move(plan));
        }
        const Plan& exact = plans.at("exact");
        for (const auto& [name, plan] : plans)
          if (plan.status == Status::ok &&
              (exact.status != Status::ok || exact.total_min > plan.total_min * (1 + 1e-9)))
            exact_never_worse = false;
      }
      std::map<std::string, std::optional<double>> medians;
      out << "| " << row.places << " | " << (row.monotone ? "yes" : "no") << " |";
      for (const std::string& column : kColumns) {
        const auto found = timings.find(column);
        if (found == timings.end()) {
          out << " - |";
          continue;
        }
        const Timing& timing = found->second;
        medians[column] = median(timing.finished_ms);
        if (!medians[column]) out << " none of " << timing.runs << " finished |";
        else if (timing.finished_ms.size() < timing.runs)
          out << " " << format_ms(*medians[column]) << " (" << timing.finished_ms.size() << "/"
              << timing.runs << " finished) |";
        else out << " " << format_ms(*medians[column]) << " |";
      }
      out << " " << format_ratio(medians["goa-unpruned"], medians["goa"]) << " | "
          << format_ratio(medians["goa"], medians["exact"]) << " | "
          << (exact_never_worse ? "yes" : "NO") << " |\n"
          << std::flush;
    }
    return 0;
  } catch (const io::InputError& error) {
    err << error.what() << "\n";
    return 2;
  }
}

}  // namespace sunroute::cli
