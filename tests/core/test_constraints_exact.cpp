// Fleet dispatch's constraints and the exact solver: drawn maps where a block, a zone or a
// cloud changes the plan, and brute force over a time grid on random small maps with all four
// (start battery, place blocks, no-fly zones, charge factors). The constraints themselves are in
// test_constraints.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/constraints.hpp"
#include "core/generator.hpp"
#include "core/graph.hpp"
#include "core/schedule.hpp"
#include "core/validator.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {

TEST_CASE("exact takes off between grid times to beat a deadline", "[constraints][exact][drawn]") {
  // As above, the UAV waits at S until A's block ends at 400, lands there and is charged at
  // 540.994; now it must also leave A before 540.998: a second block of A begins, or a zone on
  // A-D opens at 560.998, or D is blocked from 560.998, each until 700. On a 1-minute grid it
  // leaves at 540 (short of charge) or 541 (too late); the upper search also takes off just
  // before the deadline, and polishing then leaves at 540.994. No schedule of the shortest path
  // waits at S, so without that take-off there would be no plan before 700.
  Instance instance = two_legs();
  instance.time_step_min = 1.0;
  instance.blocks = {{1, {30, 400}}};
  SECTION("a block of the place") {
    instance.blocks.push_back({1, {540.998, 700}});
  }
  SECTION("a zone opening on the leg") {
    instance.no_fly = {{box(1.7, -0.1, 1.9, 0.1), {560.998, 700}}};
  }
  SECTION("a block of the place landed at") {
    instance.blocks.push_back({2, {560.998, 700}});
  }
  const Plan exact = solve(instance, "exact");
  require_valid(instance, exact);
  CHECK(exact.total_min == Approx(420 + 0.6 * kFull).epsilon(1e-9));
  CHECK(*exact.stats.lower_bound_min <= exact.total_min);
}

TEST_CASE("a zone on the direct leg sends exact round it", "[constraints][exact][drawn]") {
  // S(0,0), A(1.2,0), D(2.4,0), B(1.8,0.8): A-B = B-D = 1 km. A zone on A-D until 400 makes
  // the wait at A cost 420 minutes; S-A-B-D charges (3.2 / 1.5 - 1) of a battery at rho 1 and
  // flies 3.2 km: 319.655 minutes.
  Instance instance = ascii_map(
      {
          ".........B...",
          ".............",
          ".............",
          ".............",
          "S.....A.....D",
      },
      0.2, {{'S', 1.0}, {'A', 1.0}, {'B', 1.0}, {'D', 1.0}}, 'S', 'D');
  instance.no_fly = {{box(1.75, -0.05, 1.85, 0.05), {0, 400}}};
  const Plan exact = solve(instance, "exact");
  require_valid(instance, exact);
  CHECK(stop_ids(instance, exact) == Ids{"S", "A", "B", "D"});
  CHECK(exact.total_min == Approx(3.2 * kPerKm + (3.2 / 1.5 - 1) * kFull).epsilon(1e-9));
  const Plan cta = solve(instance, "cta");  // the shortest path waits
  require_valid(instance, cta);
  CHECK(cta.total_min == Approx(420));
  for (const char* algorithm : {"goa", "goa-unpruned"}) {
    const Plan plan = solve(instance, algorithm);
    require_valid(instance, plan);
    CHECK(plan.total_min == Approx(exact.total_min).epsilon(1e-9));
  }
}

TEST_CASE("a cloud at one place makes exact charge at another", "[constraints][exact][factors]") {
  // Kaplanis from 06:00. A (rho 1) and B (rho 0.6) lie 1.265 km from both S and D; a cloud
  // over A from 0 to 600 leaves B the better place to charge. Brute force over departure levels
  // (complete for charge factors alone) agrees with exact. The places are in the order
  // brute_force_two_stops expects: S, D, then the two landing places.
  Instance instance;
  instance.places = {
      {"S", 0, 0.4, 0.3}, {"D", 2.4, 0.4, 1.0}, {"A", 1.2, 0.8, 1.0}, {"B", 1.2, 0.0, 0.6}};
  instance.target = 1;
  instance.charging_model = "kaplanis";
  instance.monotone = true;
  instance.charge_factors = {{index_of(instance, "A"), {0, 600}, 0.1}};
  const Plan exact = solve(instance, "exact");
  require_valid(instance, exact);
  CHECK(stop_ids(instance, exact) == Ids{"S", "B", "D"});
  const Minutes brute = brute_force_two_stops(instance);
  CHECK(exact.total_min <= brute + 1e-6);
  CHECK(exact.total_min >= brute - 0.1);
  CHECK(*exact.stats.lower_bound_min <= brute + 1e-6);
  check_exact_dynamic(instance);
  // Without the cloud A is the place.
  instance.charge_factors.clear();
  CHECK(stop_ids(instance, solve(instance, "exact")) == Ids{"S", "A", "D"});
}

