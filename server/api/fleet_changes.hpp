#pragma once
// What a call to a fleet's dispatcher changed, as rows of the store (internal to the API's fleet
// service): the missions whose plans changed, with their history and reservations.
#include <string>
#include <vector>

#include "core/dispatch/dispatcher.hpp"
#include "geo/fleet.hpp"
#include "server/db/database.hpp"

namespace sunroute::api {

// Adds to `write` every mission of `dispatcher` whose plan is not the one in `before` (the
// records as stored before the call, by mission index): the missions the call added (their
// records from `fresh`, in order) and those it changed, the events of their history (at
// `at_utc_s` unless the dispatcher says when) and their reservations. `uav_names[u]` names UAV u.
void collect_changes(const geo::FleetGeoMap& map, const dispatch::Dispatcher& dispatcher,
                     const std::vector<db::MissionRecord>& before,
                     const std::vector<std::string>& uav_names,
                     const std::vector<db::MissionRecord>& fresh, double at_utc_s,
                     db::FleetWrite& write);

}  // namespace sunroute::api
