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
//    chosen path is then replayed exactly (schedule_route), which is never later (under blocks
//    and zones the replay of the grid's own timing guarantees that: see polished);
//  - the relaxed search lets a take-off at grid time t_j land as if it had left at t_j - step
//    with the battery of t_j. Every real plan, leaving at some tau in (t_j - step, t_j], is matched
//    by a relaxed one that lands no later with no less battery, so its earliest arrival is a lower
//    bound on the true optimum: lower_bound_min.
// A label is also pruned when even the best place on the map could not charge what is missing in
// time to beat the best arrival found (ChargingModel::earliest_gain_bound).
//
// Fleet dispatch: the source starts with instance.start_energy; no label lies on a
// place during one of its blocks (landing, waiting, the source's start included), no take-off
// flies a leg through an active no-fly zone, and charge factors are in the charging model. Both
// searches look the windows up in a Limits (the blocks of each place merged; per leg the merged
// windows of the zones it crosses or touches, computed once per query), so the hot loop pays
// for constraints only on places and legs that have them; without blocks and zones the checks
// are compiled out (TimeGridSearch<false>).
//  - The upper search checks real spans: a landing at exactly l entered at the grid step s costs
//    the ground span [l, s], each wait [s, s'], each take-off at grid time t the flight
//    [t, t + f]. Its plans obey every rule, and replaying them with their own take-off times
//    (schedule_route's depart_not_before) gives the same plan, which polishing can only improve.
//  - The relaxed search must be permissive wherever it relaxes: a take-off at grid t_j stands for
//    the real ones in (t_j - step, t_j], so a zone forbids it only when it would forbid all of
//    them (t_j < to and t_j - step + f >= from). On the ground, a relaxed chain of labels
//    l_r -> s_0 -> ... -> s_k stands for a real span [l, tau] with l in (l_r, l_r + step] and
//    tau in (s_k - step, s_k], so within a step of each label lies a real ground time: a block
//    is shrunk by a step at both ends, [from + step, to - step), before a relaxed span is
//    tested against it, and any real plan that avoids the block keeps its relaxed chain.
//  - Two rules skip take-offs as dominated, and both need waiting to be free: a later take-off
//    along a leg whose landing potential is no higher (it lands later with no more than waiting
//    after the earlier landing gives) is skipped only when no block of the place landed at lies
//    between the two landings; and a UAV that gains nothing by waiting (a full battery, a night,
//    a cloud of factor 0) jumps ahead only to the next time something changes: the sun, a leg's
//    daylight, a zone that forbids a leg now ending, or a block of a place it could fly to
//    ending (landing right after it). Jumps never pass through a block of the place itself.
//  - Windows also set deadlines between grid times (take off before a block of the place
//    begins, before a zone opens on the leg, so as to land before a block there begins): the
//    upper search also takes off just before each deadline within the next step, off the grid,
//    so a coarse step does not lose a plan that only fits before one.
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
#include "core/constraints.hpp"
#include "core/schedule.hpp"

