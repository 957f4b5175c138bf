// The Section 8.1 baselines, Algorithm 1 on a fixed path, and what they share.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/common.hpp"
#include "core/algorithms/shortest_path.hpp"
#include "core/schedule.hpp"

namespace sunroute {

Plan unreachable_plan(const Graph& graph) {
  const Instance& instance = graph.instance();
  std::ostringstream why;
  why << "no chain of legs of at most " << instance.uav.usable_range_km() << " km"
      << (instance.monotone ? " that never fly back along the source-target axis" : "")
      << " connects " << instance.places[instance.source].id << " to "
      << instance.places[instance.target].id;
  Plan plan;
  plan.status = Status::no_route;
  plan.reason = why.str();
  return plan;
}

std::optional<std::vector<PlaceIndex>> shortest_distance_path(const Graph& graph,
                                                              SearchStats& stats,
                                                              SearchMeter& meter) {
  const PlaceIndex target = graph.instance().target;
  return shortest_path(
      graph, [](PlaceIndex, const Edge& edge) { return edge.km; },
      [&](PlaceIndex place) { return graph.distance(place, target); }, stats, meter);
}

Plan finish(const Graph& graph, const ChargingModel& charging, std::vector<PlaceIndex> path,
            std::vector<Energy> levels, SearchStats stats) {
  Plan plan = schedule_route(graph, charging, Route{std::move(path), std::move(levels)});
  plan.stats = stats;
  return plan;
}

namespace {

// "Charge to full at every stop except just enough to reach the destination at the last".
std::vector<Energy> full_charge_levels(const Graph& graph, const std::vector<PlaceIndex>& path) {
  const std::vector<Km> along = cumulative_km(graph, path);
  std::vector<Energy> levels(path.size());
  for (std::size_t i = 0; i < path.size(); ++i)
    levels[i] = fill_level(graph.instance().uav, along.back() - along[i]);
  return levels;
}

}  // namespace

Plan full_charging_on_path(const Graph& graph, const ChargingModel& charging,
                           std::vector<PlaceIndex> path) {
  if (path.empty()) return unreachable_plan(graph);
  std::vector<Energy> levels = full_charge_levels(graph, path);
  return finish(graph, charging, std::move(path), std::move(levels), {});
}

Plan cta_on_path(const Graph& graph, const ChargingModel& charging, std::vector<PlaceIndex> path) {
  if (path.empty()) return unreachable_plan(graph);
  std::vector<Energy> levels = cta_levels(graph, path);
  return finish(graph, charging, std::move(path), std::move(levels), {});
}

namespace {

Plan dijkstra_baseline(const Graph& graph, const ChargingModel& charging, const LegCost& cost,
                       const CostToGo& cost_to_go, SearchMeter& meter) {
  SearchStats stats;
  auto path = shortest_path(graph, cost, cost_to_go, stats, meter);
  if (meter.stopped()) return stopped_plan(meter);
  if (!path) return unreachable_plan(graph);
  std::vector<Energy> levels = full_charge_levels(graph, *path);
  meter.record(stats);
  return finish(graph, charging, std::move(*path), std::move(levels), stats);
}

}  // namespace

Plan solve_d_dij(const Graph& graph, const ChargingModel& charging) {
  const PlaceIndex target = graph.instance().target;
  SearchMeter meter(graph);
  return dijkstra_baseline(
      graph, charging, [](PlaceIndex, const Edge& edge) { return edge.km; },
      [&](PlaceIndex place) { return graph.distance(place, target); }, meter);
}

Plan solve_w_dij(const Graph& graph, const ChargingModel& charging) {
  SearchMeter meter(graph);
  return w_dij_plan(graph, charging, meter);
}

Plan w_dij_plan(const Graph& graph, const ChargingModel& charging, SearchMeter& meter) {
  const Instance& instance = graph.instance();
  const Uav& uav = instance.uav;
  // Flight time plus the time to recharge the leg's energy at the place landed on, at its
  // (peak) efficiency rho. Nothing is recharged at the target. Every leg but the last (at most one
  // usable range) also pays a recharge at the best efficiency on the map: a consistent bound, so
  // A* returns Dijkstra's path while settling far fewer places.
  auto recharge_min = [&](Km km, Efficiency rho) {
    return uav.flight_energy(km) * uav.full_charge_min / rho;
  };
  auto cost = [&](PlaceIndex, const Edge& edge) {
    const Minutes flight = uav.flight_min(edge.km);
    if (edge.to == instance.target) return flight;
    return flight + recharge_min(edge.km, instance.places[edge.to].rho);
  };
  Efficiency best = 0;
  for (const Place& place : instance.places)
    best = std::max(best, place.rho);
  auto cost_to_go = [&](PlaceIndex place) {
    const Km km = graph.distance(place, instance.target);
    return uav.flight_min(km) + recharge_min(std::max(0.0, km - uav.usable_range_km()), best);
  };
  return dijkstra_baseline(graph, charging, cost, cost_to_go, meter);
}

std::vector<Energy> cta_levels(const Graph& graph, std::span<const PlaceIndex> path) {
  if (path.empty()) return {};
  const Instance& instance = graph.instance();
  const Uav& uav = instance.uav;
  const std::size_t last = path.size() - 1;
  std::vector<Km> along(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i)
    along[i] = along[i - 1] + graph.distance(path[i - 1], path[i]);
  std::vector<Energy> levels(path.size(), 0.0);
  for (std::size_t i = 0; i < last; ++i) {
    const Efficiency rho = instance.places[path[i]].rho;
    levels[i] = fill_level(uav, along[last] - along[i]);
    // The target never charges, so only places strictly between count as cheaper stops ahead.
    for (std::size_t j = i + 1; j < last && along[j] - along[i] <= uav.usable_range_km() + kEpsilon;
         ++j) {
      if (instance.places[path[j]].rho > rho) {
        levels[i] = uav.reserve + uav.flight_energy(along[j] - along[i]);
        break;
      }
    }
  }
  return levels;
}

Minutes static_route_minutes(const Graph& graph, const StaticCharging& charging,
                             std::span<const PlaceIndex> path, std::span<const Energy> levels) {
  const Uav& uav = graph.instance().uav;
  Minutes total = 0;
  Energy energy = graph.instance().start_energy;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (levels[i] > energy) {
      total += (levels[i] - energy) * charging.minutes_per_energy(path[i]);
      energy = levels[i];
    }
    const Km km = graph.distance(path[i], path[i + 1]);
    energy -= uav.flight_energy(km);
    if (energy < uav.reserve - kEpsilon) return std::numeric_limits<Minutes>::infinity();
    total += uav.flight_min(km);
  }
  return total;
}

Plan solve_cta(const Graph& graph, const ChargingModel& charging) {
  const Instance& instance = graph.instance();
  SearchStats stats;
  SearchMeter meter(graph);
  std::vector<PlaceIndex> path;
  if (instance.path) {
    path = *instance.path;
  } else if (auto shortest = shortest_distance_path(graph, stats, meter)) {
    path = std::move(*shortest);
  } else {
    return meter.stopped() ? stopped_plan(meter) : unreachable_plan(graph);
  }
  meter.record(stats);
  std::vector<Energy> levels = cta_levels(graph, path);
  return finish(graph, charging, std::move(path), std::move(levels), stats);
}

}  // namespace sunroute
