// The exact time-dependent solver: optimal up to a stated time resolution, with a certified
// lower bound.
//
// Labels are (place, time step) -> the most battery the UAV can have on the ground there then.
// More battery at the same time is never worse, and so is being somewhere earlier with as much
// battery, because waiting only adds charge. Steps run forward in time: from each label the UAV
// either waits one step (charging by the model) or takes off for a neighbour, lands at the exact
// time, and enters the first step at or after landing with what it has charged by then. Nights
// are jumped over (nothing changes), and flights are only generated from a place when its battery
// has grown since its last take-offs or a leg that did not fit before sunset may fit now.
//
// Two searches share this code:
//  - the upper search takes off only at grid times: every plan it finds is flyable, and the
//    chosen path is then replayed exactly (schedule_route), which is never later;
//  - the relaxed search lets a take-off at grid time t_j land as if it had left at t_j - step
//    with the battery of t_j. Every real plan, leaving at some tau in (t_j - step, t_j], is matched
//    by a relaxed one that lands no later with no less battery, so its earliest arrival is a lower
//    bound on the true optimum: lower_bound_min.
// A label is also pruned when even the best place on the map could not charge what is missing in
// time to beat the best arrival found (ChargingModel::earliest_gain_bound).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <sstream>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/charge_bound.hpp"
#include "core/algorithms/common.hpp"
#include "core/algorithms/dg_cta.hpp"
#include "core/schedule.hpp"

namespace sunroute {
namespace {

using Step = std::int64_t;
constexpr Minutes kTargetGapMin = 0.5;  // refine the lower bound until the gap is at most this,
constexpr std::uint64_t kRefineLabels = 3'000'000;  // unless the searches so far took this many
constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();
constexpr PlaceIndex kNoPlace = std::numeric_limits<PlaceIndex>::max();

struct Parent {
  PlaceIndex place = kNoPlace;  // the same place for a wait, the departure place for a flight
  Step step = 0;
};

// The labels of one place: energies for the steps base .. base + size - 1 (NaN: none).
struct Column {
  Step base = 0;
  std::vector<double> energy;
  std::vector<Parent> parent;
  // Per out-edge: the best "landing potential" sent along it so far, landing battery minus the
  // target place's cumulative energy at landing. A take-off whose potential is no higher lands
  // later with no more than waiting after the earlier landing would give: it is dominated.
  std::vector<double> sent;
  // Where each edge's potential was last computed: the battery then and the potential then. The
  // target's cumulative energy never falls, so until the battery has grown by more than
  // sent - potential_then the potential cannot beat `sent`, and the edge is skipped unevaluated.
  std::vector<double> checked_energy, checked_potential;
  Step cumulative_step = -1;  // cumulative_energy(place, time(cumulative_step)) is cached
  double cumulative = 0;
  bool blocked = false;  // some leg could not take off at the last expansion (sunset)

  bool has(Step step) const {
    return step >= base && step < base + static_cast<Step>(energy.size()) &&
           !std::isnan(energy[static_cast<std::size_t>(step - base)]);
  }
  double get(Step step) const { return has(step) ? at(step) : -kInf; }
  double& at(Step step) { return energy[static_cast<std::size_t>(step - base)]; }
  double at(Step step) const { return energy[static_cast<std::size_t>(step - base)]; }
  Parent& parent_at(Step step) { return parent[static_cast<std::size_t>(step - base)]; }
  void reserve_step(Step step) {
    if (energy.empty()) base = step - 512;  // room for landings that arrive a little earlier
    if (step < base) {
      const auto grow = static_cast<std::size_t>(base - step);
      energy.insert(energy.begin(), grow, std::nan(""));
      parent.insert(parent.begin(), grow, Parent{});
      base = step;
    }
    const auto need = static_cast<std::size_t>(step - base + 1);
    if (energy.size() < need) {  // grow geometrically: one label a step is the common case
      const std::size_t size = std::max(need, energy.size() + energy.size() / 2 + 256);
      energy.resize(size, std::nan(""));
      parent.resize(size);
    }
  }
};

struct SearchResult {
  Minutes arrival = kInf;  // at the target, exact minutes on the instance's clock
  Parent last;             // the take-off of the final leg
  bool complete = true;    // false when the time budget ended the search
  std::uint64_t labels = 0;
};

class TimeGridSearch {
 public:
  TimeGridSearch(const Graph& graph, const ChargingModel& charging, bool relaxed,
                 const ChargeBound& bound, Minutes step)
      : bound_(bound),
        graph_(graph),
        instance_(graph.instance()),
        uav_(instance_.uav),
        charging_(charging),
        step_(step),
        relaxed_(relaxed),
        columns_(graph.size()) {}

