#pragma once
// A fleet's results in JSON and CSV (docs/FLEET.md): the per-mission rows and the totals of a
// day, and a summary of the settings they were planned with.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dispatch/fleet.hpp"
#include "geo/fleet.hpp"

namespace sunroute::io {

// One mission's row: its times in UTC, durations in minutes, the reroutes and the stops of the
// outbound and return flights (place, position, arrive, depart, charge, wait, battery; arrive_min
// and depart_min on the fleet's clock, exact). `uav_ids[u]` names UAV u.
nlohmann::ordered_json mission_row_json(const geo::FleetGeoMap& map,
                                        const dispatch::MissionResult& row,
                                        const std::vector<std::string>& uav_ids);
// Every row as CSV, one line per mission (docs/FLEET.md lists the columns).
std::string mission_rows_csv(const geo::FleetGeoMap& map,
                             const std::vector<dispatch::MissionResult>& rows,
                             const std::vector<std::string>& uav_ids);
// The totals of a day: Equation 7's total mission time, mean and 95th percentile delivery time,
// missions delayed, the most UAVs at once per place (places that held any), UAV utilisation.
nlohmann::ordered_json totals_json(const geo::FleetGeoMap& map, const dispatch::Totals& totals);
// What a simulation's settings were, for its totals (`sunroute simulate` and the server's).
nlohmann::ordered_json settings_summary_json(const dispatch::RoutingSettings& settings,
                                             dispatch::Lookahead lookahead);

}  // namespace sunroute::io
