#pragma once
// Every routing algorithm behind one signature and one table, selectable by name (as Valhalla's
// cost-model factory). Each returns the same Plan shape, timed by schedule_route.
#include <span>
#include <string_view>

#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"

namespace sunroute {

using SolveFunction = Plan (*)(const Graph& graph, const ChargingModel& charging);

struct AlgorithmInfo {
  std::string_view name;
  std::string_view summary;
  SolveFunction solve;
  // Works with the static model (Section 4). goa and goa-unpruned need it plain: charge factors
  // make its rates time-dependent, and they throw std::invalid_argument.
  bool static_charging;
  bool dynamic_charging;  // works with time-dependent models (Section 5), factored static included
};

std::span<const AlgorithmInfo> algorithms();
const AlgorithmInfo* find_algorithm(std::string_view name);  // nullptr when unknown

// Convenience for callers holding only an instance: builds the graph and charging model, runs
// the named algorithm. The instance must be valid (see the JSON reader); an unknown algorithm or
// charging model, or a problem constraint_problem finds (core/constraints.hpp), throws
// std::invalid_argument.
Plan solve(const Instance& instance, std::string_view algorithm);

}  // namespace sunroute
