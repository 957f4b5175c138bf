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

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/dispatch/synthetic.hpp"
#include "core/generator.hpp"
#include "core/graph.hpp"
#include "core/solar_position.hpp"
#include "geo/geo_error.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/options.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;

const std::vector<std::string> kColumns{"d-dij",     "w-dij",        "cta", "dg-cta",
                                        "heuristic", "goa-unpruned", "goa", "exact"};

struct Row {
  std::uint32_t places;
  bool monotone;
  // "static", or a sun from 06:00: "kaplanis", "solar-position" (Phoenix on 21 June 2026)
  std::string charging;
  std::vector<std::string> algorithms;  // the ones that finish on such maps
  std::uint32_t max_queries = 1000;     // fewer maps for the slowest rows
  bool grid = false;  // dynamic: also the time grid (the exact solver before the sun ladder)
  bool night_flight = false;
  bool dynamic() const { return charging != "static"; }
};

// The solar-position rows' site: Phoenix, clock minute 0 at 06:00 local time (UTC-7) on the
// summer solstice of 2026.
SolarSite phoenix_solstice() {
  using namespace std::chrono;
  return SolarSite{33.4484, -112.0740, utc_minutes(year{2026} / June / 21, 13 * 60.0), -420};
}

struct Timing {
  std::vector<double> finished_ms;  // runs that completed (ok or no_route)
  std::vector<double> all_ms;       // including runs that stopped at their budget
};

std::optional<double> median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : (values[mid - 1] + values[mid]) / 2;
}

std::string format_ms(double ms) {
  std::ostringstream text;
  if (ms >= 1000)
    text << std::fixed << std::setprecision(0) << ms;  // no scientific notation
  else
    text << std::setprecision(ms < 10 ? 3 : 4) << ms;
  return text.str();
}

// all runs, budget-limited ones included, is only a lower bound: printed as ">= r".
std::string format_ratio(const std::map<std::string, Timing>& timings, const std::string& a,
                         const std::string& b) {
  const auto ta = timings.find(a), tb = timings.find(b);
  if (ta == timings.end() || tb == timings.end()) return "-";
  const bool bounded = ta->second.finished_ms.size() < ta->second.all_ms.size();
  const auto top = median(ta->second.all_ms), bottom = median(tb->second.finished_ms);
  if (!top || !bottom || *bottom <= 0 || tb->second.finished_ms.size() < tb->second.all_ms.size())
    return "-";
  std::ostringstream text;
  const double ratio = *top / *bottom;
  text << (bounded ? ">= " : "") << std::fixed << std::setprecision(ratio < 10 ? 2 : 0) << ratio;
  return text.str();
}

}  // namespace

