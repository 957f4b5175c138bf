// The dispatcher on maps small enough to check by hand. Static charging (Equation 3: a battery
// fraction e at efficiency rho takes e * 234.99 / rho minutes, at any hour) and the paper's UAV
// (1.5 km on a full battery, 25 min of flight: 1 km is 16.67 min and 2/3 of a battery).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/constraints.hpp"
#include "core/dispatch/dispatcher.hpp"
#include "core/dispatch/occupancy.hpp"
#include "tests/core/core_fixtures.hpp"
#include "tests/core/dispatch/fleet_fixtures.hpp"

namespace sunroute::test {
namespace {

using namespace dispatch;

constexpr double kMargin = 0.01;  // RoutingSettings::slot_margin_min

// S, D and T on a line, 0.1 km cells: S-D and D-T 1.2 km (20 min, 0.8 of a battery). At D
// (rho 0.5) a UAV lands with 0.2 and charges 0.6 for the way back: 0.6 * 234.99 / 0.5 =
// 281.988 min. A round trip from S is 20 + 281.988 + 20 = 321.988 min.
const std::vector<std::string> kLine{"S...........D...........T"};
constexpr double kStay = 0.6 * kFull / 0.5;
constexpr double kRoundTrip = 20 + kStay + 20;

TEST_CASE(
    "one UAV serves its missions one after another and the one that cannot leave that day is "
    "delayed",
    "[dispatch]") {
  for (Planner planner : {Planner::prioritized, Planner::rank}) {
    INFO("planner " << to_string(planner));
    FleetMap map = fleet_map(kLine, 0.1, {{'D', 0.5}}, {{'S', 1}});
    Dispatcher dispatcher(map, static_settings(planner));
    const PlaceIndex d = place_of(map, 'D');
    std::vector<Mission> missions;
    for (int i = 0; i < 6; ++i)
      missions.push_back(mission("m" + std::to_string(i), d, 0));
    dispatcher.add_missions(missions, 0);
    const auto rows = dispatcher.missions();
    require_consistent(map, dispatcher.settings(), rows);
    // Each leaves when the UAV is back: 0, 321.988, ..., 1287.95 on day 0, 1609.94 on day 1.
    for (int i = 0; i < 6; ++i) {
      INFO("mission " << i);
      CHECK(rows[i].departure_min == Approx(i * kRoundTrip).margin(1e-3));
      CHECK(rows[i].delivery_min == Approx(i * kRoundTrip + 20).margin(1e-3));
      CHECK(rows[i].return_min == Approx((i + 1) * kRoundTrip).margin(1e-3));
      CHECK(rows[i].charge_min == Approx(kStay).margin(1e-3));
      CHECK(rows[i].mission_min == Approx(20).margin(1e-6));
      CHECK(rows[i].delay_days == (i < 5 ? 0u : 1u));
    }
    CHECK(capacity_violations(map, rows).empty());
    // At D each mission is one stay, from the delivery to the take-off home (the store's own
    // UAV takes no capacity at home, so S has none).
    const auto spans = dispatcher.reservations(0, 1e9);
    REQUIRE(spans.size() == 6);
    for (int i = 0; i < 6; ++i) {
      CHECK(spans[i].place == d);
      CHECK(spans[i].from_min == Approx(rows[i].delivery_min));
      CHECK(spans[i].to_min == Approx(rows[i].inbound.front().depart_min));
      CHECK(spans[i].mission == static_cast<MissionIndex>(i));
    }
  }
}

TEST_CASE(
    "a full destination makes the lower-ranked mission wait, to the next day only when it must",
    "[dispatch][constraints]") {
  FleetMap map = fleet_map(kLine, 0.1, {{'D', 0.5}}, {{'S', 1}, {'T', 1}});
  const PlaceIndex d = place_of(map, 'D');
  for (Planner planner : {Planner::prioritized, Planner::rank})
    for (Minutes release : {0.0, 1300.0}) {
      INFO("planner " << to_string(planner) << ", release " << release);
      Dispatcher dispatcher(map, static_settings(planner));
      Mission first = mission("first", d, release, 2);  // weight 2: the higher rank
      first.store = store_at(map, 'S');
      Mission second = mission("second", d, release, 1);
      second.store = store_at(map, 'T');
      dispatcher.add_missions(std::vector{first, second}, 0);
      const auto rows = dispatcher.missions();
      require_consistent(map, dispatcher.settings(), rows);
      // The first keeps D from its landing to its take-off home: [r + 20, r + 301.988].
      CHECK(rows[0].departure_min == Approx(release));
      CHECK(rows[0].inbound.front().depart_min == Approx(release + 20 + kStay).margin(1e-3));
      // The second lands just after that (the slot margin), leaving T 20 min before.
      CHECK(rows[1].delivery_min >= rows[0].inbound.front().depart_min + kMargin - 1e-9);
      CHECK(rows[1].delivery_min == Approx(release + 20 + kStay + kMargin).margin(0.2));
      // Day 0 still has room for that when released at 0; at 1300 it would leave at 1582.
      CHECK(rows[1].delay_days == (release == 0 ? 0u : 1u));
      CHECK(rows[0].delay_days == 0u);
      CHECK(capacity_violations(map, rows).empty());
      CHECK(dispatcher.repair_rounds() == (planner == Planner::rank ? 1u : 0u));
      if (planner == Planner::rank) {
        REQUIRE_FALSE(rows[1].reroutes.empty());
        CHECK(rows[1].reroutes.front().reason == RerouteReason::capacity);
        if (release > 0) CHECK(rows[1].reroutes.back().reason == RerouteReason::delayed);
      }
    }
}

// S with two UAVs, D east, E west; A north of the S-D line, the detour around a shower on it:
//
//          A            (S-A, A-D 0.781 km: 1.562 km in all, just over a battery)
//   E.....S.....~~~~~.....D
//
const std::vector<std::string> kRain{
    ".....................", ".....................", ".....................",
    "............A........", ".....................", ".....................",
    ".....................", ".....................", "E.....S...........D.."};

TEST_CASE("a rain report reroutes every affected mission around the area and leaves the rest alone",
          "[dispatch][constraints]") {
  FleetMap map = fleet_map(kRain, 0.1, {}, {{'S', 2}}, {}, 2);
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  const PlaceIndex d = place_of(map, 'D'), e = place_of(map, 'E');
  dispatcher.add_missions(std::vector{mission("east", d, 5), mission("west", e, 5)}, 0);
  const auto before = dispatcher.missions();
  REQUIRE(path_of(map, before[0].outbound) == "SD");  // straight through where the rain will be
  REQUIRE(path_of(map, before[1].outbound) == "SE");

  const WeatherReport rain{.id = "shower",
                           .kind = WeatherKind::rain,
                           .ring = {{0.9, -0.1}, {1.5, -0.1}, {1.5, 0.2}, {0.9, 0.2}},
                           .window = {10, 400},
                           .arrival_min = 0};
  const auto changed = dispatcher.report_weather(rain);
  CHECK(changed == std::vector<MissionIndex>{0});

  const auto after = dispatcher.missions();
  require_consistent(map, dispatcher.settings(), after);
  // The west mission is exactly as it was.
  CHECK(path_of(map, after[1].outbound) == path_of(map, before[1].outbound));
  CHECK(after[1].departure_min == before[1].departure_min);
  CHECK(after[1].return_min == before[1].return_min);
  CHECK(after[1].reroutes.empty());
  // The east one flies no leg through the area while it rains.
  REQUIRE(after[0].reroutes.size() == 1);
  const Reroute& reroute = after[0].reroutes.front();
  CHECK(reroute.reason == RerouteReason::rain);
  CHECK(reroute.from_place == place_of(map, 'S'));
  CHECK(reroute.from_min == Approx(5));
  CHECK(reroute.from_energy == Approx(1));
  for (const auto* stops : {&after[0].outbound, &after[0].inbound})
    for (std::size_t k = 0; k + 1 < stops->size(); ++k) {
      const Stop& a = (*stops)[k];
      const Stop& b = (*stops)[k + 1];
      if (!rain.window.meets(a.depart_min, b.arrive_min)) continue;
      const FleetPlace& pa = map.places[a.place];
      const FleetPlace& pb = map.places[b.place];
      INFO("leg " << pa.id << "-" << pb.id << " at " << a.depart_min);
      CHECK_FALSE(segment_meets_ring(pa.x_km, pa.y_km, pb.x_km, pb.y_km, rain.ring));
    }
  CHECK(capacity_violations(map, after).empty());
}

// S, A and D on a line 1.2 km apart (A must charge the UAV: it lands with 0.2 and needs 0.8),
// and B north of the A-D leg for a detour around a storm on it.
const std::vector<std::string> kMidFlight{"..................B......", ".........................",
                                          ".........................", ".........................",
                                          ".........................", ".........................",
                                          "S...........A...........D"};

WeatherReport storm_on_a_d(Minutes arrival) {
  const WeatherReport storm{.id = "storm",
                            .kind = WeatherKind::wind,
                            .ring = {{1.6, -0.1}, {2.0, -0.1}, {2.0, 0.2}, {1.6, 0.2}},
                            .window = {0, 2000},
                            .arrival_min = arrival};
  return storm;
}

TEST_CASE("re-planning mid-flight starts where the UAV lands next, with the battery it lands with",
          "[dispatch][constraints]") {
  FleetMap map = fleet_map(kMidFlight, 0.1, {}, {{'S', 1}}, {}, 2);
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  dispatcher.add_missions(std::vector{mission("m", place_of(map, 'D'), 0)}, 0);
  const MissionResult before = dispatcher.mission(0);
  REQUIRE(path_of(map, before.outbound) == "SAD");
  REQUIRE(before.outbound[1].arrive_min == Approx(20));
  REQUIRE(before.outbound[1].energy_in == Approx(0.2));

  // At minute 10 the UAV is in the air between S and A.
  dispatcher.report_weather(storm_on_a_d(10));
  const MissionResult after = dispatcher.mission(0);
  require_consistent(map, dispatcher.settings(), {after});
  REQUIRE(after.reroutes.size() == 1);
  const Reroute& r = after.reroutes.front();
  CHECK(r.reason == RerouteReason::wind);
  CHECK(r.from_place == place_of(map, 'A'));
  CHECK(r.from_min == Approx(20));
  CHECK(r.from_energy == Approx(0.2));
  CHECK(r.outbound);
  // The leg in the air stays; from A it goes round by B.
  CHECK(path_of(map, after.outbound) == "SABD");
  CHECK(after.outbound[0].depart_min == before.outbound[0].depart_min);
  CHECK(after.outbound[1].arrive_min == before.outbound[1].arrive_min);
  CHECK(after.outbound[1].energy_in == before.outbound[1].energy_in);
}

TEST_CASE("re-planning a UAV on the ground starts there, with the battery it has charged by then",
          "[dispatch][constraints]") {
  FleetMap map = fleet_map(kMidFlight, 0.1, {}, {{'S', 1}}, {}, 2);
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  dispatcher.add_missions(std::vector{mission("m", place_of(map, 'D'), 0)}, 0);
  // At minute 60 it has charged at A (rho 1) for 40 min since landing with 0.2.
  dispatcher.report_weather(storm_on_a_d(60));
  const MissionResult after = dispatcher.mission(0);
  require_consistent(map, dispatcher.settings(), {after});
  REQUIRE(after.reroutes.size() == 1);
  const Reroute& r = after.reroutes.front();
  CHECK(r.from_place == place_of(map, 'A'));
  CHECK(r.from_min == Approx(60));
  CHECK(r.from_energy == Approx(0.2 + 40 / kFull));
  CHECK(path_of(map, after.outbound) == "SABD");
  // One stop at A from the first landing to the new take-off.
  CHECK(after.outbound[1].arrive_min == Approx(20));
  CHECK(after.outbound[1].energy_in == Approx(0.2));
}

// Two ways from S to D: A on the line (charge 0.6 there) or C a little off it.
const std::vector<std::string> kClosure{"............C...........", "........................",
                                        "........................", "S...........A...........D"};

TEST_CASE("a closed place is never used while it is closed", "[dispatch][constraints]") {
  SECTION("closed from the start: plans go round it") {
    FleetMap map = fleet_map(kClosure, 0.1, {}, {{'S', 1}}, {}, 2);
    map.places[place_of(map, 'A')].closed.push_back({0, 2000});
    Dispatcher dispatcher(map, static_settings(Planner::prioritized));
    dispatcher.add_missions(std::vector{mission("m", place_of(map, 'D'), 0)}, 0);
    const auto rows = dispatcher.missions();
    require_consistent(map, dispatcher.settings(), rows);
    CHECK(path_of(map, rows[0].outbound) == "SCD");
    CHECK(capacity_violations(map, rows).empty());  // checks closures too
  }
  SECTION("reported closed: the mission planned through it is re-planned") {
    FleetMap map = fleet_map(kClosure, 0.1, {}, {{'S', 1}}, {}, 2);
    Dispatcher dispatcher(map, static_settings(Planner::prioritized));
    dispatcher.add_missions(std::vector{mission("m", place_of(map, 'D'), 10)}, 0);
    REQUIRE(path_of(map, dispatcher.mission(0).outbound) == "SAD");
    ClosureReport closed{"owner", place_of(map, 'A'), {0, 2000}, 5};
    CHECK(dispatcher.report_closure(closed) == std::vector<MissionIndex>{0});
    const auto rows = dispatcher.missions();
    require_consistent(map, dispatcher.settings(), rows);
    CHECK(path_of(map, rows[0].outbound) == "SCD");
    REQUIRE(rows[0].reroutes.size() == 1);
    CHECK(rows[0].reroutes[0].reason == RerouteReason::closure);
    map.places[place_of(map, 'A')].closed.push_back(closed.window);
    CHECK(capacity_violations(map, rows).empty());
    // Later missions avoid it too.
    dispatcher.add_missions(std::vector{mission("later", place_of(map, 'D'), 100)}, 0);
    CHECK(path_of(map, dispatcher.mission(1).outbound) == "SCD");
  }
}

TEST_CASE("a mission goes to a neighbouring store's UAV when that delivers sooner", "[dispatch]") {
  // D is 0.9 km from S (its region) and 1.2 km from T.
  FleetMap map =
      fleet_map({"S........D...........T"}, 0.1, {{'D', 0.5}}, {{'S', 1}, {'T', 1}}, {}, 2);
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  const PlaceIndex d = place_of(map, 'D');
  REQUIRE(map.region[d] == store_at(map, 'S'));
  dispatcher.add_missions(std::vector{mission("a", d, 0), mission("b", d, 0)}, 0);
  const auto rows = dispatcher.missions();
  require_consistent(map, dispatcher.settings(), rows);
  CHECK(rows[0].store == store_at(map, 'S'));
  CHECK(rows[0].delivery_min == Approx(15));
  // S's UAV is out for hours; T's delivers at minute 20.
  CHECK(rows[1].store == store_at(map, 'T'));
  CHECK(rows[1].delivery_min == Approx(20));
}

TEST_CASE("a place moves to the store that serves it in the shortest mission time", "[dispatch]") {
  FleetMap map = fleet_map({"S.......P.T"}, 0.1, {}, {{'S', 1}, {'T', 1}});
  const PlaceIndex p = place_of(map, 'P');
  map.region[p] = store_at(map, 'S');  // drawn into S's region, but T is nearer
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  const auto changes = dispatcher.update_regions(0);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].place == p);
  CHECK(changes[0].from == store_at(map, 'S'));
  CHECK(changes[0].to == store_at(map, 'T'));
  CHECK(changes[0].mission_min == Approx(0.2 * kPerKm));  // P-T is 0.2 km
  CHECK(dispatcher.map().region[p] == store_at(map, 'T'));
}

