#pragma once
// A* on the reachability graph with a consistent heuristic, so it returns exactly Dijkstra's
// shortest path while settling fewer places. Used by the Dijkstra baselines and by cta's default.
#include <functional>
#include <optional>
#include <vector>

#include "core/graph.hpp"
#include "core/plan.hpp"
#include "core/search_meter.hpp"

namespace sunroute {

// Cost of the leg from -> edge.to (>= 0).
using LegCost = std::function<double(PlaceIndex from, const Edge& edge)>;
// A lower bound on the cost from a place to the target that never drops by more than a leg's
// cost along a leg (consistent); return 0 for plain Dijkstra.
using CostToGo = std::function<double(PlaceIndex place)>;

// Places from source to target, or nullopt when the target cannot be reached or the meter
// stopped the search (meter.stopped() tells which).
std::optional<std::vector<PlaceIndex>> shortest_path(const Graph& graph, const LegCost& cost,
                                                     const CostToGo& cost_to_go, SearchStats& stats,
                                                     SearchMeter& meter);

}  // namespace sunroute