namespace sunroute {
namespace {

using Step = std::int64_t;
constexpr Minutes kTargetGapMin = 0.5;  // refine the lower bound until the gap is at most this,
constexpr std::uint64_t kRefineLabels = 3'000'000;  // unless the searches so far took this many
constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();
constexpr Minutes kNaN = std::numeric_limits<Minutes>::quiet_NaN();
// An off-grid take-off before a deadline leaves this much before it (the spans are closed).
constexpr Minutes kDeadlineSlackMin = 1e-7;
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
  // With blocks only, per out-edge: the landing time of `sent` (dominance needs free waiting).
  std::vector<double> sent_landing;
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
  Minutes departure = kNaN;  // the final take-off's time when off the grid (see deadlines)
};

// The blocks and no-fly zones as the searches look them up, built once per query.
struct Limits {
  bool blocks = false, zones = false;
  std::vector<std::vector<TimeWindow>> blocked;  // per place: its blocks, merged and sorted
  // Per place, per out-edge i: zone_windows[zone_begin[place][i] .. zone_begin[place][i + 1]) are
  // the merged windows of the zones the leg crosses or touches.
  std::vector<std::vector<std::uint32_t>> zone_begin;
  std::vector<TimeWindow> zone_windows;
};

Limits make_limits(const Graph& graph) {
  const Instance& instance = graph.instance();
  Limits limits;
  limits.blocks = !instance.blocks.empty();
  limits.zones = !instance.no_fly.empty();
  if (limits.blocks) {
    std::vector<std::vector<TimeWindow>> windows(graph.size());
    for (const PlaceBlock& block : instance.blocks)
      windows[block.place].push_back(block.window);
    limits.blocked.resize(graph.size());
    for (PlaceIndex place = 0; place < graph.size(); ++place)
      limits.blocked[place] = merged_windows(std::move(windows[place]));
  }
  if (limits.zones) {
    // Bounding boxes, grown by the touching distance: most legs are far from most zones.
    struct Box {
      Km lo_x, hi_x, lo_y, hi_y;
    };
    std::vector<Box> boxes;
    for (const NoFlyZone& zone : instance.no_fly) {
      Box box{kInf, -kInf, kInf, -kInf};
      for (const auto& [x, y] : zone.ring)
        box = {std::min(box.lo_x, x), std::max(box.hi_x, x), std::min(box.lo_y, y),
               std::max(box.hi_y, y)};
      boxes.push_back({box.lo_x - kZoneTouchKm, box.hi_x + kZoneTouchKm, box.lo_y - kZoneTouchKm,
                       box.hi_y + kZoneTouchKm});
    }
    limits.zone_begin.resize(graph.size());
    std::vector<TimeWindow> windows;
    for (PlaceIndex from = 0; from < graph.size(); ++from) {
      const Place& a = instance.places[from];
      std::vector<std::uint32_t>& begin = limits.zone_begin[from];
      const auto edges = graph.out_edges(from);
      begin.reserve(edges.size() + 1);
      begin.push_back(static_cast<std::uint32_t>(limits.zone_windows.size()));
      for (const Edge& edge : edges) {
        const Place& b = instance.places[edge.to];
        windows.clear();
        for (std::size_t z = 0; z < instance.no_fly.size(); ++z) {
          const Box& box = boxes[z];
          if (std::max(a.x_km, b.x_km) < box.lo_x || std::min(a.x_km, b.x_km) > box.hi_x ||
              std::max(a.y_km, b.y_km) < box.lo_y || std::min(a.y_km, b.y_km) > box.hi_y)
            continue;
          if (leg_meets_zone(instance, from, edge.to, instance.no_fly[z]))
            windows.push_back(instance.no_fly[z].window);
        }
        for (const TimeWindow& window : merged_windows(windows))
          limits.zone_windows.push_back(window);
        begin.push_back(static_cast<std::uint32_t>(limits.zone_windows.size()));
      }
    }
  }
  return limits;
}

// kWindows: the instance has blocks or zones. Without them the search is instantiated with every
// constraint check compiled out, so that its hot loop is the one it was before fleet dispatch.
template <bool kWindows>
class TimeGridSearch {
 public:
  TimeGridSearch(const Graph& graph, const ChargingModel& charging, bool relaxed,
                 const ChargeBound& bound, const Limits& limits, Minutes step)
      : bound_(bound),
        limits_(limits),
        shrink_(relaxed ? step : 0.0),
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
    // A source blocked at the start: no plan leaves it.
    if (blocks() && blocked(instance_.source, time(0), time(0))) return result_;
    set(instance_.source, 0, instance_.start_energy, {});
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
  Minutes time(Step step) const { return instance_.start_min + static_cast<double>(step) * step_; }
  // The time of the take-off that landed at label (place, step): off the grid, or its parent's.
  Minutes departure_into(PlaceIndex place, Step step, Parent parent) const {
    const auto found = off_grid_.find({place, step});
    return found != off_grid_.end() ? found->second : time(parent.step);
  }