TEST_CASE("the validator sees what the ledger would miss", "[dispatch]") {
  FleetMap map = fleet_map({"S...A...D"}, 0.1, {}, {{'S', 3}});
  auto row = [&](MissionIndex m, UavIndex uav, Minutes at_a, Minutes leave_a) {
    MissionResult r;
    r.mission = m;
    r.id = "m" + std::to_string(m);
    r.uav = uav;
    r.store = 0;
    r.outbound = {
        {0, 0, 0, 0, 0, 1, 1}, {1, at_a, leave_a, 0, 0, 1, 1}, {2, leave_a + 5, 0, 0, 0, 1, 1}};
    r.inbound = {{2, leave_a + 5, leave_a + 5, 0, 0, 1, 1}, {0, leave_a + 15, 0, 0, 0, 1, 1}};
    return r;
  };
  // Capacity 1 at A: two UAVs that touch at one instant are over it; the same UAV twice is not.
  std::vector<MissionResult> rows{row(0, 0, 10, 20), row(1, 1, 20, 30)};
  CHECK(capacity_violations(map, rows).size() == 1);
  rows[1] = row(1, 1, 20.001, 30);
  CHECK(capacity_violations(map, rows).empty());
  rows[1] = row(1, 0, 20, 30);  // same UAV: its spans merge
  CHECK(capacity_violations(map, rows).empty());
  // Own UAVs at their store never count; the store here has 3 and place capacity 1.
  CHECK(max_occupancy(map, rows)[0] == 0u);
}

}  // namespace
}  // namespace sunroute::test

