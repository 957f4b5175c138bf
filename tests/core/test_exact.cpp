// The exact solver and the two DFS searches on random paper-style maps, checked against each
// other, against every other algorithm, and against enumeration (all simple paths; all walks on
// tiny maps) timed by an independent Algorithm 1; and two drawn maps: one where the optimum
// revisits a place, and one where Lemma 4.1 (as goa implements it) prunes the optimum.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/algorithms/common.hpp"
#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/generator.hpp"
#include "core/graph.hpp"
#include "core/schedule.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

bool same_total(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(1.0, b);
}
// True when the plan lands somewhere twice.
bool revisits(const Plan& plan) {
  std::vector<PlaceIndex> places = places_of(plan);
  std::sort(places.begin(), places.end());
  return std::adjacent_find(places.begin(), places.end()) != places.end();
}

// Algorithm 1 on the plan's own path, timed twice: by static_route_minutes (what the DFS ranks
// paths with) and by schedule_route (what every plan is built with). Both must agree, and give
// the cta-optimal time for that path.
Minutes check_cta_minutes(const Instance& instance, const Plan& plan) {
  const Graph graph(instance);
  const StaticCharging charging(instance);
  const std::vector<PlaceIndex> path = places_of(plan);
  const std::vector<Energy> levels = cta_levels(graph, path);
  const Minutes quick = static_route_minutes(graph, charging, path, levels);
  const Plan scheduled = schedule_route(graph, charging, Route{path, levels});
  REQUIRE(scheduled.status == Status::ok);
  REQUIRE(std::isfinite(quick));
  CHECK(same_total(quick, scheduled.total_min));
  return quick;
}

struct Solved {
  std::map<std::string, Plan> plans;
  const Plan& operator[](const std::string& name) const { return plans.at(name); }
};

Solved solve_all(const Instance& instance, const std::vector<std::string>& names) {
  Solved solved;
  for (const std::string& name : names) {
    INFO("algorithm " << name << ", monotone " << instance.monotone);
    Plan plan = solve(instance, name);
    require_valid(instance, plan);
    solved.plans.emplace(name, std::move(plan));
  }
  return solved;
}

const std::vector<std::string> kAll{"exact", "goa", "goa-unpruned", "cta", "d-dij", "w-dij"};
const std::vector<std::string> kPolynomial{"exact", "cta", "d-dij", "w-dij"};

// The best time for a fixed walk, written out independently of cta_levels: at each stop, if a
// strictly more efficient stop lies ahead within reach along the walk (the target excluded, it
// never charges), charge just enough to land there with the reserve, else fill up to what the
// rest of the walk needs; +infinity when a leg cannot be flown.
Minutes walk_minutes(const Instance& instance, const Graph& graph,
                     const std::vector<PlaceIndex>& walk) {
  const Uav& uav = instance.uav;
  std::vector<Km> along(walk.size(), 0.0);
  for (std::size_t i = 1; i < walk.size(); ++i)
    along[i] = along[i - 1] + graph.distance(walk[i - 1], walk[i]);
  const std::size_t last = walk.size() - 1;
  Energy energy = instance.start_energy;  // Algorithm 1 with a start battery is still optimal
  Minutes total = 0;
  for (std::size_t i = 0; i < last; ++i) {
    const Efficiency rho = instance.places[walk[i]].rho;
    Energy wanted = std::min(1.0, uav.reserve + (along[last] - along[i]) / uav.max_range_km);
    for (std::size_t j = i + 1; j < last; ++j) {
      if (along[j] - along[i] > (1 - uav.reserve) * uav.max_range_km + 1e-9) break;
      if (instance.places[walk[j]].rho > rho) {
        wanted = uav.reserve + (along[j] - along[i]) / uav.max_range_km;
        break;
      }
    }
    if (wanted > energy) {
      total += (wanted - energy) * uav.full_charge_min / rho;
      energy = wanted;
    }
    const Km km = along[i + 1] - along[i];
    energy -= km / uav.max_range_km;
    if (energy < uav.reserve - 1e-9) return std::numeric_limits<Minutes>::infinity();
    total += uav.max_flight_min * km / uav.max_range_km;
  }
  return total;
}

