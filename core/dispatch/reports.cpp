// Weather and closure reports (Section 6.3): the world changes from the report on, and every
// mission it affects is re-planned from where its UAV will be.
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>

namespace sunroute::dispatch {

// Missions whose plans, from `now` on, fly through the zone or are on the ground in it while
// it is active.
bool Dispatcher::State::crosses(const MissionResult& row, const Ring& ring,
                                const TimeWindow& window, Minutes now) const {
  for (const auto* stops : {&row.outbound, &row.inbound})
    for (std::size_t k = 0; k + 1 < stops->size(); ++k) {
      const Stop& a = (*stops)[k];
      const Stop& b = (*stops)[k + 1];
      if (b.arrive_min <= now) continue;  // flown already
      if (a.depart_min < now) continue;   // in the air now: it lands first
      if (!window.meets(a.depart_min, b.arrive_min)) continue;
      const FleetPlace& pa = map.places[a.place];
      const FleetPlace& pb = map.places[b.place];
      if (segment_meets(ring, pa.x_km, pa.y_km, pb.x_km, pb.y_km)) return true;
    }
  return false;
}

bool Dispatcher::State::charges_in(const MissionResult& row, const std::vector<bool>& inside,
                                   const TimeWindow& window, Minutes now) const {
  for (const auto* stops : {&row.outbound, &row.inbound})
    for (std::size_t k = 0; k + 1 < stops->size(); ++k) {
      const Stop& s = (*stops)[k];
      if (!inside[s.place] || s.depart_min <= now || s.charge_min <= 0) continue;
      if (window.meets(s.arrive_min, s.depart_min)) return true;
    }
  return false;
}

std::vector<MissionIndex> Dispatcher::State::replan_all(const std::vector<MissionIndex>& affected,
                                                        Minutes now, RerouteReason reason,
                                                        const std::string& detail) {
  std::vector<MissionIndex> changed;
  bumped_.clear();
  const Mode mode = emergency_mode();
  auto order = affected;
  std::sort(order.begin(), order.end(),
            [this](MissionIndex a, MissionIndex b) { return before_in_rank(a, b); });
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (replan(order[i], now, mode, reason, detail)) changed.push_back(order[i]);
    report_progress("reroute", i + 1, order.size(), now);
  }
  for (MissionIndex m : settle(now))
    changed.push_back(m);
  changed.insert(changed.end(), bumped_.begin(), bumped_.end());
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

std::vector<MissionIndex> Dispatcher::State::weather(const WeatherReport& w) {
  const Minutes now = w.arrival_min;
  std::vector<bool> inside(map.places.size(), false);
  for (PlaceIndex p = 0; p < map.places.size(); ++p)
    inside[p] = inside_or_on(w.ring, map.places[p].x_km, map.places[p].y_km);
  std::vector<MissionIndex> affected;
  if (w.kind == WeatherKind::cloud) {
    // The past has charged as it did: the factor counts from the report on.
    const TimeWindow window{std::max(w.window.from_min, now), w.window.to_min};
    if (window.to_min <= window.from_min) return {};
    for (PlaceIndex p = 0; p < map.places.size(); ++p)
      if (inside[p]) world.factors[p].push_back({window, w.factor});
    clouds.push_back({w.ring, window, w.factor});
    for (MissionIndex m = 0; m < slots.size(); ++m)
      if (slots[m].placed && charges_in(slots[m].row, inside, window, now)) affected.push_back(m);
    return replan_all(affected, now, RerouteReason::cloud, "cloud report " + w.id);
  }
  world.no_fly.push_back({w.ring, w.window});
  for (MissionIndex m = 0; m < slots.size(); ++m)
    if (slots[m].placed && crosses(slots[m].row, w.ring, w.window, now)) affected.push_back(m);
  const RerouteReason reason =
      w.kind == WeatherKind::rain ? RerouteReason::rain : RerouteReason::wind;
  return replan_all(affected, now, reason, std::string(to_string(w.kind)) + " report " + w.id);
}

std::vector<MissionIndex> Dispatcher::State::closure(const ClosureReport& c) {
  const Minutes now = c.arrival_min;
  world.closed[c.place].push_back(c.window);
  std::vector<MissionIndex> affected;
  for (MissionIndex m = 0; m < slots.size(); ++m) {
    if (!slots[m].placed) continue;
    bool hit = false;
    for (const auto* stops : {&slots[m].row.outbound, &slots[m].row.inbound})
      for (std::size_t k = 0; k < stops->size() && !hit; ++k) {
        const Stop& s = (*stops)[k];
        const Minutes to = k + 1 == stops->size() ? s.arrive_min : s.depart_min;
        hit = s.place == c.place && to >= now && c.window.meets(s.arrive_min, to);
      }
    if (hit) affected.push_back(m);
  }
  return replan_all(affected, now, RerouteReason::closure,
                    "closure " + c.id + " of " + map.places[c.place].id);
}

}  // namespace sunroute::dispatch
