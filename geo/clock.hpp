#pragma once
// Times of a real map: ISO 8601 text, UTC instants and the routing core's clock. The core counts
// minutes from 06:00 local time of "day 0" (core/charging.hpp), so that the kaplanis model's
// daylight is 06:00 to 18:00 where the map is; the map's IANA time zone (read from the system's
// tz database by Howard Hinnant's date library) says when that is in UTC.
#include <string>
#include <string_view>

#include "geo/units.hpp"

namespace sunroute::geo {

// Throws GeoError(invalid_argument) for a name the tz database does not know.
void check_time_zone(const std::string& time_zone);

// "2026-06-21T09:30:00-07:00", "...Z", fractions of a second, or no offset (then local time in
// `time_zone`). Throws GeoError(invalid_argument) naming the text when it is not such a time.
UtcSeconds parse_iso8601(std::string_view text, const std::string& time_zone);

// "2026-06-21T16:30:00Z", to the whole second (the core's minutes carry no more precision).
std::string format_iso8601_utc(UtcSeconds time);

// "2026-06-21T09:30:00-07:00": the local time in `time_zone` with its offset, to the whole
// second (for files people read, such as mission files). Throws like check_time_zone.
std::string format_iso8601_local(UtcSeconds time, const std::string& time_zone);

// The core's clock for a trip that departs at `departure` in `time_zone`: day 0 is the local
// day of (departure - 6 h), so that a departure before 06:00 lies in the night of day 0.
struct CoreClock {
  UtcSeconds origin = 0;       // the UTC instant of the core's minute 0 (06:00 local, day 0)
  Minutes utc_offset_min = 0;  // local time minus UTC at the origin
  Minutes start_min = 0;       // the departure on the core's clock
  UtcSeconds to_utc(Minutes core_min) const { return origin + core_min * 60.0; }
  Minutes to_core(UtcSeconds time) const { return (time - origin) / 60.0; }
};
CoreClock core_clock_for(UtcSeconds departure, const std::string& time_zone);

}  // namespace sunroute::geo
