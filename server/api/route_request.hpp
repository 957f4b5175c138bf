#pragma once
// The body of POST /api/v1/maps/{id}/routes (and .../routes/compare), read in two steps as every
// request is: syntax (JSON, fields, types), then meaning (ids, times, ranges). Errors are
// Errors with a JSON pointer.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/geo_map.hpp"
#include "geo/route.hpp"

namespace sunroute::api {

struct RouteBody {
  geo::RouteRequest request;
  // Points given as [lon, lat] instead of ids: added to the map as ad-hoc places.
  std::optional<geo::LonLat> from_point, to_point;
  std::vector<std::string> algorithms;  // compare only
};

// `map` is the map the route is for (its time zone reads local times, its ids are checked).
// With `compare`, "algorithms" (a list of names) is required and "algorithm" is not allowed.
RouteBody read_route_body(const nlohmann::json& body, const geo::GeoMap& map, bool compare);

// The map with the body's ad-hoc points added (ids "@from" and "@to"), or `map` itself.
geo::GeoMap with_points(const geo::GeoMap& map, const RouteBody& body);

}  // namespace sunroute::api
