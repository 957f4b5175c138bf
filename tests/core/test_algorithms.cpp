// Every algorithm on drawn maps with the answer worked out by hand, the search budget, and the
// no-route cases.
//
// Arithmetic used throughout (the paper's Section 7 UAV, reserve 0 unless stated):
//   flying d km takes 25 * d / 1.5 = 16.667 * d minutes and uses d / 1.5 of the battery;
//   charging e at efficiency rho takes e * 234.99 / rho minutes.
#include <catch2/catch.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/algorithms/registry.hpp"
#include "core/generator.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

// The showcase map, 0.08 km cells, monotone (west to east):
//
//                  M             rho: S 0.1, P 0.1, M 0.5, Q 1, D 0.1
//                /   \  (M-P, M-Q 0.8 km; S-M, M-D 1.36 km)
//   S ------ P ------ Q ------ D
//
//   S(0,0) P(0.72,0) M(1.2,0.64) Q(1.68,0) D(2.4,0)
//   legs: S-P 0.72 km (12 min, 0.48 battery), P-Q 0.96 (16 min, 0.64), Q-D 0.72 (12, 0.48),
//         P-M = M-Q 0.8 (13.333 min, 0.5333), S-M = M-D 1.36 (15-8-17 cells; 22.667, 0.90667).
//   out of range: S-Q 1.68, P-D 1.68, S-D 2.4.
//
// The simple paths, each charged optimally (Algorithm 1):
//   S-P-Q-D    2.40 km: P lands 0.52, charge to 0.64 for Q: 0.12 * 2349.9 = 281.988;
//                       Q lands 0, charge 0.48 at 1: 112.7952.        40 + 394.7832 = 434.7832
//   S-M-D      2.72 km: M lands 0.09333, charge to 0.90667: 0.81333 * 469.98 = 382.2504.
//                                                                    45.333 + 382.25 = 427.5837
//   S-M-Q-D    2.88 km: M lands 0.09333, Q is better and 0.8 away: charge to 0.53333:
//                       0.44 * 469.98 = 206.7912; Q lands 0, charge 0.48: 112.7952.
//                                                                    48 + 319.5864 = 367.5864
//   S-P-M-D    2.88 km: P charges 0.01333 at 0.1 (31.332), M 0.90667 at 0.5 (426.1152): 505.4472
//   S-P-M-Q-D  3.04 km: P 0.01333 at 0.1 (31.332), M 0.53333 at 0.5 (250.656), Q 0.48 at 1
//                       (112.7952).                               50.667 + 394.7832 = 445.4499
// So the optimum is S-M-Q-D at 367.5864 minutes.
Instance showcase() {
  Instance instance = showcase_map();
  instance.monotone = true;
  return instance;
}

void check_times(const Plan& plan, double total, double flight, double charge) {
  CHECK(plan.status == Status::ok);
  CHECK(plan.total_min == Approx(total));
  CHECK(plan.flight_min == Approx(flight));
  CHECK(plan.charge_min == Approx(charge));
}

TEST_CASE("d-dij: shortest path, charged to full", "[algorithms][d-dij]") {
  const Instance instance = showcase();
  const Plan plan = run(instance, "d-dij");
  // Shortest distance: S-P-Q-D, 2.4 km, flight 40 min. P lands 1 - 0.48 = 0.52 and fills to
  // min(1, 1.68 / 1.5) = 1: 0.48 * 234.99 / 0.1 = 1127.952. Q lands 1 - 0.64 = 0.36 and fills to
  // 0.72 / 1.5 = 0.48: 0.12 * 234.99 = 28.1988. Charge 1156.1508, total 1196.1508.
  CHECK(stop_ids(instance, plan) == Ids{"S", "P", "Q", "D"});
  const double charge = 0.48 * kFull / 0.1 + 0.12 * kFull;
  check_times(plan, 40 + charge, 40, charge);
  CHECK(plan.total_min == Approx(1196.1508));
  CHECK(plan.distance_km == Approx(2.4));
  REQUIRE(plan.stops.size() == 4);
  CHECK(plan.stops[1].energy_in == Approx(0.52));
  CHECK(plan.stops[1].energy_out == Approx(1.0));
  CHECK(plan.stops[2].energy_in == Approx(0.36));
  CHECK(plan.stops[2].energy_out == Approx(0.48));
  CHECK(plan.stops[3].energy_in == Approx(0.0).margin(1e-12));
}

