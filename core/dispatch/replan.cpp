// Re-planning a mission from where its UAV will be (after a report, or to make room at a
// place), keeping the UAV; the UAV's later missions it then comes back too late for are
// re-dispatched.
#include "core/dispatch/dispatcher_state.hpp"

#include <limits>
#include <optional>

namespace sunroute::dispatch {

namespace {

constexpr PlaceIndex kNoPlace = std::numeric_limits<PlaceIndex>::max();

// The stop at which a UAV was on the ground until `t`, continued by `next` (which starts at t at
// the same place): one stop from the first landing to the new take-off.
Stop merged(const Stop& before, const Stop& next, Minutes t, const LegSearch& legs) {
  Stop stop = next;
  stop.arrive_min = before.arrive_min;
  stop.energy_in = before.energy_in;
  const Minutes charged_before =
      std::min(before.charge_min, legs.daylight_minutes(before.arrive_min, t));
  stop.charge_min = charged_before + next.charge_min;
  stop.wait_min = std::max(0.0, stop.depart_min - stop.arrive_min - stop.charge_min);
  return stop;
}

}  // namespace

// Re-plans mission m at time `now` from where its UAV is then (or lands next), keeping the
// UAV. Returns false when nothing changes (the mission is over, or its UAV is on its last leg
// home). The missions its UAV then comes back too late for are re-dispatched (uav_busy).
bool Dispatcher::State::replan(MissionIndex m, Minutes now, const Mode& mode, RerouteReason reason,
                               const std::string& detail) {
  Slot& slot = slots[m];
  if (!slot.placed) return false;
  const MissionResult& row = slot.row;
  const UavIndex uav = row.uav;
  const Position at = position_at(row, now);
  PlaceIndex from = kNoPlace;
  Minutes t = now;
  Energy energy = 1;
  bool outbound = at.outbound;
  std::vector<Stop> kept_out, kept_in;  // stops flown before the new plan
  std::optional<Stop> split;            // the stop the UAV is on, until now
  switch (at.kind) {
    case Position::done:
      return false;
    case Position::before:
      from = home(uav);
      t = std::max(now, row.outbound.front().arrive_min);
      break;
    case Position::grounded: {
      const auto& stops = at.outbound ? row.outbound : row.inbound;
      const Stop& stop = stops[at.stop];
      from = stop.place;
      energy = legs.battery_at(stop.place, stop.arrive_min, stop.energy_in, now, world);
      split = stop;
      auto& kept = at.outbound ? kept_out : kept_in;
      kept.assign(stops.begin(), stops.begin() + static_cast<std::ptrdiff_t>(at.stop));
      if (!at.outbound) kept_out = row.outbound;
      break;
    }
    case Position::flying: {
      const auto& stops = at.outbound ? row.outbound : row.inbound;
      const Stop& next = stops[at.stop + 1];
      if (!at.outbound && at.stop + 2 == stops.size()) return false;  // on its way home
      from = next.place;
      t = next.arrive_min;
      energy = next.energy_in;
      if (at.outbound && at.stop + 2 == stops.size()) {
        // Landing at the destination next: the delivery stands, the return is re-planned.
        outbound = false;
        kept_out = row.outbound;
        break;
      }
      auto& kept = at.outbound ? kept_out : kept_in;
      kept.assign(stops.begin(), stops.begin() + static_cast<std::ptrdiff_t>(at.stop + 1));
      if (!at.outbound) kept_out = row.outbound;
      break;
    }
  }
  std::string note = detail;
  Trip trip = plan_trip(m, uav, from, t, energy, outbound, mode);
  if (!trip.ok && at.kind != Position::before) {
    // On the ground there (or landing there next) and unable to leave before the place fills
    // or closes: it stays until it can leave, and the others make room (settle()).
    trip = plan_trip(m, uav, from, t, energy, outbound, mode, true);
    note += "; it cannot leave " + map.places[from].id + " in time and stays until it can";
  }
  if (!trip.ok) return false;  // nothing flies: the plan stands
  auto stitch = [&](std::vector<Stop> kept, std::vector<Stop> fresh) {
    if (split && !fresh.empty()) fresh.front() = merged(*split, fresh.front(), now, legs);
    kept.insert(kept.end(), fresh.begin(), fresh.end());
    return kept;
  };
  std::vector<Stop> new_out, new_in;
  if (outbound) {
    new_out = stitch(std::move(kept_out), std::move(trip.outbound));
    split.reset();
    new_in = std::move(trip.inbound);
  } else {
    new_out = std::move(kept_out);
    new_in = stitch(std::move(kept_in), std::move(trip.inbound));
  }
  Reroute record;
  record.at_min = now;
  record.reason = reason;
  record.detail = note;
  record.from_place = from;
  record.from_min = t;
  record.from_energy = energy;
  record.outbound = outbound;
  std::vector<Reroute> history = std::move(slot.row.reroutes);
  history.push_back(record);
  uncommit(m);
  commit(m, uav, std::move(new_out), std::move(new_in));
  slot.row.reroutes = std::move(history);
  bump_followers(m, now, mode);
  return true;
}

// After m's plan changed: the UAV's later missions that now start before it is back are
// re-dispatched.
void Dispatcher::State::bump_followers(MissionIndex m, Minutes now, const Mode& mode) {
  const Slot& slot = slots[m];
  const UavIndex uav = slot.row.uav;
  std::vector<MissionIndex> late;
  for (const Busy& b : busy[uav])
    if (b.mission != m && b.from_min >= slot.row.outbound.front().arrive_min &&
        b.from_min <= slot.row.return_min)
      late.push_back(b.mission);
  for (MissionIndex k : late) {
    Slot& other = slots[k];
    Reroute record;
    record.at_min = now;
    record.reason = RerouteReason::uav_busy;
    record.detail = "its UAV comes back from mission " + slot.mission.id + " later";
    record.from_place = home(uav);
    record.from_min = std::max(now, other.earliest);
    record.from_energy = 1;
    std::vector<Reroute> history = std::move(other.row.reroutes);
    uncommit(k);
    dispatch(k, now, mode);
    other.row.reroutes = std::move(history);
    other.row.reroutes.push_back(record);
    bumped_.push_back(k);
  }
}

}  // namespace sunroute::dispatch