  // Runs until nothing can beat `upper_bound` (an arrival time) or the deadline passes.
  SearchResult run(Minutes upper_bound, std::chrono::steady_clock::time_point deadline) {
    result_.arrival = upper_bound;
    result_.last = {};
    set(instance_.source, 0, 1.0, {});
    std::vector<PlaceIndex> now{instance_.source}, next;
    Step step = 0;
    while (true) {
      if (now.empty()) {
        const Step pending = next_pending(step - 1);
        if (pending < 0) break;
        step = pending;
      }
      take_pending(step, now);
      if (time(step) >= result_.arrival) break;  // nothing later can land earlier
      if ((++steps_ & 1023) == 0 && std::chrono::steady_clock::now() > deadline) {
        result_.complete = false;
        break;
      }
      next.clear();
      // A flight may land within its own step (a leg shorter than a step, relaxed or not):
      // a place is expanded again at a step when its battery there has grown since.
      for (std::size_t i = 0; i < now.size(); ++i) {
        const PlaceIndex place = now[i];
        const double energy = columns_[place].at(step);
        if (processed_at_[place] == step && energy <= processed_energy_[place] + 1e-12) continue;
        processed_at_[place] = step;
        processed_energy_[place] = energy;
        expand(place, step, now, next);
      }
      std::swap(now, next);
      ++step;
    }
    return result_;
  }

  const Column& column(PlaceIndex place) const { return columns_[place]; }

 private:
  Minutes time(Step step) const { return instance_.start_min + static_cast<double>(step) * step_; }
  Step step_at_or_after(Minutes t) const {
    return static_cast<Step>(std::ceil((t - instance_.start_min) / step_ - 1e-9));
  }

  // Records a label if it improves on what the place has at that step.
  bool set(PlaceIndex place, Step step, double energy, Parent parent) {
    Column& column = columns_[place];
    if (energy <= column.get(step) + 1e-12) return false;
    column.reserve_step(step);
    column.at(step) = std::min(1.0, energy);
    column.parent_at(step) = parent;
    ++result_.labels;
    return true;
  }

  // Future steps within kRing of the current one live in a ring of reused vectors; the rarer
  // far ones (a full battery waiting for the next morning) in a map.
  static constexpr Step kRing = 1 << 14;
  void schedule(PlaceIndex place, Step step, Step current, std::vector<PlaceIndex>& now,
                std::vector<PlaceIndex>& next) {
    if (step == current)
      now.push_back(place);
    else if (step == current + 1)
      next.push_back(place);
    else if (step - current < kRing) {
      ring_[static_cast<std::size_t>(step % kRing)].push_back(place);
      ++ring_count_;
    } else
      far_[step].push_back(place);
  }
  // The earliest step after `current` with pending places, or -1.
  Step next_pending(Step current) const {
    Step earliest = far_.empty() ? -1 : far_.begin()->first;
    if (ring_count_ > 0)
      for (Step step = current + 1; step < current + kRing; ++step)
        if (!ring_[static_cast<std::size_t>(step % kRing)].empty()) {
          if (earliest < 0 || step < earliest) earliest = step;
          break;
        }
    return earliest;
  }
  void take_pending(Step step, std::vector<PlaceIndex>& now) {
    auto& bucket = ring_[static_cast<std::size_t>(step % kRing)];
    now.insert(now.end(), bucket.begin(), bucket.end());
    ring_count_ -= bucket.size();
    bucket.clear();
    if (const auto found = far_.find(step); found != far_.end()) {
      now.insert(now.end(), found->second.begin(), found->second.end());
      far_.erase(found);
    }
  }

