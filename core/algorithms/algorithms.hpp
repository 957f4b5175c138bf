#pragma once
// The algorithms. Section numbers refer to the paper; docs/ALGORITHMS.md explains each one.
#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"

namespace sunroute {

// Section 8.1 baselines: a Dijkstra path, then charge to full at every stop except just enough
// for the rest of the trip once that fits in one battery.
Plan solve_d_dij(const Graph& graph, const ChargingModel& charging);  // edge weight: distance
Plan solve_w_dij(const Graph& graph, const ChargingModel& charging);  // flight + recharge time
// Algorithm 1 (Section 4.1) on instance.path, or on the shortest-distance path without one.
Plan solve_cta(const Graph& graph, const ChargingModel& charging);
// DFS over every simple path with Algorithm 1 on each (the paper's unpruned baseline).
Plan solve_goa_unpruned(const Graph& graph, const ChargingModel& charging);
// Algorithm 2 (Section 4.2): DFS with Lemma 4.1 pruning and the Dijkstra bound (MEFT).
Plan solve_goa(const Graph& graph, const ChargingModel& charging);
// Globally optimal: label-setting A* over (place, battery level) states of the gas station
// problem. Polynomial; never worse than any other algorithm.
Plan solve_exact(const Graph& graph, const ChargingModel& charging);

}  // namespace sunroute