 private:
  Step step_at_or_after(Minutes t) const {
    return static_cast<Step>(std::ceil((t - instance_.start_min) / step_ - 1e-9));
  }

  // Records a label if it improves on what the place has at that step.
  // `departure`: the time of the take-off that lands here when it is not the parent's grid time
  // (an upper-search take-off before a deadline); NaN otherwise.
  bool set(PlaceIndex place, Step step, double energy, Parent parent, Minutes departure = kNaN) {
    Column& column = columns_[place];
    if (energy <= column.get(step) + 1e-12) return false;
    column.reserve_step(step);
    column.at(step) = std::min(1.0, energy);
    column.parent_at(step) = parent;
    ++result_.labels;
    if constexpr (kWindows) {
      if (!std::isnan(departure))
        off_grid_[{place, step}] = departure;
      else if (!off_grid_.empty())
        off_grid_.erase({place, step});
    }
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

  // Whether there are blocks and zones to check: false at compile time without windows.
  bool blocks() const { return kWindows && limits_.blocks; }
  bool zones() const { return kWindows && limits_.zones; }

  // A block of `place` (merged) that the ground span [a, b] meets, or nullptr. The relaxed search
  // tests the block shrunk to [from + step, to - step) (see the top of the file).
  const TimeWindow* blocked(PlaceIndex place, Minutes a, Minutes b) const {
    const std::vector<TimeWindow>& windows = limits_.blocked[place];
    auto window =
        std::upper_bound(windows.begin(), windows.end(), a + shrink_,
                         [](Minutes value, const TimeWindow& w) { return value < w.to_min; });
    for (; window != windows.end() && window->from_min + shrink_ <= b; ++window)
      if (window->from_min + shrink_ < window->to_min - shrink_) return &*window;
    return nullptr;
  }

  // The merged zone window that forbids out-edge `edge` of `place` to take off at t for a flight
  // of `flight` minutes, or nullptr. Upper: the flight [t, t + f] meets it. Relaxed: every real
  // take-off in (t - step, t] would, t < to and t - step + f >= from. Windows are disjoint and
  // sorted, so only the first one that ends after t can.
  const TimeWindow* zone_forbids(PlaceIndex place, std::size_t edge, Minutes t,
                                 Minutes flight) const {
    const std::vector<std::uint32_t>& begin = limits_.zone_begin[place];
    const auto first = limits_.zone_windows.begin() + begin[edge];
    const auto last = limits_.zone_windows.begin() + begin[edge + 1];
    const auto window = std::upper_bound(
        first, last, t, [](Minutes value, const TimeWindow& w) { return value < w.to_min; });
    return window != last && t - shrink_ + flight >= window->from_min ? &*window : nullptr;
  }

  // With blocks or zones: the earliest time after t at which a take-off from `place` with
  // `energy` may do better than one now: a zone that forbids a leg now ends, or a block of a
  // place it can fly to ends after its landing (landing right after it, which waiting there
  // could not reach). +inf if none. (In the relaxed search too: its landing l_r = t + f - step is
  // out of a shrunk block [from + step, to - step) exactly when t >= to - f.)
  Minutes next_event(PlaceIndex place, Minutes t, double energy) const {
    Minutes event = kInf;
    const auto edges = graph_.out_edges(place);
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const Edge& edge = edges[i];
      if (energy - uav_.flight_energy(edge.km) < uav_.reserve - kEpsilon) break;
      if (bound_.km_to_target(edge.to) == kInf) continue;
      const Minutes flight = uav_.flight_min(edge.km);
      if (zones())
        if (const TimeWindow* zone = zone_forbids(place, i, t, flight))
          event = std::min(event, zone->to_min);
      if (blocks()) {
        const std::vector<TimeWindow>& windows = limits_.blocked[edge.to];
        const auto window =
            std::upper_bound(windows.begin(), windows.end(), t + flight,
                             [](Minutes value, const TimeWindow& w) { return value < w.to_min; });
        if (window != windows.end()) event = std::min(event, window->to_min - flight);
      }
    }
    return event;
  }

