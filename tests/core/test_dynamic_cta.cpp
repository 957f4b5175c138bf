// DG-CTA (Algorithm 3) and the DG-CTA heuristic (Algorithm 4) under the Kaplanis charging model:
// the paper's Section 7 example, a drawn case of the Fig. 12 discussion, the night, brute-force
// scans of Operation 5.4's choice, an independent ranking of paths by Equation 26, and random maps.
//
// Arithmetic used throughout (the paper's Section 7 UAV, reserve 0): flying d km takes
// 25 d / 1.5 min and uses d / 1.5 of the battery. A place of peak efficiency rho gains
// rho / 234.99 * (sun(t1) - sun(t0)) between t0 and t1 on day 0, sun(t) = 229.18 (1 + sin(pi (t -
// 360) / 720)) (229.18 = 720 / pi), so reaching a level is Equation 12's asin.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/algorithms/dg_cta.hpp"
#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/generator.hpp"
#include "core/graph.hpp"
#include "core/schedule.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

constexpr double kPi = std::numbers::pi;

Instance dynamic(Instance instance, Minutes start = 0) {
  instance.charging_model = "kaplanis";
  instance.start_min = start;
  return instance;
}

// The cumulative sun on day 0, written out independently of the library (see the top).
double sun0(Minutes t) {
  return 720 / kPi * (1 + std::sin(kPi * (t - 360) / 720));
}
// Equation 12 on day 0: when charging at rho from t0 has gained `energy`.
Minutes reach0(Efficiency rho, Minutes t0, Energy energy) {
  return 360 + 720 / kPi * std::asin((sun0(t0) + energy * kFull / rho) * kPi / 720 - 1);
}

struct Scan {
  Minutes departure = 0;  // from path[i] at the best grid point
  Minutes objective = std::numeric_limits<Minutes>::infinity();  // T_total(i, i+1) there
};

// Brute force over the pair (path[i], path[i+1]) of a route: the UAV stops charging at path[i] at
// every grid time t from its landing, so it leaves with landing + gained(t) (capped at full),
// while every other level stays as given (in particular the level leaving path[i+1]). Levels
// below `lowest` cannot reach path[i+1]; the scan ends once `highest` is reached. The objective
// is the paper's T_total(i, i+1), the departure from path[i+1].
Scan scan_pair(const Instance& instance, const std::vector<PlaceIndex>& path,
               std::vector<Energy> levels, std::size_t i, Energy lowest, Energy highest,
               Minutes step) {
  const Graph graph(instance);
  const auto charging = make_charging_model(instance);
  const Plan base = schedule_route(graph, *charging, Route{path, levels});
  REQUIRE(base.status == Status::ok);
  const Minutes arrive = base.stops[i].arrive_min;
  const Energy landed = base.stops[i].energy_in;
  Scan best;
  for (Minutes t = arrive;; t += step) {
    const Energy level = std::min(1.0, landed + charging->energy_gained(path[i], arrive, t));
    const bool last = level >= highest - 1e-12;
    if (level >= lowest - 1e-12) {
      levels[i] = std::min(level, highest);
      const Plan plan = schedule_route(graph, *charging, Route{path, levels});
      if (plan.status == Status::ok && plan.stops[i + 1].depart_min < best.objective) {
        best.objective = plan.stops[i + 1].depart_min;
        best.departure = plan.stops[i].depart_min;
      }
    }
    if (last) break;
  }
  return best;
}

// Every simple path from source to target over the legs the graph allows, found without the
// graph's neighbour cache (is_edge on every pair).
void simple_paths(const Graph& graph, std::vector<PlaceIndex>& path, std::vector<bool>& on,
                  std::vector<std::vector<PlaceIndex>>& out) {
  const Instance& instance = graph.instance();
  const PlaceIndex at = path.back();
  if (at == instance.target) {
    out.push_back(path);
    return;
  }
  for (PlaceIndex next = 0; next < graph.size(); ++next) {
    if (on[next] || !graph.is_edge(at, next)) continue;
    on[next] = true;
    path.push_back(next);
    simple_paths(graph, path, on, out);
    path.pop_back();
    on[next] = false;
  }
}

std::vector<std::vector<PlaceIndex>> all_simple_paths(const Graph& graph) {
  std::vector<std::vector<PlaceIndex>> out;
  std::vector<PlaceIndex> path{graph.instance().source};
  std::vector<bool> on(graph.size(), false);
  on[graph.instance().source] = true;
  simple_paths(graph, path, on, out);
  return out;
}

