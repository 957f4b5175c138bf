// Fleet dispatch: start battery, place blocks, no-fly zones and charge factors. The
// factor decorator against numerical integration, the geometry, the input checks, the schedule
// builder's waiting and the validator's reports. The exact solver under them:
// test_constraints_exact.cpp.
#include <algorithm>
#include <catch2/catch.hpp>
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
namespace {

using Ring = std::vector<std::pair<Km, Km>>;

std::vector<std::string> violations_of(const Instance& instance, const Plan& plan) {
  const auto charging = make_charging_model(instance);
  return validate_plan(instance, *charging, plan);
}

// S(0,0) -- D(1.2,0): one 20-minute leg that uses 0.8 of the battery.
Instance one_leg() {
  return ascii_map({"S.....D"}, 0.2, {{'S', 1.0}, {'D', 1.0}}, 'S', 'D');
}

}  // namespace

TEST_CASE("charge factors: the rate is the base times the factors in force, which multiply",
          "[constraints][factors]") {
  Instance instance = one_leg();
  instance.places[0].rho = 0.5;
  instance.charge_factors = {{0, {100, 200}, 0.5}, {0, {150, 300}, 0.2}, {0, {400, 450}, 0.0}};
  const auto model = make_charging_model(instance);
  const double r = 0.5 / kFull;
  CHECK(model->rate(0, 50) == Approx(r));
  CHECK(model->rate(0, 100) == Approx(0.5 * r));  // windows are [from, to)
  CHECK(model->rate(0, 160) == Approx(0.1 * r));  // both: 0.5 * 0.2
  CHECK(model->rate(0, 200) == Approx(0.2 * r));
  CHECK(model->rate(0, 420) == 0.0);
  CHECK(model->rate(0, 450) == Approx(r));
  CHECK(model->rate(1, 160) == Approx(1.0 / kFull));  // another place is untouched
  // 100 + 50 * 0.5 + 50 * 0.1 + 100 * 0.2 + 100 + 0 + 50 minutes at the full rate.
  CHECK(model->energy_gained(0, 0, 500) == Approx(300 * r));
  CHECK(model->cumulative_energy(0, 500) - model->cumulative_energy(0, 0) == Approx(300 * r));
  // A charge that runs into the factor-0 window goes on after it ends.
  CHECK(model->time_to_gain(0, 440, 5 * r) == Approx(455));
  CHECK(model->time_to_gain(0, 410, 1e-12) == Approx(450));
  CHECK_FALSE(model->is_static());  // the rate changes with time now
  CHECK(plain_static(*model) == nullptr);
  CHECK(model->name() == "static");
  CHECK(sun_model(*model).is_static());
  // Factors that change nothing leave the plain model.
  instance.charge_factors = {{0, {100, 200}, 1.0}, {1, {50, 50}, 0.5}};
  const auto plain = make_charging_model(instance);
  CHECK(plain->is_static());
  CHECK(plain_static(*plain) != nullptr);
}

TEST_CASE("charge factors: closed forms agree with numeric integration over the pieces",
          "[constraints][factors]") {
  std::mt19937_64 bits(11);
  for (const char* base : {"static", "kaplanis"}) {
    Instance instance = two_legs(0.6);
    instance.charging_model = base;
    for (int k = 0; k < 8; ++k) {
      const Minutes from = uniform(bits, 0, 2500);
      instance.charge_factors.push_back({static_cast<PlaceIndex>(k % 2),
                                         {from, from + uniform(bits, 5, 600)},
                                         k % 4 == 3 ? 0.0 : uniform(bits, 0.05, 1)});
    }
    const auto model = make_charging_model(instance);
    const Graph graph(instance);
    double best = 0;
    for (PlaceIndex p = 0; p < 3; ++p)
      best = std::max(best, model->peak_rate(p));
    for (int trial = 0; trial < 24; ++trial) {
      const PlaceIndex place = static_cast<PlaceIndex>(trial % 3);
      const Minutes t0 = uniform(bits, 0, 2500), t1 = t0 + uniform(bits, 0, 900);
      INFO(base << ", place " << place << ", from " << t0 << " to " << t1);
      const Energy gained = model->energy_gained(place, t0, t1);
      CHECK(gained == Approx(integrate_rate(*model, place, t0, t1)).epsilon(1e-5).margin(1e-9));
      CHECK(model->cumulative_energy(place, t1) - model->cumulative_energy(place, t0) ==
            Approx(gained).margin(1e-12));
      // time_to_gain is the earliest time the charge is done.
      const Energy want = uniform(bits, 0.001, 0.6);
      const Minutes done = model->time_to_gain(place, t0, want);
      if (std::isfinite(done)) {
        CHECK(model->energy_gained(place, t0, done) == Approx(want).epsilon(1e-9));
        CHECK(model->energy_gained(place, t0, done - 1e-3) < want);
      }
      // The bounds the exact solver prunes with stay bounds: factors are at most 1.
      CHECK(model->rate(place, t0) <= model->peak_rate(place) * (1 + 1e-12));
      CHECK(model->earliest_gain_bound(t0, want * best / model->peak_rate(place)) <= done + 1e-9);
    }
  }
}