  // Upper search only. A block of this place, a zone opening on a leg, or a block of the place
  // a leg lands at can set a deadline between two grid times: the UAV must take off before it.
  // The grid would take off at t, maybe short of charge, or at t + step, too late; so from each
  // label, take-offs also leave just before every deadline within the next step, with the
  // charge gathered until then. They skip the `sent` bookkeeping (they are not in time order
  // with the grid's take-offs) and record their own time for the replay. The relaxed search
  // needs none of this: its take-off at t + step already stands for these.
  void take_off_before_deadlines(PlaceIndex place, Step step, double energy,
                                 std::vector<PlaceIndex>& now, std::vector<PlaceIndex>& next) {
    const Minutes t = time(step), t1 = time(step + 1);
    const auto edges = graph_.out_edges(place);
    const double most = std::min(1.0, energy + charging_.energy_gained(place, t, t1));
    deadlines_.clear();
    auto first_ending_after = [](const TimeWindow* first, const TimeWindow* last, Minutes at) {
      return std::upper_bound(first, last, at,
                              [](Minutes value, const TimeWindow& w) { return value < w.to_min; });
    };
    if (blocks()) {
      const std::vector<TimeWindow>& own = limits_.blocked[place];
      const TimeWindow* window = first_ending_after(own.data(), own.data() + own.size(), t);
      if (window != own.data() + own.size() && window->from_min > t && window->from_min <= t1)
        deadlines_.push_back(window->from_min);
    }
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const Edge& edge = edges[i];
      if (most - uav_.flight_energy(edge.km) < uav_.reserve - kEpsilon) break;
      const Minutes flight = uav_.flight_min(edge.km);
      if (zones()) {
        const TimeWindow* first = limits_.zone_windows.data() + limits_.zone_begin[place][i];
        const TimeWindow* last = limits_.zone_windows.data() + limits_.zone_begin[place][i + 1];
        const TimeWindow* window = first_ending_after(first, last, t);
        if (window != last && window->from_min - flight > t && window->from_min - flight <= t1)
          deadlines_.push_back(window->from_min - flight);
      }
      if (blocks()) {
        const std::vector<TimeWindow>& there = limits_.blocked[edge.to];
        const TimeWindow* window =
            first_ending_after(there.data(), there.data() + there.size(), t + flight);
        if (window != there.data() + there.size() && window->from_min - flight > t &&
            window->from_min - flight <= t1)
          deadlines_.push_back(window->from_min - flight);
      }
    }
    std::sort(deadlines_.begin(), deadlines_.end());
    deadlines_.erase(std::unique(deadlines_.begin(), deadlines_.end()), deadlines_.end());
    for (const Minutes deadline : deadlines_) {
      const Minutes tau = deadline - kDeadlineSlackMin;
      if (!(tau > t)) continue;
      if (blocks() && blocked(place, t, tau)) break;  // it cannot stay until then
      const double charged_until = std::min(1.0, energy + charging_.energy_gained(place, t, tau));
      for (std::size_t i = 0; i < edges.size(); ++i) {
        const Edge& edge = edges[i];
        const Energy landing_energy = charged_until - uav_.flight_energy(edge.km);
        if (landing_energy < uav_.reserve - kEpsilon) break;
        const Minutes flight = uav_.flight_min(edge.km);
        if (!may_take_off(tau, flight)) continue;
        if (bound_.km_to_target(edge.to) == kInf) continue;
        if (zones() && zone_forbids(place, i, tau, flight)) continue;
        const Minutes landing = tau + flight;
        if (edge.to == instance_.target) {
          if (blocks() && blocked(edge.to, landing, landing)) continue;
          if (landing < result_.arrival)
            result_ = {landing, {place, step}, true, result_.labels, tau};
          continue;
        }
        const Step at = std::max(step + 1, step_at_or_after(landing));
        if (blocks() && blocked(edge.to, landing, time(at))) continue;
        const double charged =
            landing_energy + charging_.energy_gained(edge.to, landing, std::max(landing, time(at)));
        if (set(edge.to, at, charged, {place, step}, tau)) schedule(edge.to, at, step, now, next);
      }
    }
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
      if (blocks()) column.sent_landing.resize(edges.size(), -kInf);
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
      if (zones() && zone_forbids(place, i, t, flight)) continue;
      const Minutes landing = t + flight - (relaxed_ ? step_ : 0.0);
      const bool blocks_there = blocks() && !limits_.blocked[edge.to].empty();
      if (edge.to == instance_.target) {
        if (blocks_there && blocked(edge.to, landing, landing)) continue;
        if (landing < result_.arrival)
          result_ = {landing, {place, step}, true, result_.labels, kNaN};
        continue;
      }
      // On the ground from the landing to the step it enters; and an earlier landing along this
      // leg dominates only if waiting there from it until this one (and its step) is free.
      bool dominance = true;
      if (blocks_there) {
        if (blocked(edge.to, landing, time(std::max(step, step_at_or_after(landing))))) continue;
        dominance = !blocked(edge.to, column.sent_landing[i], landing + step_);
      }
      if (dominance &&
          energy - column.checked_energy[i] + column.checked_potential[i] <= column.sent[i] + 1e-12)
        continue;
      double potential = 0;
      column.checked_energy[i] = energy;
      if (relaxed_) {
        // The bound for later labels: both ends of the relaxed potential are at most the battery
        // less the target's cumulative energy at the earliest landing, plus the largest bump.
        const double at_landing = charging_.cumulative_energy(edge.to, landing);
        column.checked_potential[i] =
            landing_energy - at_landing + step_ * charging_.peak_rate(place);
        if (dominance && energy - column.checked_energy[i] + column.checked_potential[i] <=
                             column.sent[i] + 1e-12)
          continue;
        if (!cell) cell = cell_start(place, t, energy);
        potential = relaxed_potential(*cell, edge.to, t, energy, edge.km, at_landing);
      } else {
        potential = landing_energy - charging_.cumulative_energy(edge.to, landing);
        column.checked_potential[i] = potential;
      }
      if (dominance && potential <= column.sent[i] + 1e-12) continue;
      column.sent[i] = potential;
      if (blocks_there) column.sent_landing[i] = landing;
      const Step at = std::max(step, step_at_or_after(landing));
      const double charged =
          potential + charging_.cumulative_energy(edge.to, std::max(landing, time(at)));
      if (set(edge.to, at, charged, {place, step})) schedule(edge.to, at, step, now, next);
    }
    if (kWindows && !relaxed_) take_off_before_deadlines(place, step, energy, now, next);
    // Waiting: one step while the sun charges; over a night, straight to the next gain; when
    // full, only until a blocked leg may take off (later take-offs are dominated). With blocks or
    // zones a wait that gains nothing also stops at the next event (next_event), and no wait
    // passes a block of this place: the UAV must have left before it.
    if (energy >= 1.0 - 1e-12) {
      Minutes until = column.blocked ? unblock : kInf;
      if constexpr (kWindows) until = std::min(until, next_event(place, t, energy));
      if (std::isfinite(until)) {
        const Step at = std::max(step + 1, step_at_or_after(until));
        if (blocks() && blocked(place, t, time(at))) return;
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
      const Minutes event = kWindows ? next_event(place, t, energy) : kInf;
      if (!std::isfinite(sunrise) && !std::isfinite(event)) return;
      Step until =
          std::isfinite(sunrise) ? step_at_or_after(sunrise) - 1 : std::numeric_limits<Step>::max();
      if (std::isfinite(event)) until = std::min(until, step_at_or_after(event));
      at = std::max(at, until);
      after = charging_.cumulative_energy(place, time(at));
    }
    if (blocks() && blocked(place, t, time(at))) return;
    column.cumulative_step = at;
    column.cumulative = after;
    const double waited = energy + (after - before);
    if (set(place, at, waited, {place, step})) schedule(place, at, step, now, next);
  }