// Equation 26, written out again: 2 (gamma1 T_f + gamma2 T_cm max(0, T_f - T_fm) / (rho_avg
// T_fm)), charging term 0 without intermediate places.
double eq26(const Graph& graph, const std::vector<PlaceIndex>& path) {
  const Instance& instance = graph.instance();
  const Uav& uav = instance.uav;
  double km = 0, rho = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    km += graph.distance(path[i - 1], path[i]);
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    rho += instance.places[path[i]].rho;
  const double flight = uav.flight_min(km);
  const double gamma1 = instance.heuristic.gamma1;
  if (path.size() == 2) return 2 * gamma1 * flight;
  const double rho_avg = rho / static_cast<double>(path.size() - 2);
  return 2 * (gamma1 * flight + (1 - gamma1) * uav.full_charge_min *
                                    std::max(0.0, flight - uav.max_flight_min) /
                                    (rho_avg * uav.max_flight_min));
}

TEST_CASE("Equation 21: the singular point equalises the two charging rates", "[dg-cta]") {
  // Two places whose rates we compare: i with rho_i, and i+1 with rho_next, F minutes away.
  std::mt19937_64 bits(21);
  std::uniform_real_distribution<double> rho(0.1, 1.0), flight(0.5, 25.0), start(0.0, 4000.0);
  for (int k = 0; k < 200; ++k) {
    Instance instance;
    instance.places = {{"i", 0, 0, rho(bits)}, {"n", 1, 0, rho(bits)}};
    const KaplanisCharging charging(instance);
    const Minutes f = flight(bits), lo = start(bits), hi = lo + 3 * 1440;
    INFO("rho " << instance.places[0].rho << " -> " << instance.places[1].rho << ", F " << f);
    const std::vector<Minutes> times =
        equal_rate_departures(instance.places[0].rho, instance.places[1].rho, f, lo, hi);
    // One solution in the daylight of each day, so an interval three days long holds three.
    CHECK(times.size() == 3);
    for (const Minutes t : times) {
      CHECK(t >= lo);
      CHECK(t <= hi);
      CHECK(charging.rate(0, t) > 0);
      CHECK(charging.rate(0, t) == Approx(charging.rate(1, t + f)).epsilon(1e-9));
    }
  }
  // Equation 21 as printed puts rho_i / rho_{i+1} inside the cosine, cos(phi - rho_i/rho_{i+1});
  // the derivation from Equation 20 has cos(phi) - rho_i/rho_{i+1}. Equal efficiencies make the
  // difference plain: the rates meet F/2 before noon (Remark 5.7: 360 - t = F/2), where the
  // printed form would give 360 + 229.18 atan(cos(pi 20/720 - 1) / sin(pi 20/720)) = 687.6.
  const std::vector<Minutes> equal = equal_rate_departures(0.5, 0.5, 20, 0, 720);
  REQUIRE(equal.size() == 1);
  CHECK(equal[0] == Approx(350));
  // No solution without a flight, or outside the interval.
  CHECK(equal_rate_departures(0.5, 0.7, 0, 0, 720).empty());
  CHECK(equal_rate_departures(0.5, 0.5, 20, 400, 1000).empty());
}

// The paper's Section 7 example: places 1-4 on a line, legs 1, 0.6, 1.2 km, peak efficiencies
// 0.6 at 2 and 0.9 at 3, start at 06:00.
Instance section7() {
  // The paper's places 1, 2, 3, 4 are S, A, B, D here; S and D never charge.
  Instance instance = ascii_map({"S.........A.....B...........D"}, 0.1,
                                {{'S', 0.5}, {'A', 0.6}, {'B', 0.9}, {'D', 0.5}}, 'S', 'D');
  return dynamic(instance);
}