TEST_CASE("static charging with factors or windows goes to the time-dependent exact solver",
          "[constraints][exact]") {
  Instance instance = two_legs();
  CHECK_FALSE(solve(instance, "exact").stats.lower_bound_min.has_value());  // the static one
  Instance clouded = instance;
  clouded.charge_factors = {{1, {0, 100}, 0.5}};
  const Plan plan = solve(clouded, "exact");
  require_valid(clouded, plan);
  REQUIRE(plan.stats.lower_bound_min.has_value());
  // A charges at half the rate until 100: 0.6 = (80 / 2 + (t - 100)) / 234.99 from 20.
  CHECK(plan.total_min == Approx(100 + 0.6 * kFull - 40 + 20).margin(0.11));
  CHECK_THROWS_AS(solve(clouded, "goa"), std::invalid_argument);
  for (const char* algorithm : {"cta", "d-dij", "w-dij", "heuristic", "dg-cta"})
    require_valid(clouded, solve(clouded, algorithm));
  Instance blocked = instance;
  blocked.blocks = {{2, {0, 10}}};
  REQUIRE(solve(blocked, "exact").stats.lower_bound_min.has_value());
}

namespace {

// A small random map with all four constraints, static or Kaplanis, of the sizes the brute
// force handles in a blink.
Instance constrained_map(std::uint64_t seed) {
  std::mt19937_64 bits(seed * 7919 + 3);
  const double side = 2.0 + 0.15 * static_cast<double>(seed % 6);
  Instance instance = paper_map({.side_km = side,
                                 .landing_places = 3 + static_cast<std::uint32_t>(seed % 3),
                                 .min_efficiency = 0.2 + 0.2 * static_cast<double>(seed % 3),
                                 .seed = 3000 + seed,
                                 .monotone = seed % 3 != 0});
  instance.charging_model = seed % 2 ? "kaplanis" : "static";
  instance.start_min = seed % 2 ? static_cast<double>((seed * 53) % 600) : 0.0;
  instance.night_flight = seed % 5 == 3;
  if (seed % 4 == 1) instance.uav.reserve = 0.05;
  if (seed % 3 != 2) instance.start_energy = uniform(bits, 0.55, 1.0);
  const auto places = static_cast<PlaceIndex>(instance.places.size());
  const Minutes t0 = instance.start_min;
  for (std::uint64_t k = bits() % 4; k > 0; --k) {
    const Minutes from = t0 + uniform(bits, -50, 500);
    instance.blocks.push_back(
        {static_cast<PlaceIndex>(bits() % places), {from, from + uniform(bits, 5, 300)}});
  }
  for (std::uint64_t k = bits() % 3; k > 0; --k) {
    const Km x = uniform(bits, 0.3, side - 0.3), y = uniform(bits, 0.3, side - 0.3),
             r = uniform(bits, 0.05, 0.4);
    const Minutes from = t0 + uniform(bits, -50, 400);
    instance.no_fly.push_back(
        {box(x - r, y - r, x + r, y + r), {from, from + uniform(bits, 10, 400)}});
  }
  for (std::uint64_t k = bits() % 4; k > 0; --k) {
    const Minutes from = t0 + uniform(bits, -50, 600);
    instance.charge_factors.push_back({static_cast<PlaceIndex>(bits() % places),
                                       {from, from + uniform(bits, 20, 500)},
                                       k % 3 == 0 ? 0.0 : uniform(bits, 0.1, 0.9)});
  }
  return instance;
}

}  // namespace

