// Time-dependent charging: the Kaplanis closed forms against numeric integration, the paper's
// worked example of Section 7, and the exact time-dependent solver, under the Kaplanis and the
// solar-position models, against every other algorithm and against brute force over departure
// levels.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/algorithms/charge_bound.hpp"
#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/generator.hpp"
#include "core/graph.hpp"
#include "core/schedule.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

Instance one_place(Efficiency rho) {
  Instance instance;
  instance.places = {{"A", 0, 0, rho}, {"B", 1, 0, rho}};
  instance.target = 1;
  instance.charging_model = "kaplanis";
  return instance;
}

// The paper's Section 7 instance: 1 -> 2 -> 3 -> 4 on a line, legs 1, 0.6 and 1.2 km, peak
// efficiencies 0.6 at place 2 and 0.9 at place 3, leaving at 06:00 (t = 0).
Instance paper_example() {
  Instance instance;
  instance.places = {{"1", 0, 0, 1.0}, {"2", 1.0, 0, 0.6}, {"3", 1.6, 0, 0.9}, {"4", 2.8, 0, 1.0}};
  instance.source = 0;
  instance.target = 3;
  instance.charging_model = "kaplanis";
  instance.path = std::vector<PlaceIndex>{0, 1, 2, 3};
  return instance;
}

// The random maps below run under each time-dependent model: `maps` of them, seeds 0 to maps - 1
// (the generator's seed is first_seed + seed), and each run must route or compare at least
// `at_least` of them. The solar-position model runs at the four scenes in turn, on fewer maps.
struct ModelRuns {
  const char* model;
  std::uint64_t maps;
  std::uint64_t first_seed;
  int at_least;
};

// Map number `seed` under `model`: the solar-position model at scene seed % 4.
void charge_under(Instance& instance, const std::string& model, std::uint64_t seed) {
  instance.charging_model = model;
  if (model == "solar-position") instance.site = kScenes[seed % 4].site();
}

std::string scene_of(const Instance& instance, std::uint64_t seed) {
  return instance.site ? std::string(", ") + kScenes[seed % 4].name : "";
}

Instance small_dynamic(std::uint64_t seed, const std::string& model = "kaplanis",
                       std::uint64_t first_seed = 500) {
  const std::uint32_t places = 4 + static_cast<std::uint32_t>(seed % 5);
  Instance instance = paper_map({.side_km = 2.5 + 0.25 * static_cast<double>(seed % 7),
                                 .landing_places = places,
                                 .min_efficiency = 0.1 + 0.2 * static_cast<double>(seed % 4),
                                 .seed = first_seed + seed,
                                 .monotone = seed % 2 == 0});
  charge_under(instance, model, seed);
  // Mornings (before dawn at some scenes), noon and late afternoons, so that some trips run into
  // the night.
  instance.start_min = static_cast<double>((seed * 97) % 700);
  instance.night_flight = seed % 5 == 4;
  return instance;
}

}  // namespace

TEST_CASE("kaplanis: the rate is the cosine of Equation 5 by day and zero at night", "[kaplanis]") {
  const Instance instance = one_place(0.8);
  const KaplanisCharging model(instance);
  CHECK(model.rate(0, 360) == Approx(0.8 / 234.99));  // noon, the peak
  CHECK(model.rate(0, 0) == Approx(0.0).margin(1e-15));
  CHECK(model.rate(0, 180) == Approx(0.8 / 234.99 * std::cos(std::numbers::pi / 4)));
  CHECK(model.rate(0, 900) == 0.0);                          // 21:00
  CHECK(model.rate(0, 1440 + 360) == Approx(0.8 / 234.99));  // noon of day 1
}

TEST_CASE("kaplanis: closed forms agree with numeric integration across nights", "[kaplanis]") {
  const Instance instance = one_place(0.7);
  const KaplanisCharging model(instance);
  for (const auto& [t0, t1] : std::vector<std::pair<double, double>>{
           {0, 720}, {100, 400}, {650, 800}, {700, 1500}, {300, 3000}, {1000, 1400}}) {
    INFO("from " << t0 << " to " << t1);
    CHECK(model.energy_gained(0, t0, t1) ==
          Approx(integrate_rate(model, 0, t0, t1)).epsilon(1e-6).margin(1e-9));
  }
  // A whole day gives peak * 720 * 2 / pi minutes of sun.
  CHECK(model.energy_gained(0, 0, 1440) == Approx(0.7 / 234.99 * 1440 / std::numbers::pi));
}