TEST_CASE("cta and dg-cta on the paper's Section 7 example", "[dg-cta][cta][paper]") {
  const Instance instance = section7();
  // Algorithm 1: at 2, place 3 is more efficient and 0.6 km on: charge 1/3 -> 0.4; at 3 fill to
  // 1.2 / 1.5 = 0.8 from empty. The paper's Equation 12 and 13 figures:
  const Plan cta = run(instance, "cta");
  REQUIRE(stop_ids(instance, cta) == Ids{"S", "A", "B", "D"});
  CHECK(cta.stops[1].arrive_min == Approx(16.67).margin(0.01));
  CHECK(cta.stops[1].depart_min == Approx(111.76).margin(0.01));  // t11
  CHECK(cta.stops[2].arrive_min == Approx(121.76).margin(0.01));  // t20
  CHECK(cta.stops[2].depart_min == Approx(371.29).margin(0.01));  // t21
  CHECK(cta.stops[3].arrive_min == Approx(391.29).margin(0.01));  // t30: 12:31 pm
  // The same from our own Equation 12 (not the library's):
  CHECK(cta.stops[1].depart_min == Approx(reach0(0.6, 25.0 / 1.5, 0.4 - 1.0 / 3)).margin(1e-6));
  CHECK(cta.stops[2].depart_min == Approx(reach0(0.9, cta.stops[2].arrive_min, 0.8)).margin(1e-6));

  // DG-CTA: the pair (2, 3) is mixed (2 just enough, 3 fills), so Operation 5.4 applies, with
  // R'_2 in [0.4, min(1, 0.8 + 0.4)] = [0.4, 1]. The rates meet (Equation 21) at
  // 360 + 229.18 atan((cos(pi 10/720) - 0.6/0.9) / sin(pi 10/720)) = 690.1, beyond t_21(max), so
  // 3 charges faster than 2 over the whole interval: charging more at 2 only delays, and
  // t_21(min) = 111.76, Algorithm 1's own choice, is optimal.
  const Plan dg = run(instance, "dg-cta");
  REQUIRE(stop_ids(instance, dg) == Ids{"S", "A", "B", "D"});
  CHECK(not_worse(dg.total_min, cta.total_min));
  CHECK(dg.stats.expansions >= 2);  // t_21(min) and t_21(max)
  // Brute force on a 0.01-minute grid of departures from 2, the level leaving 3 fixed at 0.8.
  const std::vector<PlaceIndex> path = places_of(cta);
  const Scan scan = scan_pair(instance, path, {1, 0.4, 0.8, 0}, 1, 0.4, 1.0, 0.01);
  CHECK(scan.departure == Approx(111.76).margin(0.02));
  CHECK(dg.stops[1].depart_min == Approx(scan.departure).margin(0.05));
  CHECK(dg.stops[2].depart_min == Approx(scan.objective).margin(0.05));
  CHECK(dg.total_min == Approx(cta.total_min).margin(1e-9));
}

TEST_CASE("dg-cta charges less at a morning stop when the sun is rising (Fig. 12)",
          "[dg-cta][drawn]") {
  // 0.1 km cells: S(0) A(0.3) B(1.5) C(2.4) D(2.7); peak rho A 0.5, B 0.48, C 0.9.
  //   S -0.3- A ----1.2---- B ---0.9--- C -0.3- D
  // Algorithm 1 with peak efficiencies: from A only B is in reach (C is 2.1 km on) and B is
  // poorer, so A fills up: "full". B charges just enough for C, which is better; C fills for D.
  // The pair (A, B) is mixed: R'_A in [max(0.8, 0.8), min(1, 0.6 + 0.8)] = [0.8, 1].
  //
  // Algorithm 1 (t in minutes from 06:00): A lands 0.8 at 5 and charges 0.2 at 0.5 in the early
  // sun, until 215.48; B lands 0.2 at 235.48 and charges 0.4 at 0.48, until 438.89; C lands 0 at
  // 453.89 and charges 0.2; arrival 520.07.
  // DG-CTA: at A at 5 the sun has barely risen (rate 0.5 cos(pi (5 - 360) / 720) = 0.011 of the
  // peak 1), while B, 20 minutes later, charges at nearly the same peak and the sun climbs
  // quickly, so B's rate at t + 20 beats A's at t until the rates meet (Equation 21) at
  // 360 + 229.18 atan((cos(pi 20/720) - 0.5/0.48) / sin(pi 20/720)) = 249.8 > t_A1(max) = 215.48.
  // So charging at A only delays: t_A1(min) = 5, leave A at once with 0.8, land at B empty at 25
  // and charge 0.6 there, until 426.86, 12 minutes before Algorithm 1 leaves B. C then charges
  // its 0.2 from 441.86; arrival 506.10, 13.97 minutes sooner.
  Instance instance =
      ascii_map({"S..A...........B........C..D"}, 0.1,
                {{'S', 0.1}, {'A', 0.5}, {'B', 0.48}, {'C', 0.9}, {'D', 0.1}}, 'S', 'D');
  instance = dynamic(instance);
  // S-B is also exactly 1.5 km, so the shortest path could skip A: fix the path.
  const std::vector<PlaceIndex> path = path_through(instance, "SABCD");
  instance.path = path;

  const Plan cta = run(instance, "cta");
  REQUIRE(stop_ids(instance, cta) == Ids{"S", "A", "B", "C", "D"});
  CHECK(cta.stops[1].depart_min == Approx(reach0(0.5, 5, 0.2)));
  CHECK(cta.stops[1].depart_min == Approx(215.48).margin(0.01));
  CHECK(cta.stops[2].depart_min == Approx(reach0(0.48, 235.4778, 0.4)).margin(1e-3));
  CHECK(cta.stops[2].depart_min == Approx(438.89).margin(0.01));
  CHECK(cta.total_min == Approx(520.07).margin(0.01));

  const Plan dg = run(instance, "dg-cta");
  REQUIRE(stop_ids(instance, dg) == Ids{"S", "A", "B", "C", "D"});
  CHECK(dg.stops[1].depart_min == Approx(5));  // t_A1(min): nothing charged at A
  CHECK(dg.stops[1].energy_out == Approx(0.8));
  CHECK(dg.stops[2].depart_min == Approx(reach0(0.48, 25, 0.6)));
  CHECK(dg.stops[2].depart_min == Approx(426.86).margin(0.01));
  CHECK(dg.total_min == Approx(506.10).margin(0.01));
  CHECK(dg.total_min < cta.total_min - 13);

  // Brute force over the time A stops charging (0.01-minute grid), B leaving with 0.6 as before:
  // the best departure from B comes from leaving A at once.
  const Scan scan = scan_pair(instance, path, {1, 1, 0.6, 0.2, 0}, 1, 0.8, 1.0, 0.01);
  CHECK(scan.departure == Approx(5).margin(1e-9));
  CHECK(dg.stops[1].depart_min == Approx(scan.departure).margin(0.05));
  CHECK(dg.stops[2].depart_min == Approx(scan.objective).margin(0.05));
}