// The best walk of at most `max_legs` legs by enumerating all of them (the target ends a walk).
struct BestWalk {
  Minutes minutes = std::numeric_limits<Minutes>::infinity();
  std::vector<PlaceIndex> walk;
};

void enumerate_walks(const Instance& instance, const Graph& graph, std::size_t max_legs,
                     std::vector<PlaceIndex>& walk, BestWalk& best) {
  if (walk.back() == instance.target) {
    const Minutes minutes = walk_minutes(instance, graph, walk);
    if (minutes < best.minutes) best = {minutes, walk};
    return;
  }
  if (walk.size() > max_legs) return;
  for (const Edge& edge : graph.out_edges(walk.back())) {
    walk.push_back(edge.to);
    enumerate_walks(instance, graph, max_legs, walk, best);
    walk.pop_back();
  }
}

BestWalk best_walk(const Instance& instance, std::size_t max_legs) {
  const Graph graph(instance);
  BestWalk best;
  std::vector<PlaceIndex> walk{instance.source};
  enumerate_walks(instance, graph, max_legs, walk, best);
  return best;
}

// Every simple path from the source to the target by enumeration, each timed by walk_minutes:
// the best of all of them (what goa-unpruned must find), and the best of those that Lemma 4.1
// leaves, written out: a path is cut at its first place N = path[j] (not the target) for which
// some path[v], v <= j - 2, reaches N directly while N's rho beats every rho on path[v..j-1].
struct SimplePaths {
  Minutes best = std::numeric_limits<Minutes>::infinity();
  Minutes best_after_lemma = std::numeric_limits<Minutes>::infinity();
};

bool lemma_cuts(const Instance& instance, const Graph& graph, const std::vector<PlaceIndex>& path,
                PlaceIndex added) {
  const std::size_t j = path.size();  // the index `added` would get
  for (std::size_t v = 0; v + 2 <= j; ++v) {
    Efficiency best_between = 0;
    for (std::size_t k = v; k < j; ++k)
      best_between = std::max(best_between, instance.places[path[k]].rho);
    if (instance.places[added].rho > best_between && graph.is_edge(path[v], added)) return true;
  }
  return false;
}

void enumerate_paths(const Instance& instance, const Graph& graph, std::vector<PlaceIndex>& path,
                     std::vector<bool>& on_path, bool lemma_keeps, SimplePaths& found) {
  if (path.back() == instance.target) {
    const Minutes minutes = walk_minutes(instance, graph, path);
    found.best = std::min(found.best, minutes);
    if (lemma_keeps) found.best_after_lemma = std::min(found.best_after_lemma, minutes);
    return;
  }
  for (const Edge& edge : graph.out_edges(path.back())) {
    if (on_path[edge.to]) continue;
    const bool keeps =
        lemma_keeps && (edge.to == instance.target || !lemma_cuts(instance, graph, path, edge.to));
    path.push_back(edge.to);
    on_path[edge.to] = true;
    enumerate_paths(instance, graph, path, on_path, keeps, found);
    on_path[edge.to] = false;
    path.pop_back();
  }
}

SimplePaths simple_paths(const Instance& instance) {
  const Graph graph(instance);
  SimplePaths found;
  std::vector<PlaceIndex> path{instance.source};
  std::vector<bool> on_path(graph.size(), false);
  on_path[instance.source] = true;
  enumerate_paths(instance, graph, path, on_path, true, found);
  return found;
}

// goa's answer by enumeration: the best path Lemma 4.1 leaves, or the w-dij path it starts from
// (charged by Algorithm 1) if that is better. (The MEFT bound only cuts prefixes that are slower
// than a mission already known, so it cannot change the answer.)
void check_dfs_against_enumeration(const Instance& instance, const Solved& solved) {
  const SimplePaths found = simple_paths(instance);
  const Plan& w_dij = solved["w-dij"];
  if (w_dij.status != Status::ok) {
    CHECK_FALSE(std::isfinite(found.best));
    return;
  }
  const Graph graph(instance);
  const Minutes incumbent = walk_minutes(instance, graph, places_of(w_dij));
  CHECK(same_total(solved["goa-unpruned"].total_min, found.best));
  CHECK(same_total(solved["goa"].total_min, std::min(found.best_after_lemma, incumbent)));
}

