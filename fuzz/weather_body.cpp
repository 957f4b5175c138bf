// Fuzz target weather_body: the body of POST /api/v1/maps/{id}/weather (a GeoJSON Feature or
// FeatureCollection of weather areas), read by io::read_weather as FleetApi::post_weather does,
// then each area turned into the dispatcher's reports on a small fixed map's fleet
// (geo::fleet_map on the clock of the earliest area, geo::to_weather_reports: GEOS validity,
// projection), as FleetService::report_weather does before it re-plans.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "fuzz/fuzz_support.hpp"
#include "geo/fleet.hpp"
#include "geo/route.hpp"
#include "server/io/fleet_json.hpp"
#include "server/io/instance_json.hpp"

namespace {

using namespace sunroute;

constexpr const char* kTarget = "weather_body";

const geo::RoutingMap& routing_map() {
  static const geo::RoutingMap map = geo::prepare_routing_map(fuzz::small_map());
  return map;
}

void one_input(std::string_view text) {
  const std::vector<geo::WeatherArea> areas =
      io::read_weather(io::parse_json(text), {"", ""}, routing_map().map.time_zone);
  if (areas.empty()) return;
  geo::UtcSeconds day = std::numeric_limits<geo::UtcSeconds>::infinity();
  for (const geo::WeatherArea& area : areas)
    day = std::min(day, area.from);
  const geo::FleetGeoMap fleet = geo::fleet_map(routing_map(), day);
  for (const geo::WeatherArea& area : areas)
    (void)geo::to_weather_reports(fleet, area);
  for (const geo::WeatherArea& area : areas)
    (void)io::weather_json(area).dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run_input(kTarget, [&] { one_input(fuzz::as_text(data, size)); });
  return 0;
}
