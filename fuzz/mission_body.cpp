// Fuzz target mission_body: the body of POST /api/v1/maps/{id}/missions, read as
// FleetApi::post_missions reads it (io::read_missions_body: one mission object, or {"missions":
// [...], "now": ISO 8601}; syntax, then meaning),
// then each mission placed on a small fixed map's fleet (geo::fleet_map on the clock of the
// first release's day, geo::to_mission) as FleetService::add_missions does before it plans.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "geo/fleet.hpp"
#include "geo/route.hpp"
#include "server/io/fleet_json.hpp"
#include "server/io/instance_json.hpp"

namespace {

using namespace sunroute;
using nlohmann::json;

constexpr const char* kTarget = "mission_body";

const geo::RoutingMap& routing_map() {
  static const geo::RoutingMap map = geo::prepare_routing_map(fuzz::small_map());
  return map;
}

void one_input(std::string_view text) {
  const json body = io::parse_json(text);
  const io::MissionsBody request = io::read_missions_body(body, routing_map().map.time_zone);
  const std::vector<geo::MissionSpec>& missions = request.missions;
  const std::optional<geo::UtcSeconds>& now = request.now;
  // FleetService: no missions is invalid_value; at most 1,000 at a time (its default bound).
  if (missions.empty() || missions.size() > 1000) return;
  // The fleet's clock: the day of the first release (or of "now").
  geo::UtcSeconds day = std::numeric_limits<geo::UtcSeconds>::infinity();
  for (const geo::MissionSpec& spec : missions)
    day = std::min(day, spec.release);
  if (now) day = std::min(day, *now);
  geo::FleetGeoMap fleet = geo::fleet_map(routing_map(), day);
  for (const geo::MissionSpec& spec : missions)
    (void)geo::to_mission(fleet, spec);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run_input(kTarget, [&] { one_input(fuzz::as_text(data, size)); });
  return 0;
}