TEST_CASE("w-dij: flight plus recharge weights, charged to full", "[algorithms][w-dij]") {
  const Instance instance = showcase();
  const Plan plan = run(instance, "w-dij");
  // Edge weights (flight + recharging the leg's energy at the place landed on; none into D):
  //   S->P 12 + 0.48 * 2349.9 = 1139.952   S->M 22.667 + 0.90667 * 469.98 = 448.782
  //   P->Q 16 + 0.64 * 234.99 = 166.394    M->Q 13.333 + 0.53333 * 234.99 = 138.661
  //   P->M 13.333 + 0.53333 * 469.98 = 263.989   Q->D 12   M->D 22.667
  // S-M-D 471.45 < S-M-Q-D 599.44 < S-P-Q-D 1318.35 (< the paths through P-M). Had the leg into
  // D been charged at D's rho 0.1, S-M-D would cost 471.45 + 0.90667 * 2349.9 and lose to S-M-Q-D.
  // Plan: M lands 0.09333, fills to 0.90667: 0.81333 * 469.98 = 382.2504; flight 2.72 km 45.333.
  CHECK(stop_ids(instance, plan) == Ids{"S", "M", "D"});
  const double flight = 2.72 * kPerKm;
  const double charge = (1.36 / 1.5 - (1 - 1.36 / 1.5)) * kFull / 0.5;
  check_times(plan, flight + charge, flight, charge);
  CHECK(plan.total_min == Approx(427.5837));
}

TEST_CASE("cta: Algorithm 1 on the shortest path, or on a given one", "[algorithms][cta]") {
  Instance instance = showcase();
  SECTION("the shortest-distance path by default") {
    const Plan plan = run(instance, "cta");
    // S-P-Q-D: at P (rho 0.1) Q is better and 0.96 km on: charge 0.52 -> 0.64, 0.12 * 2349.9 =
    // 281.988; Q (only the target ahead) fills 0 -> 0.48: 112.7952. Total 40 + 394.7832.
    CHECK(stop_ids(instance, plan) == Ids{"S", "P", "Q", "D"});
    const double charge = 0.12 * kFull / 0.1 + 0.48 * kFull;
    check_times(plan, 40 + charge, 40, charge);
    CHECK(plan.total_min == Approx(434.7832));
    REQUIRE(plan.stops.size() == 4);
    CHECK(plan.stops[1].energy_out == Approx(0.64));
    CHECK(plan.stops[2].energy_in == Approx(0.0).margin(1e-12));
  }
  SECTION("an explicit path") {
    instance.path = path_through(instance, "SPMQD");
    const Plan plan = run(instance, "cta");
    // S-P-M-Q-D, 3.04 km = 50.667 min. P: M (0.5 > 0.1) is 0.8 km on: 0.52 -> 0.53333,
    // 0.01333 * 2349.9 = 31.332. M: Q (1 > 0.5) 0.8 km on: 0 -> 0.53333, 0.53333 * 469.98 =
    // 250.656. Q: 0 -> 0.48, 112.7952. Charge 394.7832, total 445.4499.
    CHECK(stop_ids(instance, plan) == Ids{"S", "P", "M", "Q", "D"});
    const double charge =
        (0.8 / 1.5 - 0.52) * kFull / 0.1 + (0.8 / 1.5) * kFull / 0.5 + 0.48 * kFull;
    check_times(plan, 3.04 * kPerKm + charge, 3.04 * kPerKm, charge);
    CHECK(plan.total_min == Approx(445.4499));
  }
  SECTION("an explicit path with a leg beyond the range") {
    instance.path = path_through(instance, "SPD");  // P-D is 1.68 km
    const Plan plan = run(instance, "cta");
    CHECK(plan.status == Status::no_route);
    CHECK(plan.stops.empty());
    CHECK_THAT(plan.reason, Catch::Contains("P -> D"));
  }
}

