#include "server/io/solve.hpp"

#include <chrono>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/search_meter.hpp"

namespace sunroute::io {

nlohmann::ordered_json run_solve(const SolveRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const Graph graph(request.instance);
  const auto charging = make_charging_model(request.instance);
  const Plan plan = find_algorithm(request.algorithm)->solve(graph, *charging);
  // Out of memory with nothing to show is the request's size, not a result (out of time with
  // nothing to show stays a result: budget_exceeded, the same request may fit another time).
  if (plan.stops.empty() && plan.stats.memory_exceeded)
    fail(ErrorCode::search_too_big,
         search_too_big_message(request.instance, plan, "--search-memory"));
  const double runtime_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return write_plan(request.instance, plan, request.algorithm, runtime_ms);
}

}  // namespace sunroute::io