TEST_CASE("kaplanis: a charge not done by sunset goes on next morning", "[kaplanis]") {
  const Instance instance = one_place(0.5);
  const KaplanisCharging model(instance);
  // From 17:00 (t = 660) the rest of the day gives 0.5/234.99 * 720/pi * (1 - sin(5pi/12))
  // = 0.016562 of the battery; asking for 0.3 must run into day 1.
  const Minutes done = model.time_to_gain(0, 660, 0.3);
  CHECK(done > 1440);
  CHECK(done < 1440 + 720);
  CHECK(integrate_rate(model, 0, 660, done) == Approx(0.3).epsilon(1e-6));
  // Equation 12 on day 1 by hand: what is left after sunset comes from the morning:
  // left = 0.3 * 234.99 / 0.5 - 720/pi * (1 - sin(5pi/12)) minutes of sun at peak 1, and
  // t = 1440 + 360 + 720/pi * asin(left * pi / 720 - 1).
  const double pi = std::numbers::pi;
  const double evening = 720 / pi * (1 - std::sin(5 * pi / 12));
  const double left = 0.3 * 234.99 / 0.5 - evening;
  CHECK(done == Approx(1440 + 360 + 720 / pi * std::asin(left * pi / 720 - 1)));
  // And the inverse is an inverse, from any time of day or night.
  for (const double t0 : {0.0, 200.0, 719.0, 900.0, 1500.0})
    for (const double energy : {0.01, 0.2, 0.9})
      CHECK(model.energy_gained(0, t0, model.time_to_gain(0, t0, energy)) == Approx(energy));
}

TEST_CASE("the paper's worked example of Section 7", "[dynamic][paper]") {
  const Instance instance = paper_example();
  // Charge at 2 just enough for 3, at 3 enough for 4: Algorithm 1's plan on this path.
  const Plan cta = solve(instance, "cta");
  require_valid(instance, cta);
  REQUIRE(cta.stops.size() == 4);
  CHECK(cta.stops[1].arrive_min == Approx(16.67).margin(0.01));
  CHECK(cta.stops[1].depart_min == Approx(111.76).margin(0.01));  // t11
  CHECK(cta.stops[2].arrive_min == Approx(121.76).margin(0.01));  // t20
  CHECK(cta.stops[2].depart_min == Approx(371.29).margin(0.01));  // t21
  CHECK(cta.stops[3].arrive_min == Approx(391.29).margin(0.01));  // 12:31
  CHECK(cta.total_min == Approx(391.29).margin(0.01));

  Instance free = instance;
  free.path.reset();
  const Plan exact = solve(free, "exact");
  require_valid(free, exact);
  CHECK(exact.total_min <= cta.total_min + 1e-6);
  REQUIRE(exact.stats.lower_bound_min.has_value());
  CHECK(*exact.stats.lower_bound_min <= exact.total_min + 1e-9);
  CHECK(exact.total_min - *exact.stats.lower_bound_min <= 0.5);
}