TEST_CASE("Operation 5.4 misses the last departure that lands before sunset (a known gap)",
          "[dg-cta][drawn][night]") {
  // S(0) A(0.6) B(1.8) D(3.0) km, peak rho A 0.3, B 0.32, start 10:30 (270). A lands 0.6 at 280;
  // B is better, so Algorithm 1 charges A just enough for B (0.8), B fills to 0.8 for D: the pair
  // is mixed, R'_A in [0.8, 1]. t_A1(min) = 439.88; t_A1(max) = 1491.45 (filling A at 0.3 runs
  // into the next morning). The rates meet (Equation 21) at 495.83: before it B's rate 20
  // minutes later is higher, after it A's is, so T_total(A, B) rises to a maximum there and falls
  // after it, until t = 720 - F = 700, the last departure from A that lands at B by sunset;
  // leaving later means waiting at A for the morning. Operation 5.4's candidates give:
  //   t_A1(min) 439.88 (Algorithm 1) -> total 1870.92; the singular point (a maximum) -> worse;
  //   t_A1(max) 1491.45 -> 1854.40, DG-CTA's choice.
  // Leaving A at 700 with 0.9915 lands at B at sunset, and B charges the remaining 0.6085 from
  // sunrise: 1836.93, 17.47 minutes sooner. The night makes T_total discontinuous at 720 - F (and
  // flat from there to sunset), points that Equations 20-21 do not see. (Measured on 1,148 random
  // routed maps: 65 of 1,398 mixed pairs lose this way, 16 minutes on average, up to a night.)
  Instance instance = ascii_map({"S.....A...........B...........D"}, 0.1,
                                {{'S', 0.1}, {'A', 0.3}, {'B', 0.32}, {'D', 0.1}}, 'S', 'D');
  instance = dynamic(instance, 270);
  const std::vector<PlaceIndex> path{0, 1, 2, 3};
  instance.path = path;
  const Plan cta = run(instance, "cta");
  CHECK(cta.stops[1].depart_min == Approx(439.88).margin(0.01));
  CHECK(cta.total_min == Approx(1870.92).margin(0.01));
  const Plan dg = run(instance, "dg-cta");
  CHECK(dg.stops[1].depart_min == Approx(1491.45).margin(0.01));
  CHECK(dg.stops[1].energy_out == Approx(1.0));
  CHECK(dg.total_min == Approx(1854.40).margin(0.01));
  CHECK(not_worse(dg.total_min, cta.total_min));

  const Scan scan = scan_pair(instance, path, {1, 0.8, 0.8, 0}, 1, 0.8, 1.0, 0.05);
  CHECK(scan.departure == Approx(700).margin(0.05));
  CHECK(scan.objective + 20 == Approx(270 + 1836.93).margin(0.05));
  CHECK(scan.objective < dg.stops[2].depart_min - 17);
}

// 0.1 km cells: S(0) A(0.3) B(1.5) D(2.7), peak rho A 0.2 and B 0.9, on the given path S-A-B-D,
// from `start`.
Instance poor_a(Minutes start) {
  Instance instance = ascii_map({"S..A...........B...........D"}, 0.1,
                                {{'S', 0.1}, {'A', 0.2}, {'B', 0.9}, {'D', 0.1}}, 'S', 'D');
  instance = dynamic(instance, start);
  instance.path = path_through(instance, "SABD");
  return instance;
}