// exact never loses to any of the others; all agree on whether there is a route.
void check_exact_is_best(const Solved& solved) {
  const Plan& exact = solved["exact"];
  for (const auto& [name, plan] : solved.plans) {
    INFO("exact " << exact.total_min << " vs " << name << " " << plan.total_min);
    REQUIRE(plan.status != Status::budget_exceeded);
    CHECK((plan.status == Status::ok) == (exact.status == Status::ok));
    if (plan.status == Status::ok && exact.status == Status::ok)
      CHECK(not_worse(exact.total_min, plan.total_min));
  }
}

TEST_CASE("exact equals goa-unpruned on random monotone maps", "[exact][random]") {
  // Sides of 2.2 to 4.2 km need one to four charging stops; the larger ones get more places so
  // that most maps have a route.
  constexpr int kInstances = 300;
  constexpr std::array<Km, 5> kSides{2.2, 2.7, 3.2, 3.7, 4.2};
  constexpr std::array<std::uint32_t, 5> kFewest{6, 6, 8, 11, 13};
  constexpr std::array<Efficiency, 4> kMce{0.1, 0.3, 0.5, 0.8};
  int routed = 0, with_reserve = 0, goa_worse = 0, revisit_count = 0;
  std::map<std::size_t, int> charging_stops;  // stops between source and target -> instances
  for (int i = 0; i < kInstances; ++i) {
    PaperMapSpec spec;
    const std::size_t size = static_cast<std::size_t>(i) % kSides.size();
    spec.side_km = kSides[size];
    spec.landing_places =  // kFewest[size] .. 14
        kFewest[size] + static_cast<std::uint32_t>(i / 5 * 7) % (15 - kFewest[size]);
    spec.min_efficiency = kMce[static_cast<std::size_t>(i / 5) % kMce.size()];
    spec.seed = 1000 + static_cast<std::uint64_t>(i);
    Instance instance = paper_map(spec);
    if (i % 4 == 3) {
      instance.uav.reserve = 0.1;
      ++with_reserve;
    }
    INFO("instance " << i << ": side " << spec.side_km << " km, " << spec.landing_places
                     << " places, MCE " << spec.min_efficiency << ", seed " << spec.seed
                     << ", reserve " << instance.uav.reserve);

    const Solved monotone = solve_all(instance, kAll);
    check_exact_is_best(monotone);
    const Plan& exact = monotone["exact"];
    if (exact.status == Status::ok) {
      ++routed;
      ++charging_stops[exact.stops.size() - 2];
      CHECK(same_total(exact.total_min, monotone["goa-unpruned"].total_min));
      check_dfs_against_enumeration(instance, monotone);
      if (!same_total(exact.total_min, monotone["goa"].total_min)) ++goa_worse;
      // The DFS plans and cta are Algorithm 1 on their path; exact's path charged by Algorithm 1
      // is exact's plan again (Algorithm 1 is optimal for a fixed path, exact over all paths).
      for (const char* name : {"exact", "goa", "goa-unpruned", "cta"}) {
        INFO("algorithm " << name);
        CHECK(same_total(check_cta_minutes(instance, monotone[name]), monotone[name].total_min));
      }
    }

    // The same places without Assumption 3.2.1: more walks, so never slower.
    instance.monotone = false;
    const bool small = spec.landing_places <= 8;  // the DFS over simple paths stays cheap
    const Solved free = solve_all(instance, small ? kAll : kPolynomial);
    check_exact_is_best(free);
    if (small) check_dfs_against_enumeration(instance, free);
    const Plan& free_exact = free["exact"];
    if (exact.status == Status::ok) {
      REQUIRE(free_exact.status == Status::ok);
      CHECK(not_worse(free_exact.total_min, exact.total_min));
      CHECK(same_total(check_cta_minutes(instance, free_exact), free_exact.total_min));
      if (revisits(free_exact)) ++revisit_count;
    }
  }
  INFO(routed << " of " << kInstances << " routed; goa worse than exact on " << goa_worse
              << "; non-monotone optimum revisits on " << revisit_count);
  CHECK(with_reserve == kInstances / 4);
  CHECK(routed >= kInstances * 2 / 3);
  // The maps need from one up to four charging stops.
  for (std::size_t stops = 1; stops <= 4; ++stops) {
    INFO("routes with " << stops << " charging stops");
    CHECK(charging_stops[stops] > 0);
  }
}