  // A lower bound on the arrival time from `place` at time t when `missing` best-place energy is
  // still to charge (ChargeBound): the earliest the best place could gather it from now; and, for
  // the upper search, the shortest flyable distance's flight time. (Relaxed legs land a step
  // early each, so the relaxed search can only use the charging part. Both assume legs of at
  // least one step.)
  Minutes arrival_bound(Minutes t, Energy missing, PlaceIndex place) const {
    if (missing == kInf) return kInf;
    const Minutes charged = charging_.earliest_gain_bound(t, missing);
    return relaxed_ ? charged : std::max(charged, t + uav_.flight_min(bound_.km_to_target(place)));
  }
  // True when no plan from this label can arrive before the best arrival found. The charge
  // bound's one-leg look-ahead costs a pass over the place's legs, so it is taken only when the
  // cheaper charge-here estimate (never below it) already says "prune".
  bool hopeless(PlaceIndex place, Minutes t, Energy energy) const {
    if (arrival_bound(t, bound_.charging_here(place, energy), place) < result_.arrival)
      return false;
    return arrival_bound(t, bound_.needed(place, energy), place) >= result_.arrival;
  }

  // The relaxed take-off from a label at time t stands for every real take-off at some tau in
  // (t - step, t]. The real battery then is at most min(1, pi + C_v(tau)) for the label's
  // potential pi = energy - C_v(t) (C: cumulative energy), so the real landing potential at w,
  // q(tau) = min(1, pi + C_v(tau)) - c - C_w(tau + f), is bounded by its larger end value plus
  // the bump of an interior maximum: q' = r_v(tau) - r_w(tau + f) is taken to be monotone within
  // a step, so the bump is at most step * min(q'(start), -q'(end)) when q' turns from + to -.
  // The relaxed flight lands at t - step + f, no later than any of them, with that potential.
  // What the take-off place contributes, the same for all its legs: its battery at the start of
  // the step, and its rate at both ends.
  struct CellStart {
    double energy_at_start, rate_at_start, rate_at_end;
  };
  CellStart cell_start(PlaceIndex from, Minutes t, double energy) const {
    const Minutes start = t - step_;
    const double gained = charging_.energy_gained(from, start, t);
    return {energy < 1.0 - 1e-12 ? energy - gained : 1.0, charging_.rate(from, start),
            charging_.rate(from, t)};
  }
  // `landing_potential_at_start`: the battery less `to`'s cumulative energy for a take-off at
  // the start of the step, with the battery of the step's end (already computed by the caller).
  double relaxed_potential(const CellStart& cell, PlaceIndex to, Minutes t, double energy, Km km,
                           double cumulative_at_start_landing) const {
    const Minutes start = t - step_, flight = uav_.flight_min(km);
    const Energy cost = uav_.flight_energy(km);
    const double q_end = energy - cost - charging_.cumulative_energy(to, t + flight);
    const double q_start = cell.energy_at_start - cost - cumulative_at_start_landing;
    const double slope_start = cell.rate_at_start - charging_.rate(to, start + flight);
    const double slope_end = cell.rate_at_end - charging_.rate(to, t + flight);
    const double bump =
        slope_start > 0 && slope_end < 0 ? step_ * std::min(slope_start, -slope_end) : 0.0;
    return std::max(q_start, q_end) + bump;
  }

  bool may_take_off(Minutes t, Minutes flight) const {
    if (instance_.night_flight) return true;
    if (!relaxed_) return charging_.next_daylight_flight(t, flight) <= t;
    return charging_.next_daylight_flight(t - step_, flight) <= t;
  }