TEST_CASE("dg-cta flies past the places where Algorithm 1 charges nothing", "[dg-cta][drawn]") {
  // A lands 0.8, and B (0.9 > 0.2) is 1.2 km on, so Algorithm 1 leaves A with 0.8 as it
  // landed: A is not a "stayed node". P' = S-B-D, with S-B exactly one battery: B lands empty
  // and fills 0.8 for D.
  const Instance instance = poor_a(60);
  const Plan cta = run(instance, "cta");
  CHECK(stop_ids(instance, cta) == Ids{"S", "A", "B", "D"});
  CHECK(cta.stops[1].charge_min == 0);
  const Plan dg = run(instance, "dg-cta");
  CHECK(stop_ids(instance, dg) == Ids{"S", "B", "D"});
  CHECK(dg.stops[1].energy_in == Approx(0).margin(1e-12));
  CHECK(dg.stops[1].energy_out == Approx(0.8));
  CHECK(dg.total_min == Approx(cta.total_min));  // the same legs on a straight line
}

TEST_CASE("dg-cta keeps Algorithm 1's plan when a skipped place is where to spend the night",
          "[dg-cta][drawn][night]") {
  // poor_a started at 17:40 (700). A lands 0.8 at 17:45 and Algorithm 1
  // charges nothing there, but the 20-minute leg to B would land after sunset: the UAV spends the
  // night at A and flies to B at 06:00, landing at 1460. Flying past A (P' = S-B-D), the 25-minute
  // leg S-B cannot start before sunrise either, and lands at 1465: B's charging starts 5 minutes
  // later (and without A's 0.0004 of evening sun), which in the faint early sun costs 0.6 minutes
  // at the end. Theorem 4.1 does not hold under the sun, so DG-CTA keeps Algorithm 1's plan on
  // the given path.
  const Instance instance = poor_a(700);
  const Plan cta = run(instance, "cta");
  REQUIRE(stop_ids(instance, cta) == Ids{"S", "A", "B", "D"});
  CHECK(cta.stops[1].depart_min == Approx(1440));
  CHECK(cta.stops[2].arrive_min == Approx(1460));
  Instance skipped = instance;
  skipped.path = path_through(instance, "SBD");
  const Plan reduced = run(skipped, "cta");
  CHECK(reduced.stops[1].arrive_min == Approx(1465));
  CHECK(reduced.total_min == Approx(cta.total_min + 0.6).margin(0.01));

  const Plan dg = run(instance, "dg-cta");
  CHECK(stop_ids(instance, dg) == Ids{"S", "A", "B", "D"});
  CHECK(dg.total_min == Approx(cta.total_min));
}

TEST_CASE("dg-cta on a path it cannot fly reports Algorithm 1's reason", "[dg-cta]") {
  Instance instance = dynamic(showcase_map());
  instance.path = path_through(instance, "SPD");  // P-D is 1.68 km
  const Plan plan = run(instance, "dg-cta");
  CHECK(plan.status == Status::no_route);
  CHECK_THAT(plan.reason, Catch::Contains("P -> D"));
  instance.path = std::vector<PlaceIndex>{};
  CHECK(run(instance, "dg-cta").status == Status::no_route);
}

TEST_CASE("a trip started at 17:00 waits overnight and flies only in daylight", "[dg-cta][night]") {
  // 0.1 km cells: S(0) A(1.2) D(2.4), peak rho A 0.8. Start at 17:00 (660): A at 17:20 with 0.2
  // needs 0.8 for D; the 40 minutes of evening sun give little, charging stops at sunset and goes
  // on at sunrise (1440), so A's ground time is its charging plus exactly the 12-hour night.
  Instance instance =
      ascii_map({"S...........A...........D"}, 0.1, {{'S', 0.1}, {'A', 0.8}, {'D', 0.1}}, 'S', 'D');
  instance = dynamic(instance, 660);
  for (const char* algorithm : {"cta", "dg-cta", "heuristic", "w-dij"}) {
    INFO("algorithm " << algorithm);
    const Plan plan = run(instance, algorithm);  // require_valid: no leg flies at night
    REQUIRE(stop_ids(instance, plan) == Ids{"S", "A", "D"});
    const Stop& a = plan.stops[1];
    CHECK(a.arrive_min == Approx(680));
    CHECK(a.wait_min == Approx(720));
    CHECK(a.depart_min > 1440);
    CHECK(a.charge_min == Approx(a.depart_min - a.arrive_min - 720));
    CHECK(plan.wait_min == Approx(720));
    CHECK(a.depart_min + 20 <= 1440 + 720);  // the leg to D lands in day 1's daylight
  }

  // Leaving at 17:40 with a full battery for a 1.5 km leg (25 minutes) would land after sunset:
  // the UAV waits at the source until sunrise, 740 minutes, and flies at 06:00.
  Instance direct =
      dynamic(ascii_map({"S...............D"}, 0.09375, {{'S', 0.1}, {'D', 0.1}}, 'S', 'D'), 700);
  for (const char* algorithm : {"cta", "dg-cta", "heuristic"}) {
    INFO("algorithm " << algorithm);
    const Plan plan = run(direct, algorithm);
    REQUIRE(stop_ids(direct, plan) == Ids{"S", "D"});
    CHECK(plan.stops[0].wait_min == Approx(740));
    CHECK(plan.stops[0].depart_min == Approx(1440));
    CHECK(plan.total_min == Approx(740 + 25));
  }
}

