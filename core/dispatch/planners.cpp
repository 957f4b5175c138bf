// The Equation 27 rank, how searches treat the others (Mode), and the two capacity planners:
// prioritized (one mission at a time against every reservation) and the rank protocol's first
// plans (capacity-free, then repaired: rank_repair.cpp).
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>

namespace sunroute::dispatch {

// Equation 27: weight * (tau1 T_MP(initial) + (1 - tau1) T_MP(realtime)), in weighted minutes;
// T_MP(realtime) is the planned delivery time, T_MP(initial) until there is a plan.
double Dispatcher::State::rank(const Slot& slot) const {
  const Minutes realtime =
      slot.placed ? slot.row.delivery_min - slot.mission.release_min : slot.t_initial;
  return slot.mission.weight * (settings.tau1 * slot.t_initial + (1 - settings.tau1) * realtime);
}

// Higher rank first; ties by release, then input order.
bool Dispatcher::State::before_in_rank(MissionIndex a, MissionIndex b) const {
  const double ra = rank(slots[a]), rb = rank(slots[b]);
  if (ra != rb) return ra > rb;
  if (slots[a].mission.release_min != slots[b].mission.release_min)
    return slots[a].mission.release_min < slots[b].mission.release_min;
  return a < b;
}

Mode Dispatcher::State::planning_mode(bool honour) const {
  Mode mode;
  mode.honour_ledger = honour;
  mode.algorithm = honour ? "exact" : settings.algorithm;
  return mode;
}

Mode Dispatcher::State::emergency_mode() const {
  Mode mode;
  mode.honour_ledger = true;
  mode.algorithm = settings.emergency_algorithm;
  mode.nop_max = settings.emergency_algorithm == "heuristic" ? settings.emergency_nop_max : 0;
  return mode;
}

// T_MP(initial): release to delivery from its region's (or fixed) store leaving at its release,
// or at `now` when it becomes known later (it cannot leave before: and no search starts before
// the clock, which weather_problem counts on), on the map as it is but without other UAVs, by
// W-Dij (fast, and an upper bound of the optimum).
void Dispatcher::State::estimate(MissionIndex m, Minutes now) {
  Slot& slot = slots[m];
  const StoreIndex s =
      slot.mission.store ? *slot.mission.store : map.region[slot.mission.destination];
  const PlaceIndex from = map.stores[s].place, to = slot.mission.destination;
  slot.t_initial = legs.flight_min(from, to);
  if (from == to) return;
  LegRequest request;
  request.source = from;
  request.target = to;
  request.start_min = std::max(slot.mission.release_min, now);
  request.algorithm = "w-dij";
  request.fallback_to_exact = false;
  const Plan plan = legs.route(request, world);
  if (plan.status == Status::ok)
    slot.t_initial = plan.stops.back().arrive_min - slot.mission.release_min;
}

void Dispatcher::State::report_progress(std::string_view phase, std::size_t done, std::size_t total,
                                        Minutes clock) const {
  if (progress) progress({phase, done, total, clock});
}

void Dispatcher::State::plan_prioritized(std::vector<MissionIndex> order, Minutes now) {
  std::sort(order.begin(), order.end(),
            [this](MissionIndex a, MissionIndex b) { return before_in_rank(a, b); });
  const Mode mode = planning_mode(true);
  for (std::size_t i = 0; i < order.size(); ++i) {
    dispatch(order[i], now, mode);
    report_progress("plan", i + 1, order.size(), now);
  }
}

void Dispatcher::State::plan_rank(std::vector<MissionIndex> order, Minutes now) {
  std::sort(order.begin(), order.end(), [this](MissionIndex a, MissionIndex b) {
    const Minutes ra = slots[a].mission.release_min, rb = slots[b].mission.release_min;
    return ra != rb ? ra < rb : a < b;
  });
  const Mode mode = planning_mode(false);
  for (std::size_t i = 0; i < order.size(); ++i) {
    dispatch(order[i], now, mode);
    report_progress("plan", i + 1, order.size(), now);
  }
  repair(now);
}

}  // namespace sunroute::dispatch