int bench_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options("sunroute bench: time the algorithms (docs/PERFORMANCE.md)");
  options.add_options()("help,h", "show this help")(
      "queries,n", po::value<std::uint32_t>()->default_value(15), "random maps per row")(
      "seed", po::value<std::uint64_t>()->default_value(1), "seed of the first map")(
      "mce", po::value<double>()->default_value(0.1, "0.1"),
      "minimum charging efficiency, in (0, 1]")("quick", "3 maps per row, no 10,000-place row")(
      "city", po::value<std::string>(),
      "instead: import, route and export timings on a GIS map, e.g. data/phoenix/phoenix.gpkg")(
      "fleet", "instead: the fleet-dispatch day (both planners, and the certified baseline)")(
      "missions", po::value<std::uint32_t>()->default_value(1000), "--fleet: missions of the day")(
      "threads", po::value<unsigned>()->default_value(1), "--fleet: the dispatcher's threads");
  return run_command(args, options, out, err, [&](const po::variables_map& values) {
    const bool quick = values.count("quick") > 0;
    const std::uint32_t queries = quick ? 3 : values["queries"].as<std::uint32_t>();
    const std::uint64_t seed = values["seed"].as<std::uint64_t>();
    if (values.count("fleet")) {
      dispatch::SyntheticDaySpec spec;
      spec.seed = seed;
      spec.missions = values["missions"].as<std::uint32_t>();
      const unsigned threads = values["threads"].as<unsigned>();
      if (spec.missions == 0 || threads == 0)
        fail(ErrorCode::invalid_argument, "--missions and --threads must be at least 1",
             "--missions");
      return bench_fleet(spec, threads, !quick, out, err);
    }
    if (values.count("city") && queries > 0)
      return bench_city(values["city"].as<std::string>(), queries, seed, out);
    const double mce = values["mce"].as<double>();
    if (!(mce > 0 && mce <= 1) || queries == 0)
      fail(ErrorCode::invalid_argument, "--mce must be in (0, 1] and --queries at least 1",
           "--mce");

    const std::vector<std::string> statics{"d-dij", "w-dij", "cta", "goa-unpruned", "goa", "exact"};
    const std::vector<std::string> polynomial{"d-dij", "w-dij", "cta", "exact"};
    const std::vector<std::string> dynamics{"d-dij",  "w-dij",     "cta",
                                            "dg-cta", "heuristic", "exact"};
    const std::string flat = "static";
    std::vector<Row> rows{{40, true, flat, statics},
                          {60, true, flat, statics},
                          {80, true, flat, statics},
                          {80, false, flat, {"d-dij", "w-dij", "cta", "goa", "exact"}},
                          {500, true, flat, polynomial},
                          {500, false, flat, polynomial},
                          {2000, true, flat, polynomial},
                          {2000, false, flat, polynomial}};
    if (!quick)
      rows.insert(rows.end(), {{10000, true, flat, polynomial}, {10000, false, flat, polynomial}});
    // Dynamic rows also time static exact on the same maps (the dynamic/static column) and, up
    // to 2,000 places, the time grid that the sun ladder replaced (the grid/exact column; at
    // 2,000 places in a row of its own on the first 3 maps, the grid taking half a minute each).
    const std::vector<std::string> dense_dynamics{"d-dij", "w-dij", "cta", "dg-cta", "exact"};
    const std::string kaplanis = "kaplanis", solar = "solar-position";
    rows.insert(rows.end(), {{40, true, kaplanis, dynamics, 1000, true},
                             {80, true, kaplanis, dynamics, 1000, true},
                             {80, false, kaplanis, dynamics, 1000, true},
                             {2000, true, kaplanis, dense_dynamics, 1000},
                             {2000, false, kaplanis, dense_dynamics, 1000},
                             {2000, false, kaplanis, dense_dynamics, 3, true}});
    if (!quick) rows.push_back({10000, false, kaplanis, dense_dynamics, 5});
    // The other sun, and night flight, on the goal's sizes (issue 15).
    rows.insert(rows.end(), {{80, true, solar, dynamics, 1000},
                             {80, false, solar, dynamics, 1000},
                             {2000, false, solar, dense_dynamics, 1000},
                             {80, false, kaplanis, dynamics, 1000, false, true},
                             {2000, false, kaplanis, dense_dynamics, 1000, false, true},
                             {80, false, solar, dynamics, 1000, false, true},
                             {2000, false, solar, dense_dynamics, 1000, false, true}});

    out << "sunroute bench: median ms per query, " << queries
        << " random maps per row (the grid's 2,000-place row 3, 10,000 dynamic 5; seed " << seed
        << "), 7 km square, rho uniform in [" << mce << ", 1]\n\n"
        << "| places | monotone | charging |";
    for (const std::string& column : kColumns)
      out << " " << column << " |";
    out << " unpruned/goa | goa/exact | dynamic/static | grid/exact | exact never worse |\n"
        << "|---|---|---|";
    for (std::size_t i = 0; i < kColumns.size() + 5; ++i)
      out << "---|";
    out << "\n";

    for (const Row& row : rows) {
      std::map<std::string, Timing> timings;
      bool exact_never_worse = true;
      for (std::uint32_t q = 0; q < std::min(queries, row.max_queries); ++q) {
        Instance instance = paper_map({.side_km = 7,
                                       .landing_places = row.places,
                                       .min_efficiency = mce,
                                       .seed = seed + q,
                                       .monotone = row.monotone});
        if (row.dynamic()) instance.charging_model = row.charging;
        if (row.charging == "solar-position") instance.site = phoenix_solstice();
        instance.night_flight = row.night_flight;
        // The exponential path searches stop at 2 s here (their default is a minute).
        Instance limited = instance;
        limited.budget.time_limit_ms = 2000;
        std::map<std::string, Plan> plans;
        for (const std::string& name : row.algorithms) {
          const auto started = std::chrono::steady_clock::now();
          Plan plan = solve(name == "exact" ? instance : limited, name);
          const double ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
                  .count();
          Timing& timing = timings[name];
          timing.all_ms.push_back(ms);
          if (plan.status != Status::budget_exceeded) timing.finished_ms.push_back(ms);
          plans.emplace(name, std::move(plan));
        }
        // The same map under static charging, and the time grid on it, timed the same way.
        auto time_alone = [&](const std::string& column, const Instance& variant, auto&& run) {
          const auto started = std::chrono::steady_clock::now();
          const Plan plan = run(variant);
          const double ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
                  .count();
          timings[column].all_ms.push_back(ms);
          if (plan.status != Status::budget_exceeded) timings[column].finished_ms.push_back(ms);
          return plan;
        };
        if (row.dynamic()) {
          Instance still = instance;
          still.charging_model = "static";
          time_alone("static exact", still, [](const Instance& i) { return solve(i, "exact"); });
        }
        if (row.grid) {
          const Plan grid = time_alone("grid", instance, [](const Instance& i) {
            const Graph graph(i);
            return solve_exact_time_grid(graph, *make_charging_model(i));
          });
          // The grid's plans are real plans: the ladder may never be slower than one.
          if (grid.status == Status::ok && (plans.at("exact").status != Status::ok ||
                                            plans.at("exact").total_min > grid.total_min + 1e-6))
            exact_never_worse = false;
        }
        const Plan& exact = plans.at("exact");
        for (const auto& [name, plan] : plans)
          if (plan.status == Status::ok &&
              (exact.status != Status::ok || exact.total_min > plan.total_min * (1 + 1e-9)))
            exact_never_worse = false;
      }
      out << "| " << row.places << " | " << (row.monotone ? "yes" : "no") << " | " << row.charging
          << (row.night_flight ? ", night flight" : "") << " |";
      for (const std::string& column : kColumns) {
        const auto found = timings.find(column);
        if (found == timings.end()) {
          out << " - |";
          continue;
        }
        const Timing& timing = found->second;
        // Runs that stopped at their budget count with the time they took, marked.
        const auto all = median(timing.all_ms);
        const std::size_t runs = timing.all_ms.size();
        const std::size_t stopped = runs - timing.finished_ms.size();
        if (stopped == 0)
          out << " " << format_ms(*all) << " |";
        else
          out << " " << format_ms(*all) << " (" << stopped << "/" << runs << " at budget) |";
      }
      out << " " << format_ratio(timings, "goa-unpruned", "goa") << " | "
          << format_ratio(timings, "goa", "exact") << " | "
          << format_ratio(timings, "exact", "static exact") << " | "
          << format_ratio(timings, "grid", "exact") << " | " << (exact_never_worse ? "yes" : "NO")
          << " |\n"
          << std::flush;
    }
    return 0;
  });
}

}  // namespace sunroute::cli
