#pragma once
// The label search of the exact time-dependent solver's time grid (exact_dynamic.cpp;
// docs/ALGORITHMS.md, "The time grid", says why it is exact). Internal to core/algorithms.
//
// A label is (place, grid step) -> the most battery (a fraction of a full one) the UAV can have
// on the ground there then; step k is at instance.start_min + k * step minutes. One class, two
// searches: the upper one (relaxed = false) takes off on the grid, or just before a deadline,
// and checks real spans, so every arrival it finds is flown by a real plan; the relaxed one lets
// a take-off at grid time t stand for every real one in (t - step, t], so its earliest arrival
// is a lower bound on every real plan's.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "core/algorithms/charge_bound.hpp"
#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/search_meter.hpp"

namespace sunroute::time_grid {

using Step = std::int64_t;
inline constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();
inline constexpr Minutes kNaN = std::numeric_limits<Minutes>::quiet_NaN();
// An off-grid take-off before a deadline leaves this much before it (the spans are closed).
inline constexpr Minutes kDeadlineSlackMin = 1e-7;
inline constexpr PlaceIndex kNoPlace = std::numeric_limits<PlaceIndex>::max();

struct Parent {
  PlaceIndex place = kNoPlace;  // the same place for a wait, the departure place for a flight
  Step step = 0;
};

// The labels of one place: batteries for the steps base .. base + size - 1 (NaN: none).
struct Column {
  Step base = 0;
  std::vector<Energy> energy;
  std::vector<Parent> parent;
  // Per out-edge: the best "landing potential" sent along it so far, landing battery minus the
  // target place's cumulative energy at landing. A take-off whose potential is no higher lands
  // later with no more than waiting after the earlier landing would give: it is dominated.
  std::vector<Energy> sent;
  // Where each edge's potential was last computed: the battery then and the potential then. The
  // target's cumulative energy never falls, so until the battery has grown by more than
  // sent - potential_then the potential cannot beat `sent`, and the edge is skipped unevaluated.
  std::vector<Energy> checked_energy, checked_potential;
  // With blocks only, per out-edge: the landing time of `sent` (dominance needs free waiting).
  std::vector<Minutes> sent_landing;
  Step cumulative_step = -1;  // cumulative_energy(place, time(cumulative_step)) is cached
  Energy cumulative = 0;
  bool blocked = false;  // some leg could not take off at the last expansion (sunset)