TEST_CASE("a trip that cannot finish by sunset waits the night on a landing place",
          "[dynamic][night]") {
  // S -> A -> D, 1.4 km legs, leaving at 17:00 (t = 660): A charges until sunset, the night
  // passes on the ground, and the UAV goes on next morning.
  Instance instance =
      ascii_map({"S.......A.......D"}, 0.175, {{'S', 1.0}, {'A', 0.6}, {'D', 1.0}}, 'S', 'D');
  instance.charging_model = "kaplanis";
  instance.start_min = 660;
  for (const char* algorithm : {"exact", "cta", "d-dij", "w-dij"}) {
    INFO(algorithm);
    const Plan plan = solve(instance, algorithm);
    require_valid(instance, plan);
    REQUIRE(stop_ids(instance, plan) == Ids{"S", "A", "D"});
    const Stop& stop = plan.stops[1];
    CHECK(stop.arrive_min == Approx(660 + 1.4 * 25 / 1.5));
    CHECK(stop.depart_min > 1440);       // after 06:00 of day 1
    CHECK(stop.wait_min >= 720 - 1e-6);  // the whole night at least
    // The battery it leaves with is what the sun gave, integrated numerically.
    const KaplanisCharging model(instance);
    CHECK(stop.energy_out ==
          Approx(std::min(1.0, stop.energy_in +
                                   integrate_rate(model, 1, stop.arrive_min, stop.depart_min)))
              .epsilon(1e-6));
  }
  // With night flight allowed the UAV still cannot charge at night, but need not wait for
  // daylight to fly: the same charge, no later.
  Instance night = instance;
  night.night_flight = true;
  CHECK(solve(night, "exact").total_min <= solve(instance, "exact").total_min + 1e-6);
}

TEST_CASE("exact is never worse than any dynamic algorithm on random small maps",
          "[dynamic][exact][random][solar]") {
  const ModelRuns runs =
      GENERATE(values<ModelRuns>({{"kaplanis", 120, 500, 60}, {"solar-position", 60, 700, 30}}));
  INFO(runs.model);
  int routed = 0;
  double worst_gap = 0;
  for (std::uint64_t seed = 0; seed < runs.maps; ++seed) {
    const Instance instance = small_dynamic(seed, runs.model, runs.first_seed);
    INFO("seed " << seed << scene_of(instance, seed) << ", start " << instance.start_min);
    const auto gap = check_exact_dynamic(instance);
    if (!gap) continue;
    ++routed;
    worst_gap = std::max(worst_gap, *gap);
  }
  INFO("worst gap " << worst_gap);
  CHECK(routed >= runs.at_least);
}

TEST_CASE("exact agrees with brute force over departure levels on tiny maps",
          "[dynamic][exact][brute][solar]") {
  // Monotone maps with two landing places: the only paths are S-D, S-A-D, S-B-D and S-A-B-D
  // (or S-B-A-D). On a two-stop path the level leaving the second stop is "just enough" for the
  // last leg in some optimal plan (more battery at the target is wasted), so one scan over the
  // level leaving the first stop covers every plan; schedule_route times each.
  const ModelRuns runs =
      GENERATE(values<ModelRuns>({{"kaplanis", 150, 900, 20}, {"solar-position", 60, 1900, 10}}));
  INFO(runs.model);
  int compared = 0;
  for (std::uint64_t seed = 0; seed < runs.maps; ++seed) {
    Instance instance = paper_map({.side_km = 1.8 + 0.12 * static_cast<double>(seed % 10),
                                   .landing_places = 2,
                                   .min_efficiency = 0.2,
                                   .seed = runs.first_seed + seed,
                                   .monotone = true});
    charge_under(instance, runs.model, seed);
    instance.start_min = static_cast<double>((seed * 131) % 700);
    const Plan exact = solve(instance, "exact");
    if (exact.status != Status::ok) continue;
    require_valid(instance, exact);
    const Minutes brute = brute_force_two_stops(instance);
    INFO("seed " << seed << ": exact " << exact.total_min << ", brute force " << brute);
    REQUIRE(std::isfinite(brute));
    const double gap = exact.total_min - *exact.stats.lower_bound_min;
    // Exact is optimal to its gap; the scan's level grid (1/4000 of a battery) is finer still.
    CHECK(exact.total_min <= brute + 1e-6);
    CHECK(*exact.stats.lower_bound_min <= brute + 1e-6);
    CHECK(exact.total_min >= brute - gap - 0.1);
    ++compared;
  }
  CHECK(compared >= runs.at_least);
}

