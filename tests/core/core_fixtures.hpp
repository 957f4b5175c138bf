#pragma once
// Test helpers shared by the core tests: small maps drawn as text, and a plan check that prints
// what is wrong.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/plan.hpp"

namespace sunroute::testing {

// The paper's Section 7 UAV, for hand arithmetic in comments and expectations.
inline constexpr double kFull = 234.99;       // minutes to charge a full battery at rho = 1
inline constexpr double kPerKm = 25.0 / 1.5;  // flight minutes per km

// Turns a drawing into an instance. Every letter is a place whose id is that letter, at
// x = column * km_per_cell and y = (rows.size() - 1 - row) * km_per_cell (the top row is north);
// '.' and ' ' are empty. Every letter needs an efficiency in `rho`; `source` and `target` name
// two of the letters. Throws std::invalid_argument on anything else (an unknown character, a
// letter drawn twice, a letter without an efficiency, a missing source or target).
Instance ascii_map(const std::vector<std::string>& rows, Km km_per_cell,
                   const std::map<char, Efficiency>& rho, char source, char target);

// The showcase map shared by the graph and algorithm tests, 0.08 km cells, not monotone:
//
//                  M             rho: S 0.1, P 0.1, M 0.5, Q 1, D 0.1
//                /   \  (M-P, M-Q 0.8 km; S-M, M-D 1.36 km)
//   S ------ P ------ Q ------ D       S-P 0.72, P-Q 0.96, Q-D 0.72; S-Q, P-D 1.68, S-D 2.4
Instance showcase_map();

// The index of the place with this id (one letter on drawn maps); throws when there is none.
PlaceIndex index_of(const Instance& instance, const std::string& id);

// The ids of a plan's stops, in order ("S", "A", "D").
std::vector<std::string> stop_ids(const Instance& instance, const Plan& plan);

// Checks `plan` with validate_plan under the instance's charging model; on failure the Catch2
// message lists every violation.
void require_valid(const Instance& instance, const Plan& plan);

// For time-dependent models: solves `instance` with exact, replays it, and checks that its
// certified gap is within [0, 0.5] min and that no other dynamic algorithm's plan (each
// replayed too) is below its lower bound, nor faster than it (with blocks, zones, factors or a
// start battery below full: by more than the gap). Returns the gap, or nothing when exact finds
// no route.
std::optional<Minutes> check_exact_dynamic(const Instance& instance);

// The fastest plan over every path of a monotone map with two landing places (S-D, S-A-D,
// S-B-D, S-A-B-D, S-B-A-D, with the source at 0, the target at 1), by brute force: on a two-stop
// path the second stop leaves with just enough for the last leg, so one scan over the first
// stop's level (1/4000 of a battery) covers every plan. +inf if no path is flyable.
Minutes brute_force_two_stops(const Instance& instance);

// The fastest plan whose take-offs all fall on the grid start_min + k * step, within
// `horizon_min` minutes of the start, by dynamic programming over (place, grid time) -> the most
// battery on the ground there: exhaustive over such plans (more battery at the same place and
// time is never worse, blocks or not), with every rule checked on real spans (start battery,
// range, reserve, daylight, blocks on landing, waiting and arrival, zones during each flight)
// and none of the exact solver's shortcuts: no dominance across times, no jumps, no bounds. A
// landing at exact time l waits, charging, until the next grid time. +inf if none.
Minutes brute_force_grid(const Instance& instance, Minutes step, Minutes horizon_min);

}  // namespace sunroute::testing