TEST_CASE("a leg meets a zone when it crosses or touches the polygon", "[constraints][geometry]") {
  const Ring square = box(1, -1, 2, 1);
  CHECK(segment_meets_ring(0, 0, 3, 0, square));        // straight through
  CHECK(segment_meets_ring(1.5, 0, 1.6, 0.1, square));  // wholly inside
  CHECK(segment_meets_ring(1.5, 0, 5, 5, square));      // from inside out
  CHECK(segment_meets_ring(0, 1, 3, 1, square));        // along an edge
  CHECK(segment_meets_ring(0, 0, 2, 2, square));        // touching the corner (1, 1) only
  CHECK(segment_meets_ring(0, 0, 1, 0, square));        // ending on the boundary
  CHECK_FALSE(segment_meets_ring(0, 0, 0.99, 0, square));
  CHECK_FALSE(segment_meets_ring(0, 1.000001, 3, 1.000001, square));  // a millimetre above
  CHECK(segment_meets_ring(0, 1 + 0.5e-9, 3, 1 + 0.5e-9, square));    // within a micrometre
  const Ring triangle{{0, 0}, {2, 0}, {1, 2}};
  CHECK(segment_meets_ring(1, 2, 1, 3, triangle));  // a vertex
  CHECK_FALSE(segment_meets_ring(1.6, 1.5, 3, 1.5, triangle));
  // A concave ring: the notch is outside.
  const Ring notch{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  CHECK_FALSE(segment_meets_ring(1.5, 2, 1.5, 4, notch));
  CHECK(segment_meets_ring(1.5, 0.5, 1.5, 4, notch));
}

TEST_CASE("the validator's own zone test agrees with the solvers' on random legs",
          "[constraints][geometry][validator]") {
  // A plan that flies one leg while a zone is active is flagged exactly when
  // segment_meets_ring says the leg meets the zone (away from the micrometre of tolerance).
  std::mt19937_64 bits(5);
  int met = 0, missed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Instance instance;
    const Km ax = uniform(bits, 0, 2), ay = uniform(bits, 0, 2);
    const double angle = uniform(bits, 0, 6.283), length = uniform(bits, 0.1, 1.4);
    instance.places = {{"S", ax, ay, 1},
                       {"D", ax + length * std::cos(angle), ay + length * std::sin(angle), 1}};
    instance.target = 1;
    // A random star-shaped ring around a point near the leg.
    const double along = uniform(bits, -0.3, 1.3);
    const Km cx = ax + along * length * std::cos(angle) + uniform(bits, -0.5, 0.5);
    const Km cy = ay + along * length * std::sin(angle) + uniform(bits, -0.5, 0.5);
    Ring ring;
    const int sides = 3 + trial % 6;
    for (int k = 0; k < sides; ++k) {
      const double a = 6.283 * k / sides + uniform(bits, 0, 0.5), r = uniform(bits, 0.05, 0.6);
      ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
    }
    instance.no_fly = {{ring, {-1e6, 1e6}}};
    if (constraint_problem(instance)) continue;
    const bool meets = segment_meets_ring(instance.places[0].x_km, instance.places[0].y_km,
                                          instance.places[1].x_km, instance.places[1].y_km, ring);
    Instance clear = instance;
    clear.no_fly.clear();
    const Plan plan = solve(clear, "exact");
    REQUIRE(plan.status == Status::ok);
    INFO("trial " << trial);
    CHECK(reports(violations_of(instance, plan), "through no-fly zone 0") == meets);
    (meets ? met : missed) += 1;
  }
  CHECK(met > 50);
  CHECK(missed > 50);
}

