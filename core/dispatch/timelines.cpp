// UAV timelines and the reservation ledger: a mission's plan committed to its UAV's timeline
// and to the ledger (every ground span but at the UAV's own store), or taken back.
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>

namespace sunroute::dispatch {

void Dispatcher::State::commit(MissionIndex m, UavIndex uav, std::vector<Stop> out,
                               std::vector<Stop> in) {
  Slot& slot = slots[m];
  slot.placed = true;
  MissionResult& row = slot.row;
  row.status = MissionStatus::planned;
  row.reason.clear();
  row.uav = uav;
  row.store = uav_store[uav];
  row.outbound = std::move(out);
  row.inbound = std::move(in);
  refresh_row(slot);
  auto& line = busy[uav];
  const Busy span{row.outbound.front().arrive_min, row.return_min, m};
  line.insert(
      std::upper_bound(line.begin(), line.end(), span,
                       [](const Busy& a, const Busy& b) { return a.from_min < b.from_min; }),
      span);
  const PlaceIndex own = home(uav);
  for (const auto* stops : {&row.outbound, &row.inbound})
    for (std::size_t i = 0; i < stops->size(); ++i) {
      const Stop& stop = (*stops)[i];
      if (stop.place == own) continue;  // a UAV at its own store takes no capacity
      ledger.add(m, uav, stop.place, stop.arrive_min,
                 i + 1 == stops->size() ? stop.arrive_min : stop.depart_min);
    }
}

void Dispatcher::State::uncommit(MissionIndex m) {
  Slot& slot = slots[m];
  if (!slot.placed) return;
  ledger.remove(m);
  auto& line = busy[slot.row.uav];
  line.erase(
      std::remove_if(line.begin(), line.end(), [m](const Busy& b) { return b.mission == m; }),
      line.end());
  slot.placed = false;
}

void Dispatcher::State::refresh_row(Slot& slot) {
  MissionResult& row = slot.row;
  row.departure_min = row.outbound.front().depart_min;
  row.delivery_min = row.outbound.back().arrive_min;
  row.return_min = row.inbound.back().arrive_min;
  row.waiting_min = row.departure_min - row.release_min;
  row.mission_min = row.delivery_min - row.departure_min;
  row.charge_min = 0;
  for (const Stop& s : row.outbound)
    row.charge_min += s.charge_min;
  for (const Stop& s : row.inbound)
    row.charge_min += s.charge_min;
  row.delay_days = day_of(row.departure_min) - day_of(row.release_min);
  row.rank = rank(slot);
}

void Dispatcher::State::mark_undeliverable(MissionIndex m, std::string reason) {
  uncommit(m);
  Slot& slot = slots[m];
  slot.done = true;
  slot.row.status = MissionStatus::undeliverable;
  slot.row.reason = std::move(reason);
  slot.row.outbound.clear();
  slot.row.inbound.clear();
}

}  // namespace sunroute::dispatch
