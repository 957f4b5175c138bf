#pragma once
// The algorithms. Section numbers refer to the paper; docs/ALGORITHMS.md explains each one.
#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"

#include <vector>

namespace sunroute {

// Section 8.1 baselines: a Dijkstra path, then charge to full at every stop except just enough
// for the rest of the trip once that fits in one battery.
Plan solve_d_dij(const Graph& graph, const ChargingModel& charging);  // edge weight: distance
Plan solve_w_dij(const Graph& graph, const ChargingModel& charging);  // flight + recharge time
// The charging policies on a given path (source first, target last), for comparisons on fixed
// paths (the paper's Fig. 12): the Dijkstra baselines' "always full, just enough at the last",
// and Algorithm 1. dg_cta_on_path (dg_cta.hpp) is Algorithm 3's.
Plan full_charging_on_path(const Graph& graph, const ChargingModel& charging,
                           std::vector<PlaceIndex> path);
Plan cta_on_path(const Graph& graph, const ChargingModel& charging, std::vector<PlaceIndex> path);
// The k simple paths of least flight distance from source to target, shortest first (Yen, 1971).
std::vector<std::vector<PlaceIndex>> k_shortest_paths(const Graph& graph, std::size_t k);

// Algorithm 1 (Section 4.1) on instance.path, or on the shortest-distance path without one.
Plan solve_cta(const Graph& graph, const ChargingModel& charging);
// DFS over every simple path with Algorithm 1 on each (the paper's unpruned baseline).
Plan solve_goa_unpruned(const Graph& graph, const ChargingModel& charging);
// Algorithm 2 (Section 4.2): DFS with Lemma 4.1 pruning and the Dijkstra bound (MEFT).
Plan solve_goa(const Graph& graph, const ChargingModel& charging);
// Globally optimal. Static charging: label-setting A* over (place, battery level) states of the
// gas station problem, polynomial. Time-dependent charging: solve_exact_dynamic.
Plan solve_exact(const Graph& graph, const ChargingModel& charging);
Plan solve_exact_static(const Graph& graph, const StaticCharging& charging);
// Optimal up to instance.time_step_min over (place, time step) labels with the most battery,
// replayed exactly, with a certified lower bound in stats.lower_bound_min.
// The sun ladder (exact in continuous time) where it applies (sun_ladder_applies), else the
// time grid.
Plan solve_exact_dynamic(const Graph& graph, const ChargingModel& charging);
// The time grid alone, where the sun ladder would apply too (the tests compare the two).
Plan solve_exact_time_grid(const Graph& graph, const ChargingModel& charging);

// Algorithm 3 (Section 5.3): Algorithm 1's plan with peak efficiencies, then Operation 5.4 on each
// pair of adjacent charging stops. On instance.path or the shortest-distance path.
Plan solve_dg_cta(const Graph& graph, const ChargingModel& charging);
// Algorithm 4 (Section 5.4): the nop_max paths of least Equation 26 cost, each scheduled with
// DG-CTA, the best kept (and W-Dij's, the MEFT bound, if nothing beats it).
Plan solve_heuristic(const Graph& graph, const ChargingModel& charging);

}  // namespace sunroute