TEST_CASE("the charge bound never exceeds what a real plan charges", "[dynamic][bound]") {
  // ChargeBound::needed is the least best-place energy any plan must charge from a state. Every
  // plan of every algorithm charges at least that much, each charge weighted by best peak / its
  // peak (the best place gathers that much in the sun-time the charge took).
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Instance instance = small_dynamic(seed);
    const Graph graph(instance);
    const auto charging = make_charging_model(instance);
    SearchMeter meter(graph);
    const ChargeBound bound(graph, *charging, meter);
    double best = 0;
    for (PlaceIndex p = 0; p < graph.size(); ++p)
      best = std::max(best, charging->peak_rate(p));
    for (const char* algorithm : {"exact", "cta", "w-dij", "heuristic"}) {
      const Plan plan = solve(instance, algorithm);
      if (plan.status != Status::ok) continue;
      // From every landing on (its own charge included), the rest of the plan charges at least
      // what the bound says; at the target nothing is needed.
      double rest = 0;
      for (std::size_t i = plan.stops.size(); i-- > 0;) {
        const Stop& stop = plan.stops[i];
        rest += (stop.energy_out - stop.energy_in) * best / charging->peak_rate(stop.place);
        INFO("seed " << seed << ", " << algorithm << ", stop " << i);
        CHECK(bound.needed(stop.place, stop.energy_in) <= rest + 1e-9);
        ++checked;
      }
      // And it is not vacuous: a trip longer than one battery needs charge from the start.
      if (bound.km_to_target(instance.source) > instance.uav.usable_range_km())
        CHECK(bound.needed(instance.source, 1.0) > 0);
    }
  }
  CHECK(checked > 300);
}

TEST_CASE("the charge bound looks one leg ahead from any battery level", "[dynamic][bound]") {
  // A review found this: U (rho 0.2) next to M (rho 1, 0.15 km east), T 1.51 km from U (out of
  // range) and 1.36 km from M. From U with half a battery the cheapest plan charges nothing at U:
  // fly to M (lands with 0.5 - 0.1 = 0.4), charge to 1.36 / 1.5 = 0.90667 there: 0.50667 at the
  // best efficiency. Rounding U's battery up to its next rung would ask for 2.5067 instead.
  Instance instance;
  instance.places = {{"U", 0, 0, 0.2}, {"M", 0.15, 0, 1.0}, {"T", 1.51, 0, 1.0}};
  instance.source = 0;
  instance.target = 2;
  instance.charging_model = "kaplanis";
  const Graph graph(instance);
  const auto charging = make_charging_model(instance);
  SearchMeter meter(graph);
  const ChargeBound bound(graph, *charging, meter);
  CHECK(bound.needed(0, 0.5) == Approx(1.36 / 1.5 - 0.4));
  CHECK(bound.needed(0, 0.8) == Approx(1.36 / 1.5 - 0.7));
  // With 0.05 the UAV cannot reach M: it charges at U to 0.1 first (0.05 at rho 0.2 costs
  // 0.25 best-place energy), lands at M empty and charges 0.90667 there.
  CHECK(bound.needed(0, 0.05) == Approx(0.05 / 0.2 + 1.36 / 1.5));
  CHECK(bound.needed(1, 0.95) == 0.0);  // M reaches T directly
  CHECK(bound.needed(2, 0.0) == 0.0);   // at the target
}

TEST_CASE("a coarse step's lower bound stays below every plan a fine step finds",
          "[dynamic][bound][random]") {
  // The certificate must hold at any resolution: the bound at a 2-minute step may be loose, but
  // never above a plan that flies.
  int compared = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Instance coarse = small_dynamic(seed);
    coarse.time_step_min = 2.0;
    const Plan rough = solve(coarse, "exact");
    if (rough.status != Status::ok) continue;
    Instance fine = coarse;
    fine.time_step_min = 0.1;
    const Plan sharp = solve(fine, "exact");
    INFO("seed " << seed << ": bound at 2 min " << *rough.stats.lower_bound_min
                 << ", plan at 0.1 min " << sharp.total_min);
    CHECK(*rough.stats.lower_bound_min <= sharp.total_min + 1e-6);
    CHECK(*sharp.stats.lower_bound_min <= rough.total_min + 1e-6);
    ++compared;
  }
  CHECK(compared >= 30);
}