// The showcase map (see test_algorithms.cpp), monotone, under the sun from 06:00.
TEST_CASE("heuristic: Equation 26 ranks the paths, DG-CTA times them, W-Dij bounds them",
          "[heuristic][drawn]") {
  Instance instance = showcase_map();
  instance.monotone = true;
  instance = dynamic(instance);
  // Equation 26 with gamma1 = 0.5 (flight minutes T_f; rho_avg over the intermediate places):
  //   S-P-Q-D   T_f 40     rho_avg 0.55   2 (20 + 0.5 * 234.99 * 15 / (0.55 * 25))   = 296.4
  //   S-M-Q-D   T_f 48     rho_avg 0.75   2 (24 + 0.5 * 234.99 * 23 / (0.75 * 25))   = 336.3
  //   S-M-D     T_f 45.33  rho_avg 0.5    2 (22.67 + 0.5 * 234.99 * 20.33 / 12.5)     = 427.6
  //   S-P-M-Q-D T_f 50.67  rho_avg 0.533                                             = 503.0
  //   S-P-M-D   T_f 48     rho_avg 0.3                                               = 768.6
  // Timed under the sun: W-Dij (S-M-D, M filled) 551.79; DG-CTA on S-P-Q-D 581.20 (Algorithm 1's
  // plan: the pair P, Q is mixed but charging more at P, rho 0.1, only delays); on S-M-Q-D
  // 480.88.
  const Plan w_dij = run(instance, "w-dij");
  REQUIRE(stop_ids(instance, w_dij) == Ids{"S", "M", "D"});
  CHECK(w_dij.total_min == Approx(551.79).margin(0.01));
  const Graph graph(instance);
  const auto paths = all_simple_paths(graph);
  REQUIRE(paths.size() == 5);
  for (const auto& path : paths) {
    Plan named;  // stop_ids wants a plan
    for (const PlaceIndex place : path)
      named.stops.push_back({.place = place});
    const Ids ids = stop_ids(instance, named);
    INFO("path of " << ids.size() << " places through " << ids[1]);
    const double expected = ids == Ids{"S", "P", "Q", "D"}        ? 296.35
                            : ids == Ids{"S", "M", "Q", "D"}      ? 336.25
                            : ids == Ids{"S", "M", "D"}           ? 427.58
                            : ids == Ids{"S", "P", "M", "Q", "D"} ? 503.02
                                                                  : 768.64;
    CHECK(eq26(graph, path) == Approx(expected).margin(0.01));
  }

  SECTION("nop_max 20 sees all five paths and picks S-M-Q-D") {
    const Plan plan = run(instance, "heuristic");
    CHECK(plan.status == Status::ok);
    CHECK(stop_ids(instance, plan) == Ids{"S", "M", "Q", "D"});
    CHECK(plan.total_min == Approx(480.88).margin(0.01));
    CHECK(plan.stats.expansions == 5);  // no cut: the set is never full
  }
  SECTION("nop_max 1 keeps only S-P-Q-D, slower than W-Dij: W-Dij's plan") {
    instance.heuristic.nop_max = 1;
    const Plan plan = run(instance, "heuristic");
    CHECK(stop_ids(instance, plan) == Ids{"S", "M", "D"});
    CHECK(plan.total_min == Approx(w_dij.total_min));
    CHECK(plan.stats.expansions <= 5);
  }
  SECTION("nop_max 2 adds S-M-Q-D") {
    instance.heuristic.nop_max = 2;
    const Plan plan = run(instance, "heuristic");
    CHECK(stop_ids(instance, plan) == Ids{"S", "M", "Q", "D"});
    CHECK(plan.total_min == Approx(480.88).margin(0.01));
  }
  SECTION("gamma1 = 1 ranks by flight time alone") {
    // S-P-Q-D (40) first, then S-M-D (45.33): nop_max 2 gives W-Dij's path at best.
    instance.heuristic.gamma1 = 1;
    instance.heuristic.nop_max = 2;
    const Plan plan = run(instance, "heuristic");
    CHECK(plan.total_min == Approx(w_dij.total_min));
  }
}