TEST_CASE("constraint_problem names the bad field of every constraint", "[constraints][input]") {
  Instance instance = two_legs();
  CHECK_FALSE(constraint_problem(instance).has_value());
  auto field = [&]() {
    const auto problem = constraint_problem(instance);
    return problem ? problem->field : std::string("none");
  };
  SECTION("start energy in [reserve, 1]") {
    instance.start_energy = 1.01;
    CHECK(field() == "/start_energy");
    instance.uav.reserve = 0.2;
    instance.start_energy = 0.19;
    CHECK(field() == "/start_energy");
    instance.start_energy = 0.2;  // landed on the reserve: it charges before it flies
    CHECK(field() == "none");
    instance.start_energy = std::nan("");
    CHECK(field() == "/start_energy");
  }
  SECTION("blocks") {
    instance.blocks = {{1, {10, 20}}, {7, {10, 20}}};
    CHECK(field() == "/blocks/1/place");
    instance.blocks[1] = {2, {20, 20}};
    CHECK(field() == "/blocks/1/to_min");
    instance.blocks[1] = {2, {std::numeric_limits<double>::infinity(), 30}};
    CHECK(field() == "/blocks/1/from_min");
  }
  SECTION("zones") {
    instance.no_fly = {{box(0, 0, 1, 1), {0, 10}}, {{{0, 0}, {1, 0}}, {0, 10}}};
    CHECK(field() == "/no_fly/1/ring");
    instance.no_fly[1].ring = {{0, 0}, {1, 0}, {2, 0}};  // no area
    CHECK(field() == "/no_fly/1/ring");
    instance.no_fly[1].ring = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};  // a bow tie
    CHECK(field() == "/no_fly/1/ring");
    instance.no_fly[1].ring = {{0, 0}, {1, 0}, {1, 0}, {0, 1}};  // a repeated vertex
    CHECK(field() == "/no_fly/1/ring/2");
    instance.no_fly[1].ring = {{0, 0}, {1, std::nan("")}, {0, 1}};
    CHECK(field() == "/no_fly/1/ring/1");
    instance.no_fly[1].ring = {{0, 0}, {1, 0}, {0, 1}};
    instance.no_fly[1].window = {5, 1};
    CHECK(field() == "/no_fly/1/to_min");
  }
  SECTION("charge factors") {
    instance.charge_factors = {{0, {0, 10}, 0.0}, {0, {0, 10}, 1.5}};
    CHECK(field() == "/charge_factors/1/factor");
    instance.charge_factors[1] = {3, {0, 10}, 0.5};
    CHECK(field() == "/charge_factors/1/place");
  }
  SECTION("solve() refuses what the check refuses") {
    instance.start_energy = -0.1;
    CHECK_THROWS_AS(solve(instance, "exact"), std::invalid_argument);
  }
}

TEST_CASE("schedule_route waits on the ground for a zone to clear the leg",
          "[constraints][schedule]") {
  Instance instance = one_leg();
  instance.no_fly = {{box(0.5, -0.1, 0.7, 0.1), {0, 60}}};
  for (const char* algorithm : {"cta", "d-dij", "w-dij", "exact", "goa"}) {
    INFO(algorithm);
    const Plan plan = solve(instance, algorithm);
    require_valid(instance, plan);
    REQUIRE(stop_ids(instance, plan) == Ids{"S", "D"});
    CHECK(plan.stops[0].depart_min == Approx(60));  // the zone's window ends: [0, 60)
    CHECK(plan.stops[0].wait_min == Approx(60));
    CHECK(plan.total_min == Approx(80));
  }
  // A flight that ends before the zone opens may go; one that would still fly then may not.
  instance.no_fly[0].window = {30, 60};
  CHECK(solve(instance, "cta").total_min == Approx(20));
  instance.no_fly[0].window = {20, 60};  // the landing instant meets it
  CHECK(solve(instance, "cta").total_min == Approx(80));
  // On the ground inside a zone the UAV stays until it ends: every leg from there touches it.
  instance.no_fly[0] = {box(-0.1, -0.1, 0.1, 0.1), {0, 45}};
  CHECK(solve(instance, "cta").stops[0].depart_min == Approx(45));
}

