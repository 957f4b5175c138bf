// The dispatcher's public calls: each checks its input and hands it to Dispatcher::State
// (core/dispatch/dispatcher_state.hpp says which file does which part of the work).
#include "core/dispatch/dispatcher.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/dispatch/dispatcher_state.hpp"

namespace sunroute::dispatch {

std::vector<std::string> fleet_problems(const FleetMap& map, const RoutingSettings& settings) {
  std::vector<std::string> out;
  const std::size_t n = map.places.size();
  if (map.stores.empty()) out.push_back("the map has no store");
  if (map.region.size() != n) out.push_back("region must name a store for every place");
  for (std::size_t p = 0; p < n; ++p) {
    const FleetPlace& place = map.places[p];
    if (!(place.rho > 0 && place.rho <= 1))
      out.push_back("place " + place.id + ": rho must be in (0, 1]");
    if (place.capacity < 1) out.push_back("place " + place.id + ": capacity must be at least 1");
    if (p < map.region.size() && map.region[p] >= map.stores.size())
      out.push_back("place " + place.id + ": its region names no store");
  }
  for (std::size_t s = 0; s < map.stores.size(); ++s) {
    if (map.stores[s].place >= n) {
      out.push_back("store " + std::to_string(s) + " is at no place");
      continue;
    }
    for (std::size_t t = 0; t < s; ++t)
      if (map.stores[t].place == map.stores[s].place)
        out.push_back("two stores share place " + map.places[map.stores[s].place].id);
  }
  if (!find_algorithm(settings.algorithm))
    out.push_back("unknown algorithm \"" + settings.algorithm + "\"");
  if (settings.emergency_algorithm != "heuristic" && settings.emergency_algorithm != "exact")
    out.push_back("the emergency algorithm is \"heuristic\" or \"exact\"");
  if (!(settings.tau1 >= 0 && settings.tau1 <= 1)) out.push_back("tau1 must be in [0, 1]");
  if (!(settings.time_step_min > 0)) out.push_back("the time step must be positive");
  if (settings.horizon_km < 0) out.push_back("the horizon must not be negative");
  bool known = false;
  for (std::string_view name : charging_model_names())
    known = known || name == settings.charging_model;
  if (!known) out.push_back("unknown charging model \"" + settings.charging_model + "\"");
  return out;
}

Dispatcher::State::State(FleetMap m, RoutingSettings s)
    : map(std::move(m)),
      settings(std::move(s)),
      legs(map, settings),
      world(map),
      ledger(map.places.size()) {
  for (StoreIndex s = 0; s < map.stores.size(); ++s)
    for (std::uint32_t k = 0; k < map.stores[s].uavs; ++k) {
      uav_store.push_back(s);
      uav_number.push_back(k + 1);
    }
  busy.resize(uav_store.size());
  for (const FleetPlace& p : map.places)
    if (!p.destination_only) best_rho = std::max(best_rho, p.rho);
  compute_neighbours();
}

Dispatcher::Dispatcher(FleetMap map, RoutingSettings settings) {
  const auto problems = fleet_problems(map, settings);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  state_ = std::make_unique<State>(std::move(map), std::move(settings));
}
Dispatcher::~Dispatcher() = default;
Dispatcher::Dispatcher(Dispatcher&&) noexcept = default;
Dispatcher& Dispatcher::operator=(Dispatcher&&) noexcept = default;

const FleetMap& Dispatcher::map() const {
  return state_->map;
}
const RoutingSettings& Dispatcher::settings() const {
  return state_->settings;
}

std::vector<MissionIndex> Dispatcher::add_missions(std::span<const Mission> missions,
                                                   Minutes now_min) {
  State& s = *state_;
  std::vector<MissionIndex> added;
  for (const Mission& mission : missions) {
    if (mission.destination >= s.map.places.size())
      throw std::invalid_argument("mission " + mission.id + ": no such destination");
    if (mission.store && *mission.store >= s.map.stores.size())
      throw std::invalid_argument("mission " + mission.id + ": no such store");
    if (!(mission.weight > 0))
      throw std::invalid_argument("mission " + mission.id + ": the weight must be positive");
    const MissionIndex m = static_cast<MissionIndex>(s.slots.size());
    Slot slot;
    slot.mission = mission;
    slot.row.mission = m;
    slot.row.id = mission.id;
    slot.row.release_min = mission.release_min;
    slot.earliest = mission.release_min;
    slot.day = day_of(std::max(now_min, mission.release_min));
    s.slots.push_back(std::move(slot));
    added.push_back(m);
  }
  std::vector<MissionIndex> to_plan;
  for (MissionIndex m : added) {
    Slot& slot = s.slots[m];
    const PlaceIndex dest = slot.mission.destination;
    s.estimate(m, now_min);
    bool at_store = false;
    for (const FleetStore& store : s.map.stores)
      at_store = at_store || store.place == dest;
    if (at_store) {
      s.mark_undeliverable(m, "the destination is a store");
      continue;
    }
    to_plan.push_back(m);
  }
  if (s.settings.planner == Planner::prioritized)
    s.plan_prioritized(to_plan, now_min);
  else
    s.plan_rank(to_plan, now_min);
  return added;
}

std::vector<MissionIndex> Dispatcher::report_weather(const WeatherReport& report) {
  return state_->weather(report);
}
std::vector<MissionIndex> Dispatcher::report_closure(const ClosureReport& report) {
  if (report.place >= state_->map.places.size())
    throw std::invalid_argument("closure " + report.id + ": no such place");
  return state_->closure(report);
}
std::vector<RegionChange> Dispatcher::update_regions(Minutes at_min) {
  return state_->update_regions(at_min);
}

PlaceIndex Dispatcher::add_place(FleetPlace place, StoreIndex region) {
  State& s = *state_;
  if (!place.destination_only)
    throw std::invalid_argument("place " + place.id +
                                ": only delivery points (destination_only) are added later");
  FleetMap grown = s.map;  // checked as the map it would make
  grown.places.push_back(place);
  grown.region.push_back(region);
  const auto problems = fleet_problems(grown, s.settings);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  const auto index = static_cast<PlaceIndex>(s.map.places.size());
  s.map.places.push_back(std::move(place));
  s.map.region.push_back(region);
  const FleetPlace& added = s.map.places.back();
  s.world.closed.push_back(added.closed);
  s.world.factors.emplace_back();
  for (const State::Cloud& cloud : s.clouds)
    if (inside_or_on(cloud.ring, added.x_km, added.y_km))
      s.world.factors.back().push_back({cloud.window, cloud.factor});
  s.ledger.add_place();
  for (auto& row : s.bound_cache)
    row.push_back(std::nan(""));
  s.legs.place_added();
  return index;
}

std::size_t Dispatcher::mission_count() const {
  return state_->slots.size();
}
const MissionResult& Dispatcher::mission(MissionIndex index) const {
  return state_->slots.at(index).row;
}
std::vector<MissionResult> Dispatcher::missions() const {
  std::vector<MissionResult> rows;
  rows.reserve(state_->slots.size());
  for (const Slot& slot : state_->slots)
    rows.push_back(slot.row);
  return rows;
}

std::vector<Reservation> Dispatcher::reservations(Minutes from_min, Minutes to_min) const {
  const State& s = *state_;
  std::vector<Reservation> out;
  for (PlaceIndex p = 0; p < s.map.places.size(); ++p) {
    // One span per stay: a UAV's touching spans at a place (the delivery instant and the stay
    // before the return, say) become one, under the mission that began it.
    std::vector<Reservation> here;
    for (const LedgerEntry& e : s.ledger.at(p))
      here.push_back({p, e.from_min, e.to_min, e.mission, e.uav});
    std::sort(here.begin(), here.end(), [](const Reservation& a, const Reservation& b) {
      if (a.uav != b.uav) return a.uav < b.uav;
      if (a.from_min != b.from_min) return a.from_min < b.from_min;
      return a.mission < b.mission;
    });
    std::vector<Reservation> merged;
    for (const Reservation& r : here) {
      if (!merged.empty() && merged.back().uav == r.uav && r.from_min <= merged.back().to_min) {
        merged.back().to_min = std::max(merged.back().to_min, r.to_min);
        continue;
      }
      merged.push_back(r);
    }
    for (const Reservation& r : merged)
      if (r.from_min <= to_min && r.to_min >= from_min) out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const Reservation& a, const Reservation& b) {
    if (a.place != b.place) return a.place < b.place;
    if (a.from_min != b.from_min) return a.from_min < b.from_min;
    return a.uav < b.uav;
  });
  return out;
}

std::vector<UavStatus> Dispatcher::uavs(Minutes at_min) const {
  std::vector<UavStatus> out;
  for (UavIndex u = 0; u < state_->uav_store.size(); ++u)
    out.push_back(state_->status_at(u, at_min));
  return out;
}
std::uint32_t Dispatcher::uav_count() const {
  return static_cast<std::uint32_t>(state_->uav_store.size());
}
StoreIndex Dispatcher::store_of(UavIndex uav) const {
  return state_->uav_store.at(uav);
}
std::string Dispatcher::uav_id(UavIndex uav) const {
  const State& s = *state_;
  return s.map.places[s.map.stores[s.uav_store.at(uav)].place].id + "-" +
         std::to_string(s.uav_number[uav]);
}
std::uint32_t Dispatcher::repair_rounds() const {
  return state_->repair_rounds;
}
void Dispatcher::set_progress(ProgressCallback progress) {
  state_->progress = std::move(progress);
}
const LegSearchStats& Dispatcher::leg_search_stats() const {
  return state_->legs.stats();
}

}  // namespace sunroute::dispatch
