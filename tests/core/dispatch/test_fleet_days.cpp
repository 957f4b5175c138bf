// Whole days: seeded synthetic cities under dynamic charging, both planners, the simulation.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/constraints.hpp"
#include "core/dispatch/occupancy.hpp"
#include "core/dispatch/simulation.hpp"
#include "core/dispatch/synthetic.hpp"
#include "tests/core/dispatch/fleet_fixtures.hpp"

namespace sunroute::test {
namespace {

using namespace dispatch;

std::vector<MissionResult> plan_day(const SimulationInput& input, Planner planner,
                                    std::uint32_t* rounds = nullptr, unsigned threads = 1) {
  RoutingSettings settings = input.settings;
  settings.planner = planner;
  settings.threads = threads;
  Dispatcher dispatcher(input.map, settings);
  dispatcher.add_missions(input.missions, 0);
  if (rounds) *rounds = dispatcher.repair_rounds();
  return dispatcher.missions();
}

TEST_CASE("no place is ever over capacity under either planner on randomised days",
          "[dispatch][constraints]") {
  for (std::uint64_t seed : {1, 2, 3}) {
    const SimulationInput input = synthetic_day(crowded_small_day(seed));
    for (Planner planner : {Planner::prioritized, Planner::rank}) {
      INFO("seed " << seed << ", planner " << to_string(planner));
      const auto rows = plan_day(input, planner);
      require_consistent(input.map, input.settings, rows);
      const auto violations = capacity_violations(input.map, rows);
      for (const std::string& v : violations)
        UNSCOPED_INFO(v);
      CHECK(violations.empty());
      std::uint32_t planned = 0;
      for (const MissionResult& row : rows)
        planned += row.status == MissionStatus::planned;
      CHECK(planned == rows.size());
    }
  }
}

TEST_CASE("rank and prioritized on the same day: both within capacity, prioritized needs no repair",
          "[dispatch][constraints]") {
  const SimulationInput input = synthetic_day(crowded_small_day(7));
  std::uint32_t rank_rounds = 0, prioritized_rounds = 0;
  const auto rank = plan_day(input, Planner::rank, &rank_rounds);
  const auto prioritized = plan_day(input, Planner::prioritized, &prioritized_rounds);
  const Totals r = totals_of(input.map, rank, 6, rank_rounds);
  const Totals p = totals_of(input.map, prioritized, 6, prioritized_rounds);
  INFO("rank: " << r.repair_rounds << " rounds, " << r.reroutes << " reroutes, Eq. 7 total "
                << r.total_mission_min << ", mean delivery " << r.mean_delivery_min);
  INFO("prioritized: Eq. 7 total " << p.total_mission_min << ", mean delivery "
                                   << p.mean_delivery_min);
  CHECK(prioritized_rounds == 0u);
  CHECK(p.reroutes == 0u);
  CHECK(rank_rounds >= 1u);  // this day's first plans crowd some place
  CHECK(capacity_violations(input.map, rank).empty());
  CHECK(capacity_violations(input.map, prioritized).empty());
}

TEST_CASE("the plans do not depend on the number of threads", "[dispatch]") {
  const SimulationInput input = synthetic_day(crowded_small_day(4));
  const auto one = plan_day(input, Planner::prioritized, nullptr, 1);
  const auto two = plan_day(input, Planner::prioritized, nullptr, 2);
  REQUIRE(one.size() == two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    CHECK(one[i].uav == two[i].uav);
    CHECK(one[i].departure_min == two[i].departure_min);
    CHECK(one[i].return_min == two[i].return_min);
    CHECK(path_of(input.map, one[i].outbound) == path_of(input.map, two[i].outbound));
  }
}

TEST_CASE("the simulation's totals are the sums of its rows", "[dispatch][constraints]") {
  SimulationInput input = synthetic_day(crowded_small_day(5));
  const WeatherReport rain{.id = "rain",
                           .kind = WeatherKind::rain,
                           .ring = {{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}, {1.0, 2.0}},
                           .window = {120, 240},
                           .arrival_min = 100};
  const WeatherReport cloud{.id = "cloud",
                            .kind = WeatherKind::cloud,
                            .ring = {{0, 0}, {1.5, 0}, {1.5, 3}, {0, 3}},
                            .window = {200, 500},
                            .factor = 0.3,
                            .arrival_min = 150};
  input.weather = {rain, cloud};
  std::size_t reports = 0;
  const SimulationResult result = simulate(input, [&](const Progress& p) {
    if (p.phase == "simulate") reports = p.done;
  });
  CHECK(reports == 3);  // one batch of missions, two reports
  const Totals& t = result.totals;
  REQUIRE(result.missions.size() == input.missions.size());
  Minutes mission_sum = 0, charge_sum = 0, waiting_sum = 0, delivery_sum = 0;
  std::uint32_t planned = 0, delayed = 0, reroutes = 0;
  for (const MissionResult& row : result.missions) {
    CHECK(row.id == input.missions[row.mission].id);
    reroutes += static_cast<std::uint32_t>(row.reroutes.size());
    if (row.status != MissionStatus::planned) continue;
    ++planned;
    delayed += row.delay_days > 0;
    mission_sum += row.mission_min;
    charge_sum += row.charge_min;
    waiting_sum += row.waiting_min;
    delivery_sum += row.delivery_time_min();
    CHECK(row.mission_min == Approx(row.delivery_min - row.departure_min));
    CHECK(row.waiting_min == Approx(row.departure_min - row.release_min));
  }
  CHECK(t.missions == input.missions.size());
  CHECK(t.planned == planned);
  CHECK(t.delayed == delayed);
  CHECK(t.reroutes == reroutes);
  CHECK(t.total_mission_min == Approx(mission_sum));
  CHECK(t.total_charge_min == Approx(charge_sum));
  CHECK(t.total_waiting_min == Approx(waiting_sum));
  CHECK(t.mean_delivery_min == Approx(delivery_sum / planned));
  CHECK(t.max_occupancy == max_occupancy(input.map, result.missions));
  CHECK(result.capacity_violations.empty());
  // Every delivery is an event, in time order, and the tracks end where they began.
  std::size_t deliveries = 0;
  for (std::size_t i = 0; i < result.events.size(); ++i) {
    if (i > 0) CHECK(result.events[i - 1].t_min <= result.events[i].t_min);
    deliveries += result.events[i].kind == EventKind::delivery;
  }
  CHECK(deliveries == planned);
  for (const UavTrack& track : result.tracks) {
    REQUIRE_FALSE(track.points.empty());
    const FleetPlace& home = input.map.places[input.map.stores[track.store].place];
    CHECK(track.points.back().x_km == home.x_km);
    CHECK(track.points.back().state == UavState::idle);
    for (std::size_t i = 1; i < track.points.size(); ++i)
      CHECK(track.points[i - 1].t_min <= track.points[i].t_min);
  }
}

TEST_CASE("every mission affected by a rain report flies round it while it rains",
          "[dispatch][constraints]") {
  SimulationInput input = synthetic_day(crowded_small_day(6));
  const WeatherReport rain{.id = "band",
                           .kind = WeatherKind::rain,
                           .ring = {{0.8, 1.2}, {2.2, 1.2}, {2.2, 1.8}, {0.8, 1.8}},
                           .window = {60, 300},
                           .arrival_min = 30};
  Dispatcher dispatcher(input.map, input.settings);
  dispatcher.add_missions(input.missions, 0);
  const auto before = dispatcher.missions();
  const auto changed = dispatcher.report_weather(rain);
  const auto after = dispatcher.missions();
  require_consistent(input.map, input.settings, after);
  std::vector<bool> was_changed(after.size(), false);
  for (MissionIndex m : changed)
    was_changed[m] = true;
  for (std::size_t m = 0; m < after.size(); ++m) {
    INFO("mission " << after[m].id);
    // No leg that takes off after the report meets the area during the window.
    for (const auto* stops : {&after[m].outbound, &after[m].inbound})
      for (std::size_t k = 0; k + 1 < stops->size(); ++k) {
        const Stop& a = (*stops)[k];
        const Stop& b = (*stops)[k + 1];
        if (a.depart_min < rain.arrival_min || !rain.window.meets(a.depart_min, b.arrive_min))
          continue;
        const FleetPlace& pa = input.map.places[a.place];
        const FleetPlace& pb = input.map.places[b.place];
        CHECK_FALSE(segment_meets_ring(pa.x_km, pa.y_km, pb.x_km, pb.y_km, rain.ring));
      }
    // The others are exactly as they were.
    if (!was_changed[m]) {
      CHECK(after[m].departure_min == before[m].departure_min);
      CHECK(after[m].return_min == before[m].return_min);
      CHECK(path_of(input.map, after[m].outbound) == path_of(input.map, before[m].outbound));
      CHECK(after[m].reroutes.empty());
    } else {
      CHECK_FALSE(after[m].reroutes.empty());
    }
  }
  CHECK(capacity_violations(input.map, after).empty());
}

}  // namespace
}  // namespace sunroute::test
