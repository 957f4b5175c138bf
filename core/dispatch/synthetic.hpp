#pragma once
// Seeded synthetic days, for tests and the benchmark: a city of stores and landing places in
// a square, regions by the nearest store, missions released over the daylight to destinations
// weighted by place. Reproducible on every platform (mt19937_64 and our own uniform mapping).
#include <cstdint>

#include "core/dispatch/simulation.hpp"

namespace sunroute::dispatch {

struct SyntheticDaySpec {
  std::uint32_t stores = 10;
  std::uint32_t uavs_per_store = 10;
  std::uint32_t places = 300;  // landing places besides the stores
  std::uint32_t capacity = 2;
  std::uint32_t missions = 1000;
  Km side_km = 7.0;
  Efficiency min_efficiency = 0.3;
  Minutes release_from_min = 0;  // 06:00
  Minutes release_to_min = 600;  // 16:00
  std::uint64_t seed = 1;
};

// The map (stores on a jittered grid, places uniform, regions by nearest store), the missions
// and default settings with "kaplanis" (dynamic) charging.
SimulationInput synthetic_day(const SyntheticDaySpec& spec);

// A crowded little city for tests: 3 stores with 2 UAVs each, 30 places of capacity 1 in a 3 km
// square, 24 missions released from 06:00 to 14:00, so that capacity and reports re-plan
// missions and a day plans in well under a second.
SyntheticDaySpec crowded_small_day(std::uint64_t seed);

// The benchmark hook (`sunroute bench --fleet`): plans the synthetic day (no weather)
// and returns the wall time of the planning with the result's totals.
struct BenchmarkOptions {
  Planner planner = Planner::prioritized;
  unsigned threads = 1;
  bool certify = false;  // true: the exact solver also proves its lower bound (the old cost)
};
struct BenchmarkRun {
  double plan_ms = 0;
  std::uint64_t route_searches = 0;
  Totals totals;
  std::size_t capacity_violations = 0;
};
BenchmarkRun benchmark_day(const SyntheticDaySpec& spec, const BenchmarkOptions& options,
                           const ProgressCallback& progress = {});

}  // namespace sunroute::dispatch
