// The label search's windows (make_limits) and its expansion: take-offs, waits, deadlines.
#include "core/algorithms/time_grid_search.hpp"

#include <optional>

#include "core/constraints.hpp"

namespace sunroute::time_grid {

Limits make_limits(const Graph& graph, SearchMeter& meter) {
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
      if (meter.out_of_time((edges.size() + 1) * instance.no_fly.size()) || meter.out_of_memory())
        return limits;
      meter.add_bytes((edges.size() + 1) * sizeof(std::uint32_t));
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

template <bool kWindows>
SearchResult TimeGridSearch<kWindows>::run(Minutes upper_bound) {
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
    // Nothing later can land earlier (a relaxed last leg shorter than a step lands up to
    // final_leg_slack_ before its take-off).
    if (time(step) - final_leg_slack_ >= result_.arrival) break;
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
      // One expansion looks at each of the place's legs: that is the work between clock reads.
      if (meter_.out_of_time(graph_.out_edges(place).size() + 1) || meter_.memory_exceeded()) {
        result_.complete = false;
        return result_;
      }
    }
    std::swap(now, next);
    ++step;
  }
  return result_;
}

// With blocks or zones: the earliest time after t at which a take-off from `place` with
// `energy` may do better than one now: a zone that forbids a leg now ends, or a block of a
// place it can fly to ends after its landing (landing right after it, which waiting there
// could not reach). +inf if none. (In the relaxed search too: its landing l_r = t + f - step is
// out of a shrunk block [from + step, to - step) exactly when t >= to - f.)
template <bool kWindows>
Minutes TimeGridSearch<kWindows>::next_event(PlaceIndex place, Minutes t, Energy energy) const {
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
template <bool kWindows>
void TimeGridSearch<kWindows>::take_off_before_deadlines(PlaceIndex place, Step step, Energy energy,
                                                         std::vector<PlaceIndex>& now,
                                                         std::vector<PlaceIndex>& next) {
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

template <bool kWindows>
void TimeGridSearch<kWindows>::expand(PlaceIndex place, Step step, std::vector<PlaceIndex>& now,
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
    const std::uint64_t bytes =
        (edges.size() - column.sent.size()) * sizeof(Energy) * (blocks() ? 4 : 3);
    if (!meter_.fits(bytes)) return;  // over the memory bound: run() stops after this label
    meter_.hold(held_, held_ + bytes);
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
      if (landing < result_.arrival) result_ = {landing, {place, step}, true, result_.labels, kNaN};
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
      if (dominance &&
          energy - column.checked_energy[i] + column.checked_potential[i] <= column.sent[i] + 1e-12)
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

template class TimeGridSearch<false>;
template class TimeGridSearch<true>;

}  // namespace sunroute::time_grid
