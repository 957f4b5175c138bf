#include "core/dispatch/leg_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/algorithms/registry.hpp"

namespace sunroute::dispatch {

World::World(const FleetMap& map) : closed(map.places.size()), factors(map.places.size()) {
  for (PlaceIndex p = 0; p < map.places.size(); ++p)
    closed[p] = map.places[p].closed;
}

LegSearch::LegSearch(const FleetMap& map, const RoutingSettings& settings)
    : map_(map), settings_(settings) {
  base_.uav = settings.uav;
  base_.charging_model = settings.charging_model;
  base_.site = settings.site;
  base_.night_flight = settings.night_flight;
  base_.time_step_min = settings.time_step_min;
  base_.budget = settings.budget;
  base_.heuristic = settings.heuristic;
  base_.monotone = false;
  place_added();
}

void LegSearch::place_added() {
  // Per-place models (the rate at place p depends on p alone), so rebuilding them on the longer
  // list changes nothing for the places before.
  Instance whole = base_;
  for (const FleetPlace& p : map_.places)
    whole.places.push_back({p.id, p.x_km, p.y_km, p.rho});
  charging_ = make_charging_model(whole);
  static_base_ = whole;
  static_base_.charging_model = "static";
  static_base_.night_flight = true;
  if (!charging_)
    throw std::invalid_argument("unknown charging model \"" + settings_.charging_model + "\"");
  capacity_.clear();
  for (const FleetPlace& p : map_.places)
    capacity_.push_back(p.capacity);
}

Km LegSearch::distance(PlaceIndex a, PlaceIndex b) const {
  const FleetPlace& pa = map_.places[a];
  const FleetPlace& pb = map_.places[b];
  return std::hypot(pa.x_km - pb.x_km, pa.y_km - pb.y_km);
}

Minutes LegSearch::flight_min(PlaceIndex a, PlaceIndex b) const {
  return settings_.uav.flight_min(distance(a, b));
}

Minutes LegSearch::daylight_minutes(Minutes t0, Minutes t1) const {
  return charging_->daylight_minutes(t0, t1);
}

Energy LegSearch::battery_at(PlaceIndex place, Minutes arrive_min, Energy energy_in, Minutes t,
                             const World& world) const {
  if (t <= arrive_min) return energy_in;
  // Split [arrive, t] where a factor starts or ends; each piece gains the model's energy times
  // the product of the factors active in it.
  std::vector<Minutes> cuts{arrive_min, t};
  for (const auto& [window, factor] : world.factors[place]) {
    if (window.from_min > arrive_min && window.from_min < t) cuts.push_back(window.from_min);
    if (window.to_min > arrive_min && window.to_min < t) cuts.push_back(window.to_min);
  }
  std::sort(cuts.begin(), cuts.end());
  Energy energy = energy_in;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const Minutes a = cuts[i], b = cuts[i + 1];
    if (b <= a) continue;
    double scale = 1;
    const Minutes mid = (a + b) / 2;
    for (const auto& [window, factor] : world.factors[place])
      if (window.from_min <= mid && mid < window.to_min) scale *= factor;
    energy += scale * charging_->energy_gained(place, a, b);
  }
  return std::min(1.0, energy);
}

Plan LegSearch::route(const LegRequest& request, const World& world) const {
  ++stats_.queries;
  Plan plan = solve_on(request, world, settings_.horizon_km <= 0, request.algorithm);
  if (plan.status != Status::ok && settings_.horizon_km > 0) {
    ++stats_.widened;
    plan = solve_on(request, world, true, request.algorithm);
  }
  if (plan.status != Status::ok && request.algorithm != "exact" && request.fallback_to_exact) {
    ++stats_.fallbacks;
    plan = solve_on(request, world, settings_.horizon_km <= 0, "exact");
    if (plan.status != Status::ok && settings_.horizon_km > 0)
      plan = solve_on(request, world, true, "exact");
  }
  return plan;
}

Minutes LegSearch::after_working_minutes(Minutes t0, Minutes minutes) const {
  if (!std::isfinite(minutes)) return minutes;
  if (settings_.night_flight || charging_->is_static() || minutes <= 0) return t0 + minutes;
  // Whole days first, then bisection within the last one (daylight minutes never decrease).
  Minutes lo = t0, hi = t0 + 1440;
  for (int day = 0; charging_->daylight_minutes(t0, hi) < minutes; ++day) {
    if (day > 3650) return std::numeric_limits<Minutes>::infinity();
    lo = hi;
    hi += 1440;
  }
  for (int i = 0; i < 40; ++i) {
    const Minutes mid = (lo + hi) / 2;
    (charging_->daylight_minutes(t0, mid) < minutes ? lo : hi) = mid;
  }
  return lo;
}

