// Drone profiles: the payload's linear range, the Uav made from a profile, the built-in
// paper-2022, the value checks; and drawn maps where the drone and its parcel change the plan,
// with the times worked out by hand and every plan replayed by the validator.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "core/algorithms/registry.hpp"
#include "core/uav_profile.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

// A 3 km drone with the paper's speed (0.06 km/min: 50 min on a full battery) that charges in
// 120 min at rho = 1 and carries up to 2 kg, with 2 km of range at 2 kg.
UavProfile long_range() {
  UavProfile profile;
  profile.id = "x3";
  profile.name = "three kilometres";
  profile.max_range_km = 3.0;
  profile.max_flight_min = 50.0;
  profile.full_charge_min = 120.0;
  profile.max_payload_kg = 2.0;
  profile.range_at_max_payload_km = 2.0;
  return profile;
}

//   S .... L .... D     S-L and L-D 1.2 km, S-D 2.4 km; rho 1 everywhere, static charging
Instance line_map(const Uav& uav) {
  Instance instance =
      ascii_map({"S.....L.....D"}, 0.2, {{'S', 1.0}, {'L', 1.0}, {'D', 1.0}}, 'S', 'D');
  instance.uav = uav;
  return instance;
}

}  // namespace

TEST_CASE("paper-2022 is Section 7's UAV, bit for bit, and the default Uav") {
  const UavProfile& paper = paper_2022_profile();
  CHECK(paper.id == "paper-2022");
  const Uav uav = paper.uav();
  const Uav defaults;
  CHECK(uav.max_range_km == defaults.max_range_km);
  CHECK(uav.max_flight_min == defaults.max_flight_min);
  CHECK(uav.full_charge_min == defaults.full_charge_min);
  CHECK(uav.reserve == defaults.reserve);
  CHECK(uav.max_range_km == 1.5);
  CHECK(uav.max_flight_min == 25.0);
  CHECK(uav.full_charge_min == 234.99);
  CHECK_FALSE(profile_problem(paper));
  CHECK(payload_problem(paper, 0.0) == std::nullopt);
  CHECK(payload_problem(paper, 0.1));  // it models no parcel
}

TEST_CASE("the range falls linearly with the payload and the speed stays") {
  const UavProfile profile = long_range();
  CHECK(profile.range_km(0) == 3.0);
  CHECK(profile.range_km(1.0) == Approx(2.5));
  CHECK(profile.range_km(2.0) == Approx(2.0));
  CHECK(profile.range_km(0.5) == Approx(2.75));
  const Uav loaded = profile.uav(1.0);
  CHECK(loaded.max_range_km == Approx(2.5));
  CHECK(loaded.max_flight_min == Approx(2.5 / 0.06));  // 41.67 min at 0.06 km/min
  CHECK(loaded.flight_min(1.2) == Approx(20.0));       // 1.2 km at the same speed
  CHECK(loaded.flight_energy(1.2) == Approx(1.2 / 2.5));
  CHECK(profile.uav(0, 0.25).reserve == 0.25);
}

TEST_CASE("a 3 km drone flies straight where paper-2022 must stop, and a heavy parcel stops it") {
  // paper-2022: S-D is 2.4 km > 1.5, so S-L-D. At L after 20 min with 1 - 1.2/1.5 = 0.2; it
  // needs 0.8 for L-D: 0.6 of a battery at rho 1 is 0.6 * 234.99 = 140.994 min. Total 180.994.
  const Instance paper = line_map(paper_2022_profile().uav());
  const Plan split = run(paper, "exact");
  REQUIRE(split.status == Status::ok);
  CHECK(stop_ids(paper, split) == std::vector<std::string>{"S", "L", "D"});
  CHECK(split.total_min == Approx(40.0 + 0.6 * 234.99));

  // x3 empty: 2.4 km < 3 km nonstop, 2.4 / 0.06 = 40 min.
  const Instance empty = line_map(long_range().uav(0));
  const Plan straight = run(empty, "exact");
  REQUIRE(straight.status == Status::ok);
  CHECK(stop_ids(empty, straight) == std::vector<std::string>{"S", "D"});
  CHECK(straight.total_min == Approx(40.0));

  // x3 with 1 kg: 2.5 km of range, still straight; the landing has 1 - 2.4/2.5 = 0.04 left.
  const Instance one_kg = line_map(long_range().uav(1.0));
  const Plan still = run(one_kg, "exact");
  CHECK(stop_ids(one_kg, still) == std::vector<std::string>{"S", "D"});
  CHECK(still.stops.back().energy_in == Approx(0.04));

  // x3 with 2 kg: 2 km of range < 2.4, so S-L-D. At L with 1 - 1.2/2 = 0.4, it needs 0.6:
  // 0.2 * 120 = 24 min of charge. Total 40 + 24 = 64 min.
  const Instance heavy = line_map(long_range().uav(2.0));
  const Plan stop = run(heavy, "exact");
  REQUIRE(stop.status == Status::ok);
  CHECK(stop_ids(heavy, stop) == std::vector<std::string>{"S", "L", "D"});
  CHECK(stop.total_min == Approx(64.0));
  CHECK(stop.stops[1].charge_min == Approx(24.0));
}

TEST_CASE("a profile's bad values are each named") {
  auto field_of = [](const UavProfile& profile) {
    const auto problem = profile_problem(profile);
    return problem ? problem->field : std::string();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  UavProfile p = long_range();
  CHECK(field_of(p).empty());
  p.max_range_km = 0;
  CHECK(field_of(p) == "max_range_km");
  p = long_range();
  p.max_range_km = nan;
  CHECK(field_of(p) == "max_range_km");
  p = long_range();
  p.max_flight_min = -1;
  CHECK(field_of(p) == "max_flight_min");
  p = long_range();
  p.full_charge_min = std::numeric_limits<double>::infinity();
  CHECK(field_of(p) == "full_charge_min");
  p = long_range();
  p.reserve = 1;
  CHECK(field_of(p) == "reserve");
  p = long_range();
  p.max_payload_kg = -0.5;
  CHECK(field_of(p) == "max_payload_kg");
  p = long_range();
  p.range_at_max_payload_km = 3.5;  // above max_range_km
  CHECK(field_of(p) == "range_at_max_payload_km");
  p = long_range();
  p.id = "Bad Id";
  CHECK(field_of(p) == "id");
  p.id = "";
  CHECK(field_of(p) == "id");
  p = long_range();
  CHECK(payload_problem(p, 2.5));  // over 2 kg
  CHECK(payload_problem(p, -1));
  CHECK(payload_problem(p, nan));
  CHECK_FALSE(payload_problem(p, 2.0));
}

}  // namespace sunroute::test