TEST_CASE("exact is optimal on the grid and certified, under all four constraints",
          "[constraints][exact][random][brute]") {
  // brute_force_grid is exhaustive over plans that take off on a grid: at the solver's own step
  // no such plan beats exact's (which polishing may only improve), and at a finer step no plan
  // at all beats the certified lower bound. Every other algorithm's plan is valid and no faster.
  int routed = 0, constrained = 0, none = 0;
  for (std::uint64_t seed = 0; seed < 120; ++seed) {
    const Instance instance = constrained_map(seed);
    INFO("seed " << seed << ": " << instance.blocks.size() << " blocks, " << instance.no_fly.size()
                 << " zones, " << instance.charge_factors.size() << " factors, start "
                 << instance.start_energy << ", " << instance.charging_model);
    REQUIRE_FALSE(constraint_problem(instance).has_value());
    const Plan exact = solve(instance, "exact");
    if (plain_static(*make_charging_model(instance)) && !has_time_windows(instance)) {
      // The static exact solver (a start battery only): optimal, not just on the grid.
      require_valid(instance, exact);
      if (exact.status == Status::ok) {
        ++routed;
        CHECK(exact.total_min <= brute_force_grid(instance, 0.1, exact.total_min + 1) + 1e-6);
      }
      continue;
    }
    const auto gap = check_exact_dynamic(instance);
    if (!gap) {
      ++none;
      REQUIRE(exact.status == Status::no_route);
      CHECK_FALSE(std::isfinite(brute_force_grid(instance, instance.time_step_min, 3000)));
      continue;
    }
    ++routed;
    if (has_time_windows(instance)) ++constrained;
    const Minutes on_grid = brute_force_grid(instance, instance.time_step_min, exact.total_min + 1);
    CHECK(exact.total_min <= on_grid + 1e-6);
    const Minutes finer = brute_force_grid(instance, 0.025, exact.total_min + 1);
    CHECK(*exact.stats.lower_bound_min <= finer + 1e-6);
  }
  CHECK(routed >= 50);
  CHECK(constrained >= 30);
  CHECK(none >= 1);
}

TEST_CASE("a coarse step's lower bound stays certified under blocks and zones",
          "[constraints][exact][random][bound]") {
  // The relaxed search is permissive by a whole step at a 2-minute step: its bound must still be
  // below every plan the fine brute force finds, windows ending off the grid included.
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    Instance instance = constrained_map(seed);
    if (!has_time_windows(instance)) continue;
    instance.time_step_min = 2.0;
    const Plan rough = solve(instance, "exact");
    require_valid(instance, rough);
    if (rough.status != Status::ok) continue;
    const Minutes finer = brute_force_grid(instance, 0.05, rough.total_min + 1);
    INFO("seed " << seed << ": bound " << *rough.stats.lower_bound_min << ", brute " << finer);
    CHECK(*rough.stats.lower_bound_min <= finer + 1e-6);
    CHECK(rough.total_min <= brute_force_grid(instance, 2.0, rough.total_min + 1) + 1e-6);
    ++compared;
  }
  CHECK(compared >= 20);
}

