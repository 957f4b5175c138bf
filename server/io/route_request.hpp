#pragma once
// A route request (POST /api/v1/maps/{id}/routes and .../routes/compare, and `sunroute route`),
// read once at the edge in two steps: syntax (JSON, fields, types), then meaning (ids, times,
// ranges, the algorithm for the charging). What comes out is valid for geo::plan_route, which
// checks nothing again. Errors are Errors with a JSON pointer ("/depart"); the command line
// builds the same JSON from its options and names the option instead.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/uav_profile.hpp"
#include "geo/geo_map.hpp"
#include "geo/route.hpp"

namespace sunroute::io {

struct RouteBody {
  geo::RouteRequest request;
  // Points given as [lon, lat] instead of ids: added to the map as ad-hoc places.
  std::optional<geo::LonLat> from_point, to_point;
  std::vector<std::string> algorithms;  // compare only
};

// The stored drone profiles by id (the server's database); nothing when there is none. The
// built-in paper-2022 is found without it.
using ProfileLookup = std::function<std::optional<UavProfile>(const std::string& id)>;

// What a caller allows beyond the model's own ranges: the server bounds the work of a request.
struct RouteLimits {
  bool compare = false;  // "algorithms" (1 to 8 names) is required and "algorithm" not allowed
  Minutes min_time_step = 0.05;
  Minutes max_time_step = 10;
};

// `map` is the map the route is for (its time zone reads local times, its ids are checked).
// "uav" is a profile id (found in `profiles`, or paper-2022) or an inline profile object
// (io/uav_profile_json.hpp); "payload_kg" must be within its max_payload_kg. The request's
// "reserve" and "night_flight", when given, override the profile's defaults.
RouteBody read_route_body(const nlohmann::json& body, const geo::GeoMap& map,
                          const RouteLimits& limits = {}, const ProfileLookup& profiles = {});

// The map with the body's ad-hoc points added (ids "@from" and "@to"), or `map` itself.
geo::GeoMap with_points(const geo::GeoMap& map, const RouteBody& body);

}  // namespace sunroute::io