TEST_CASE("heuristic: a truncated enumeration says so", "[heuristic][budget]") {
  SECTION("the path budget") {
    Instance instance = showcase_map();
    instance.monotone = true;
    instance = dynamic(instance);
    instance.heuristic.max_paths = 1;
    const Plan w_dij = run(instance, "w-dij");
    const Plan plan = run(instance, "heuristic");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK_THAT(plan.reason, Catch::Contains("truncated"));
    CHECK(plan.stats.expansions == 1);
    REQUIRE_FALSE(plan.stops.empty());
    CHECK(not_worse(plan.total_min, w_dij.total_min));
  }
  SECTION("the time limit") {
    // Not monotone, 20 places in 4 km: far more paths than the 1024 extensions between clock
    // readings.
    Instance instance = dynamic(paper_map(
        {.side_km = 4, .landing_places = 20, .min_efficiency = 0.1, .seed = 7, .monotone = false}));
    const Plan w_dij = run(instance, "w-dij");
    REQUIRE(w_dij.status == Status::ok);
    // A limit of zero now also stops W-Dij, the incumbent, at its first check (every search
    // honours the limit, docs/ALGORITHMS.md "Limits of one search"): nothing was found yet.
    instance.budget.time_limit_ms = 0;
    CHECK(run(instance, "w-dij").status == Status::budget_exceeded);
    const Plan plan = run(instance, "heuristic");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK_THAT(plan.reason, Catch::Contains("time limit of 0 ms"));
    CHECK(plan.stops.empty());
  }
  SECTION("the extension budget, when prefixes never complete") {
    // S - X - T on a line (1.4 km legs); a clique of 24 places 1.2 km north of X reaches only X
    // and itself. The one complete path is S X T; every simple path into the clique is a dead
    // end (X is on it already), so the cut never starts (fewer than nop_max complete paths) and
    // the DFS would extend about 24! prefixes. max_paths counts only complete paths; the
    // extension budget stops it.
    Instance instance;
    instance.places = {{"S", 0, 0, 1.0}, {"X", 1.4, 0, 1.0}, {"T", 2.8, 0, 1.0}};
    for (int i = 0; i < 24; ++i)
      instance.places.push_back(
          {"c" + std::to_string(i), 1.3 + 0.04 * (i % 6), 1.1 + 0.04 * (i / 6), 0.5});
    instance.source = 0;
    instance.target = 2;
    instance = dynamic(instance, 60);
    instance.budget.max_expansions = 100'000;
    instance.budget.time_limit_ms = 1e12;  // no clock: without the cap this runs for hours
    const Plan plan = run(instance, "heuristic");
    CHECK(plan.status == Status::budget_exceeded);
    CHECK_THAT(plan.reason, Catch::Contains("the extension budget (100000 path extensions)"));
    CHECK(places_of(plan) == std::vector<PlaceIndex>{0, 1, 2});
  }
}

// Random small dynamic maps: side 3 to 5 km with 6 to 17 landing places (enough for a route to
// exist on most), starts from dawn to late afternoon (so that nights occur), monotone or (on the
// smaller maps, whose simple paths stay few) not, sometimes a reserve.
Instance random_instance(int i) {
  constexpr std::array<Km, 5> kSides{3.0, 3.5, 4.0, 4.5, 5.0};
  constexpr std::array<std::uint32_t, 5> kFewest{6, 8, 10, 12, 14};
  constexpr std::array<Minutes, 8> kStarts{0, 60, 180, 360, 540, 660, 700, 1000};
  PaperMapSpec spec;
  const std::size_t size = static_cast<std::size_t>(i) % kSides.size();
  spec.side_km = kSides[size];
  spec.landing_places = kFewest[size] + static_cast<std::uint32_t>(i / 5) % 4;
  spec.min_efficiency = i % 3 == 0 ? 0.1 : 0.4;
  spec.seed = 5000 + static_cast<std::uint64_t>(i);
  spec.monotone = i % 4 != 3 || size > 1;  // not monotone: only the small maps, few paths
  Instance instance = paper_map(spec);
  if (i % 5 == 4) instance.uav.reserve = 0.1;
  return dynamic(instance, kStarts[static_cast<std::size_t>(i / 5) % kStarts.size()]);
}

