// Fuzz target mission_body: the body of POST /api/v1/maps/{id}/missions, in the two steps of
// FleetApi::post_missions (one mission object, or {"missions": [...], "now": ISO 8601}: syntax
// with io::check_mission_syntax, then meaning with io::read_mission and geo::parse_iso8601),
// then each mission placed on a small fixed map's fleet (geo::fleet_map on the clock of the
// first release's day, geo::to_mission) as FleetService::add_missions does before it plans.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "geo/clock.hpp"
#include "geo/fleet.hpp"
#include "geo/geo_error.hpp"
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
  const std::string& zone = routing_map().map.time_zone;
  // Step one, syntax (as FleetApi::post_missions).
  if (!body.is_object())
    fail(ErrorCode::wrong_type, "the body is a mission object or {\"missions\": [...]}");
  const bool batch = body.contains("missions");
  if (batch) {
    for (const auto& [key, value] : body.items())
      if (key != "missions" && key != "now")
        fail(ErrorCode::unknown_field, "unknown field \"" + key + "\"", "/" + key);
    if (!body["missions"].is_array()) fail(ErrorCode::wrong_type, "not an array", "/missions");
    if (body.contains("now") && !body["now"].is_string())
      fail(ErrorCode::wrong_type, "\"now\" is an ISO 8601 string", "/now");
    for (std::size_t i = 0; i < body["missions"].size(); ++i)
      io::check_mission_syntax(body["missions"][i], {"", "/missions/" + std::to_string(i)}, false);
  } else {
    io::check_mission_syntax(body, {"", ""}, false);
  }
  // Step two, meaning.
  std::vector<geo::MissionSpec> missions;
  std::optional<geo::UtcSeconds> now;
  if (batch) {
    for (std::size_t i = 0; i < body["missions"].size(); ++i)
      missions.push_back(
          io::read_mission(body["missions"][i], {"", "/missions/" + std::to_string(i)}, zone));
    if (body.contains("now")) {
      try {
        now = geo::parse_iso8601(body["now"].get<std::string>(), zone);
      } catch (const geo::GeoError& error) {
        fail(ErrorCode::invalid_value, error.what(), "/now");
      }
    }
  } else {
    missions.push_back(io::read_mission(body, {"", ""}, zone));
  }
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