Minutes LegSearch::static_bound(PlaceIndex from, PlaceIndex to) const {
  if (from == to) return 0;
  Instance instance = static_base_;
  instance.source = from;
  instance.target = to;
  // Delivery points are no stop of anyone else's (the bound is then the one a map without them
  // gives, whenever they were added).
  if (std::any_of(map_.places.begin(), map_.places.end(),
                  [](const FleetPlace& p) { return p.destination_only; })) {
    instance.places.clear();
    for (PlaceIndex p = 0; p < map_.places.size(); ++p) {
      if (map_.places[p].destination_only && p != from && p != to) continue;
      if (p == from) instance.source = static_cast<PlaceIndex>(instance.places.size());
      if (p == to) instance.target = static_cast<PlaceIndex>(instance.places.size());
      instance.places.push_back(static_base_.places[p]);
    }
  }
  const Plan plan = solve(instance, "exact");
  return plan.status == Status::ok ? plan.total_min : std::numeric_limits<Minutes>::infinity();
}

Plan LegSearch::solve_on(const LegRequest& request, const World& world, bool whole_map,
                         const std::string& algorithm) const {
  Instance instance = base_;
  instance.start_min = request.start_min;
  // The core takes start energies in [reserve, 1]: a UAV that landed with exactly the reserve
  // (every "just enough" leg does) charges before it flies. Clamped against rounding.
  instance.start_energy = std::clamp(request.start_energy, settings_.uav.reserve, 1.0);
  if (request.nop_max > 0) instance.heuristic.nop_max = request.nop_max;
  // Algorithm 4's path DFS is exponential without Assumption 3.2.1 (legs only forward along the
  // source-target axis, as in the paper's experiments); with it, it stays small.
  instance.monotone = algorithm == "heuristic";

  // The places of the search, and each one's index in it.
  const Km leg = distance(request.source, request.target);
  const Km slack = 2 * settings_.horizon_km;
  std::vector<PlaceIndex> fleet_of;  // search index -> fleet index
  std::vector<PlaceIndex> local(map_.places.size(), static_cast<PlaceIndex>(-1));
  for (PlaceIndex p = 0; p < map_.places.size(); ++p) {
    const bool ends = p == request.source || p == request.target;
    if (map_.places[p].destination_only && !ends) continue;  // only its own missions land there
    const bool wanted = whole_map || ends ||
                        distance(request.source, p) + distance(p, request.target) <= leg + slack;
    if (!wanted) continue;
    local[p] = static_cast<PlaceIndex>(fleet_of.size());
    fleet_of.push_back(p);
    const FleetPlace& place = map_.places[p];
    instance.places.push_back({place.id, place.x_km, place.y_km, place.rho});
  }
  instance.source = local[request.source];
  instance.target = local[request.target];
  stats_.places += fleet_of.size();

  // Constraints from the start on. A window the UAV is already inside at the source is left
  // out: it is on the ground there and leaves as its plan says.
  const Minutes from = request.start_min;
  auto block = [&](PlaceIndex fleet, const TimeWindow& window) {
    if (window.to_min <= from || !(window.from_min < window.to_min)) return;
    if (fleet == request.source && (request.free_source || window.meets(from, from))) return;
    instance.blocks.push_back({local[fleet], window});
  };
  std::vector<TimeWindow> windows;
  for (std::size_t i = 0; i < fleet_of.size(); ++i) {
    const PlaceIndex p = fleet_of[i];
    for (const TimeWindow& w : world.closed[p])
      block(p, w);
    if (request.ledger && p != request.home) {
      windows.clear();
      request.ledger->full_windows(p, capacity_[p], request.uav, from, settings_.slot_margin_min,
                                   windows);
      for (const TimeWindow& w : windows)
        block(p, w);
    }
    for (const auto& [window, factor] : world.factors[p])
      if (window.to_min > from && window.from_min < window.to_min)
        instance.charge_factors.push_back({static_cast<PlaceIndex>(i), window, factor});
  }
  if (request.own_blocks)
    for (const PlaceBlock& b : *request.own_blocks)
      if (local[b.place] != static_cast<PlaceIndex>(-1)) block(b.place, b.window);
  for (const NoFlyZone& zone : world.no_fly)
    if (zone.window.to_min > from) instance.no_fly.push_back(zone);

  const auto started = std::chrono::steady_clock::now();
  if (algorithm == "exact" && !charging_->is_static() &&
      settings_.max_time_step_min > settings_.time_step_min) {
    // The step for this trip: W-Dij's plan (microseconds) says how long it is.
    Instance probe = instance;  // W-Dij does not wait for blocks or zones: without them
    probe.blocks.clear();
    probe.no_fly.clear();
    const Plan estimate = solve(probe, "w-dij");
    if (estimate.status == Status::ok)
      instance.time_step_min = std::clamp(estimate.total_min / settings_.steps_per_trip,
                                          settings_.time_step_min, settings_.max_time_step_min);
  }
  Plan plan = solve(instance, algorithm);
  stats_.solve_us +=
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                     std::chrono::steady_clock::now() - started)
                                     .count());
  if (plan.status == Status::budget_exceeded && !plan.stops.empty()) plan.status = Status::ok;
  if (plan.status != Status::ok) plan.stops.clear();
  for (Stop& stop : plan.stops)
    stop.place = fleet_of[stop.place];
  return plan;
}

}  // namespace sunroute::dispatch
