#pragma once
// Drone profiles as JSON (GET/PUT/POST /api/v1/uav-profiles, a route's inline "uav", `sunroute
// route --uav FILE`), read in the two steps of every reader: syntax (ObjectReader: types,
// unknown fields), then meaning (core/uav_profile.hpp's ranges), each error with its pointer.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/uav_profile.hpp"

namespace sunroute::io {

// A profile object at `pointer` ("" for a whole body, "/uav" inline). Fields: id, name,
// max_range_km, max_flight_min or cruise_speed_kmh (one of them), full_charge_min, reserve,
// night_flight, max_payload_kg, range_at_max_payload_km. Missing ones take paper-2022's values
// (range_at_max_payload_km: max_range_km); `id` is required unless `default_id` is given.
UavProfile read_uav_profile(const nlohmann::json& value, const std::string& pointer,
                            const std::optional<std::string>& default_id = std::nullopt);

// The profile as stored and served, with its cruise speed and whether it is built in.
nlohmann::json write_uav_profile(const UavProfile& profile, bool built_in = false);

}  // namespace sunroute::io
