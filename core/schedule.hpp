#pragma once
// Turns a Route into a timed Plan with the instance's charging model. Every algorithm ends here,
// so the times it reports are computed one way only.
#include <span>

#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"

namespace sunroute {

// Battery level to leave with so that the rest of the trip (`rest_km`) lands at the target with
// the reserve, capped at full: the "fill up, but never more than the trip needs" rule.
Energy fill_level(const Uav& uav, Km rest_km);

// Times the route from start_min, leaving the source with instance.start_energy. At each place
// the UAV charges from its landing level until it reaches depart_energy (never down), then takes
// off at the earliest time it may (never before depart_not_before[i], when given):
//  - not before the next leg ends by sunset, unless night flight is on (it waits for the next
//    morning);
//  - not while a no-fly zone the leg crosses or touches is active during the flight: it waits
//    for the zone's window to end;
//  - not so that it lands at the next place during one of its blocks: it waits to land when the
//    block ends (the target too).
// Waiting charges whenever the sun shines, up to a full battery. The place it waits at must not
// be blocked at any time of its ground span [arrival, take-off] (the source's from start_min):
// waiting is only allowed where the UAV may be. Returns status ok, or no_route with a reason
// that names the place, leg or zone: a leg longer than the battery allows, charging that never
// reaches the level, a leg longer than any daylight, or a block the UAV cannot avoid by waiting.
// It does not look ahead: a stop reached before its block begins must be able to leave before
// it, or the route fails there (the exact solver and the searches choose the times instead).
Plan schedule_route(const Graph& graph, const ChargingModel& charging, const Route& route,
                    std::span<const Minutes> depart_not_before = {});

// Cumulative distances along a path: result[i] = km flown from places[0] to places[i].
std::vector<Km> cumulative_km(const Graph& graph, const std::vector<PlaceIndex>& places);

}  // namespace sunroute