TEST_CASE("goa-unpruned and goa find the optimum S-M-Q-D", "[algorithms][goa]") {
  const Instance instance = showcase();
  // See the table above showcase(): S-M-Q-D at 48 + 0.44 * 469.98 + 0.48 * 234.99 = 367.5864.
  // goa keeps it: adding Q after S-M, the only earlier place is S, which does not reach Q.
  const double charge = 0.44 * kFull / 0.5 + 0.48 * kFull;
  for (const char* algorithm : {"goa-unpruned", "goa", "exact"}) {
    INFO("algorithm " << algorithm);
    const Plan plan = run(instance, algorithm);
    CHECK(stop_ids(instance, plan) == Ids{"S", "M", "Q", "D"});
    check_times(plan, 48 + charge, 48, charge);
    CHECK(plan.total_min == Approx(367.5864));
    REQUIRE(plan.stops.size() == 4);
    CHECK(plan.stops[1].energy_in == Approx(1 - 1.36 / 1.5));
    CHECK(plan.stops[1].energy_out == Approx(0.8 / 1.5));
  }
}

TEST_CASE("exact: the same optimum without monotone", "[algorithms][exact]") {
  Instance instance = showcase();
  instance.monotone = false;
  // Walks that double back (S-M-P-Q-D, S-P-S-M-Q-D, ...) become legal, but none is faster here;
  // test_exact.cpp checks exact against an enumeration of all walks on maps of this size.
  const Plan plan = run(instance, "exact");
  CHECK(stop_ids(instance, plan) == Ids{"S", "M", "Q", "D"});
  CHECK(plan.total_min == Approx(367.5864));
}

TEST_CASE("every algorithm keeps the reserve", "[algorithms]") {
  // 0.3 km cells: S(0) A(1.2) D(2.4), reserve 0.1 (usable range 1.35 km).
  Instance instance = ascii_map({"S...A...D"}, 0.3, {{'S', 1.0}, {'A', 0.5}, {'D', 1.0}}, 'S', 'D');
  instance.uav.reserve = 0.1;
  // One path: A lands 1 - 0.8 = 0.2 and must leave with 0.1 + 0.8 = 0.9: 0.7 * 469.98 = 328.986.
  // D is reached with exactly the reserve. Total 40 + 328.986 = 368.986.
  for (const AlgorithmInfo& info : algorithms()) {
    if (!info.static_charging) continue;  // these maps are static
    INFO("algorithm " << info.name);
    const Plan plan = run(instance, info.name);
    CHECK(stop_ids(instance, plan) == Ids{"S", "A", "D"});
    check_times(plan, 40 + 0.7 * kFull / 0.5, 40, 0.7 * kFull / 0.5);
    REQUIRE(plan.stops.size() == 3);
    CHECK(plan.stops[1].energy_out == Approx(0.9));
    CHECK(plan.stops[2].energy_in == Approx(0.1));
  }
}

TEST_CASE("a direct leg needs no stop", "[algorithms]") {
  const Instance instance = ascii_map({"S....D"}, 0.25, {{'S', 1.0}, {'D', 1.0}}, 'S', 'D');
  for (const AlgorithmInfo& info : algorithms()) {
    if (!info.static_charging) continue;  // these maps are static
    INFO("algorithm " << info.name);
    const Plan plan = run(instance, info.name);
    CHECK(stop_ids(instance, plan) == Ids{"S", "D"});
    check_times(plan, 1.25 * kPerKm, 1.25 * kPerKm, 0);  // 20.833 min, nothing charged
  }
}