TEST_CASE("dg-cta is never worse than cta on random maps, on the shortest and other paths",
          "[dg-cta][random]") {
  constexpr int kInstances = 150;
  int routed = 0, improved = 0, pairs_tried = 0;
  for (int i = 0; i < kInstances; ++i) {
    Instance instance = random_instance(i);
    INFO("instance " << i << ", start " << instance.start_min << ", " << instance.places.size()
                     << " places, monotone " << instance.monotone);
    const Plan cta = run(instance, "cta");
    const Plan dg = run(instance, "dg-cta");
    REQUIRE((cta.status == Status::ok) == (dg.status == Status::ok));
    if (cta.status != Status::ok) continue;
    ++routed;
    CHECK(not_worse(dg.total_min, cta.total_min));
    if (dg.total_min < cta.total_min - 1e-6) ++improved;
    pairs_tried += dg.stats.expansions > 0;
    // Up to five more paths of the map, each given explicitly.
    const Graph graph(instance);
    const auto paths = all_simple_paths(graph);
    for (std::size_t k = 0; k < paths.size() && k < 5; ++k) {
      Instance fixed = instance;
      fixed.path = paths[paths.size() - 1 - k];
      const Plan fixed_cta = run(fixed, "cta");
      const Plan fixed_dg = run(fixed, "dg-cta");
      REQUIRE((fixed_cta.status == Status::ok) == (fixed_dg.status == Status::ok));
      if (fixed_cta.status != Status::ok) continue;
      CHECK(not_worse(fixed_dg.total_min, fixed_cta.total_min));
      if (fixed_dg.total_min < fixed_cta.total_min - 1e-6) ++improved;
    }
  }
  INFO(routed << " routed, dg-cta strictly better on " << improved << " paths, candidates on "
              << pairs_tried);
  CHECK(routed >= kInstances / 2);
  CHECK(improved > 0);
  CHECK(pairs_tried > 0);
}

TEST_CASE("heuristic on random maps: valid, never worse than w-dij, more candidates never hurt",
          "[heuristic][random]") {
  constexpr int kInstances = 150;
  int routed = 0, beats_w_dij = 0;
  for (int i = 0; i < kInstances; ++i) {
    Instance instance = random_instance(i);
    INFO("instance " << i << ", start " << instance.start_min << ", " << instance.places.size()
                     << " places, monotone " << instance.monotone);
    const Plan w_dij = run(instance, "w-dij");
    const Plan wide = run(instance, "heuristic");
    REQUIRE((w_dij.status == Status::ok) == (wide.status == Status::ok));
    if (w_dij.status != Status::ok) continue;
    ++routed;
    CHECK(not_worse(wide.total_min, w_dij.total_min));
    if (wide.total_min < w_dij.total_min - 1e-6) ++beats_w_dij;

    instance.heuristic.nop_max = 1;
    const Plan narrow = run(instance, "heuristic");
    REQUIRE(narrow.status == Status::ok);
    CHECK(not_worse(wide.total_min, narrow.total_min));
    CHECK(not_worse(narrow.total_min, w_dij.total_min));
    CHECK(narrow.stats.expansions <= wide.stats.expansions);  // the cut bites harder

    // An independent Algorithm 4 with nop_max = 3: every simple path ranked by our own
    // Equation 26, the three cheapest timed by dg-cta on the fixed path, W-Dij as the bound.
    // The search's cut must not change the result.
    instance.heuristic.nop_max = 3;
    const Plan three = run(instance, "heuristic");
    const Graph graph(instance);
    auto paths = all_simple_paths(graph);
    std::stable_sort(paths.begin(), paths.end(),
                     [&](const auto& a, const auto& b) { return eq26(graph, a) < eq26(graph, b); });
    Minutes expected = w_dij.total_min;
    for (std::size_t k = 0; k < paths.size() && k < 3; ++k) {
      Instance fixed = instance;
      fixed.path = paths[k];
      const Plan dg = run(fixed, "dg-cta");
      if (dg.status == Status::ok) expected = std::min(expected, dg.total_min);
    }
    CHECK(three.total_min == Approx(expected).epsilon(1e-9));
    CHECK(three.stats.expansions <= paths.size());
    if (paths.size() <= 3) CHECK(three.stats.expansions == paths.size());
  }
  INFO(routed << " routed, heuristic strictly better than w-dij on " << beats_w_dij);
  CHECK(routed >= kInstances / 2);
  CHECK(beats_w_dij > 0);
}

}  // namespace
}  // namespace sunroute::test