TEST_CASE("schedule_route waits to land when the next place is blocked at the landing",
          "[constraints][schedule]") {
  Instance instance = one_leg();
  instance.blocks = {{1, {10, 50}}};  // D
  const Plan plan = solve(instance, "cta");
  require_valid(instance, plan);
  CHECK(plan.stops[0].depart_min == Approx(30));
  CHECK(plan.stops[1].arrive_min == Approx(50));  // exactly when the block ends
  CHECK(plan.stops[1].arrive_min >= 50);
  // The target's ground span is the instant of arrival: a block after it does not matter.
  instance.blocks = {{1, {21, 50}}};
  CHECK(solve(instance, "cta").total_min == Approx(20));
}

TEST_CASE("schedule_route says which place and zone when waiting is impossible",
          "[constraints][schedule]") {
  Instance instance = one_leg();
  SECTION("the source is blocked at the start") {
    instance.blocks = {{0, {0, 100}}};
    const Plan plan = solve(instance, "cta");
    CHECK(plan.status == Status::no_route);
    CHECK(plan.reason.find("S is blocked from 0 to 100 min") != std::string::npos);
    CHECK(plan.reason.find("starts there") != std::string::npos);
    require_valid(instance, plan);
    CHECK(solve(instance, "exact").status == Status::no_route);
    // The path searches say so too: goa with W-Dij's reason, goa-unpruned in its own words.
    CHECK(solve(instance, "goa").reason.find("S is blocked") != std::string::npos);
    const Plan unpruned = solve(instance, "goa-unpruned");
    CHECK(unpruned.status == Status::no_route);
    CHECK(unpruned.reason.find("no path's schedule honours the blocks") != std::string::npos);
  }
  SECTION("the zone keeps the UAV on the ground into a block of its place") {
    instance.no_fly = {{box(0.5, -0.1, 0.7, 0.1), {0, 60}}};
    instance.blocks = {{0, {5, 100}}};
    const Plan plan = solve(instance, "cta");
    CHECK(plan.status == Status::no_route);
    INFO(plan.reason);
    CHECK(plan.reason.find("S is blocked from 5 to 100 min") != std::string::npos);
    CHECK(plan.reason.find("no-fly zone 0") != std::string::npos);
    // No plan at all: the UAV cannot leave before 5 nor wait at S.
    CHECK(solve(instance, "exact").status == Status::no_route);
  }
  SECTION("charging runs into a block of the place") {
    Instance line = two_legs();
    line.blocks = {{1, {30, 100}}};  // A, where the UAV charges from 20 to 161
    const Plan plan = solve(line, "cta");
    CHECK(plan.status == Status::no_route);
    INFO(plan.reason);
    CHECK(plan.reason.find("A is blocked from 30 to 100 min") != std::string::npos);
    CHECK(plan.reason.find("charging for leg A -> D") != std::string::npos);
  }
}

TEST_CASE("a start battery below full charges at the source first", "[constraints][start]") {
  // S rho 0.2, A rho 1 1.2 km on, D 1.2 km further: A -> D needs 0.8 of the battery.
  Instance instance = two_legs(0.2);
  SECTION("enough to reach A: leave at once, charge at A") {
    instance.start_energy = 0.9;  // lands at A with 0.1, charges 0.7 there
    for (const char* algorithm : {"exact", "cta", "goa", "goa-unpruned", "w-dij", "d-dij"}) {
      INFO(algorithm);
      const Plan plan = solve(instance, algorithm);
      require_valid(instance, plan);
      CHECK(plan.stops[0].energy_in == Approx(0.9));
      if (std::string(algorithm) == "exact" || std::string(algorithm) == "cta")
        CHECK(plan.total_min == Approx(40 + 0.7 * kFull));
    }
  }
  SECTION("not enough: charge the missing tenth at S, slowly") {
    instance.start_energy = 0.7;
    const Plan plan = solve(instance, "exact");
    require_valid(instance, plan);
    CHECK(plan.stops[0].charge_min == Approx(0.1 * kFull / 0.2));
    CHECK(plan.total_min == Approx(40 + 0.1 * kFull / 0.2 + 0.8 * kFull));
  }
  SECTION("landed on the reserve: everything it flies is charged at S") {
    instance.uav.reserve = 0.1;
    instance.start_energy = 0.1;
    for (const char* algorithm : {"exact", "cta", "goa", "w-dij", "d-dij"}) {
      INFO(algorithm);
      const Plan plan = solve(instance, algorithm);
      require_valid(instance, plan);
      REQUIRE(plan.status == Status::ok);
      CHECK(plan.stops[0].energy_in == Approx(0.1));
      CHECK(plan.stops[0].charge_min > 0);
    }
    // Each leg costs 0.8 and must leave 0.1: 0.8 charged at S (rho 0.2) and 0.8 at A (rho 1).
    CHECK(solve(instance, "exact").total_min == Approx(40 + 0.8 * kFull / 0.2 + 0.8 * kFull));
  }
  SECTION("landed on the reserve under a time-dependent model: every dynamic algorithm") {
    instance.charging_model = "kaplanis";
    instance.uav.reserve = 0.1;
    instance.start_energy = 0.1;
    const Plan plan = solve(instance, "exact");
    require_valid(instance, plan);
    REQUIRE(plan.status == Status::ok);
    CHECK(plan.stops[0].charge_min > 0);
    check_exact_dynamic(instance);  // heuristic, dg-cta, cta, w-dij, d-dij: valid, none faster
  }
  SECTION("the time-dependent models start there too") {
    instance.charging_model = "kaplanis";
    instance.start_energy = 0.75;
    const Plan plan = solve(instance, "exact");
    require_valid(instance, plan);
    CHECK(plan.stops[0].energy_in == Approx(0.75));
    check_exact_dynamic(instance);
  }
}

