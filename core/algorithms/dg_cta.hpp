#pragma once
// Algorithm 3 (DG-CTA, Section 5.3) on a given path, shared by solve_dg_cta and the heuristic of
// Section 5.4, which schedules each of its candidate paths with it (internal to core/algorithms).
#include <vector>

#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"

namespace sunroute {

// DG-CTA on `path` (source first, target last): Algorithm 1 with peak efficiencies, the places
// where it charges nothing dropped, then Operation 5.4 on every adjacent pair of charging stops
// of mixed type ("just enough" next to "full"). The plan comes from schedule_route and is never
// slower than Algorithm 1 on `path` or on the reduced path; stats.expansions counts the
// Operation 5.4 candidates scheduled. A path Algorithm 1 cannot fly gives its no_route plan.
Plan dg_cta_on_path(const Graph& graph, const ChargingModel& charging,
                    std::vector<PlaceIndex> path);

// The singular points of Equation 20 in [lo, hi]: the times t at which charging at a place of
// peak efficiency `rho_here` is exactly as fast as charging, after a flight of `flight` minutes,
// at one of peak efficiency `rho_next`: rho_here cos(theta) = rho_next cos(theta + phi), with
// theta = pi (t - 360) / 720 and phi = pi flight / 720, so
// tan(theta) = (cos(phi) - rho_here / rho_next) / sin(phi) (Equation 21 without its misplaced
// bracket), one solution in the daylight of every day. It assumes the Kaplanis shape of
// Equation 5; under another model it is just one more candidate, evaluated exactly like the rest.
std::vector<Minutes> equal_rate_departures(Efficiency rho_here, Efficiency rho_next, Minutes flight,
                                           Minutes lo, Minutes hi);

}  // namespace sunroute
