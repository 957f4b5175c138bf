// The rank protocol's repair: at each place over capacity the C highest-ranked missions keep
// their slots and the others move, in rounds; settle() is the fall-back that re-plans what is
// still in conflict against every reservation.
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>
#include <sstream>

namespace sunroute::dispatch {

bool Dispatcher::State::still_over(PlaceIndex p, Minutes t) const {
  const auto over = ledger.first_overfull(p, map.places[p].capacity, t);
  if (!over) return false;
  return over->at_min <= t + 1e-9 && t <= over->until_min + 1e-9;
}

// Section 6.1's protocol, steps 2 to 6, in rounds until no place is over capacity from `now`
// on (what has happened cannot be re-planned, and was within capacity when it was planned).
void Dispatcher::State::repair(Minutes now) {
  const Mode mode = planning_mode(false);
  for (std::uint32_t rounds = 0; rounds < settings.max_repair_rounds; ++rounds) {
    std::vector<PlaceIndex> crowded;
    for (PlaceIndex p = 0; p < map.places.size(); ++p)
      if (ledger.first_overfull(p, map.places[p].capacity, now)) crowded.push_back(p);
    if (crowded.empty()) break;
    ++repair_rounds;
    report_progress("repair", rounds + 1, settings.max_repair_rounds, now);
    bool moved = false;
    for (PlaceIndex p : crowded)
      moved = repair_place(p, now, mode) || moved;
    if (!moved) break;  // the same conflicts again: left to the fall-back
  }
  settle(now);
}

// Every place over capacity from `now` on: the lower-ranked missions of each conflict that
// can still move are planned again against every reservation, which cannot conflict. Returns
// the missions re-planned.
std::vector<MissionIndex> Dispatcher::State::settle(Minutes now) {
  std::vector<MissionIndex> moved_missions;
  for (PlaceIndex p = 0; p < map.places.size(); ++p) {
    for (int guard = 0; guard < 1000; ++guard) {
      const auto over = ledger.first_overfull(p, map.places[p].capacity, now);
      if (!over) break;
      const auto order = keep_order(p, over->present, now);
      if (order.size() <= map.places[p].capacity) break;
      std::ostringstream why;
      why << map.places[p].id << " over capacity at minute " << over->at_min;
      bool moved = false;
      for (std::size_t i = order.size(); i-- > map.places[p].capacity && !moved;) {
        if (pinned_at(order[i], p, now)) continue;
        moved = replan(order[i], now, planning_mode(true), RerouteReason::capacity, why.str());
        if (moved) moved_missions.push_back(order[i]);
      }
      if (!moved) break;
    }
  }
  return moved_missions;
}

// True when mission m's UAV is on the ground at p at `now`, or in the air to it: it will be
// there whatever a new plan says.
bool Dispatcher::State::pinned_at(MissionIndex m, PlaceIndex p, Minutes now) const {
  const MissionResult& row = slots[m].row;
  const Position at = position_at(row, now);
  const auto& stops = at.outbound ? row.outbound : row.inbound;
  if (at.kind == Position::grounded) return stops[at.stop].place == p;
  if (at.kind == Position::flying) return stops[at.stop + 1].place == p;
  return false;
}

// The missions of a conflict in the order they keep their slots: those pinned there first,
// then by rank.
std::vector<MissionIndex> Dispatcher::State::keep_order(PlaceIndex p,
                                                        std::vector<MissionIndex> present,
                                                        Minutes now) const {
  std::sort(present.begin(), present.end(), [&](MissionIndex a, MissionIndex b) {
    const bool pa = pinned_at(a, p, now), pb = pinned_at(b, p, now);
    if (pa != pb) return pa;
    return before_in_rank(a, b);
  });
  return present;
}

// Returns true when some mission was re-planned.
bool Dispatcher::State::repair_place(PlaceIndex p, Minutes now, const Mode& mode) {
  const std::uint32_t capacity = map.places[p].capacity;
  bool any = false;
  for (std::size_t guard = 0; guard < 4 * slots.size() + 16; ++guard) {
    const auto over = ledger.first_overfull(p, capacity, now);
    if (!over) return any;
    const auto present = keep_order(p, over->present, now);
    bool moved = false;
    // Keep the C highest; move the others, higher rank first, while still over capacity.
    for (std::size_t i = capacity; i < present.size(); ++i) {
      if (!still_over(p, over->at_min)) break;
      const MissionIndex j = present[i];
      Slot& slot = slots[j];
      if (!slot.placed || pinned_at(j, p, now)) continue;
      std::vector<TimeWindow> full;
      ledger.full_windows(p, capacity, slot.row.uav, -kInf, settings.slot_margin_min, full);
      for (const TimeWindow& w : full) {
        const bool known =
            std::any_of(slot.own_blocks.begin(), slot.own_blocks.end(), [&](const PlaceBlock& b) {
              return b.place == p && b.window.from_min == w.from_min && b.window.to_min == w.to_min;
            });
        if (!known) slot.own_blocks.push_back({p, w});
      }
      std::ostringstream why;
      why << map.places[p].id << " over capacity at minute " << over->at_min;
      const std::uint32_t day = slot.day;
      const bool started = position_at(slot.row, now).kind != Position::before;
      if (!replan(j, now, mode, RerouteReason::capacity, why.str())) continue;
      moved = true;
      if (!started && day_of(slot.row.departure_min) > day) delay(j, now, mode);
    }
    if (!moved) return any;  // nothing can move: left to the fall-back after the rounds
    any = true;
  }
  return any;
}

// Nothing fitted on the mission's day: it moves to the next day, dispatched afresh (Section 6.1
// step 4; the rank's T_MP(realtime) grows with the wait).
void Dispatcher::State::delay(MissionIndex m, Minutes now, const Mode& mode) {
  Slot& slot = slots[m];
  std::vector<Reroute> history = std::move(slot.row.reroutes);
  const std::uint32_t next_day = slot.day + 1;
  uncommit(m);
  slot.earliest = std::max(slot.earliest, next_day * kDayMin);
  Reroute record;
  record.at_min = now;
  record.reason = RerouteReason::delayed;
  record.detail = "nothing fits on day " + std::to_string(slot.day) + ": moved to day " +
                  std::to_string(next_day);
  record.from_min = slot.earliest;
  dispatch(m, now, mode);
  record.from_place =
      slot.row.outbound.empty() ? slot.mission.destination : slot.row.outbound.front().place;
  slot.row.reroutes = std::move(history);
  slot.row.reroutes.push_back(record);
}

}  // namespace sunroute::dispatch