TEST_CASE("goa and goa-unpruned equal the enumeration of simple paths", "[exact][goa][random]") {
  // Denser maps with a wide spread of efficiencies, where Lemma 4.1 cuts many paths (and now and
  // then the optimum): goa must return exactly what the lemma leaves.
  int lemma_loses = 0, routed = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    PaperMapSpec spec;
    spec.side_km = 2.5 + 0.25 * static_cast<double>(seed % 7);        // 2.5 .. 4 km
    spec.landing_places = 10 + static_cast<std::uint32_t>(seed % 7);  // 10 .. 16
    spec.min_efficiency = 0.02;
    spec.seed = 5000 + seed;
    Instance instance = paper_map(spec);
    if (seed % 3 == 0) instance.uav.reserve = 0.05;
    INFO("seed " << spec.seed);
    const Solved solved = solve_all(instance, {"exact", "goa", "goa-unpruned", "w-dij"});
    check_exact_is_best(solved);
    check_dfs_against_enumeration(instance, solved);
    if (solved["exact"].status != Status::ok) continue;
    ++routed;
    if (!same_total(solved["goa"].total_min, solved["exact"].total_min)) ++lemma_loses;
  }
  CHECK(routed >= 200);
  CHECK(lemma_loses >= 3);  // the comparison covers cases where the lemma cuts the optimum
}

// A random map shaped like the drawn revisit map: S and D 2.7 to 2.98 km apart, a poor hub v
// near the middle, a rich spur w 0.3 to 0.7 km to its side, and up to two other places.
Instance spur_map(std::mt19937_64& bits) {
  Instance instance;
  const Km length = uniform(bits, 2.7, 2.98);
  const Km vx = length / 2 + uniform(bits, -0.05, 0.05), vy = uniform(bits, -0.05, 0.05);
  const double side = bits() % 2 ? 1.0 : -1.0;
  instance.places = {
      {"S", 0, 0, uniform(bits, 0.05, 1)},
      {"D", length, 0, uniform(bits, 0.05, 1)},
      {"v", vx, vy, uniform(bits, 0.03, 0.2)},
      {"w", vx + uniform(bits, -0.1, 0.1), vy + side * uniform(bits, 0.3, 0.7),
       uniform(bits, 0.6, 1)},
  };
  for (std::uint64_t k = bits() % 3; k > 0; --k)
    instance.places.push_back({"x" + std::to_string(k), uniform(bits, 0, length),
                               uniform(bits, -1, 1), uniform(bits, 0.05, 1)});
  instance.source = 0;
  instance.target = 1;
  return instance;
}

