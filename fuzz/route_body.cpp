// Fuzz target route_body: the body of POST /api/v1/maps/{id}/routes and .../routes/compare
// (and what `sunroute route` builds from its options), read by the functions the API uses
// (io::parse_json, io::read_route_body against a small fixed map, io::with_points for [lon, lat]
// ends), then planned under a tiny time limit with geo::plan_route and written with
// io::route_document, as Api::plan_route and Api::compare_routes do.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "fuzz/fuzz_support.hpp"
#include "geo/route.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/route_export.hpp"
#include "server/io/route_request.hpp"

namespace {

using namespace sunroute;

constexpr const char* kTarget = "route_body";

const geo::RoutingMap& routing_map() {
  static const geo::RoutingMap map = geo::prepare_routing_map(fuzz::small_map());
  return map;
}

void one_input(std::string_view text) {
  const nlohmann::json body = io::parse_json(text);
  // A body with "algorithms" is what /routes/compare takes; the others go to /routes.
  const bool compare = body.is_object() && body.contains("algorithms");
  io::RouteBody route = io::read_route_body(body, routing_map().map, {.compare = compare});
  route.request.time_limit_ms = 5;  // the server's bound is seconds; inputs must stay fast
  std::optional<geo::RoutingMap> extended;
  if (route.from_point || route.to_point)
    extended = geo::prepare_routing_map(io::with_points(routing_map().map, route));
  const geo::RoutingMap& routed = extended ? *extended : routing_map();
  const std::vector<std::string> algorithms =
      compare ? route.algorithms : std::vector<std::string>{route.request.algorithm};
  for (const std::string& algorithm : algorithms) {
    geo::RouteRequest request = route.request;
    request.algorithm = algorithm;
    const geo::PlannedRoute planned = geo::plan_route(routed, request);
    if (planned.plan.status == Status::no_route) continue;  // the API's no_route, 422
    (void)io::route_document(planned, request, routed.map).totals.dump();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::run_input(kTarget, [&] { one_input(fuzz::as_text(data, size)); });
  return 0;
}