TEST_CASE("exact is never worse than the algorithms that plan on the shortest path",
          "[dynamic][exact]") {
  // Issue 15's second wrong answer: at the default step the grid did not beat W-Dij's plan
  // (S-L6-L1-D, 340.5127 min), and exact answered that, where Algorithm 1 on the shortest path
  // S-L0-L1-D flies in 340.4547 (cta, d-dij, dg-cta and the heuristic all found it).
  Instance instance;
  instance.places = {{"S", 0.0, 1.31, 0.9089},
                     {"L0", 1.0327, 1.524, 0.8088},
                     {"L1", 2.1417, 1.7416, 0.8026},
                     {"L6", 0.8306, 1.1286, 0.9561},
                     {"D", 2.62, 1.31, 0.8234}};
  instance.target = 4;
  instance.charging_model = "kaplanis";
  instance.start_min = 120;
  const bool night_flight = GENERATE(false, true);
  const bool certify = GENERATE(true, false);
  instance.night_flight = night_flight;
  instance.budget.certify = certify;
  INFO("night flight " << night_flight << ", certify " << certify);
  const Plan exact = solve(instance, "exact");
  REQUIRE(exact.status == Status::ok);
  require_valid(instance, exact);
  for (const char* other : {"cta", "d-dij", "w-dij", "dg-cta", "heuristic"}) {
    INFO(other);
    const Plan plan = solve(instance, other);
    REQUIRE(plan.status == Status::ok);
    CHECK(exact.total_min <= plan.total_min + 1e-9);
  }
  CHECK(exact.total_min == Approx(340.4547).margin(1e-3));
}

TEST_CASE("the bound holds when legs are shorter than the step", "[dynamic][bound][random]") {
  // A relaxed last leg shorter than a step lands before its take-off; the search must neither
  // stop nor prune before such a landing could beat what it found (issue 15's first wrong
  // answer: the bound was 245.45 with S-L0-L1-D flying in 243.66 at a step of 8.5 min).
  SECTION("the reported instance") {
    Instance instance;
    instance.places = {{"S", 0.0, 0.975, 0.9633},
                       {"L0", 0.5047, 1.2263, 0.8265},
                       {"L1", 1.639, 0.9387, 0.8683},
                       {"D", 1.95, 0.975, 0.9235}};
    instance.target = 3;
    instance.charging_model = "kaplanis";
    instance.time_step_min = 8.5;
    const Plan coarse = solve(instance, "exact");
    REQUIRE(coarse.status == Status::ok);
    instance.path = std::vector<PlaceIndex>{0, 1, 2, 3};
    const Plan flown = solve(instance, "cta");  // Algorithm 1 on S-L0-L1-D
    REQUIRE(flown.status == Status::ok);
    CHECK(flown.total_min == Approx(243.66).margin(0.01));
    CHECK(*coarse.stats.lower_bound_min <= flown.total_min + 1e-9);
  }
  SECTION("random maps of a kilometre or so, at steps of 5 to 10 min") {
    int compared = 0;
    for (std::uint64_t seed = 0; seed < 80; ++seed) {
      Instance coarse = small_dynamic(seed);
      const double shrink = 0.25 + 0.05 * static_cast<double>(seed % 4);
      for (Place& place : coarse.places) {  // the map shrunk to 25-40%: legs of 1 to 10 min
        place.x_km *= shrink;
        place.y_km *= shrink;
      }
      Instance fine = coarse;
      fine.time_step_min = 0.05;
      const Plan sharp = solve(fine, "exact");
      if (sharp.status != Status::ok) continue;
      for (const Minutes step : {5.0, 8.5, 10.0}) {
        coarse.time_step_min = step;
        const Plan rough = solve(coarse, "exact");
        INFO("seed " << seed << ", step " << step << ": bound " << *rough.stats.lower_bound_min
                     << ", plan at 0.05 min " << sharp.total_min);
        REQUIRE(rough.status == Status::ok);
        CHECK(*rough.stats.lower_bound_min <= sharp.total_min + 1e-6);
      }
      ++compared;
    }
    CHECK(compared >= 40);
  }
}

}  // namespace sunroute::test