TEST_CASE("places at one point keep the time grid's bound certified and tight",
          "[constraints][exact][random][bound]") {
  // Issue 15's third wrong answer under the time grid: places sharing coordinates (a building's
  // rooftops) let the relaxed search hop between them within a step and collapse the bound (a
  // gap of 250 min on the drawn map of the next test, and the search ran to its budget). The
  // relaxed search now charges such a cluster at its envelope (the best member's rate at every
  // moment): the bound must be below every plan the exhaustive search finds, and tight on most
  // maps. Where blocks or zones keep the UAV from switching roofs when the envelope would, the
  // bound is looser (at most 9.3 min here, on 3 of the 25 maps with a route), never wrong.
  int compared = 0, tight = 0;
  Minutes worst = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Instance instance = constrained_map(seed);
    instance.charging_model = "kaplanis";
    std::mt19937_64 bits(seed + 99);
    // Copies of one landing place at its very point (and one 3 m off, under a step's flight),
    // with their own rho and clouds.
    const Place roof = instance.places[2];
    for (int k = 0; k < 4; ++k) {
      Place copy = roof;
      copy.id = roof.id + "-" + std::to_string(k);
      copy.rho = uniform(bits, 0.2, 1.0);
      if (k == 3) copy.x_km += 0.003;
      instance.places.push_back(copy);
      const Minutes from = instance.start_min + uniform(bits, 0, 400);
      instance.charge_factors.push_back({static_cast<PlaceIndex>(instance.places.size() - 1),
                                         {from, from + uniform(bits, 30, 300)},
                                         uniform(bits, 0.0, 0.8)});
    }
    INFO("seed " << seed);
    const Plan exact = solve(instance, "exact");
    require_valid(instance, exact);
    if (exact.status != Status::ok) continue;
    REQUIRE(exact.stats.lower_bound_min);
    const Minutes bound = *exact.stats.lower_bound_min;
    CHECK(bound <= exact.total_min);
    const Minutes finer = brute_force_grid(instance, 0.05, exact.total_min + 1);
    CHECK(bound <= finer + 1e-6);
    // The plan is the grid's optimum: no plan taking off on its grid is faster.
    CHECK(exact.total_min <=
          brute_force_grid(instance, instance.time_step_min, exact.total_min + 1) + 1e-6);
    const Minutes gap = exact.total_min - bound;
    worst = std::max(worst, gap);
    tight += gap <= 0.5;
    ++compared;
  }
  CHECK(compared >= 20);
  CHECK(tight >= compared - 4);
  CHECK(worst < 10);
}

TEST_CASE("eight roofs at one point under clouds: the bound of the one best roof",
          "[constraints][exact][drawn]") {
  // The instance, under the time grid (a cloud at the store sends it there): eight
  // places at one point, rho 0.3 to 1.0. Alone, the best roof gives 290.42 min with a bound
  // within 0.02; the eight together gave a bound of 39.95 min after 7 million labels.
  auto building = [](const std::vector<Efficiency>& roofs) {
    Instance instance = building_map(roofs);
    instance.charge_factors.push_back({0, {0, 30}, 0.9});  // a cloud at the store: the grid
    return instance;
  };
  const Instance eight = building({0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0});
  const Plan together = run(eight, "exact");
  const Plan alone = run(building({1.0}), "exact");
  REQUIRE(together.status == Status::ok);
  CHECK(together.total_min == Approx(alone.total_min).epsilon(1e-9));
  CHECK(together.stats.time_step_min == 0.1);  // the grid, not the ladder
  CHECK(*together.stats.lower_bound_min >= together.total_min - 0.5);
  CHECK(*together.stats.lower_bound_min <= together.total_min);
  CHECK(together.stats.expansions < 1'000'000);
}

TEST_CASE("the static algorithms honour blocks and zones through the schedule",
          "[constraints][static][random]") {
  // goa and goa-unpruned time complete paths with the schedule under windows: their plans are
  // valid, and exact (time-dependent here) is never slower.
  int routed = 0;
  for (std::uint64_t seed = 0; seed < 60; seed += 2) {  // the static maps
    Instance instance = constrained_map(seed);
    instance.charge_factors.clear();
    const Plan exact = solve(instance, "exact");
    require_valid(instance, exact);
    for (const char* algorithm : {"goa", "goa-unpruned", "cta", "d-dij", "w-dij"}) {
      INFO("seed " << seed << ", " << algorithm);
      const Plan plan = solve(instance, algorithm);
      require_valid(instance, plan);
      if (plan.status == Status::ok) {
        CHECK(exact.status == Status::ok);
        CHECK(exact.total_min <= plan.total_min + 1e-6);
      }
    }
    routed += exact.status == Status::ok;
  }
  CHECK(routed >= 15);
}

TEST_CASE("without constraints nothing changes: the same plans as before", "[constraints]") {
  // Empty lists and a full start battery are the model of the paper: the exact solver's plan on a
  // random dynamic map is the same with and without explicitly empty constraint fields.
  Instance instance = paper_map({.side_km = 4, .landing_places = 12, .seed = 77});
  instance.charging_model = "kaplanis";
  const Plan before = solve(instance, "exact");
  instance.charge_factors = {{0, {0, 100}, 1.0}};  // a factor of 1 changes nothing
  const Plan after = solve(instance, "exact");
  CHECK(after.total_min == before.total_min);
  CHECK(after.stats.expansions == before.stats.expansions);
}

}  // namespace sunroute::test
