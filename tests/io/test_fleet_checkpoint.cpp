// A dispatcher's checkpoint in JSON (server/io/fleet_checkpoint.hpp): a dispatcher restored from
// one, cut after any call of a day with every kind of call (missions in batches under both
// planners, a delivery point added, rain, cloud, a closure, the region update), makes the rest of
// the calls exactly as the dispatcher that never stopped: the same answers and the same state to
// the bit. And a checkpoint that does not fit is refused, not trusted.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dispatch/dispatcher.hpp"
#include "core/dispatch/synthetic.hpp"
#include "server/io/fleet_checkpoint.hpp"

namespace sunroute::test {
namespace {

using namespace dispatch;
using nlohmann::json;

SimulationInput small_day(std::uint64_t seed, Planner planner) {
  SimulationInput input = synthetic_day(crowded_small_day(seed));
  input.settings.planner = planner;
  return input;
}

// The day's calls in order, each a function of the dispatcher that returns what it answered (as
// text, to compare).
using Call = std::function<std::string(Dispatcher&)>;

std::string indices(const std::vector<MissionIndex>& list) {
  std::string out;
  for (MissionIndex m : list)
    out += std::to_string(m) + ",";
  return out;
}

std::vector<Call> day_calls(const SimulationInput& input) {
  std::vector<Call> calls;
  const auto batch = [&](std::size_t from, std::size_t to) {
    std::vector<Mission> missions(input.missions.begin() + static_cast<std::ptrdiff_t>(from),
                                  input.missions.begin() + static_cast<std::ptrdiff_t>(to));
    Minutes now = std::numeric_limits<Minutes>::infinity();
    for (const Mission& m : missions)
      now = std::min(now, m.release_min);
    calls.push_back(
        [missions, now](Dispatcher& d) { return indices(d.add_missions(missions, now)); });
  };
  batch(0, 6);
  batch(6, 12);
  calls.push_back([](Dispatcher& d) {
    return indices(d.report_weather({.id = "rain",
                                     .kind = WeatherKind::rain,
                                     .ring = {{0.8, 1.2}, {2.2, 1.2}, {2.2, 1.8}, {0.8, 1.8}},
                                     .window = {60, 300},
                                     .arrival_min = 30}));
  });
  calls.push_back([](Dispatcher& d) {
    return indices(d.report_weather({.id = "cloud",
                                     .kind = WeatherKind::cloud,
                                     .ring = {{0, 0}, {1.6, 0}, {1.6, 3}, {0, 3}},
                                     .window = {90, 400},
                                     .factor = 0.4,
                                     .arrival_min = 40}));
  });
  // A delivery point, then a mission to it: the point inside the cloud gets its factor.
  calls.push_back([](Dispatcher& d) {
    FleetPlace point;
    point.id = "@point";
    point.x_km = 1.1;
    point.y_km = 2.4;
    point.rho = 0.8;
    point.destination_only = true;
    const PlaceIndex p = d.add_place(point, 0);
    Mission to_point;
    to_point.id = "to-point";
    to_point.destination = p;
    to_point.release_min = 120;
    return std::to_string(p) + ":" + indices(d.add_missions(std::vector{to_point}, 50));
  });
  batch(12, 18);
  calls.push_back([](Dispatcher& d) {
    // The first stop after the store of the first mission planned, closed for an hour.
    PlaceIndex place = 0;
    for (const MissionResult& row : d.missions())
      if (row.status == MissionStatus::planned) {
        place = row.outbound.at(1).place;
        break;
      }
    return indices(
        d.report_closure({.id = "roof", .place = place, .window = {150, 210}, .arrival_min = 60}));
  });
  calls.push_back([](Dispatcher& d) {
    std::string out;
    for (const RegionChange& c : d.update_regions(70))
      out += std::to_string(c.place) + ":" + std::to_string(c.to) + ",";
    return out;
  });
  batch(18, 24);
  return calls;
}

std::string state_of(const Dispatcher& d) {
  return io::checkpoint_json(d.checkpoint());
}

std::string restored_text(const std::string& text, const RoutingSettings& settings) {
  return state_of(Dispatcher::restore(io::read_checkpoint_json(text, settings)));
}

}  // namespace

TEST_CASE(
    "a dispatcher restored from its checkpoint after any call goes on exactly as the one "
    "that never stopped",
    "[dispatch][checkpoint]") {
  for (const Planner planner : {Planner::prioritized, Planner::rank}) {
    const SimulationInput input = small_day(3, planner);
    const std::vector<Call> calls = day_calls(input);
    // The day without a stop: each call's answer, and the checkpoint after each call.
    Dispatcher whole(input.map, input.settings);
    std::vector<std::string> answers;
    std::vector<std::string> checkpoints{state_of(whole)};
    for (const Call& call : calls) {
      answers.push_back(call(whole));
      checkpoints.push_back(state_of(whole));
    }
    REQUIRE(whole.mission_count() == input.missions.size() + 1);
    std::size_t rerouted = 0;
    for (const MissionResult& row : whole.missions())
      rerouted += !row.reroutes.empty();
    CHECK(rerouted > 0);  // the reports and the closure did re-plan something
    for (std::size_t cut = 0; cut <= calls.size(); ++cut) {
      INFO("planner " << to_string(planner) << ", stopped after call " << cut);
      // The text reads back to a dispatcher that writes the same text.
      REQUIRE(restored_text(checkpoints[cut], input.settings) == checkpoints[cut]);
      Dispatcher resumed =
          Dispatcher::restore(io::read_checkpoint_json(checkpoints[cut], input.settings));
      for (std::size_t k = cut; k < calls.size(); ++k) {
        INFO("call " << k);
        CHECK(calls[k](resumed) == answers[k]);
        REQUIRE(state_of(resumed) == checkpoints[k + 1]);
      }
      // And the views the server reads: rows, reservations, UAV positions.
      const auto a = whole.reservations(0, 3 * kDayMin);
      const auto b = resumed.reservations(0, 3 * kDayMin);
      REQUIRE(a.size() == b.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        CHECK((a[i].place == b[i].place && a[i].from_min == b[i].from_min &&
               a[i].to_min == b[i].to_min && a[i].mission == b[i].mission));
      for (const Minutes t : {100.0, 250.0})
        for (const auto& [u, v] : {std::pair{whole.uavs(t), resumed.uavs(t)}})
          for (std::size_t i = 0; i < u.size(); ++i)
            CHECK((u[i].x_km == v[i].x_km && u[i].y_km == v[i].y_km && u[i].energy == v[i].energy));
    }
  }
}

TEST_CASE("a checkpoint's doubles read back to the same bits, infinities included",
          "[checkpoint]") {
  const SimulationInput input = small_day(4, Planner::prioritized);
  Dispatcher d(input.map, input.settings);
  d.add_missions(input.missions, 0);
  DispatcherCheckpoint c = d.checkpoint();
  REQUIRE(c.slots.size() > 2);
  constexpr Minutes inf = std::numeric_limits<Minutes>::infinity();
  c.clouds.push_back({{{0, 0}, {3, 0}, {3, 3}}, {10, inf}, 1.0 / 3});
  c.slots[0].t_initial = inf;
  c.slots[1].earliest = -inf;
  c.slots[2].row.rank = std::nan("");
  const std::string text = io::checkpoint_json(c);
  CHECK(text.find("null") == std::string::npos);  // nothing lost as JSON's null
  const DispatcherCheckpoint back = io::read_checkpoint_json(text, input.settings);
  REQUIRE(back.clouds.size() == 1);
  CHECK(back.clouds[0].window.to_min == inf);
  CHECK(back.clouds[0].factor == 1.0 / 3);
  CHECK(back.slots[0].t_initial == inf);
  CHECK(back.slots[1].earliest == -inf);
  CHECK(std::isnan(back.slots[2].row.rank));
  REQUIRE(back.slots.size() == c.slots.size());
  for (std::size_t m = 0; m < c.slots.size(); ++m) {
    CHECK(back.slots[m].row.departure_min == c.slots[m].row.departure_min);
    CHECK(back.slots[m].row.outbound.back().energy_in == c.slots[m].row.outbound.back().energy_in);
  }
  CHECK(io::checkpoint_json(back) == text);
}

TEST_CASE("a checkpoint that does not fit is refused, not trusted", "[checkpoint]") {
  const SimulationInput input = small_day(5, Planner::prioritized);
  Dispatcher d(input.map, input.settings);
  d.add_missions(input.missions, 0);
  const json good = json::parse(state_of(d));

  const auto refused = [&](const std::function<void(json&)>& spoil) {
    json bad = good;
    spoil(bad);
    return Dispatcher::restore(io::read_checkpoint_json(bad.dump(), input.settings));
  };
  CHECK_THROWS_AS(io::read_checkpoint_json("{not json", input.settings), io::CheckpointError);
  CHECK_THROWS_WITH(refused([](json& j) { j["format"] = 2; }),
                    Catch::Contains("format 2") && Catch::Contains("reads 1"));
  CHECK_THROWS_AS(refused([](json& j) { j.erase("ledger"); }), io::CheckpointError);
  CHECK_THROWS_AS(refused([](json& j) { j["slots"][0]["row"]["status"] = 7; }),
                  io::CheckpointError);
  CHECK_THROWS_AS(refused([](json& j) { j["slots"][0]["row"]["departure_min"] = "soon"; }),
                  io::CheckpointError);
  CHECK_THROWS_WITH(refused([](json& j) { j["ledger"][0][3] = 999; }),
                    Catch::Contains("reservation"));
  CHECK_THROWS_WITH(refused([](json& j) { j["closed"].erase(0); }), Catch::Contains("closures"));
  CHECK_THROWS_WITH(refused([](json& j) { j["busy"].erase(0); }), Catch::Contains("UAVs"));
  CHECK_THROWS_WITH(refused([](json& j) { j["slots"][1]["row"]["mission"] = 0; }),
                    Catch::Contains("mission 1"));
  CHECK_THROWS_WITH(refused([](json& j) { j["slots"][0]["row"]["outbound"][0][0] = 10'000; }),
                    Catch::Contains("stops at a place"));
  CHECK_THROWS_AS(refused([](json& j) { j["map"]["places"][0]["rho"] = 0; }),
                  std::invalid_argument);  // fleet_problems: the map itself is checked
  // The good one is taken.
  CHECK(json::parse(restored_text(good.dump(), input.settings)) == good);
}

}  // namespace sunroute::test