  bool has(Step step) const {
    return step >= base && step < base + static_cast<Step>(energy.size()) &&
           !std::isnan(energy[static_cast<std::size_t>(step - base)]);
  }
  Energy get(Step step) const { return has(step) ? at(step) : -kInf; }
  Energy& at(Step step) { return energy[static_cast<std::size_t>(step - base)]; }
  Energy at(Step step) const { return energy[static_cast<std::size_t>(step - base)]; }
  Parent& parent_at(Step step) { return parent[static_cast<std::size_t>(step - base)]; }
  // Bytes of one step's slot (energy and parent).
  static constexpr std::uint64_t kSlotBytes = sizeof(Energy) + sizeof(Parent);
  // Makes room for a label at `step`, growing by half (one label a step is the common case).
  // `fits(bytes)` is asked before the vectors grow by that much (the memory bound,
  // core/search_meter.hpp); when it says no, nothing changes and the result is false. The
  // vectors are reserved to exactly their new size, so what was asked is what is allocated.
  template <typename Fits>
  bool reserve_step(Step step, Fits&& fits) {
    if (energy.empty()) base = step - 512;  // room for landings that arrive a little earlier
    const std::size_t front = step < base ? static_cast<std::size_t>(base - step) : 0;
    const auto need = static_cast<std::size_t>(step - std::min(base, step) + 1);
    std::size_t size = energy.size() + front;
    if (size < need) size = std::max(need, size + size / 2 + 256);
    if (size <= energy.size()) return true;
    if (size > energy.capacity() && !fits((size - energy.capacity()) * kSlotBytes)) return false;
    energy.reserve(size);
    parent.reserve(size);
    if (front > 0) {
      energy.insert(energy.begin(), front, std::nan(""));
      parent.insert(parent.begin(), front, Parent{});
      base = step;
    }
    energy.resize(size, std::nan(""));
    parent.resize(size);
    return true;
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

// Reads the meter's clock per place (each place's legs are tested against the zones); stops
// early, incomplete, when the meter stops (the caller checks meter.stopped()).
Limits make_limits(const Graph& graph, SearchMeter& meter);

// kWindows: the instance has blocks or zones. Without them the search is instantiated with every
// constraint check compiled out, so that its hot loop is the one it was before fleet dispatch.
template <bool kWindows>
class TimeGridSearch {
 public:
  // The meter (one per query, shared by its searches) bounds the time and the memory; the
  // search gives back what it counted when it is destroyed.
  TimeGridSearch(const Graph& graph, const ChargingModel& charging, bool relaxed,
                 const ChargeBound& bound, const Limits& limits, Minutes step, SearchMeter& meter)
      : meter_(meter),
        bound_(bound),
        limits_(limits),
        shrink_(relaxed ? step : 0.0),
        graph_(graph),
        instance_(graph.instance()),
        uav_(instance_.uav),
        charging_(charging),
        step_(step),
        relaxed_(relaxed),
        final_leg_slack_(relaxed ? std::max(0.0, step - shortest_final_leg_min(graph)) : 0.0),
        columns_(graph.size()) {
    meter_.hold(held_, graph.size() * (sizeof(Column) + sizeof(Step) + sizeof(Energy)) +
                           kRing * sizeof(std::vector<PlaceIndex>));
  }
  ~TimeGridSearch() { meter_.hold(held_, 0); }
  TimeGridSearch(const TimeGridSearch&) = delete;
  TimeGridSearch& operator=(const TimeGridSearch&) = delete;

  // Runs until nothing can beat `upper_bound` (an arrival time), or the meter stops it (its time
  // limit or memory bound: then result.complete is false).
  SearchResult run(Minutes upper_bound);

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
  bool set(PlaceIndex place, Step step, Energy energy, Parent parent, Minutes departure = kNaN) {
    Column& column = columns_[place];
    if (energy <= column.get(step) + 1e-12) return false;
    const bool room = column.reserve_step(step, [this](std::uint64_t bytes) {
      if (!meter_.fits(bytes)) return false;
      meter_.hold(held_, held_ + bytes);
      return true;
    });
    if (!room) return false;  // over the memory bound: run() stops at its next check
    column.at(step) = std::min(1.0, energy);
    column.parent_at(step) = parent;
    ++result_.labels;
    if constexpr (kWindows) {
      if (!std::isnan(departure)) {
        if (off_grid_.emplace(std::pair{place, step}, departure).second)
          meter_.hold(held_, held_ + kMapNodeBytes);
        else
          off_grid_[{place, step}] = departure;
      } else if (!off_grid_.empty())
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
    } else {
      const auto [bucket, added] = far_.try_emplace(step);
      if (added) meter_.hold(held_, held_ + kMapNodeBytes);
      bucket->second.push_back(place);
    }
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
  // the upper search, the shortest flyable distance's flight time. Relaxed legs land a step early
  // each, so the relaxed search can only use the charging part, and even that only less what its
  // last leg gains: the last take-off is at a grid time t_k with everything charged, and lands at
  // t_k - step + f, before t_k when the leg f is shorter than the step (a landing elsewhere enters
  // the grid at or after t_k, so only the last leg can end before its take-off).
  Minutes arrival_bound(Minutes t, Energy missing, PlaceIndex place) const {
    if (missing == kInf) return kInf;
    const Minutes charged = charging_.earliest_gain_bound(t, missing);
    return relaxed_ ? charged - final_leg_slack_
                    : std::max(charged, t + uav_.flight_min(bound_.km_to_target(place)));
  }
  // The shortest flight any plan's last leg can take: from the place nearest the target.
  static Minutes shortest_final_leg_min(const Graph& graph) {
    const Instance& instance = graph.instance();
    Km nearest = kInf;
    for (PlaceIndex p = 0; p < graph.size(); ++p)
      if (p != instance.target) nearest = std::min(nearest, graph.distance(p, instance.target));
    return std::isfinite(nearest) ? instance.uav.flight_min(nearest) : 0.0;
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
    Energy energy_at_start;
    double rate_at_start, rate_at_end;  // energy per minute
  };
  CellStart cell_start(PlaceIndex from, Minutes t, Energy energy) const {
    const Minutes start = t - step_;
    const double gained = charging_.energy_gained(from, start, t);
    return {energy < 1.0 - 1e-12 ? energy - gained : 1.0, charging_.rate(from, start),
            charging_.rate(from, t)};
  }
  // `landing_potential_at_start`: the battery less `to`'s cumulative energy for a take-off at
  // the start of the step, with the battery of the step's end (already computed by the caller).
  Energy relaxed_potential(const CellStart& cell, PlaceIndex to, Minutes t, Energy energy, Km km,
                           Energy cumulative_at_start_landing) const {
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
  // tests the block shrunk to [from + step, to - step) (docs/ALGORITHMS.md).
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

  // In time_grid_search.cpp: the next event a wait stops at, the take-offs before deadlines,
  // and one label's expansion (take-offs and the wait).
  Minutes next_event(PlaceIndex place, Minutes t, Energy energy) const;
  void take_off_before_deadlines(PlaceIndex place, Step step, Energy energy,
                                 std::vector<PlaceIndex>& now, std::vector<PlaceIndex>& next);
  void expand(PlaceIndex place, Step step, std::vector<PlaceIndex>& now,
              std::vector<PlaceIndex>& next);

  // A std::map node of off_grid_ or far_, with the allocator's overhead.
  static constexpr std::uint64_t kMapNodeBytes = 80;

  SearchMeter& meter_;
  std::uint64_t held_ = 0;    // bytes this search counted with the meter
  const ChargeBound& bound_;  // what is still to charge, and to fly, from each place
  const Limits& limits_;
  const Minutes shrink_;  // how much blocks shrink at each end: a step when relaxed, else 0
  const Graph& graph_;
  const Instance& instance_;
  const Uav& uav_;
  const ChargingModel& charging_;
  const Minutes step_;
  const bool relaxed_;
  // Relaxed only: how much earlier than its last take-off a plan may arrive (step - the shortest
  // last leg, when that is shorter than a step).
  const Minutes final_leg_slack_;
  std::vector<Column> columns_;
  std::vector<Step> processed_at_ = std::vector<Step>(graph_.size(), -1);
  std::vector<Energy> processed_energy_ = std::vector<Energy>(graph_.size(), -kInf);
  std::vector<std::vector<PlaceIndex>> ring_ = std::vector<std::vector<PlaceIndex>>(kRing);
  std::size_t ring_count_ = 0;
  std::map<Step, std::vector<PlaceIndex>> far_;
  SearchResult result_;
  // Landing labels reached by a take-off off the grid (take_off_before_deadlines): its time.
  std::map<std::pair<PlaceIndex, Step>, Minutes> off_grid_;
  std::vector<Minutes> deadlines_;  // scratch
};

extern template class TimeGridSearch<false>;
extern template class TimeGridSearch<true>;

}  // namespace sunroute::time_grid
