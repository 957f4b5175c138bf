#include "core/dispatch/synthetic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "core/dispatch/leg_search.hpp"
#include "core/dispatch/occupancy.hpp"

namespace sunroute::dispatch {
namespace {

class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : bits_(seed) {}
  double operator()(double lo, double hi) {
    const double unit = static_cast<double>(bits_() >> 11) * 0x1.0p-53;  // [0, 1)
    return lo + (hi - lo) * unit;
  }

 private:
  std::mt19937_64 bits_;
};

}  // namespace

SimulationInput synthetic_day(const SyntheticDaySpec& spec) {
  Uniform uniform(spec.seed);
  SimulationInput input;
  FleetMap& map = input.map;
  // Stores on a grid of cells over the square, each jittered within the middle half of its cell.
  const auto cols =
      static_cast<std::uint32_t>(std::ceil(std::sqrt(static_cast<double>(spec.stores))));
  const std::uint32_t rows = cols == 0 ? 0 : (spec.stores + cols - 1) / cols;
  for (std::uint32_t s = 0; s < spec.stores; ++s) {
    const double cw = spec.side_km / cols, ch = spec.side_km / rows;
    const double x = (s % cols + uniform(0.25, 0.75)) * cw;
    const double y = (s / cols + uniform(0.25, 0.75)) * ch;
    char id[16];
    std::snprintf(id, sizeof id, "S%02u", s + 1);
    map.places.push_back({id, x, y, uniform(spec.min_efficiency, 1.0), spec.capacity, {}});
    map.stores.push_back({s, spec.uavs_per_store});
  }
  for (std::uint32_t i = 0; i < spec.places; ++i) {
    char id[16];
    std::snprintf(id, sizeof id, "P%04u", i + 1);
    const double x = uniform(0, spec.side_km), y = uniform(0, spec.side_km);
    map.places.push_back({id, x, y, uniform(spec.min_efficiency, 1.0), spec.capacity, {}});
  }
  // Regions: the nearest store.
  for (const FleetPlace& p : map.places)
    map.region.push_back(nearest_store(map, p.x_km, p.y_km));
  // Destinations weighted by place (some addresses order more), releases uniform over the day.
  std::vector<double> cumulative;
  double total = 0;
  for (std::uint32_t i = 0; i < spec.places; ++i) {
    const double w = uniform(0, 1);
    total += w * w + 0.05;
    cumulative.push_back(total);
  }
  for (std::uint32_t m = 0; m < spec.missions && spec.places > 0; ++m) {
    Mission mission;
    char id[16];
    std::snprintf(id, sizeof id, "M%05u", m + 1);
    mission.id = id;
    const double pick = uniform(0, total);
    const auto at = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    mission.destination = spec.stores + static_cast<PlaceIndex>(std::min<std::ptrdiff_t>(
                                            at - cumulative.begin(), spec.places - 1));
    mission.release_min = std::floor(uniform(spec.release_from_min, spec.release_to_min));
    input.missions.push_back(mission);
  }
  std::stable_sort(
      input.missions.begin(), input.missions.end(),
      [](const Mission& a, const Mission& b) { return a.release_min < b.release_min; });
  input.settings.charging_model = "kaplanis";
  return input;
}

BenchmarkRun benchmark_day(const SyntheticDaySpec& spec, const BenchmarkOptions& options,
                           const ProgressCallback& progress) {
  SimulationInput input = synthetic_day(spec);
  input.settings.planner = options.planner;
  input.settings.threads = options.threads;
  input.settings.budget.certify = options.certify;
  Dispatcher dispatcher(input.map, input.settings);
  if (progress) dispatcher.set_progress(progress);
  const auto started = std::chrono::steady_clock::now();
  dispatcher.add_missions(input.missions, 0);
  BenchmarkRun run;
  run.plan_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  run.route_searches = dispatcher.leg_search_stats().queries;
  const auto rows = dispatcher.missions();
  run.totals =
      totals_of(dispatcher.map(), rows, dispatcher.uav_count(), dispatcher.repair_rounds());
  run.capacity_violations = capacity_violations(dispatcher.map(), rows).size();
  return run;
}

SyntheticDaySpec crowded_small_day(std::uint64_t seed) {
  SyntheticDaySpec spec;
  spec.stores = 3;
  spec.uavs_per_store = 2;
  spec.places = 30;
  spec.capacity = 1;
  spec.missions = 24;
  spec.side_km = 3;
  spec.release_to_min = 480;
  spec.seed = seed;
  return spec;
}

}  // namespace sunroute::dispatch
