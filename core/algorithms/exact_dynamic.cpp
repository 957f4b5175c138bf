// The exact time-dependent solver: the sun ladder (sun_ladder.hpp) where it applies; elsewhere
// the upper label search of the time grid (time_grid_search.hpp) for the plan, the polish that
// turns its grid plan into the plan flown, and relaxed searches for the certificate.
// docs/ALGORITHMS.md ("the sun ladder", "the time grid", and under fleet dispatch the blocks,
// zones and the replay) says why each is exact. Times are minutes of the instance clock,
// batteries fractions of a full one.
// Invariants: the plan is never later than the upper search's arrival and honours every block
// and zone the search honoured; lower_bound_min (with budget.certify) is at most the plan's total
// and, under the assumptions the doc states, at most any real plan's.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/charge_bound.hpp"
#include "core/algorithms/common.hpp"
#include "core/algorithms/dg_cta.hpp"
#include "core/algorithms/sun_ladder.hpp"
#include "core/algorithms/time_grid_search.hpp"
#include "core/schedule.hpp"

namespace sunroute {
namespace {

using time_grid::Column;
using time_grid::kInf;
using time_grid::kNoPlace;
using time_grid::Limits;
using time_grid::Parent;
using time_grid::SearchResult;
using time_grid::TimeGridSearch;

constexpr Minutes kTargetGapMin = 0.5;  // refine the lower bound until the gap is at most this,
constexpr std::uint64_t kRefineLabels = 3'000'000;  // unless the searches so far took this many

// The path, take-off levels and take-off times of the upper search's best arrival.
struct SearchedRoute {
  Route route;
  // Per place but the target: the take-off time (on the grid, or just before a deadline).
  std::vector<Minutes> departures;
};

template <typename Search>
SearchedRoute route_of(const Search& search, const ChargingModel& charging,
                       const Instance& instance, const SearchResult& found) {
  std::vector<PlaceIndex> places{instance.target};
  std::vector<Energy> levels{0.0};
  std::vector<Minutes> departures;
  Parent at = found.last;
  Minutes departure = std::isnan(found.departure) ? search.time(at.step) : found.departure;
  while (at.place != kNoPlace) {
    // `at` is a take-off: its battery is the level to leave with (and what it charged until its
    // time, when it leaves off the grid). Walk back through the waits to the landing that began
    // this visit.
    const Column& column = search.column(at.place);
    places.push_back(at.place);
    levels.push_back(std::min(
        1.0,
        column.at(at.step) + charging.energy_gained(at.place, search.time(at.step), departure)));
    departures.push_back(departure);
    Parent label = at;
    Parent parent = column.parent[static_cast<std::size_t>(label.step - column.base)];
    while (parent.place == label.place) {
      label = parent;
      parent = column.parent[static_cast<std::size_t>(label.step - column.base)];
    }
    at = parent;
    if (at.place != kNoPlace) departure = search.departure_into(label.place, label.step, at);
  }
  std::reverse(places.begin(), places.end());
  std::reverse(levels.begin(), levels.end());
  std::reverse(departures.begin(), departures.end());
  return {{std::move(places), std::move(levels)}, std::move(departures)};
}

// The upper search leaves only at grid times, so a stop that needs "just enough for the next leg"
// leaves up to a step late, with a sliver more battery than needed. Snapping such levels down to
// exactly enough (when within two steps of charge at the best rate) removes that rounding.
Route snapped(const Graph& graph, const ChargingModel& charging, Route route) {
  const Uav& uav = graph.instance().uav;
  const double sliver = 2 * graph.instance().time_step_min;
  for (std::size_t i = 0; i + 1 < route.places.size(); ++i) {
    const Energy enough =
        uav.reserve + uav.flight_energy(graph.distance(route.places[i], route.places[i + 1]));
    const Energy over = route.depart_energy[i] - enough;
    if (over > 0 && over <= sliver * charging.peak_rate(route.places[i]))
      route.depart_energy[i] = enough;
  }
  return route;
}

void keep_better(Plan& best, Plan candidate) {
  if (candidate.status == Status::ok &&
      (best.status != Status::ok || candidate.total_min < best.total_min - 1e-9))
    best = std::move(candidate);
}

// The grid plan, polished: the exact replay of its path and levels, the same with rounding
// slivers snapped, and Algorithms 1 and 3 on its path; the fastest one flies. One more candidate
// replays the grid plan's own timing (no level to reach, each take-off not before the search's):
// it flies and arrives when the search did, so the plan is never later than the searched arrival
// even where an earlier replay meets a block or zone (docs/ALGORITHMS.md, "The replay").
Plan polished(const Graph& graph, const ChargingModel& charging, const SearchedRoute& searched) {
  const Route& route = searched.route;
  Plan best = schedule_route(graph, charging, route);
  if (!searched.departures.empty()) {
    keep_better(best, schedule_route(graph, charging,
                                     {route.places, std::vector<Energy>(route.places.size(), 0.0)},
                                     searched.departures));
    // The grid takes off up to a step after a zone clears or a block ends; schedule_route, let
    // loose a step before each grid take-off with the grid's levels, waits for exactly that end.
    std::vector<Minutes> earlier = searched.departures;
    for (Minutes& departure : earlier)
      departure -= graph.instance().time_step_min;
    keep_better(best, schedule_route(graph, charging, route, earlier));
    keep_better(best, schedule_route(graph, charging, snapped(graph, charging, route), earlier));
  }
  keep_better(best, schedule_route(graph, charging, snapped(graph, charging, route)));
  keep_better(best,
              schedule_route(graph, charging, {route.places, cta_levels(graph, route.places)}));
  keep_better(best, dg_cta_on_path(graph, charging, route.places));
  return best;
}

// A plan's path polished (its levels replayed and snapped, Algorithms 1 and 3 on its path).
Plan polished_path(const Graph& graph, const ChargingModel& charging, const Plan& plan) {
  SearchedRoute path;
  for (const Stop& stop : plan.stops) {
    path.route.places.push_back(stop.place);
    path.route.depart_energy.push_back(stop.energy_out);
  }
  return polished(graph, charging, path);
}

// The paths the other polynomial algorithms plan on: W-Dij's (the incumbent), the shortest
// distance path (d-dij, cta and dg-cta), and the instance's own path if it gives one (cta and
// dg-cta then use it). Each is polished, and the fastest plan flies unless the grid beats it, so
// exact is never worse than those algorithms, whatever the step. The heuristic's candidate paths
// are not tried (their enumeration is the heuristic's whole cost): against it, exact is within
// its gap.
Plan best_of_other_paths(const Graph& graph, const ChargingModel& charging, const Plan& w_dij,
                         SearchMeter& meter) {
  Plan best;
  if (w_dij.status == Status::ok) best = polished_path(graph, charging, w_dij);
  keep_better(best, w_dij);
  SearchStats unused;
  std::vector<std::vector<PlaceIndex>> paths;
  if (auto shortest = shortest_distance_path(graph, unused, meter)) paths.push_back(*shortest);
  if (graph.instance().path) paths.push_back(*graph.instance().path);
  for (std::vector<PlaceIndex>& path : paths) {
    const Plan full = full_charging_on_path(graph, charging, std::move(path));
    if (full.status == Status::ok) keep_better(best, polished_path(graph, charging, full));
    keep_better(best, full);
  }
  if (best.status != Status::ok) return w_dij;  // no route, with W-Dij's reason
  return best;
}

// Places joined by legs shorter than `step` (a rooftop's pads, a store and the landing pad on it:
// real data has them at one point) charge, in the relaxed searches, at their cluster's envelope:
// at every moment the best rate any member has then (rho times its clouds' factors; the sun's
// shape is shared). Nullopt when no leg is that short. The relaxed search lets each take-off
// pick its own instant within its step, so a hop to a better place and back within a step
// credited that place's step of sun on every round: the bound collapsed (issue 15's third wrong
// answer: 46.63 min under a 409.97-min plan). With the envelope every member charges at least as
// fast as any of them does at every moment, so each real plan flies in this instance at least as
// early and the relaxed search over it is still a lower bound; and hops within a cluster gain
// nothing, since its members' rates are equal.
std::optional<Instance> cluster_relaxation(const Graph& graph, Minutes step) {
  const Instance& instance = graph.instance();
  const std::size_t n = graph.size();
  std::vector<PlaceIndex> parent(n);
  for (PlaceIndex p = 0; p < n; ++p)
    parent[p] = p;
  auto root = [&parent](PlaceIndex p) {
    while (parent[p] != p)
      p = parent[p] = parent[parent[p]];
    return p;
  };
  bool joined = false;
  for (PlaceIndex p = 0; p < n; ++p)
    for (const Edge& edge : graph.out_edges(p)) {  // sorted by length
      if (!(instance.uav.flight_min(edge.km) < step)) break;
      const PlaceIndex a = root(p), b = root(edge.to);
      if (a != b) parent[a] = b, joined = true;
    }
  if (!joined) return std::nullopt;
  std::vector<std::vector<PlaceIndex>> members(n);
  for (PlaceIndex p = 0; p < n; ++p)
    members[root(p)].push_back(p);
  std::vector<std::vector<const ChargeFactor*>> factors_of(n);
  for (const ChargeFactor& factor : instance.charge_factors)
    factors_of[factor.place].push_back(&factor);
  Instance relaxed = instance;
  std::vector<bool> clustered(n, false);
  std::vector<ChargeFactor> envelope;
  for (PlaceIndex r = 0; r < n; ++r) {
    const std::vector<PlaceIndex>& cluster = members[r];
    if (cluster.size() < 2) continue;
    Efficiency best = 0;
    std::vector<Minutes> cuts;
    for (const PlaceIndex p : cluster) {
      clustered[p] = true;
      best = std::max(best, instance.places[p].rho);
      for (const ChargeFactor* factor : factors_of[p])
        cuts.insert(cuts.end(), {factor->window.from_min, factor->window.to_min});
    }
    for (const PlaceIndex p : cluster)
      relaxed.places[p].rho = best;
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    // Between two cuts every member's factor is constant: the best member's rate is the
    // envelope's, as a factor of `best` on every member.
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const Minutes mid = 0.5 * (cuts[i] + cuts[i + 1]);
      double top = 0;
      for (const PlaceIndex p : cluster) {
        double rate = instance.places[p].rho;
        for (const ChargeFactor* factor : factors_of[p])
          if (factor->window.from_min <= mid && mid < factor->window.to_min) rate *= factor->factor;
        top = std::max(top, rate);
      }
      if (top < best)
        for (const PlaceIndex p : cluster)
          envelope.push_back({p, {cuts[i], cuts[i + 1]}, top / best});
    }
  }
  std::erase_if(relaxed.charge_factors,
                [&clustered](const ChargeFactor& factor) { return clustered[factor.place]; });
  relaxed.charge_factors.insert(relaxed.charge_factors.end(), envelope.begin(), envelope.end());
  return relaxed;
}

// The upper search, its polish and the lower bound, with or without the window checks.
template <bool kWindows>
Plan search_and_bound(const Graph& graph, const ChargingModel& charging, const ChargeBound& bound,
                      const Limits& limits, const Plan& incumbent, SearchMeter& meter) {
  const Instance& instance = graph.instance();
  const Minutes incumbent_arrival =
      incumbent.status == Status::ok ? instance.start_min + incumbent.total_min + 1e-6 : kInf;
  // The upper search's labels are needed until its route is read; then they go, so that the
  // relaxed searches of the certificate have the memory bound to themselves.
  auto upper = std::make_unique<TimeGridSearch<kWindows>>(graph, charging, false, bound, limits,
                                                          instance.time_step_min, meter);
  const SearchResult found = upper->run(incumbent_arrival);
  Plan plan;
  if (found.last.place == kNoPlace) {
    if (!found.complete) {
      // Out of time or memory before the grid found anything: the incumbent is still a plan.
      if (incumbent.status == Status::ok) {
        plan = incumbent;
        plan.status = Status::budget_exceeded;
        plan.reason = meter.reason() +
                      " before the exact search beat the plans of W-Dij's and the shortest "
                      "path; this is the faster of them";
      } else {
        plan = stopped_plan(meter);
      }
      plan.stats.expansions = found.labels;
      meter.record(plan.stats);
      return plan;
    }
    // Nothing beat the incumbent bound (or nothing flies at all).
    if (incumbent.status != Status::ok) return incumbent;  // no route, with its reason
    plan = incumbent;
  } else {
    plan = polished(graph, charging, route_of(*upper, charging, instance, found));
    keep_better(plan, incumbent);
  }
  upper.reset();
  // The lower bound: the relaxed search at the instance's step, and, while the gap is over half
  // a minute, again at a quarter of the step (twice at most). A relaxed leg gains up to about a
  // step, so a finer step tightens the bound where many legs or slow places make it loose.
  Minutes lower_bound = instance.start_min;
  bool lower_complete = true;
  std::uint64_t labels = found.labels;
  const Minutes arrival = instance.start_min + plan.total_min;
  Minutes step = instance.time_step_min;
  // A refinement at a quarter of the step is only tried while the step stays one the solver
  // honours (kMinTimeStepMin).
  const int rounds = instance.budget.certify ? 3 : 0;
  // With legs shorter than the step, the relaxed searches run on the cluster relaxation (its own
  // graph, model and charge bound; the same windows). Finer steps of the refinement keep it: it
  // is a relaxation whatever the step.
  std::optional<Instance> clusters;
  std::optional<Graph> cluster_graph;
  std::unique_ptr<ChargingModel> cluster_charging;
  std::optional<ChargeBound> cluster_bound;
  std::optional<Limits> cluster_limits;
  if (rounds > 0) clusters = cluster_relaxation(graph, instance.time_step_min);
  if (clusters) {
    cluster_graph.emplace(*clusters);
    cluster_charging = make_charging_model(*clusters);
    cluster_bound.emplace(*cluster_graph, *cluster_charging, meter);
    cluster_limits.emplace(time_grid::make_limits(*cluster_graph, meter));
    if (!cluster_bound->complete() || meter.stopped()) lower_complete = false;
  }
  const Graph& relaxed_graph = clusters ? *cluster_graph : graph;
  const ChargingModel& relaxed_charging = clusters ? *cluster_charging : charging;
  const ChargeBound& relaxed_bound = clusters ? *cluster_bound : bound;
  const Limits& relaxed_limits = clusters ? *cluster_limits : limits;
  for (int round = 0; round < rounds && lower_complete && step >= kMinTimeStepMin - 1e-15;
       ++round, step /= 4) {
    TimeGridSearch<kWindows> relaxed(relaxed_graph, relaxed_charging, true, relaxed_bound,
                                     relaxed_limits, step, meter);
    const SearchResult lower = relaxed.run(arrival + 1e-6);
    labels += lower.labels;
    lower_complete = lower.complete;
    // Nothing relaxed beat the plan's own arrival: the plan is optimal to rounding.
    lower_bound = std::max(lower_bound, lower.last.place == kNoPlace ? arrival : lower.arrival);
    if (!lower.complete || arrival - lower_bound <= kTargetGapMin || labels > kRefineLabels) break;
  }
  plan.stats.expansions = labels;
  plan.stats.time_step_min = instance.time_step_min;
  if (instance.budget.certify)
    plan.stats.lower_bound_min = std::min(plan.total_min, lower_bound - instance.start_min);
  if (!found.complete || !lower_complete) {
    plan.status = Status::budget_exceeded;
    plan.reason = meter.reason() + (found.complete ? " while certifying the plan; the plan is the "
                                                     "upper search's, the bound may be loose"
                                                   : "; the plan is the best found, the bound "
                                                     "may be loose");
  }
  meter.record(plan.stats);
  return plan;
}

// The sun ladder (sun_ladder.hpp): exact in continuous time, so its lower bound is the plan's
// own total once it completes; stopped early, the least key it had left.
Plan sun_ladder_plan(const Graph& graph, const ChargingModel& charging, const Plan& incumbent,
                     SearchMeter& meter) {
  const Instance& instance = graph.instance();
  const Minutes incumbent_arrival =
      incumbent.status == Status::ok ? instance.start_min + incumbent.total_min : kInf;
  SunLadderResult found = sun_ladder_search(graph, charging, incumbent_arrival, meter);
  Plan plan = found.found ? std::move(found.plan) : incumbent;
  keep_better(plan, incumbent);
  if (plan.status != Status::ok) {
    if (!found.complete) return stopped_plan(meter);
    return incumbent;  // no route, with W-Dij's reason
  }
  plan.stats.expansions = found.labels;
  plan.stats.time_step_min = 0.0;  // no grid: exact in continuous time
  if (instance.budget.certify)
    plan.stats.lower_bound_min =
        std::clamp(found.lower_bound - instance.start_min, 0.0, plan.total_min);
  if (!found.complete) {
    plan.status = Status::budget_exceeded;
    plan.reason = meter.reason() + "; the plan is the best found, the bound may be loose";
  }
  meter.record(plan.stats);
  return plan;
}

// The time grid: the charge bound, the window tables, the upper search and the relaxed ones.
Plan time_grid_plan(const Graph& graph, const ChargingModel& charging, SearchMeter& meter) {
  const Instance& instance = graph.instance();
  // The charge bound first: it asks the meter for the memory of every edge before it builds
  // anything, so a map too large for the bound is answered before W-Dij has cached its edges.
  const ChargeBound bound(graph, charging, meter);
  if (!bound.complete()) return stopped_plan(meter);
  if (bound.km_to_target(instance.source) == kInf) return unreachable_plan(graph);
  // An incumbent to prune with: the best plan on the other algorithms' paths, if one flies.
  const Plan incumbent =
      best_of_other_paths(graph, charging, w_dij_plan(graph, charging, meter), meter);
  if (meter.stopped()) return stopped_plan(meter);
  const Limits limits = time_grid::make_limits(graph, meter);
  if (meter.stopped()) return stopped_plan(meter);
  if (limits.blocks || limits.zones)
    return search_and_bound<true>(graph, charging, bound, limits, incumbent, meter);
  return search_and_bound<false>(graph, charging, bound, limits, incumbent, meter);
}

}  // namespace

Plan solve_exact_dynamic(const Graph& graph, const ChargingModel& charging) {
  // One meter for the whole query: W-Dij, the charge bound (every edge of the map), the window
  // tables, the upper search and the relaxed ones share its time limit and memory bound.
  SearchMeter meter(graph);
  if (sun_ladder_applies(graph, charging)) {
    // W-Dij and the ladder cache the out-edges of the places they reach: on a map whose edges
    // could outgrow the memory bound, ask for all of them first (answered before any is cached).
    if (!meter.fits(graph.edges_upper_bound() * sizeof(Edge))) return stopped_plan(meter);
    const Plan incumbent =
        best_of_other_paths(graph, charging, w_dij_plan(graph, charging, meter), meter);
    if (meter.stopped()) return stopped_plan(meter);
    return sun_ladder_plan(graph, charging, incumbent, meter);
  }
  return time_grid_plan(graph, charging, meter);
}

Plan solve_exact_time_grid(const Graph& graph, const ChargingModel& charging) {
  SearchMeter meter(graph);
  return time_grid_plan(graph, charging, meter);
}

}  // namespace sunroute