TEST_CASE("exact equals the best walk found by enumeration on tiny maps", "[exact][random]") {
  // Without monotone, walks may revisit places; every walk of up to six legs is tried, on
  // paper-style maps with efficiencies 0.05 or 1, and on maps built for revisits (spur_map).
  constexpr std::size_t kMaxLegs = 6;
  std::mt19937_64 bits(7);
  int routed = 0, compared = 0, with_revisit = 0;
  for (std::uint64_t seed = 1; seed <= 160; ++seed) {
    Instance instance;
    if (seed % 2 == 0) {
      PaperMapSpec spec;
      spec.side_km = 1.8 + 0.15 * static_cast<double>(seed % 9);  // 1.8 .. 3.0 km
      spec.landing_places = 3 + static_cast<std::uint32_t>(seed % 3);
      spec.seed = seed;
      spec.monotone = false;
      instance = paper_map(spec);
      for (std::size_t i = 0; i < instance.places.size(); ++i)
        instance.places[i].rho = (seed + i) % 3 == 0 ? 1.0 : 0.05;
    } else {
      instance = spur_map(bits);
    }
    if (seed % 5 == 0) instance.uav.reserve = 0.05;
    INFO("case " << seed);
    const Plan exact = solve(instance, "exact");
    require_valid(instance, exact);
    const BestWalk best = best_walk(instance, kMaxLegs);
    if (exact.status != Status::ok) {
      CHECK_FALSE(std::isfinite(best.minutes));
      continue;
    }
    ++routed;
    if (revisits(exact)) ++with_revisit;
    REQUIRE(std::isfinite(best.minutes));
    CHECK(not_worse(exact.total_min, best.minutes));
    if (exact.stops.size() - 1 <= kMaxLegs) {
      ++compared;
      CHECK(same_total(exact.total_min, best.minutes));
    }
  }
  CHECK(routed >= 100);
  CHECK(compared >= 100);
  CHECK(with_revisit >= 5);  // the comparison covers optima that revisit a place
}

TEST_CASE("exact equals the best walk with a start battery below full", "[exact][random][start]") {
  // A UAV back from a delivery starts with less than a full battery. The gas station
  // greedy with initial fuel is still optimal on a fixed walk, so enumeration still gives the
  // optimum; the exact solver must now also leave the source without charging for any place in
  // reach, whose landing level is on no rung.
  int compared = 0, left_without_charging = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    PaperMapSpec spec;
    spec.side_km = 1.8 + 0.15 * static_cast<double>(seed % 9);
    spec.landing_places = 3 + static_cast<std::uint32_t>(seed % 3);
    spec.seed = 7000 + seed;
    spec.monotone = seed % 2 == 0;
    Instance instance = paper_map(spec);
    if (seed % 4 == 0) instance.uav.reserve = 0.05;
    instance.start_energy = 0.3 + 0.7 * static_cast<double>(seed % 10) / 10;
    INFO("case " << seed << ", start " << instance.start_energy);
    const Plan exact = solve(instance, "exact");
    require_valid(instance, exact);
    const BestWalk best = best_walk(instance, 6);
    if (exact.status != Status::ok) {
      CHECK_FALSE(std::isfinite(best.minutes));
      continue;
    }
    REQUIRE(std::isfinite(best.minutes));
    CHECK(not_worse(exact.total_min, best.minutes));
    if (exact.stops.size() - 1 <= 6) {
      ++compared;
      CHECK(same_total(exact.total_min, best.minutes));
    }
    if (exact.stops[0].charge_min == 0 && exact.stops.size() > 2) ++left_without_charging;
    for (const char* algorithm : {"goa", "goa-unpruned", "cta", "d-dij", "w-dij"}) {
      const Plan plan = solve(instance, algorithm);
      require_valid(instance, plan);
      if (plan.status == Status::ok) CHECK(not_worse(exact.total_min, plan.total_min));
    }
  }
  CHECK(compared >= 60);
  CHECK(left_without_charging >= 10);
}

TEST_CASE("the walk enumeration finds the revisit on the drawn map", "[exact][drawn]") {
  // A check of the brute force itself, on the map of the next test cases.
  Instance instance = ascii_map({"..........w..........", ".....................",
                                 ".....................", "S.........v.........D"},
                                0.145, {{'S', 0.1}, {'v', 0.1}, {'w', 1.0}, {'D', 0.1}}, 'S', 'D');
  const BestWalk best = best_walk(instance, 6);
  std::vector<std::string> ids;
  for (PlaceIndex p : best.walk)
    ids.push_back(instance.places[p].id);
  CHECK(ids == Ids{"S", "v", "w", "v", "D"});
  CHECK(best.minutes == Approx(1504.1053));
}

