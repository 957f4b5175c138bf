#pragma once
// The independent capacity validator (Section 6.1: SO_i(t) <= C at all times): rebuilds every
// ground span from the final plans' stops, merges a UAV's touching spans at a place, and sweeps
// the interval endpoints of each place. Written apart from the planners' reservation ledger, so
// that a bug in one is caught by the other.
#include <span>
#include <string>
#include <vector>

#include "core/dispatch/fleet.hpp"

namespace sunroute::dispatch {

// Stores: a UAV on the ground at its own store never counts (the store holds its whole fleet,
// so the fleet is never a constraint there); a visiting UAV of another store counts against the
// store place's capacity like at any landing place.

// The ground spans of a mission's plans (outbound and return), one per stop, a UAV's touching
// spans at one place merged. Stops' spans are [arrive_min, depart_min]; a plan's last stop is the
// instant of arrival. Every stop, the home store's too.
std::vector<Reservation> ground_spans(const MissionResult& row);

// Per place, the most UAVs on the ground at once over the planned rows (own UAVs at their store
// left out).
std::vector<std::uint32_t> max_occupancy(const FleetMap& map, std::span<const MissionResult> rows);

// Every moment a place holds more UAVs than its capacity, and every stop at a place during one
// of its closures (FleetMap::places[p].closed; add reported closures to a copy first), in
// words; empty when there is none.
std::vector<std::string> capacity_violations(const FleetMap& map,
                                             std::span<const MissionResult> rows);

}  // namespace sunroute::dispatch
