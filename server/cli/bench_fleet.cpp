// `sunroute bench --fleet`: the fleet-dispatch benchmark (docs/PERFORMANCE.md). Plans the synthetic
// day (core/dispatch/synthetic.hpp: 10 stores x 10 UAVs, 300 places of capacity 2, 1,000 missions,
// Kaplanis charging) with each planner, and, as the baseline of the same run, the prioritized
// planner with the exact solver's lower-bound certificate on (what dispatch cost before it was
// switched off). Plans must be the same with and without it; the command says so.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "core/dispatch/synthetic.hpp"
#include "server/cli/commands.hpp"

namespace sunroute::cli {
namespace {

struct FleetRow {
  dispatch::BenchmarkOptions options;
  const char* label;
};

std::string seconds(double ms) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << ms / 1000 << " s";
  return text.str();
}

}  // namespace

int bench_fleet(const dispatch::SyntheticDaySpec& spec, unsigned threads, bool baseline,
                std::ostream& out, std::ostream& err) {
  std::vector<FleetRow> rows{
      {{dispatch::Planner::prioritized, threads, false}, "prioritized"},
      {{dispatch::Planner::rank, threads, false}, "rank"},
  };
  if (baseline)
    rows.push_back(
        {{dispatch::Planner::prioritized, threads, true}, "prioritized, certified (baseline)"});
  out << "sunroute bench --fleet: " << spec.missions << " missions, " << spec.stores << " stores x "
      << spec.uavs_per_store << " UAVs, " << spec.places << " places of capacity " << spec.capacity
      << ", kaplanis charging, seed " << spec.seed << ", " << threads << " thread(s)\n\n"
      << "| planner | plan time | route searches | repair rounds | planned | delayed | "
         "undeliverable | over capacity | Eq. 7 total (min) | mean / p95 delivery (min) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<dispatch::BenchmarkRun> runs;
  for (const FleetRow& row : rows) {
    const auto progress = [&err, &row](const dispatch::Progress& p) {
      if (p.done % 100 == 0 || p.done == p.total)
        err << row.label << ": " << p.phase << " " << p.done << "/" << p.total << "\n";
    };
    const dispatch::BenchmarkRun run = dispatch::benchmark_day(spec, row.options, progress);
    const dispatch::Totals& t = run.totals;
    out << "| " << row.label << " | " << seconds(run.plan_ms) << " | " << run.route_searches
        << " | " << t.repair_rounds << " | " << t.planned << " | " << t.delayed << " | "
        << t.undeliverable << " | " << run.capacity_violations << " | " << std::fixed
        << std::setprecision(0) << t.total_mission_min << " | " << t.mean_delivery_min << " / "
        << t.p95_delivery_min << " |\n"
        << std::defaultfloat << std::flush;
    runs.push_back(run);
  }
  if (baseline) {
    const dispatch::BenchmarkRun& fast = runs.front();
    const dispatch::BenchmarkRun& certified = runs.back();
    const bool same = fast.totals.planned == certified.totals.planned &&
                      fast.totals.delayed == certified.totals.delayed &&
                      fast.totals.total_mission_min == certified.totals.total_mission_min;
    out << "\nbaseline / prioritized: " << std::fixed << std::setprecision(2)
        << certified.plan_ms / fast.plan_ms << "; plans "
        << (same ? "the same" : "DIFFER (the certificate must not change a plan)") << "\n";
    if (!same) return 1;
  }
  for (const dispatch::BenchmarkRun& run : runs)
    if (run.capacity_violations > 0) return 1;  // the validator found a place over capacity
  return 0;
}

}  // namespace sunroute::cli
