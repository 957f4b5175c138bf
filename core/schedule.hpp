#pragma once
// Turns a Route into a timed Plan with the instance's charging model. Every algorithm ends here,
// so the times it reports are computed one way only.
#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"

namespace sunroute {

// Battery level to leave with so that the rest of the trip (`rest_km`) lands at the target with
// the reserve, capped at full: the "fill up, but never more than the trip needs" rule.
Energy fill_level(const Uav& uav, Km rest_km);

// Times the route from start_min. At each place the UAV charges from its landing level until it
// reaches depart_energy (never down), then takes off at once, unless the next leg would not end
// before sunset (and night flight is off): then it waits for the next morning, still charging
// while the sun shines, up to a full battery. Returns status ok, or no_route with a reason when a
// leg is longer than the battery allows, charging never reaches the level, or a leg is longer
// than any daylight.
Plan schedule_route(const Graph& graph, const ChargingModel& charging, const Route& route);

// Cumulative distances along a path: result[i] = km flown from places[0] to places[i].
std::vector<Km> cumulative_km(const Graph& graph, const std::vector<PlaceIndex>& places);

}  // namespace sunroute