// S(-1.45,0) v(0,0) rho 0.1, w(0,0.435) rho 1, D(1.45,0), drawn shifted by 1.45 km, 0.145 km
// cells. S-v = v-D = 1.45 km (24.1667 min, 0.96667 battery), v-w = 0.435 km (7.25 min, 0.29),
// S-w = w-D = sqrt(1.45^2 + 0.435^2) = 1.5138 km: out of range.
//
// Direct, S-v-D: v lands 1 - 0.96667 = 0.03333 and charges to 0.96667 at 0.1:
//   0.93333 * 2349.9 = 2193.24 min; flight 48.333; total 2241.5733.
// Revisit, S-v-w-v-D: v charges 0.03333 -> 0.29 (just enough for w): 0.25667 * 2349.9 = 603.141;
//   w lands 0, fills to 1 (the 1.885 km left exceed a battery): 234.99; back at v with
//   1 - 0.29 = 0.71, charge to 0.96667: 0.25667 * 2349.9 = 603.141. Charge 1441.272, flight
//   3.77 km = 62.8333, total 1504.1053. (It is the best walk: v must give 0.25667 before w can be
//   reached and again after, since nothing lands at v with more than 0.71.)
Instance revisit_map() {
  return ascii_map(
      {
          "..........w..........",
          ".....................",
          ".....................",
          "S.........v.........D",
      },
      0.145, {{'S', 0.1}, {'v', 0.1}, {'w', 1.0}, {'D', 0.1}}, 'S', 'D');
}

TEST_CASE("without monotone, exact revisits a place to buy cheap energy", "[exact][drawn]") {
  Instance instance = revisit_map();
  instance.monotone = false;
  const double direct = 2 * 1.45 * kPerKm + (2 * 1.45 / 1.5 - 1) * kFull / 0.1;
  const double revisit = 3.77 * kPerKm + 2 * (0.29 - (1 - 1.45 / 1.5)) * kFull / 0.1 + kFull;
  REQUIRE(direct == Approx(2241.5733));
  REQUIRE(revisit == Approx(1504.1053));

  const Solved solved = solve_all(instance, kAll);
  const Plan& exact = solved["exact"];
  CHECK(stop_ids(instance, exact) == Ids{"S", "v", "w", "v", "D"});
  CHECK(exact.total_min == Approx(revisit));
  CHECK(exact.flight_min == Approx(3.77 * kPerKm));
  CHECK(exact.total_min < direct);
  REQUIRE(exact.stops.size() == 5);
  CHECK(exact.stops[1].energy_out == Approx(0.29));
  CHECK(exact.stops[2].energy_out == Approx(1.0));
  CHECK(exact.stops[3].energy_in == Approx(0.71));
  CHECK(exact.stops[3].energy_out == Approx(1.45 / 1.5));
  for (const char* name : {"goa-unpruned", "goa", "cta", "d-dij", "w-dij"}) {
    INFO("algorithm " << name);
    CHECK(stop_ids(instance, solved[name]) == Ids{"S", "v", "D"});
    CHECK(solved[name].total_min == Approx(direct));
  }
}

TEST_CASE("monotone allows legs straight across the axis, so exact revisits there too",
          "[exact][drawn]") {
  // v and w are at the same position along S->D, so v->w and w->v are both "not backwards"
  // (graph.hpp). The walk S-v-w-v-D is monotone in that sense; the DFS searches simple paths
  // only, so this is a map where exact beats goa-unpruned although the instance is monotone.
  Instance instance = revisit_map();
  instance.monotone = true;
  const Solved solved = solve_all(instance, kAll);
  CHECK(stop_ids(instance, solved["exact"]) == Ids{"S", "v", "w", "v", "D"});
  CHECK(solved["exact"].total_min == Approx(1504.1053));
  CHECK(solved["goa-unpruned"].total_min == Approx(2241.5733));
}

