// Where a UAV is at some time: on which leg or stop of its mission, and where on the map.
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>

namespace sunroute::dispatch {

// A take-off at exactly t has not happened yet (a plan made at t may still change it); a landing
// at exactly t has.
Position position_at(const MissionResult& row, Minutes t) {
  const auto& out = row.outbound;
  const auto& in = row.inbound;
  if (t <= out.front().depart_min) return {Position::before, true, 0};
  auto locate = [t](const std::vector<Stop>& stops, bool outbound, Position& found) -> bool {
    for (std::size_t k = 0; k + 1 < stops.size(); ++k) {
      if (k > 0 && stops[k].arrive_min <= t && t <= stops[k].depart_min) {
        found = {Position::grounded, outbound, k};
        return true;
      }
      if (stops[k].depart_min < t && t < stops[k + 1].arrive_min) {
        found = {Position::flying, outbound, k};
        return true;
      }
    }
    return false;
  };
  Position found;
  if (locate(out, true, found)) return found;
  if (t <= in.front().depart_min) return {Position::grounded, false, 0};
  if (locate(in, false, found)) return found;
  return {Position::done, false, in.size() - 1};
}

// UAV u at time t: at its store unless a mission holds it, else where that mission has it.
UavStatus Dispatcher::State::status_at(UavIndex u, Minutes t) const {
  UavStatus status;
  status.uav = u;
  status.store = uav_store[u];
  const FleetPlace& home_place = map.places[home(u)];
  status.x_km = home_place.x_km;
  status.y_km = home_place.y_km;
  status.place = home(u);
  for (const Busy& b : busy[u]) {
    if (t < b.from_min || t >= b.to_min) continue;
    const MissionResult& row = slots[b.mission].row;
    status.mission = b.mission;
    const Position at = position_at(row, t);
    const auto& stops = at.outbound ? row.outbound : row.inbound;
    if (at.kind == Position::before || at.kind == Position::grounded) {
      const Stop& s = at.kind == Position::before ? row.outbound.front() : stops[at.stop];
      const FleetPlace& place = map.places[s.place];
      status.x_km = place.x_km;
      status.y_km = place.y_km;
      status.place = s.place;
      status.energy = at.kind == Position::before
                          ? 1.0
                          : legs.battery_at(s.place, s.arrive_min, s.energy_in, t, world);
      status.state = s.charge_min > 0 && status.energy < s.energy_out - 1e-9 ? UavState::charging
                                                                             : UavState::waiting;
    } else if (at.kind == Position::flying) {
      const Stop& a = stops[at.stop];
      const Stop& b2 = stops[at.stop + 1];
      const double f = (t - a.depart_min) / std::max(1e-9, b2.arrive_min - a.depart_min);
      const FleetPlace& pa = map.places[a.place];
      const FleetPlace& pb = map.places[b2.place];
      status.x_km = pa.x_km + f * (pb.x_km - pa.x_km);
      status.y_km = pa.y_km + f * (pb.y_km - pa.y_km);
      status.place.reset();
      status.state = UavState::flying;
      status.energy = a.energy_out;
    }
    return status;
  }
  return status;
}

}  // namespace sunroute::dispatch