  void expand(PlaceIndex place, Step step, std::vector<PlaceIndex>& now,
              std::vector<PlaceIndex>& next) {
    Column& column = columns_[place];
    const double energy = column.at(step);
    const Minutes t = time(step);
    // The bound costs two trigonometric calls: checked on every eighth step of a wait, and always
    // on a landing (pruning is only for speed; skipping a check never loses a plan).
    const bool landed = column.parent_at(step).place != place;
    if ((landed || (step & 7) == 0) && hopeless(place, t, energy)) return;

    // Take-offs that are not dominated by an earlier one along the same leg.
    Minutes unblock = kInf;  // earliest time a blocked leg may take off
    const auto edges = graph_.out_edges(place);
    if (column.sent.size() < edges.size()) {
      column.sent.resize(edges.size(), -kInf);
      column.checked_energy.resize(edges.size(), 0.0);
      column.checked_potential.resize(edges.size(), kInf);  // forces the first evaluation
    }
    column.blocked = false;
    std::optional<CellStart> cell;  // computed once, when a relaxed leg first needs it
    const bool all_fit = edges.empty() || may_take_off(t, uav_.flight_min(edges.back().km));
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const Edge& edge = edges[i];
      const Energy landing_energy = energy - uav_.flight_energy(edge.km);
      if (landing_energy < uav_.reserve - kEpsilon) break;  // edges are sorted by length
      const Minutes flight = uav_.flight_min(edge.km);
      // Longer legs end later: once one does not fit before sunset, none after it does.
      if (!all_fit && !may_take_off(t, flight)) {
        column.blocked = true;
        unblock = charging_.next_daylight_flight(t, flight);
        break;
      }
      if (bound_.km_to_target(edge.to) == kInf) continue;  // a dead end
      const Minutes landing = t + flight - (relaxed_ ? step_ : 0.0);
      if (edge.to == instance_.target) {
        if (landing < result_.arrival) result_ = {landing, {place, step}, true, result_.labels};
        continue;
      }
      if (energy - column.checked_energy[i] + column.checked_potential[i] <= column.sent[i] + 1e-12)
        continue;
      double potential = 0;
      column.checked_energy[i] = energy;
      if (relaxed_) {
        // The bound for later labels: both ends of the relaxed potential are at most the battery
        // less the target's cumulative energy at the earliest landing, plus the largest bump.
        const double at_landing = charging_.cumulative_energy(edge.to, landing);
        column.checked_potential[i] =
            landing_energy - at_landing + step_ * charging_.peak_rate(place);
        if (energy - column.checked_energy[i] + column.checked_potential[i] <=
            column.sent[i] + 1e-12)
          continue;
        if (!cell) cell = cell_start(place, t, energy);
        potential = relaxed_potential(*cell, edge.to, t, energy, edge.km, at_landing);
      } else {
        potential = landing_energy - charging_.cumulative_energy(edge.to, landing);
        column.checked_potential[i] = potential;
      }
      if (potential <= column.sent[i] + 1e-12) continue;
      column.sent[i] = potential;
      const Step at = std::max(step, step_at_or_after(landing));
      const double charged =
          potential + charging_.cumulative_energy(edge.to, std::max(landing, time(at)));
      if (set(edge.to, at, charged, {place, step})) schedule(edge.to, at, step, now, next);
    }
    // Waiting: one step while the sun charges; over a night, straight to the next gain; when
    // full, only until a blocked leg may take off (later take-offs are dominated).
    if (energy >= 1.0 - 1e-12) {
      if (column.blocked && std::isfinite(unblock)) {
        const Step at = std::max(step + 1, step_at_or_after(unblock));
        if (set(place, at, 1.0, {place, step})) schedule(place, at, step, now, next);
      }
      return;
    }
    Step at = step + 1;
    const double before =
        column.cumulative_step == step ? column.cumulative : charging_.cumulative_energy(place, t);
    double after = charging_.cumulative_energy(place, time(at));
    if (after <= before) {  // night: nothing changes until the sun charges again
      const Minutes sunrise = charging_.time_to_gain(place, t, 1e-12);
      if (!std::isfinite(sunrise)) return;
      at = std::max(at, step_at_or_after(sunrise) - 1);
      after = charging_.cumulative_energy(place, time(at));
    }
    column.cumulative_step = at;
    column.cumulative = after;
    const double waited = energy + (after - before);
    if (set(place, at, waited, {place, step})) schedule(place, at, step, now, next);
  }

