// Dispatch: the store and UAV that deliver a mission soonest, from the gaps in the UAVs'
// timelines of its region's store and the neighbouring stores.
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>
#include <cmath>

namespace sunroute::dispatch {

// The gaps of store s's UAVs from t0 on that are at least min_length long (the round trip's
// flying), each with its end (the last one of each UAV is open-ended).
std::vector<Dispatcher::State::Gap> Dispatcher::State::gaps(StoreIndex s, Minutes t0,
                                                            Minutes min_length) const {
  std::vector<Gap> out;
  UavIndex first = 0;
  for (StoreIndex k = 0; k < s; ++k)
    first += map.stores[k].uavs;
  for (UavIndex u = first; u < first + map.stores[s].uavs; ++u) {
    Minutes free = -kInf;
    for (const Busy& b : busy[u]) {
      const Minutes start = std::max(t0, free);
      if (b.from_min - start >= min_length) out.push_back({start, b.from_min, u});
      free = std::max(free, b.to_min);
    }
    out.push_back({std::max(t0, free), kInf, u});
  }
  // Earliest first; at one start the longest gap first (if the trip does not fit it, it fits
  // no other gap starting then).
  std::sort(out.begin(), out.end(), [](const Gap& a, const Gap& b) {
    if (a.start != b.start) return a.start < b.start;
    if (a.end != b.end) return a.end > b.end;
    return a.uav < b.uav;
  });
  return out;
}

Minutes Dispatcher::State::earliest_start(StoreIndex s, Minutes t0) const {
  const auto found = gaps(s, t0, 0);
  return found.empty() ? kInf : found.front().start;
}

// The first gap of store s in which the round trip fits, or why there is none. Gaps whose
// start cannot deliver before `cutoff` end the search (later ones are later still).
Dispatcher::State::Choice Dispatcher::State::best_at_store(MissionIndex m, StoreIndex s, Minutes t0,
                                                           const Mode& mode, Minutes cutoff) const {
  const Slot& slot = slots[m];
  const PlaceIndex dest = slot.mission.destination;
  Choice choice;
  if (map.stores[s].uavs == 0) {
    choice.reason = "the store has no UAV";
    return choice;
  }
  const Minutes reach = bound(s, dest), round_trip = round_trip_bound(s, dest);
  const Minutes last_start = (slot.day + settings.max_delay_days + 1) * kDayMin;
  Minutes tried = -kInf;
  for (const Gap& gap : gaps(s, t0, 2 * legs.flight_min(map.stores[s].place, dest))) {
    if (gap.start == tried) continue;  // the longest gap at this start did not fit
    if (gap.start >= last_start) {
      choice.reason = "no UAV is free within the days a mission may wait";
      break;
    }
    if (legs.after_working_minutes(gap.start, reach) > cutoff) {
      choice.reason = "another store delivers sooner";
      break;
    }
    if (legs.after_working_minutes(gap.start, round_trip) > gap.end) continue;  // too short
    tried = gap.start;
    Trip trip =
        plan_trip(m, gap.uav, map.stores[s].place, gap.start, 1.0, true, mode, false, gap.end);
    if (trip.late) continue;
    if (!trip.ok) {
      choice.reason = trip.reason;
      break;  // nothing flies from this store
    }
    if (trip.inbound.back().arrive_min <= gap.end) {
      choice.ok = true;
      choice.uav = gap.uav;
      choice.delivery = trip.outbound.back().arrive_min;
      choice.trip = std::move(trip);
      return choice;
    }
  }
  if (choice.reason.empty()) choice.reason = "no gap of any UAV fits the trip";
  return choice;
}

// Dispatches a mission: the store and UAV that deliver it soonest (its region's store first,
// then neighbouring stores that could deliver sooner), or undeliverable.
void Dispatcher::State::dispatch(MissionIndex m, Minutes now, const Mode& mode) {
  Slot& slot = slots[m];
  const PlaceIndex dest = slot.mission.destination;
  const Minutes t0 = std::max(now, slot.earliest);
  std::vector<StoreIndex> candidates;
  if (slot.mission.store) {
    candidates.push_back(*slot.mission.store);
  } else {
    candidates.push_back(map.region[dest]);
    for (StoreIndex s : neighbours[map.region[dest]])
      candidates.push_back(s);
  }
  std::vector<Choice> choices(candidates.size());
  choices[0] = best_at_store(m, candidates[0], t0, mode);
  // Neighbours that could beat it (free early enough to fly there sooner), most promising
  // first, `threads` at a time; each batch prunes with the best delivery so far. A store is
  // skipped only when its bound is strictly later, so the choice is the same for any number of
  // threads (ties go to the earlier candidate).
  std::vector<std::pair<Minutes, std::size_t>> others;
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    const Minutes reach = bound(candidates[i], dest);
    if (!std::isfinite(reach)) continue;  // cannot reach it at all
    others.push_back({legs.after_working_minutes(earliest_start(candidates[i], t0), reach), i});
  }
  std::sort(others.begin(), others.end());
  const std::size_t batch = std::max(1u, settings.threads);
  for (std::size_t from = 0; from < others.size(); from += batch) {
    Minutes cutoff = kInf;
    for (const Choice& c : choices)
      if (c.ok) cutoff = std::min(cutoff, c.delivery);
    std::vector<std::size_t> run;
    for (std::size_t k = from; k < std::min(others.size(), from + batch); ++k)
      if (others[k].first <= cutoff) run.push_back(others[k].second);
    if (run.empty()) break;  // sorted: the rest are later still
    parallel_for(run.size(), settings.threads, [&](std::size_t k) {
      choices[run[k]] = best_at_store(m, candidates[run[k]], t0, mode, cutoff);
    });
  }
  std::size_t best = choices.size();
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (choices[i].ok && (best == choices.size() || choices[i].delivery < choices[best].delivery))
      best = i;
  if (best == choices.size()) {
    mark_undeliverable(
        m, choices[0].reason.empty() ? "no store reaches the destination" : choices[0].reason);
    return;
  }
  Choice& chosen = choices[best];
  commit(m, chosen.uav, std::move(chosen.trip.outbound), std::move(chosen.trip.inbound));
  slot.day = day_of(slot.row.departure_min);
  if (slot.row.delay_days > settings.max_delay_days)
    mark_undeliverable(m, "no plan leaves within the days a mission may wait");
}

}  // namespace sunroute::dispatch
