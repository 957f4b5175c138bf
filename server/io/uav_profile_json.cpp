#include "server/io/uav_profile_json.hpp"

#include "server/io/object_reader.hpp"

#include <cmath>

namespace sunroute::io {

UavProfile read_uav_profile(const json& value, const std::string& pointer,
                            const std::optional<std::string>& default_id) {
  ObjectReader reader(value, pointer, "a drone profile", "docs/API.md, \"Drone profiles\"");
  const UavProfile& paper = paper_2022_profile();
  UavProfile profile;
  if (default_id)
    profile.id = reader.string("id", *default_id);
  else
    profile.id = reader.string("id");
  profile.name = reader.string("name", "");
  profile.max_range_km = reader.number("max_range_km", paper.max_range_km);
  // One of max_flight_min and cruise_speed_kmh, or both when they agree (as a GET serves them,
  // so that a profile read back can be sent again).
  const bool minutes = reader.has("max_flight_min"), speed = reader.has("cruise_speed_kmh");
  profile.max_flight_min = reader.number("max_flight_min", paper.max_flight_min);
  if (speed) {
    const double kmh = reader.number("cruise_speed_kmh");
    if (!(kmh > 0 && kmh <= 1000))
      fail(ErrorCode::invalid_value, "cruise_speed_kmh must be in (0, 1000]",
           reader.pointer("cruise_speed_kmh"));
    const Minutes from_speed = profile.max_range_km / (kmh / 60.0);
    if (minutes && std::abs(from_speed - profile.max_flight_min) > 1e-9 * from_speed)
      fail(ErrorCode::invalid_value,
           "cruise_speed_kmh and max_flight_min disagree (max_range_km / speed must be "
           "max_flight_min): give one of them",
           reader.pointer("cruise_speed_kmh"));
    if (!minutes) profile.max_flight_min = from_speed;
  }
  profile.full_charge_min = reader.number("full_charge_min", paper.full_charge_min);
  profile.reserve = reader.number("reserve", paper.reserve);
  profile.night_flight = reader.boolean("night_flight", false);
  profile.max_payload_kg = reader.number("max_payload_kg", 0.0);
  profile.range_at_max_payload_km = reader.number("range_at_max_payload_km", profile.max_range_km);
  if (reader.has("built_in")) reader.boolean("built_in", false);  // as served; ignored
  reader.finish();
  if (const auto problem = profile_problem(profile)) {
    // The speed's own field when the minutes came from it.
    const std::string field =
        speed && problem->field == "max_flight_min" ? "cruise_speed_kmh" : problem->field;
    fail(ErrorCode::invalid_value, problem->message, reader.pointer(field));
  }
  return profile;
}

json write_uav_profile(const UavProfile& profile, bool built_in) {
  return {{"id", profile.id},
          {"name", profile.name},
          {"max_range_km", profile.max_range_km},
          {"max_flight_min", profile.max_flight_min},
          // Rounded to a billionth: 1.5 km in 25 min is 3.6 km/h, not 3.5999999999999996.
          {"cruise_speed_kmh", std::round(profile.cruise_km_per_min() * 60.0 * 1e9) / 1e9},
          {"full_charge_min", profile.full_charge_min},
          {"reserve", profile.reserve},
          {"night_flight", profile.night_flight},
          {"max_payload_kg", profile.max_payload_kg},
          {"range_at_max_payload_km", profile.range_at_max_payload_km},
          {"built_in", built_in}};
}

}  // namespace sunroute::io
