#pragma once
// Planning one delivery on a real map: from a store to a landing place, leaving at a real time,
// with the core's algorithms. Closures of landing places (Section 6.2) become the core's
// PlaceBlocks when the first plan meets one, so the exact solver is optimal under them; a plan
// that still meets one leaves those places out. The destination is never blocked: a closed
// destination at the arrival is reported as a warning.
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/model.hpp"
#include "core/plan.hpp"
#include "core/uav_profile.hpp"
#include "geo/clock.hpp"
#include "geo/geo_map.hpp"
#include "geo/map_instance.hpp"

namespace sunroute::geo {

struct RouteRequest {
  std::string from;  // a store id (or any place id)
  std::string to;    // a landing place id
  UtcSeconds depart = 0;
  std::string charging_model = "static";  // "static", "kaplanis" or "solar-position"
  std::string algorithm = "exact";
  Uav uav;  // made from the drone profile for the payload (core/uav_profile.hpp)
  std::string uav_profile = "paper-2022";  // the profile's id, for the answer ("inline": given)
  std::string uav_name;                    // the profile's name
  Kg payload_kg = 0;
  bool night_flight = false;
  Minutes time_step_min = 0.1;
  // Wall clock for the search, every algorithm, shared by all the rounds of one plan_route.
  double time_limit_ms = 60'000;
  std::uint64_t max_search_bytes = kDefaultSearchBytes;  // memory of one search (SearchBudget)
  int epsg = 0;  // local frame; 0 = UTM zone of the map's centroid
};

struct PlannedRoute {
  MapInstance problem;  // what the core solved (the last round, after closures)
  Plan plan;
  CoreClock clock;                    // core minutes <-> UTC
  std::vector<std::string> left_out;  // places left out because they were closed
  std::vector<std::string> warnings;  // e.g. the destination is closed at the arrival
  double runtime_ms = 0;
};

// A map made ready for routing: every store and landing place projected once into a local frame.
// Immutable once made, so requests on any thread share it: the server keeps one per map version,
// and projecting is then not part of a request (it was a tenth of a static route's time).
struct RoutingMap {
  GeoMap map;
  int epsg = 0;           // the frame of `projected`; 0 = UTM zone of the map's centroid
  MapInstance projected;  // build_instance(map, frame, Uav{}): nothing left out
  LonLat centre;          // centroid of every position: where the sun is computed
  std::unordered_map<std::string, std::size_t> place_by_id;  // index into map.places
};
RoutingMap prepare_routing_map(GeoMap map, int epsg = 0);

// The request is valid (server/io/route_request.hpp reads it at the edge: known ids, a model and
// an algorithm that fit); a request that is not is a bug, std::invalid_argument. A request whose
// epsg differs from the map's frame is projected on the fly.
PlannedRoute plan_route(const RoutingMap& map, const RouteRequest& request);
// The same for a map used once (the command line): prepares it in request.epsg.
PlannedRoute plan_route(const GeoMap& map, const RouteRequest& request);

// True when [from, to] (UTC) meets one of the place's closed intervals.
bool closed_during(const LandingPlace& place, UtcSeconds from, UtcSeconds to);

}  // namespace sunroute::geo
