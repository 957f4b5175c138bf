// The sun ladder (core/algorithms/sun_ladder.hpp): the exact time-dependent solver in continuous
// time, checked against the time grid it replaces (an independent search: its plans are real
// plans, so the ladder may never be slower than one; its certified bound may never be above the
// ladder's plan), on maps that start at any hour, wait through nights, fly at night, start below
// full and charge slowly.
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/registry.hpp"
#include "core/algorithms/sun_ladder.hpp"
#include "core/charging.hpp"
#include "core/generator.hpp"
#include "core/graph.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

int faster_than_grid = 0;  // maps where the ladder's plan beat the grid's by over 1e-3 min

// Map `seed`: 3 to 9 landing places on 2 to 4 km, efficiencies from 0.05 or more, starting at
// any time of the first day (at night too), some below full, some with night flight.
Instance varied_map(std::uint64_t seed) {
  Instance instance = paper_map({.side_km = 2.0 + 0.3 * static_cast<double>(seed % 7),
                                 .landing_places = 3 + static_cast<std::uint32_t>(seed % 7),
                                 .min_efficiency = 0.05 + 0.15 * static_cast<double>(seed % 5),
                                 .seed = 4200 + seed,
                                 .monotone = seed % 3 == 0});
  instance.charging_model = "kaplanis";
  instance.start_min = static_cast<double>((seed * 173) % 1440);
  instance.night_flight = seed % 4 == 3;
  if (seed % 5 == 2) instance.start_energy = 0.4 + 0.1 * static_cast<double>(seed % 3);
  return instance;
}

// The ladder's plan (exact, replayed by the validator) against the time grid's on the same map:
// never slower than the grid's plan, never below its certified bound, its own bound its total.
// Nothing when neither routes (both must agree on that).
std::optional<Plan> ladder_against_grid(const Instance& instance) {
  const Graph graph(instance);
  const auto charging = make_charging_model(instance);
  REQUIRE(sun_ladder_applies(graph, *charging));
  const Plan ladder = solve(instance, "exact");
  const Plan grid = solve_exact_time_grid(graph, *charging);
  REQUIRE((ladder.status == Status::ok) == (grid.status == Status::ok));
  if (ladder.status != Status::ok) return std::nullopt;
  require_valid(instance, ladder);
  INFO("ladder " << ladder.total_min << ", grid " << grid.total_min << " (bound "
                 << *grid.stats.lower_bound_min << ")");
  CHECK(ladder.total_min <= grid.total_min + 1e-6);
  CHECK(ladder.total_min >= *grid.stats.lower_bound_min - 1e-6);
  // Exact in continuous time: the bound is the plan's own total, with no step.
  REQUIRE(ladder.stats.lower_bound_min);
  CHECK(*ladder.stats.lower_bound_min == Approx(ladder.total_min).margin(1e-9));
  CHECK(*ladder.stats.time_step_min == 0);
  if (ladder.total_min < grid.total_min - 1e-3) ++faster_than_grid;
  return ladder;
}

}  // namespace

TEST_CASE("the sun ladder applies to the Kaplanis sun without blocks, zones or clouds",
          "[dynamic][ladder]") {
  Instance instance = varied_map(1);
  {
    const Graph graph(instance);
    CHECK(sun_ladder_applies(graph, *make_charging_model(instance)));
  }
  instance.blocks.push_back({0, {100, 200}});
  {
    const Graph graph(instance);
    CHECK_FALSE(sun_ladder_applies(graph, *make_charging_model(instance)));
  }
  instance.blocks.clear();
  instance.charge_factors.push_back({2, {0, 300}, 0.5});
  {
    const Graph graph(instance);
    CHECK_FALSE(sun_ladder_applies(graph, *make_charging_model(instance)));
  }
}

TEST_CASE("the sun ladder is never slower than the time grid, and never below its bound",
          "[dynamic][ladder][random]") {
  int compared = 0, nights = 0;
  for (std::uint64_t seed = 0; seed < 160; ++seed) {
    const Instance instance = varied_map(seed);
    INFO("seed " << seed << ", start " << instance.start_min << ", night flight "
                 << instance.night_flight << ", start energy " << instance.start_energy);
    const auto ladder = ladder_against_grid(instance);
    if (!ladder) continue;
    ++compared;
    if (ladder->wait_min > 0) ++nights;
  }
  INFO(compared << " compared, " << nights << " wait for daylight, " << faster_than_grid
                << " faster than the grid");
  CHECK(compared >= 100);
  CHECK(nights >= 20);
}

TEST_CASE("under the solar-position sun the ladder is never slower than the time grid",
          "[dynamic][ladder][random][solar]") {
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Instance instance = varied_map(seed);
    instance.charging_model = "solar-position";
    instance.site = kScenes[seed % 4].site();
    INFO("seed " << seed << ", " << kScenes[seed % 4].name << ", start " << instance.start_min
                 << ", night flight " << instance.night_flight);
    if (ladder_against_grid(instance)) ++compared;
  }
  CHECK(compared >= 35);
}

TEST_CASE("a map without a route ends, through every night", "[dynamic][ladder]") {
  // Fuzz finding F7 (fuzz/regressions/instance_json/ladder-night-recursion.json): with night
  // flight and no route to bound it, each sunset's take-offs landed and took off again at the
  // next sunset, a recursion one level a day until the stack overflowed. Landings' daylight
  // take-offs now wait in the queue, and a landing whose rung was reached earlier adds nothing.
  Instance instance;
  instance.uav.max_range_km = 1.7;
  instance.uav.full_charge_min = 1174.9;
  instance.places = {{"S", 1, 3.5, 0.8}, {"L1", 1.4, 3.9, 0.9}, {"D", 2.0, 1.5, 0.5}};
  instance.target = 2;  // 2.08 km from S and 2.47 from L1: out of reach
  instance.charging_model = "kaplanis";
  instance.night_flight = GENERATE(true, false);
  const Plan plan = solve(instance, "exact");
  CHECK(plan.status == Status::no_route);
}

TEST_CASE("places at the same coordinates neither loosen the bound nor change the plan",
          "[dynamic][ladder]") {
  // Issue 15's third wrong answer: eight rooftops of one building gave the time grid a bound of
  // 46.63 min under a 409.97-min plan (zero-length hops let its relaxed search gain charge within
  // a step). The sun ladder has no step: the eight places answer what the best of them alone
  // does (they share the sun, so the best rate is best at every moment), with no gap.
  const Instance eight = building_map({0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0});
  const Instance one = building_map({1.0});
  const Plan together = run(eight, "exact");
  const Plan alone = run(one, "exact");
  REQUIRE(together.status == Status::ok);
  REQUIRE(alone.status == Status::ok);
  CHECK(together.total_min == Approx(alone.total_min).epsilon(1e-12));
  CHECK(*together.stats.lower_bound_min == Approx(together.total_min).epsilon(1e-12));
  CHECK(stop_ids(eight, together) == std::vector<std::string>{"S", "R7", "D"});
  CHECK(together.stats.expansions < 200);
}

}  // namespace sunroute::test
