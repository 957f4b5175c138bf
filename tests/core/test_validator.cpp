// The validator replays plans independently: an untouched plan passes, and each kind of
// tampering is reported.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/validator.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

// 0.1 km cells: S(0,0), A(1.2,0) rho 0.5, B(1.2,0.5) rho 1, D(2.4,0); S-A = A-D = 1.2 km,
// S-B = B-D = 1.3 km (5-12-13), A-B 0.5, S-D 2.4 (out of range). exact flies S-B-D:
// B lands 1 - 1.3/1.5 = 0.13333, charges to 0.86667 at rho 1 (172.326 min), total 215.659.
Instance triangle() {
  Instance instance = ascii_map(
      {
          "............B............",
          ".........................",
          ".........................",
          ".........................",
          ".........................",
          "S...........A...........D",
      },
      0.1, {{'S', 1.0}, {'A', 0.5}, {'B', 1.0}, {'D', 1.0}}, 'S', 'D');
  instance.monotone = true;
  return instance;
}

std::vector<std::string> violations(const Instance& instance, const Plan& plan) {
  const StaticCharging charging(instance);
  return validate_plan(instance, charging, plan);
}

std::string listing(const std::vector<std::string>& found) {
  std::string text;
  for (const std::string& line : found)
    text += "\n  " + line;
  return text;
}

TEST_CASE("the validator accepts every algorithm's plan", "[validator]") {
  const Instance instance = triangle();
  for (const AlgorithmInfo& info : algorithms()) {
    if (!info.static_charging) continue;  // these maps are static
    const Plan plan = solve(instance, info.name);
    INFO(info.name << listing(violations(instance, plan)));
    CHECK(plan.status == Status::ok);
    CHECK(violations(instance, plan).empty());
  }
  const Plan exact = solve(instance, "exact");
  REQUIRE(exact.stops.size() == 3);
  CHECK(exact.total_min == Approx(2.6 * 25 / 1.5 + (2 * 1.3 / 1.5 - 1) * 234.99));
}

TEST_CASE("the validator catches tampered plans", "[validator]") {
  const Instance instance = triangle();
  Plan plan = solve(instance, "exact");
  REQUIRE(plan.stops.size() == 3);  // S, B, D
  REQUIRE(violations(instance, plan).empty());
  std::string expected;

  SECTION("a stop's landing battery") {
    plan.stops[1].energy_in += 0.05;
    expected = "battery on landing";
  }
  SECTION("a landing battery that is consistent afterwards but impossible") {
    plan.stops[1].energy_in += 0.05;  // as if B were reached with more energy, and charged less
    plan.stops[1].charge_min -= 0.05 * 234.99;
    plan.stops[1].depart_min -= 0.05 * 234.99;
    expected = "leg S -> B: battery on landing";
  }
  SECTION("an arrival a minute late") {
    plan.stops[1].arrive_min += 1;
    expected = "leg S -> B: arrival time";
  }
  SECTION("an arrival a minute early at the target") {
    plan.stops[2].arrive_min -= 1;
    plan.total_min -= 1;
    expected = "leg B -> D: arrival time";
  }
  SECTION("a leg longer than the range") {
    // Fly S -> D directly (2.4 km), with the energies and times the physics would give.
    const Stop source = plan.stops[0];
    Stop target = plan.stops[2];
    target.arrive_min = target.depart_min = 2.4 * 25 / 1.5;
    target.energy_in = target.energy_out = 1 - 2.4 / 1.5;
    plan.stops = {source, target};
    plan.flight_min = plan.total_min = 2.4 * 25 / 1.5;
    plan.charge_min = 0;
    plan.distance_km = 2.4;
    expected = "leg S -> D is longer than the range";
  }
  SECTION("the wrong total") {
    plan.total_min += 0.5;
    expected = "total_min";
  }
  SECTION("the wrong flight and charge sums") {
    plan.flight_min += 3;
    plan.charge_min -= 3;
    expected = "flight_min";
  }
  SECTION("a plan that starts elsewhere than the source") {
    plan.stops[0].place = index_of(instance, "A");
    expected = "the first stop is not the source";
  }
  SECTION("a plan that ends elsewhere than the target") {
    plan.stops[2].place = index_of(instance, "A");
    expected = "the last stop is not the target";
  }
  SECTION("charging at the target") {
    Stop& target = plan.stops[2];
    target.charge_min = 10;
    target.depart_min = target.arrive_min + 10;
    target.energy_out = target.energy_in + 10 / 234.99;
    plan.charge_min += 10;
    expected = "charges at the target";
  }
  SECTION("leaving with more than a full battery") {
    plan.stops[1].energy_out = 1.05;
    expected = "leaves above a full battery";
  }
  SECTION("a negative charging time") {
    plan.stops[0].charge_min = -1;
    expected = "negative charging time";
  }
  SECTION("a route where the instance asked for none") {
    plan.status = Status::no_route;
    plan.reason = "made up";
    expected = "a plan without a route lists stops";
  }
  SECTION("no route without a reason") {
    plan = Plan{};
    plan.status = Status::no_route;
    expected = "gives no reason";
  }
  SECTION("a backward leg on a monotone instance") {
    // d-dij flies S-A-D; send its last leg back west to S instead (the same 1.2 km).
    plan = solve(instance, "d-dij");
    REQUIRE(plan.stops.size() == 3);
    plan.stops[2].place = index_of(instance, "S");
    expected = "flies back along the source->target axis";
  }
  const std::vector<std::string> found = violations(instance, plan);
  INFO("expected \"" << expected << "\" among:" << listing(found));
  CHECK(reports(found, expected));
}

TEST_CASE("the validator checks the reserve and the start time", "[validator]") {
  Instance instance = triangle();
  instance.uav.reserve = 0.1;
  instance.start_min = 600;  // 10:00
  // usable range 1.35 km: S-B-D (1.3 km legs) is still allowed. B lands 0.13333 >= 0.1 and
  // charges to 0.96667; the clock starts at 600.
  Plan plan = solve(instance, "exact");
  REQUIRE(plan.status == Status::ok);
  REQUIRE(violations(instance, plan).empty());
  CHECK(plan.stops.front().arrive_min == 600);
  CHECK(plan.stops.back().arrive_min == Approx(600 + plan.total_min));
  CHECK(plan.stops[1].energy_out == Approx(0.1 + 1.3 / 1.5));

  SECTION("landing below the reserve") {
    // Charge less at B: leave with 0.9 and land at D with 0.9 - 0.86667 = 0.0333 < 0.1.
    Stop& b = plan.stops[1];
    const double less = b.energy_out - 0.9;
    b.energy_out = 0.9;
    b.charge_min -= less * 234.99;
    b.depart_min -= less * 234.99;
    Stop& d = plan.stops[2];
    d.energy_in = d.energy_out = 0.9 - 1.3 / 1.5;
    d.arrive_min = d.depart_min = b.depart_min + 1.3 * 25 / 1.5;
    plan.charge_min -= less * 234.99;
    plan.total_min -= less * 234.99;
    const std::vector<std::string> found = violations(instance, plan);
    INFO(listing(found));
    CHECK(found.size() == 1);
    CHECK(reports(found, "stop 2 (D): lands below the reserve"));
  }
  SECTION("a plan timed from zero instead of the start time") {
    for (Stop& stop : plan.stops) {
      stop.arrive_min -= 600;
      stop.depart_min -= 600;
    }
    CHECK(reports(violations(instance, plan), "arrival at the source"));
  }
}

}  // namespace
}  // namespace sunroute::test