  const ChargeBound& bound_;  // what is still to charge, and to fly, from each place
  const Limits& limits_;
  const Minutes shrink_;  // how much blocks shrink at each end: a step when relaxed, else 0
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
  // Landing labels reached by a take-off off the grid (take_off_before_deadlines): its time.
  std::map<std::pair<PlaceIndex, Step>, Minutes> off_grid_;
  std::vector<Minutes> deadlines_;  // scratch
};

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
// slivers snapped, and Algorithms 1 and 3 on its path; the fastest one flies.
//
// The replays leave as soon as the level is reached, off the grid, so without blocks and zones
// they are never later than the grid plan. With them an earlier landing can meet a block or a
// zone the grid plan's timing avoided; schedule_route then waits for it or fails, and honours
// the constraints either way. So one more candidate replays the grid plan's own timing: no level
// to reach (nothing to wait for but what the search waited for), each take-off not before the
// search's. That replay takes off at exactly the search's times, whose spans and flights the
// search checked with the same rules, and charges what the search's labels charged: it flies,
// and arrives when the search did. The plan is therefore never later than the searched arrival,
// which keeps the gap certificate, and honours every constraint the search honoured.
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

// The upper search, its polish and the lower bound, with or without the window checks.
template <bool kWindows>
Plan search_and_bound(const Graph& graph, const ChargingModel& charging, const ChargeBound& bound,
                      const Limits& limits, const Plan& incumbent) {
  const Instance& instance = graph.instance();
  const Minutes incumbent_arrival =
      incumbent.status == Status::ok ? instance.start_min + incumbent.total_min + 1e-6 : kInf;
  TimeGridSearch<kWindows> upper(graph, charging, false, bound, limits, instance.time_step_min);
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
    // The grid cannot beat W-Dij by a step, but Algorithms 1 and 3 on its path, off the grid,
    // may (W-Dij fills up where Algorithm 1 takes just enough).
    SearchedRoute path;
    for (const Stop& stop : incumbent.stops) {
      path.route.places.push_back(stop.place);
      path.route.depart_energy.push_back(stop.energy_out);
    }
    plan = polished(graph, charging, path);
    keep_better(plan, incumbent);
  } else {
    plan = polished(graph, charging, route_of(upper, charging, instance, found));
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
  const int rounds = instance.budget.certify ? 3 : 0;
  for (int round = 0; round < rounds; ++round, step /= 4) {
    TimeGridSearch<kWindows> relaxed(graph, charging, true, bound, limits, step);
    const SearchResult lower = relaxed.run(arrival + 1e-6, deadline);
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
    plan.reason = "the time budget ran out; the plan is the best found, the bound may be loose";
  }
  return plan;
}

}  // namespace

Plan solve_exact_dynamic(const Graph& graph, const ChargingModel& charging) {
  const Instance& instance = graph.instance();
  // An incumbent to prune with: the W-Dij plan, if it flies.
  const Plan incumbent = solve_w_dij(graph, charging);
  const ChargeBound bound(graph, charging);
  if (bound.km_to_target(instance.source) == kInf) return unreachable_plan(graph);
  const Limits limits = make_limits(graph);
  if (limits.blocks || limits.zones)
    return search_and_bound<true>(graph, charging, bound, limits, incumbent);
  return search_and_bound<false>(graph, charging, bound, limits, incumbent);
}

}  // namespace sunroute