TEST_CASE("the validator reports blocks, zones, factors and the start battery",
          "[constraints][validator]") {
  Instance instance = two_legs();
  const Plan plan = solve(instance, "exact");  // S 0-0, A 20-160.994, D 180.994
  REQUIRE(plan.status == Status::ok);
  REQUIRE(violations_of(instance, plan).empty());
  Instance changed = instance;
  std::string expected;
  SECTION("a stop on the ground during a block of its place") {
    changed.blocks = {{1, {100, 110}}};
    expected = "stop 1 (A): on the ground 20 to ";
  }
  SECTION("the target blocked at the arrival") {
    changed.blocks = {{2, {170, 190}}};
    expected = "stop 2 (D): on the ground";
  }
  SECTION("a leg through an active zone") {
    changed.no_fly = {{box(1.7, -0.2, 1.9, 0.2), {170, 175}}};
    expected = "leg A -> D flies";
  }
  SECTION("a charge the factors do not allow") {
    changed.charge_factors = {{1, {50, 60}, 0.5}};
    expected = "stop 1 (A): battery after charging";
  }
  SECTION("the battery at the source") {
    changed.start_energy = 0.9;
    expected = "battery at the source";
  }
  const auto found = violations_of(changed, plan);
  INFO(expected);
  CHECK(reports(found, expected));
  // A block or zone that misses the plan by a whisker is not reported.
  Instance near = instance;
  near.blocks = {{1, {0, 20}}, {1, {plan.stops[1].depart_min + 1e-3, 400}}};
  near.no_fly = {{box(1.7, -0.2, 1.9, 0.2), {0, plan.stops[1].depart_min}}};
  CHECK(violations_of(near, plan).empty());
}

TEST_CASE("a UAV that cannot land before a block ends waits full at the place before it",
          "[constraints][exact][drawn]") {
  // A is blocked from 30 to 400. Landing at 20 leaves ten minutes to charge, far from the 0.6
  // that A -> D needs, so the UAV must land at A when the block ends: it waits at S, full, until
  // 380, lands at 400, charges 0.6 at rho 1 and arrives at 540.994 + 20. schedule_route on its
  // own cannot find this (it never waits where nothing is blocked), so cta fails.
  Instance instance = two_legs();
  instance.blocks = {{1, {30, 400}}};
  CHECK(solve(instance, "cta").status == Status::no_route);
  const Plan exact = solve(instance, "exact");
  require_valid(instance, exact);
  REQUIRE(stop_ids(instance, exact) == Ids{"S", "A", "D"});
  CHECK(exact.stops[1].arrive_min >= 400);
  CHECK(exact.total_min == Approx(420 + 0.6 * kFull).margin(0.11));
  REQUIRE(exact.stats.lower_bound_min.has_value());
  CHECK(*exact.stats.lower_bound_min <= 420 + 0.6 * kFull + 1e-6);
  CHECK(exact.total_min - *exact.stats.lower_bound_min <= 0.5);
  CHECK(exact.total_min <= brute_force_grid(instance, 0.1, exact.total_min + 5) + 1e-6);
}

}  // namespace sunroute::test