TEST_CASE("Lemma 4.1 as goa applies it prunes the optimum", "[exact][goa][drawn]") {
  // 0.2 km cells, monotone: S(0) v(1.4) M(1.6) N(2.8) D(4.2), rho v 0.1, M 0.8, N 0.9.
  // Legs in range: S-v 1.4, v-M 0.2, v-N 1.4, M-N 1.2, N-D 1.4 (S-M 1.6, M-D 2.6 are not), so
  // the paths are S-v-N-D and S-v-M-N-D, both 4.2 km = 70 min. v lands 1 - 1.4/1.5 = 0.06667.
  //
  // S-v-M-N-D: v charges to 0.2/1.5 = 0.13333 for M (better, 0.2 km on): 0.06667 * 2349.9 =
  //   156.66; M lands 0, charges to 0.8 for N (better, 1.2 km on): 0.8 * 234.99 / 0.8 = 234.99;
  //   N lands 0, fills to 1.4/1.5 = 0.93333: 0.93333 * 234.99 / 0.9 = 243.6933.
  //   Total 70 + 635.3433 = 705.3433: the optimum.
  // S-v-N-D: v charges to 0.93333 for N: 0.86667 * 2349.9 = 2036.58; N fills 0 -> 0.93333:
  //   243.6933. Total 70 + 2280.2733 = 2350.2733.
  //
  // goa, extending S-v-M by N: v = path[1] reaches N directly, and N's 0.9 beats every rho on
  // v..M (0.1, 0.8), so the branch is cut and only S-v-N-D is left. The lemma would hold if
  // charging at M were worthless; here M sells energy 8 times cheaper than v, for the 0.8 of
  // the battery that v would otherwise have to provide.
  const auto line = [](Efficiency n_rho) {
    Instance instance =
        ascii_map({"S......vM.....N......D"}, 0.2,
                  {{'S', 0.5}, {'v', 0.1}, {'M', 0.8}, {'N', n_rho}, {'D', 0.5}}, 'S', 'D');
    instance.monotone = true;
    return instance;
  };
  const Instance instance = line(0.9);
  const double optimum =
      70 + (0.2 / 1.5 - (1 - 1.4 / 1.5)) * kFull / 0.1 + kFull + (1.4 / 1.5) * kFull / 0.9;
  const double pruned =
      70 + (1.4 / 1.5 - (1 - 1.4 / 1.5)) * kFull / 0.1 + (1.4 / 1.5) * kFull / 0.9;
  REQUIRE(optimum == Approx(705.3433));
  REQUIRE(pruned == Approx(2350.2733));

  const Solved solved = solve_all(instance, kAll);
  for (const char* name : {"exact", "goa-unpruned"}) {
    INFO("algorithm " << name);
    CHECK(stop_ids(instance, solved[name]) == Ids{"S", "v", "M", "N", "D"});
    CHECK(solved[name].total_min == Approx(optimum));
  }
  CHECK(stop_ids(instance, solved["goa"]) == Ids{"S", "v", "N", "D"});
  CHECK(solved["goa"].total_min == Approx(pruned));
  CHECK(solved["goa"].total_min > solved["exact"].total_min);

  // With N only as efficient as M (0.8), N does not beat M strictly and goa keeps S-v-M-N-D:
  // v charges 0.06667 (156.66) as before; M, with nothing better ahead, fills 0 -> 1:
  // 234.99 / 0.8 = 293.7375; N lands 1 - 0.8 = 0.2, charges to 0.93333: 0.73333 * 293.7375 =
  // 215.4075. Total 70 + 665.805 = 735.805 (exact charges M to 0.8 and N from 0: the same).
  const Instance tie = line(0.8);
  const Plan goa = solve(tie, "goa");
  require_valid(tie, goa);
  CHECK(stop_ids(tie, goa) == Ids{"S", "v", "M", "N", "D"});
  const double tie_total = 70 + (0.2 / 1.5 - (1 - 1.4 / 1.5)) * kFull / 0.1 + kFull / 0.8 +
                           (1.4 / 1.5 - 0.2) * kFull / 0.8;
  CHECK(goa.total_min == Approx(tie_total));
  CHECK(tie_total == Approx(735.805));
  CHECK(solve(tie, "exact").total_min == Approx(tie_total));
}

}  // namespace
}  // namespace sunroute::test
