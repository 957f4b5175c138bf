// Reports the route searches could not carry (Dispatcher::weather_problem, closure_problem):
// every search gives the core each zone, factor and closure not over at its start, within the
// bounds of core/constraints.hpp; one over them made every later search fail.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "core/constraints.hpp"
#include "core/dispatch/dispatcher.hpp"
#include "tests/core/dispatch/fleet_fixtures.hpp"

namespace sunroute::test {
namespace {

using namespace dispatch;

const std::vector<std::string> kLine{"S...........D...........T"};

// A small square far above the line (no leg meets it), `k` apart from the others.
WeatherReport square(std::size_t k, WeatherKind kind, TimeWindow window, Minutes arrival) {
  const double x = 0.01 * static_cast<double>(k % 100), y = 5 + 0.01 * static_cast<double>(k / 100);
  WeatherReport r{.id = "z" + std::to_string(k),
                  .kind = kind,
                  .ring = {{x, y}, {x + 0.005, y}, {x + 0.005, y + 0.005}, {x, y + 0.005}},
                  .window = window,
                  .arrival_min = arrival};
  if (kind == WeatherKind::cloud) r.factor = 0.5;
  return r;
}

std::vector<WeatherReport> squares(std::size_t count, std::size_t first, TimeWindow window,
                                   Minutes arrival, WeatherKind kind = WeatherKind::rain) {
  std::vector<WeatherReport> out;
  for (std::size_t k = 0; k < count; ++k)
    out.push_back(square(first + k, kind, window, arrival));
  return out;
}

}  // namespace

TEST_CASE("no-fly zones in force are bounded with the reports already made, not each alone",
          "[dispatch][constraints]") {
  const FleetMap map = fleet_map(kLine, 0.1, {{'D', 0.5}}, {{'S', 1}});
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  const PlaceIndex d = place_of(map, 'D');

  // 1,001 at once: refused, and naming the count and the bound.
  const auto too_many = squares(kMaxZones + 1, 0, {60, 600}, 0);
  const auto problem = dispatcher.weather_problem(too_many);
  REQUIRE(problem);
  CHECK(problem->index == kMaxZones);
  CHECK(problem->field == "window");
  CHECK_THAT(problem->message,
             Catch::Contains("1001 no-fly zones") && Catch::Contains("at most 1000"));
  // What a search makes of them when they are let in anyway: the core refuses the instance.
  {
    Dispatcher unchecked(map, static_settings(Planner::prioritized));
    for (const WeatherReport& r : too_many)
      unchecked.report_weather(r);
    CHECK_THROWS_AS(unchecked.add_missions(std::vector{mission("m", d, 100)}, 0),
                    std::invalid_argument);
  }

  // 600 now, then 401 more: together over, though each is under.
  const auto first = squares(600, 0, {60, 600}, 0);
  REQUIRE_FALSE(dispatcher.weather_problem(first));
  for (const WeatherReport& r : first)
    dispatcher.report_weather(r);
  CHECK(dispatcher.weather_problem(squares(401, 600, {700, 900}, 0)));  // not over yet at 0
  CHECK_FALSE(dispatcher.weather_problem(squares(400, 600, {700, 900}, 0)));
  // Arriving after the first 600 are over, 1,000 fit again.
  CHECK_FALSE(dispatcher.weather_problem(squares(1000, 600, {700, 900}, 600)));
  // Missions still plan with the 600 in force.
  dispatcher.add_missions(std::vector{mission("m", d, 100)}, 0);
  CHECK(dispatcher.mission(0).status == MissionStatus::planned);
}

TEST_CASE("vertices of the zones, vertices per polygon and cloud factors are bounded too",
          "[dispatch][constraints]") {
  const FleetMap map = fleet_map(kLine, 0.1, {{'D', 0.5}}, {{'S', 1}});
  const Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  // A polygon of 1,001 vertices (a circle).
  WeatherReport round{.id = "round", .kind = WeatherKind::rain, .ring = {}, .window = {0, 100}};
  for (std::size_t i = 0; i <= kMaxRingVertices; ++i) {
    const double a = 6.283185307179586 * static_cast<double>(i) / (kMaxRingVertices + 1);
    round.ring.emplace_back(1 + 0.2 * std::cos(a), 5 + 0.2 * std::sin(a));
  }
  const auto big = dispatcher.weather_problem(std::vector{round});
  REQUIRE(big);
  CHECK(big->field == "area");
  CHECK_THAT(big->message, Catch::Contains("1001 vertices"));
  // 21 polygons of 1,000 vertices: 21,000 over all zones.
  round.ring.resize(kMaxRingVertices);
  std::vector<WeatherReport> many(21, round);
  const auto vertices = dispatcher.weather_problem(many);
  REQUIRE(vertices);
  CHECK(vertices->index == 20);
  CHECK_THAT(vertices->message, Catch::Contains("21000 vertices"));
  // Clouds over every place (3 places, and one for a delivery point each): 10,000 factors are
  // 2,500 clouds.
  WeatherReport everything{.id = "overcast",
                           .kind = WeatherKind::cloud,
                           .ring = {{-1, -1}, {4, -1}, {4, 1}, {-1, 1}},
                           .window = {0, 100},
                           .factor = 0.5};
  CHECK_FALSE(dispatcher.weather_problem(std::vector<WeatherReport>(2500, everything)));
  const auto factors = dispatcher.weather_problem(std::vector<WeatherReport>(2501, everything));
  REQUIRE(factors);
  CHECK_THAT(factors->message, Catch::Contains("10004 cloud factors"));
}

TEST_CASE("closures in force are bounded with those already reported", "[dispatch][constraints]") {
  const FleetMap map = fleet_map(kLine, 0.1, {{'D', 0.5}}, {{'S', 1}});
  Dispatcher dispatcher(map, static_settings(Planner::prioritized));
  const PlaceIndex d = place_of(map, 'D');
  std::vector<ClosureReport> closures;
  for (std::size_t k = 0; k < kMaxBlocks / 2; ++k)
    closures.push_back({"c" + std::to_string(k),
                        d,
                        {10.0 + static_cast<double>(k), 10.5 + static_cast<double>(k)},
                        0});
  REQUIRE_FALSE(dispatcher.closure_problem(closures));
  closures.push_back({"one-more", d, {5, 6}, 0});
  const auto problem = dispatcher.closure_problem(closures);
  REQUIRE(problem);
  CHECK(problem->index == kMaxBlocks / 2);
  CHECK_THAT(problem->message, Catch::Contains("50001 closures"));
  // Arriving once half of them are over, it fits.
  closures.back().arrival_min = 20'000;
  CHECK_FALSE(dispatcher.closure_problem(closures));
}

}  // namespace sunroute::test