TEST_CASE("no route: every algorithm says so and why", "[algorithms]") {
  // 0.3 km cells: S(0) A(1.8) D(3.6); every leg is 1.8 km or more.
  Instance instance =
      ascii_map({"S.....A.....D"}, 0.3, {{'S', 1.0}, {'A', 1.0}, {'D', 1.0}}, 'S', 'D');
  for (const bool monotone : {true, false}) {
    instance.monotone = monotone;
    for (const AlgorithmInfo& info : algorithms()) {
      if (!info.static_charging) continue;  // these maps are static
      INFO("algorithm " << info.name << ", monotone " << monotone);
      const Plan plan = run(instance, info.name);
      CHECK(plan.status == Status::no_route);
      CHECK(plan.stops.empty());
      CHECK_FALSE(plan.reason.empty());
    }
  }
  instance.path = std::vector<PlaceIndex>{0, 1, 2};
  const Plan plan = run(instance, "cta");
  CHECK(plan.status == Status::no_route);
  CHECK_THAT(plan.reason, Catch::Contains("S -> A"));
}

TEST_CASE("the search budget of goa and goa-unpruned", "[algorithms][goa][budget]") {
  // 14 landing places in 4 x 4 km: many monotone paths; the best route has six legs.
  Instance instance = paper_map(
      {.side_km = 4, .landing_places = 14, .min_efficiency = 0.1, .seed = 7, .monotone = true});
  const Plan w_dij = run(instance, "w-dij");
  REQUIRE(w_dij.status == Status::ok);
  const Plan unlimited = run(instance, "goa-unpruned");
  REQUIRE(unlimited.status == Status::ok);
  REQUIRE(unlimited.stats.expansions > 1000);  // the full search takes many extensions
  REQUIRE(unlimited.stops.size() == 7);

  instance.budget.max_expansions = 3;
  SECTION("goa-unpruned stops, with or without a plan") {
    const Plan plan = run(instance, "goa-unpruned");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK_FALSE(plan.reason.empty());
    CHECK(plan.stats.expansions <= 4);
    CHECK(plan.stops.empty());  // three extensions cannot reach D, which is 4 km away
  }
  SECTION("goa stops and returns at least the w-dij plan it starts from") {
    const Plan plan = run(instance, "goa");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK_FALSE(plan.reason.empty());
    REQUIRE_FALSE(plan.stops.empty());
    CHECK(plan.total_min <= w_dij.total_min * (1 + 1e-9));
    CHECK(plan.total_min >= unlimited.total_min * (1 - 1e-9));
  }
  SECTION("a time limit of zero also stops the search") {
    // The meter reads the clock at its first check (then every 1,024 units of work); with 20
    // places the full search takes ~50000 extensions.
    Instance larger = paper_map(
        {.side_km = 4, .landing_places = 20, .min_efficiency = 0.1, .seed = 7, .monotone = true});
    const Plan full = run(larger, "goa-unpruned");
    REQUIRE(full.status == Status::ok);
    larger.budget.time_limit_ms = 0;
    const Plan plan = run(larger, "goa-unpruned");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK_THAT(plan.reason, Catch::Contains("time limit of 0 ms"));
    CHECK(plan.stats.expansions < full.stats.expansions);
  }
}

TEST_CASE("the registry lists the algorithms by name", "[algorithms]") {
  Ids names;
  for (const AlgorithmInfo& info : algorithms())
    names.emplace_back(info.name);
  CHECK(names ==
        Ids{"exact", "goa", "goa-unpruned", "heuristic", "dg-cta", "cta", "d-dij", "w-dij"});
  CHECK(find_algorithm("goa") != nullptr);
  CHECK(find_algorithm("GOA") == nullptr);
  CHECK(find_algorithm("dijkstra") == nullptr);
}

}  // namespace
}  // namespace sunroute::test
