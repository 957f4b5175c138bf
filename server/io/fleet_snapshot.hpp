#pragma once
// The fleet's own state in JSON, as the server persists it to replay it (docs/FLEET.md,
// "Restart"): the snapshot of a fleet (its map in km as it was when the fleet began, the clock,
// the settings) and the calls of its input log (missions, weather and closure reports in core
// terms: km and minutes). Written by the server and read back by it only: the readers trust
// their input (nlohmann's own exceptions for a malformed one), they do not check it as the
// request and file readers of fleet_json.hpp do.
#include <nlohmann/json.hpp>

#include "core/dispatch/fleet.hpp"
#include "geo/fleet.hpp"

namespace sunroute::io {

nlohmann::ordered_json settings_json(const dispatch::RoutingSettings& settings);
dispatch::RoutingSettings read_settings_json(const nlohmann::json& json);
// A place of the core map (no position: the fleet map's places add theirs).
nlohmann::ordered_json core_place_json(const dispatch::FleetPlace& place);
dispatch::FleetPlace read_core_place_json(const nlohmann::json& json);
nlohmann::ordered_json fleet_map_json(const geo::FleetGeoMap& map);
geo::FleetGeoMap read_fleet_map_json(const nlohmann::json& json);
nlohmann::ordered_json core_mission_json(const dispatch::Mission& mission);
dispatch::Mission read_core_mission_json(const nlohmann::json& json);
nlohmann::ordered_json core_weather_json(const dispatch::WeatherReport& report);
dispatch::WeatherReport read_core_weather_json(const nlohmann::json& json);
nlohmann::ordered_json core_closure_json(const dispatch::ClosureReport& report);
dispatch::ClosureReport read_core_closure_json(const nlohmann::json& json);

}  // namespace sunroute::io
