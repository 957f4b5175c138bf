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

// The ground spans of a mission's plans (outbound and return), one per stop, a UAV's touching
// spans at one place merged. Stops' spans are [arrive_min, depart_min]; a plan's last stop is the
// instant of arrival.
std::vector<Reservation> ground_spans(const MissionResult& row);

// Per place, the most UAVs on the ground at once over the planned rows.
std::vector<std::uint32_t> max_occupancy(std::size_t places, std::span<const MissionResult> rows);

// Every moment a place holds more UAVs than its capacity (stores: their fleet, at least their
// place's capacity), and every stop at a place during one of its closures, in words; empty when
// there is none.
std::vector<std::string> capacity_violations(const FleetMap& map,
                                             std::span<const MissionResult> rows);

// The capacity the planners and the validator use for place p.
std::uint32_t effective_capacity(const FleetMap& map, PlaceIndex p);

}  // namespace sunroute::dispatch
