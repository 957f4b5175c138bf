#pragma once
// Small pieces shared by the algorithms (internal to core/algorithms).
#include <span>
#include <string>
#include <vector>

#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"
#include "core/search_meter.hpp"

namespace sunroute {

// The plan for "the target cannot be reached at all", with the reason in words.
Plan unreachable_plan(const Graph& graph);

// The shortest-distance path (Dijkstra on km), or nullopt (also when the meter stopped it).
std::optional<std::vector<PlaceIndex>> shortest_distance_path(const Graph& graph,
                                                              SearchStats& stats,
                                                              SearchMeter& meter);

// W-Dij's plan (solve_w_dij) within a caller's meter: the incumbent of goa, heuristic and the
// time-dependent exact solver. budget_exceeded (no stops) when the meter stopped it.
Plan w_dij_plan(const Graph& graph, const ChargingModel& charging, SearchMeter& meter);

// Algorithm 1 (Equation 8) on a fixed path with static efficiencies: the battery level to leave
// each place with. At each place, if a strictly more efficient charging stop lies ahead within
// reach along the path, charge just enough to land there with the reserve; otherwise fill up,
// never beyond what the rest of the trip needs. Optimal for the fixed path (Lin et al. 2007).
std::vector<Energy> cta_levels(const Graph& graph, std::span<const PlaceIndex> path);

// Total mission minutes of a path charged to `levels` under static charging; +infinity when a
// leg cannot be flown. The DFS searches rank thousands of paths with this instead of building a
// full schedule; tests check it against schedule_route.
Minutes static_route_minutes(const Graph& graph, const StaticCharging& charging,
                             std::span<const PlaceIndex> path, std::span<const Energy> levels);

// Times a path with levels through schedule_route and records the search statistics.
Plan finish(const Graph& graph, const ChargingModel& charging, std::vector<PlaceIndex> path,
            std::vector<Energy> levels, SearchStats stats);

}  // namespace sunroute
