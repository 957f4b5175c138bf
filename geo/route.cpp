#include "geo/route.hpp"

#include <chrono>
#include <map>
#include <stdexcept>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/error.hpp"
#include "core/graph.hpp"
#include "core/search_meter.hpp"
#include "geo/frame.hpp"

namespace sunroute::geo {

bool closed_during(const LandingPlace& place, UtcSeconds from, UtcSeconds to) {
  for (const ClosedInterval& closed : place.closed)
    if (from < closed.to_utc_s && to >= closed.from_utc_s) return true;
  return false;
}

namespace {

// The request was checked at the edge (server/io/route_request.hpp): what fails here is a bug.
const AlgorithmInfo& algorithm_for(const RouteRequest& request, bool dynamic) {
  const AlgorithmInfo* algorithm = find_algorithm(request.algorithm);
  if (!algorithm || !(dynamic ? algorithm->dynamic_charging : algorithm->static_charging))
    throw std::invalid_argument("plan_route: an unchecked algorithm \"" + request.algorithm + "\"");
  return *algorithm;
}

// The projected instance without the places in `left_out` (order kept: stores first).
MapInstance without(const MapInstance& all, const std::set<std::string>& left_out) {
  if (left_out.empty()) return all;
  MapInstance out;
  out.instance = all.instance;
  out.instance.places.clear();
  for (std::size_t i = 0; i < all.ids.size(); ++i) {
    if (left_out.count(all.ids[i])) continue;
    out.instance.places.push_back(all.instance.places[i]);
    out.ids.push_back(all.ids[i]);
    out.positions.push_back(all.positions[i]);
    out.is_store.push_back(all.is_store[i]);
    out.capacity.push_back(all.capacity[i]);
  }
  return out;
}

// Every closure of every landing place in `problem` but the destination, as PlaceBlocks on the
// core clock (the customer's own closure of the destination is a warning, not a block).
void add_closures(Instance& instance, const MapInstance& problem, const RoutingMap& routing,
                  const CoreClock& clock) {
  for (PlaceIndex p = 0; p < problem.ids.size(); ++p) {
    if (problem.is_store[p] || p == instance.target) continue;
    const auto found = routing.place_by_id.find(problem.ids[p]);
    if (found == routing.place_by_id.end()) continue;
    for (const ClosedInterval& closed : routing.map.places[found->second].closed)
      instance.blocks.push_back(
          {p, TimeWindow{clock.to_core(closed.from_utc_s), clock.to_core(closed.to_utc_s)}});
  }
}

}  // namespace

RoutingMap prepare_routing_map(GeoMap map, int epsg) {
  RoutingMap out;
  out.epsg = epsg;
  out.projected = build_instance(map, LocalFrame::cached_for_map(map, epsg), Uav{});
  out.centre = centroid_of(out.projected.positions);
  for (std::size_t i = 0; i < map.places.size(); ++i)
    out.place_by_id.emplace(map.places[i].id, i);
  out.map = std::move(map);
  return out;
}

PlannedRoute plan_route(const GeoMap& map, const RouteRequest& request) {
  return plan_route(prepare_routing_map(map, request.epsg), request);
}

PlannedRoute plan_route(const RoutingMap& routing, const RouteRequest& request) {
  if (request.epsg != routing.epsg) return plan_route(routing.map, request);
  const GeoMap& map = routing.map;
  auto landing_place = [&](const std::string& id) -> const LandingPlace* {
    const auto found = routing.place_by_id.find(id);
    return found == routing.place_by_id.end() ? nullptr : &map.places[found->second];
  };

  PlannedRoute route;
  route.clock = core_clock_for(request.depart, map.time_zone);
  std::set<std::string> left_out;
  const auto started = std::chrono::steady_clock::now();
  // Closures (Section 6.2). The first round ignores them: when its plan is on the ground nowhere
  // while closed, it is optimal under them too, and static routes keep the fast static solver.
  // Otherwise the next round gives the core every closure of every place but the destination as
  // a PlaceBlock: the exact solver is then optimal under them (it may use a place outside its
  // closure), and the paper's algorithms wait or fail as their schedules allow. Should a plan
  // still meet a closure, each further round leaves the closed places out, at most as many
  // rounds as places with closures.
  bool blocked = false;
  for (;;) {
    route.problem = without(routing.projected, left_out);
    Instance& instance = route.problem.instance;
    instance.uav = request.uav;
    const auto source = route.problem.index_of(request.from);
    const auto target = route.problem.index_of(request.to);
    if (!source || !target || *source == *target)
      throw std::invalid_argument("plan_route: unchecked ends \"" + request.from + "\", \"" +
                                  request.to + "\"");
    instance.source = *source;
    instance.target = *target;
    instance.start_min = route.clock.start_min;
    instance.charging_model = request.charging_model;
    instance.night_flight = request.night_flight;
    instance.time_step_min = request.time_step_min;
    instance.budget.time_limit_ms = request.time_limit_ms;
    instance.budget.started = started;  // one limit for every round
    instance.budget.max_bytes = request.max_search_bytes;
    if (blocked) add_closures(instance, route.problem, routing, route.clock);
    // The sun of the whole map's centroid, also when closed places are left out.
    const LonLat centre = routing.centre;
    instance.site =
        SolarSite{centre.lat, centre.lon, route.clock.origin / 60.0, route.clock.utc_offset_min};
    auto charging = make_charging_model(instance);
    if (!charging)
      throw std::invalid_argument("plan_route: an unchecked charging model \"" +
                                  request.charging_model + "\"");
    const AlgorithmInfo& algorithm = algorithm_for(request, !charging->is_static());
    const Graph graph(instance);
    route.plan = algorithm.solve(graph, *charging);
    // Out of memory with nothing to show: the request asks for more than this search may hold.
    if (route.plan.stops.empty() && route.plan.stats.memory_exceeded)
      fail(ErrorCode::search_too_big,
           search_too_big_message(instance, route.plan, "--search-memory"));

    bool replan = false;
    const auto& stops = route.plan.stops;
    for (std::size_t i = 1; i + 1 < stops.size(); ++i) {
      const std::string& id = route.problem.ids[stops[i].place];
      const LandingPlace* place = landing_place(id);
      if (!place) continue;  // a store
      if (closed_during(*place, route.clock.to_utc(stops[i].arrive_min),
                        route.clock.to_utc(stops[i].depart_min))) {
        if (blocked) left_out.insert(id);
        replan = true;
      }
    }
    if (!replan) break;
    blocked = true;
  }
  route.left_out.assign(left_out.begin(), left_out.end());
  if (route.plan.status == Status::no_route && !route.left_out.empty()) {
    std::string names;
    for (const std::string& id : route.left_out)
      names += (names.empty() ? "" : ", ") + id;
    route.plan.reason += " (left out while closed: " + names + ")";
  }
  // The customer's place closed at arrival: the delivery still lands there (it is the customer
  // who closed it), but the dispatcher is told.
  if (route.plan.status == Status::ok) {
    const LandingPlace* target = landing_place(request.to);
    const Minutes arrival = route.plan.stops.back().arrive_min;
    if (target && closed_during(*target, route.clock.to_utc(arrival), route.clock.to_utc(arrival)))
      route.warnings.push_back("the destination " + request.to + " is closed at the arrival");
  }
  route.runtime_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return route;
}

}  // namespace sunroute::geo