namespace sunroute::test {
namespace {

using namespace dispatch;

TEST_CASE("a cloud report re-plans the missions that charge under it, from where they will be",
          "[dispatch][constraints]") {
  // kMidFlight with N 0.6 km east of S: "far" charges 0.6 at A (141 min), "near" flies to N
  // and back without charging anywhere.
  std::vector<std::string> rows = kMidFlight;
  rows.back()[6] = 'N';
  FleetMap map = fleet_map(rows, 0.1, {}, {{'S', 2}}, {}, 2);
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  dispatcher.add_missions(
      std::vector{mission("far", place_of(map, 'D'), 0), mission("near", place_of(map, 'N'), 0)},
      0);
  const auto before = dispatcher.missions();
  const WeatherReport cloud{.id = "overcast",
                            .kind = WeatherKind::cloud,
                            .ring = {{1.1, -0.1}, {1.3, -0.1}, {1.3, 0.1}, {1.1, 0.1}},  // A only
                            .window = {0, 2000},
                            .factor = 0.5,
                            .arrival_min = 5};  // both UAVs in the air
  CHECK(dispatcher.report_weather(cloud) == std::vector<MissionIndex>{0});
  const auto after = dispatcher.missions();
  require_consistent(map, dispatcher.settings(), after);
  REQUIRE(after[0].reroutes.size() == 1);
  CHECK(after[0].reroutes[0].reason == RerouteReason::cloud);
  CHECK(after[0].reroutes[0].from_place == place_of(map, 'A'));
  CHECK(after[0].reroutes[0].from_min == Approx(20));
  CHECK(after[0].reroutes[0].from_energy == Approx(0.2));
  CHECK(after[0].delivery_min > before[0].delivery_min);  // slower charging, whichever way
  CHECK(after[1].return_min == before[1].return_min);
  CHECK(after[1].reroutes.empty());
}

TEST_CASE(
    "a delivery point added later: no other route lands there, the state as if it were "
    "always there",
    "[dispatch]") {
  // D is 2.4 km from S: reachable only with a stop, A (1.265 km each way) or the point P below
  // it (1.2 km), which is a customer's [lon, lat], not an offered landing place.
  FleetMap without =
      fleet_map({"......A......", ".............", "S...........D"}, 0.2, {}, {{'S', 2}}, {}, 2);
  FleetPlace point;
  point.id = "P";
  point.x_km = 1.2;
  point.y_km = 0;
  point.rho = 0.8;
  point.destination_only = true;
  FleetMap with = without;
  with.places.push_back(point);
  with.region.push_back(0);
  const auto p = static_cast<PlaceIndex>(with.places.size() - 1);
  const PlaceIndex d = place_of(without, 'D');
  // Over P only, before the point is known.
  const WeatherReport cloud{.id = "overcast",
                            .kind = WeatherKind::cloud,
                            .ring = {{1.1, -0.1}, {1.3, -0.1}, {1.3, 0.1}, {1.1, 0.1}},
                            .window = {0, 2000},
                            .factor = 0.5,
                            .arrival_min = 1};
  const RoutingSettings settings = static_settings(Planner::prioritized);

  // From the start (as a replay on the grown map sees it).
  Dispatcher always(with, settings);
  always.add_missions(std::vector{mission("far", d, 0)}, 0);
  always.report_weather(cloud);
  always.add_missions(std::vector{mission("to-p", p, 30)}, 30);
  // Added when its mission comes (as a server does).
  Dispatcher later(without, settings);
  later.add_missions(std::vector{mission("far", d, 0)}, 0);
  later.report_weather(cloud);
  CHECK(later.add_place(point, 0) == p);
  later.add_missions(std::vector{mission("to-p", p, 30)}, 30);

  const auto rows = always.missions();
  const auto same = later.missions();
  require_consistent(with, settings, rows);
  REQUIRE(rows.size() == 2);
  REQUIRE(same.size() == 2);
  for (std::size_t m = 0; m < rows.size(); ++m) {
    INFO("mission " << rows[m].id);
    CHECK(path_of(with, same[m].outbound) == path_of(with, rows[m].outbound));
    CHECK(path_of(with, same[m].inbound) == path_of(with, rows[m].inbound));
    CHECK(same[m].delivery_min == rows[m].delivery_min);
    CHECK(same[m].return_min == rows[m].return_min);
    CHECK(same[m].charge_min == rows[m].charge_min);
  }
  CHECK(path_of(with, rows[0].outbound) == "SAD");  // not by P, though it is shorter
  CHECK(path_of(with, rows[1].outbound) == "SP");
  // At P the UAV charges at rho 0.8 under the cloud's 0.5 (a factor that reached the point
  // before the point was known).
  for (const auto* row : {&rows[1], &same[1]}) {
    const Stop& at_p = row->inbound.front();
    REQUIRE(at_p.place == p);
    REQUIRE(at_p.charge_min > 0);
    CHECK(at_p.energy_out - at_p.energy_in == Approx(at_p.charge_min * 0.4 / kFull));
  }
  const auto held = always.reservations(0, 1e9);
  const auto held_later = later.reservations(0, 1e9);
  REQUIRE(held.size() == held_later.size());
  for (std::size_t i = 0; i < held.size(); ++i) {
    CHECK(held[i].place == held_later[i].place);
    CHECK(held[i].from_min == held_later[i].from_min);
    CHECK(held[i].to_min == held_later[i].to_min);
  }

  // Only delivery points are added later, and only valid ones.
  FleetPlace offered = point;
  offered.id = "Q";
  offered.destination_only = false;
  CHECK_THROWS_AS(later.add_place(offered, 0), std::invalid_argument);
  FleetPlace nowhere = point;
  nowhere.id = "R";
  CHECK_THROWS_AS(later.add_place(nowhere, 7), std::invalid_argument);  // no store 7
}

TEST_CASE("the dispatcher refuses maps and settings it cannot use", "[dispatch]") {
  FleetMap map = fleet_map(kLine, 0.1, {}, {{'S', 1}});
  FleetMap no_store = map;
  no_store.stores.clear();
  CHECK_THROWS_AS(Dispatcher(no_store, static_settings(Planner::rank)), std::invalid_argument);
  FleetMap short_regions = map;
  short_regions.region.pop_back();
  CHECK_THROWS_AS(Dispatcher(short_regions, static_settings(Planner::rank)), std::invalid_argument);
  RoutingSettings settings = static_settings(Planner::rank);
  settings.algorithm = "nope";
  CHECK_THROWS_AS(Dispatcher(map, settings), std::invalid_argument);
  Dispatcher dispatcher(map, static_settings(Planner::rank));
  CHECK_THROWS_AS(dispatcher.add_missions(std::vector{mission("m", 99, 0)}, 0),
                  std::invalid_argument);
  // A mission to a store is undeliverable, with a reason.
  dispatcher.add_missions(std::vector{mission("home", place_of(map, 'S'), 0)}, 0);
  CHECK(dispatcher.mission(0).status == MissionStatus::undeliverable);
  CHECK_FALSE(dispatcher.mission(0).reason.empty());
}

}  // namespace
}  // namespace sunroute::test