  const ChargeBound& bound_;  // what is still to charge, and to fly, from each place
  const Graph& graph_;
  const Instance& instance_;
  const Uav& uav_;
  const ChargingModel& charging_;
  const Minutes step_;
  const bool relaxed_;
  std::vector<Column> columns_;
  std::vector<Step> processed_at_ = std::vector<Step>(graph_.size(), -1);
  std::vector<double> processed_energy_ = std::vector<double>(graph_.size(), -kInf);
  std::vector<std::vector<PlaceIndex>> ring_ = std::vector<std::vector<PlaceIndex>>(kRing);
  std::size_t ring_count_ = 0;
  std::map<Step, std::vector<PlaceIndex>> far_;
  SearchResult result_;
  std::uint64_t steps_ = 0;
};

// The path and take-off levels of the upper search's best arrival.
Route route_of(const TimeGridSearch& search, const Instance& instance, Parent last) {
  std::vector<PlaceIndex> places{instance.target};
  std::vector<Energy> levels{0.0};
  Parent at = last;
  while (at.place != kNoPlace) {
    // `at` is a take-off: its battery is the level to leave with. Walk back through the waits to
    // the landing that began this visit.
    const Column& column = search.column(at.place);
    places.push_back(at.place);
    levels.push_back(column.at(at.step));
    Parent label = at;
    Parent parent = column.parent[static_cast<std::size_t>(label.step - column.base)];
    while (parent.place == label.place) {
      label = parent;
      parent = column.parent[static_cast<std::size_t>(label.step - column.base)];
    }
    at = parent;
  }
  std::reverse(places.begin(), places.end());
  std::reverse(levels.begin(), levels.end());
  return {std::move(places), std::move(levels)};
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
// slivers snapped, and Algorithms 1 and 3 on its path; the fastest one flies.
Plan polished(const Graph& graph, const ChargingModel& charging, const Route& route) {
  Plan best = schedule_route(graph, charging, route);
  keep_better(best, schedule_route(graph, charging, snapped(graph, charging, route)));
  keep_better(best,
              schedule_route(graph, charging, {route.places, cta_levels(graph, route.places)}));
  keep_better(best, dg_cta_on_path(graph, charging, route.places));
  return best;
}

}  // namespace

Plan solve_exact_dynamic(const Graph& graph, const ChargingModel& charging) {
  const Instance& instance = graph.instance();
  // An incumbent to prune with: the W-Dij plan, if it flies.
  const Plan incumbent = solve_w_dij(graph, charging);
  const Minutes incumbent_arrival =
      incumbent.status == Status::ok ? instance.start_min + incumbent.total_min + 1e-6 : kInf;

  const ChargeBound bound(graph, charging);
  if (bound.km_to_target(instance.source) == kInf) return unreachable_plan(graph);
  TimeGridSearch upper(graph, charging, false, bound, instance.time_step_min);
  // One deadline for all the searches of this query.
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::microseconds(static_cast<std::int64_t>(instance.budget.time_limit_ms * 1000));
  const SearchResult found = upper.run(incumbent_arrival, deadline);
  Plan plan;
  if (found.last.place == kNoPlace) {
    if (!found.complete) {
      plan.status = Status::budget_exceeded;
      plan.reason = "the time budget ran out before any route was found";
      return plan;
    }
    // Nothing beat the incumbent bound (or nothing flies at all).
    if (incumbent.status != Status::ok) return incumbent;  // no route, with W-Dij's reason
    plan = incumbent;
  } else {
    plan = polished(graph, charging, route_of(upper, instance, found.last));
    keep_better(plan, incumbent);
  }
  // The lower bound: the relaxed search at the instance's step, and, while the gap is over half
  // a minute, again at a quarter of the step (twice at most). A relaxed leg gains up to about a
  // step, so a finer step tightens the bound where many legs or slow places make it loose.
  Minutes lower_bound = instance.start_min;
  bool lower_complete = true;
  std::uint64_t labels = found.labels;
  const Minutes arrival = instance.start_min + plan.total_min;
  Minutes step = instance.time_step_min;
  for (int round = 0; round < 3; ++round, step /= 4) {
    TimeGridSearch relaxed(graph, charging, true, bound, step);
    const SearchResult lower = relaxed.run(arrival + 1e-6, deadline);
    labels += lower.labels;
    lower_complete = lower.complete;
    // Nothing relaxed beat the plan's own arrival: the plan is optimal to rounding.
    lower_bound = std::max(lower_bound, lower.last.place == kNoPlace ? arrival : lower.arrival);
    if (!lower.complete || arrival - lower_bound <= kTargetGapMin || labels > kRefineLabels) break;
  }
  plan.stats.expansions = labels;
  plan.stats.time_step_min = instance.time_step_min;
  plan.stats.lower_bound_min = std::min(plan.total_min, lower_bound - instance.start_min);
  if (!found.complete || !lower_complete) {
    plan.status = Status::budget_exceeded;
    plan.reason = "the time budget ran out; the plan is the best found, the bound may be loose";
  }
  return plan;
}

}  // namespace sunroute
