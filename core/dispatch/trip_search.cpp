// A mission's round trip from where its UAV is: the leg searches, the stay at the destination
// between them, and lower bounds on mission times that let dispatch skip hopeless searches.
#include "core/dispatch/dispatcher_state.hpp"

#include <cmath>
#include <optional>

namespace sunroute::dispatch {

// LegSearch::static_bound from store s to place p, cached (not thread-safe: filled before any
// parallel search).
Minutes Dispatcher::State::bound(StoreIndex s, PlaceIndex p) const {
  if (bound_cache.empty())
    bound_cache.assign(map.stores.size(), std::vector<Minutes>(map.places.size(), std::nan("")));
  Minutes& cached = bound_cache[s][p];
  if (std::isnan(cached)) cached = legs.static_bound(map.stores[s].place, p);
  return cached;
}

// A lower bound on the flying and charging minutes home from `from` with `energy`: the direct
// flight, and charging what it needs beyond the battery at the best rate on the map.
Minutes Dispatcher::State::return_bound(PlaceIndex from, PlaceIndex store, Energy energy) const {
  const Uav& uav = settings.uav;
  const Km km = legs.distance(from, store);
  const Energy charge = std::max(0.0, uav.flight_energy(km) + uav.reserve - energy);
  return uav.flight_min(km) + charge * uav.full_charge_min / max_rho_at(from);
}

// A lower bound on a round trip's flying and charging minutes from store s: the outbound's
// bound and the flight back, or twice the flight and the charge a round trip needs at the best
// rate on the map.
Minutes Dispatcher::State::round_trip_bound(StoreIndex s, PlaceIndex dest) const {
  const Uav& uav = settings.uav;
  const Km km = legs.distance(map.stores[s].place, dest);
  const Energy charge = std::max(0.0, 2 * uav.flight_energy(km) + uav.reserve - 1);
  const Minutes flight = uav.flight_min(km);
  return std::max(bound(s, dest) + flight,
                  2 * flight + charge * uav.full_charge_min / max_rho_at(dest));
}

Plan Dispatcher::State::route(PlaceIndex from, PlaceIndex to, Minutes t, Energy energy,
                              UavIndex uav, const Mode& mode, const std::vector<PlaceBlock>* blocks,
                              bool free_source) const {
  LegRequest request;
  request.free_source = free_source;
  request.source = from;
  request.target = to;
  request.start_min = t;
  request.start_energy = energy;
  request.algorithm = mode.algorithm;
  request.nop_max = mode.nop_max;
  request.own_blocks = blocks;
  request.ledger = mode.honour_ledger ? &ledger : nullptr;
  request.uav = uav;
  request.home = home(uav);
  return legs.route(request, world);
}

// The windows in which the UAV may not stay at the destination: the others' full windows (when
// honoured) and its own blocks there.
std::vector<TimeWindow> Dispatcher::State::stay_blocks(PlaceIndex dest, UavIndex uav, Minutes from,
                                                       const Mode& mode,
                                                       const std::vector<PlaceBlock>& own) const {
  std::vector<TimeWindow> out;
  if (mode.honour_ledger && dest != home(uav))
    ledger.full_windows(dest, map.places[dest].capacity, uav, from, settings.slot_margin_min, out);
  for (const TimeWindow& w : world.closed[dest])
    out.push_back(w);
  for (const PlaceBlock& b : own)
    if (b.place == dest) out.push_back(b.window);
  return out;
}

// Plans the rest of a mission from (place, t, energy): to the destination and home if
// `outbound`, else home only. The stay at the destination (landing to the return's take-off)
// is outside either search, so when it meets a window in which the UAV may not be there, the
// outbound search is repeated with that window (stretched back by the stay) blocked at the
// destination.
// The rank protocol's own blocks count only where the others' reservations are not honoured:
// where they are, the ledger says where the others are now.
// With a `deadline` (the end of a UAV's gap), a trip that cannot be home by then is given up
// as soon as a bound says so (trip.late), before the return is searched.
Dispatcher::State::Trip Dispatcher::State::plan_trip(MissionIndex m, UavIndex uav, PlaceIndex from,
                                                     Minutes t, Energy energy, bool outbound,
                                                     const Mode& mode, bool free_source,
                                                     Minutes deadline) const {
  const Slot& slot = slots[m];
  const PlaceIndex dest = slot.mission.destination;
  const PlaceIndex store = home(uav);
  static const std::vector<PlaceBlock> kNone;
  const std::vector<PlaceBlock>& own = mode.honour_ledger ? kNone : slot.own_blocks;
  Trip trip;
  if (!outbound) {
    Plan back = route(from, store, t, energy, uav, mode, &own, free_source);
    if (back.status != Status::ok) {
      trip.reason = back.reason;
      return trip;
    }
    trip.ok = true;
    trip.inbound = std::move(back.stops);
    return trip;
  }
  std::vector<PlaceBlock> blocks = own;
  for (int attempt = 0; attempt < 12; ++attempt) {
    Plan out = route(from, dest, t, energy, uav, mode, &blocks, free_source);
    if (out.status != Status::ok) {
      trip.reason = out.reason;
      return trip;
    }
    const Stop& last = out.stops.back();
    const Minutes arrive = last.arrive_min;
    if (std::isfinite(deadline) &&
        legs.after_working_minutes(arrive, return_bound(dest, store, last.energy_in)) > deadline) {
      trip.late = true;
      trip.reason = "the UAV would not be back in time for its next mission";
      return trip;
    }
    Plan back = route(dest, store, arrive, last.energy_in, uav, mode, &own);
    const auto windows = stay_blocks(dest, uav, t, mode, own);
    if (back.status != Status::ok) {
      // The return cannot leave before a window in which it may not be there begins: arrive
      // after that window instead.
      std::optional<TimeWindow> next;
      for (const TimeWindow& w : windows)
        if (w.to_min > arrive && (!next || w.from_min < next->from_min)) next = w;
      if (!next) {
        trip.reason = back.reason;
        return trip;
      }
      blocks.push_back({dest, {arrive - settings.slot_margin_min, next->to_min}});
      continue;
    }
    const Minutes leave = back.stops.front().depart_min;
    std::optional<TimeWindow> hit;
    for (const TimeWindow& w : windows)
      if (w.meets(arrive, leave) && (!hit || w.from_min < hit->from_min)) hit = w;
    if (!hit) {
      trip.ok = true;
      trip.outbound = std::move(out.stops);
      trip.inbound = std::move(back.stops);
      return trip;
    }
    // Arrive after the window, or early enough to leave before it: for a stay of this length,
    // every window from this one on, each stretched back by the stay.
    const Minutes stay = leave - arrive;
    for (const TimeWindow& w : windows)
      if (w.to_min > hit->from_min - 1e-9)
        blocks.push_back({dest, {w.from_min - stay - settings.slot_margin_min, w.to_min}});
  }
  trip.reason = "no stay at the destination fits between the windows it is full or closed";
  return trip;
}

}  // namespace sunroute::dispatch
