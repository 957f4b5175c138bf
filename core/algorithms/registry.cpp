#include "core/algorithms/registry.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "core/algorithms/algorithms.hpp"
#include "core/constraints.hpp"

namespace sunroute {
namespace {

constexpr std::array kAlgorithms{
    AlgorithmInfo{"exact", "globally optimal: label-setting search (default)", solve_exact, true,
                  true},
    AlgorithmInfo{"goa", "Algorithm 2: DFS with Lemma 4.1 pruning and the Dijkstra bound",
                  solve_goa, true, false},
    AlgorithmInfo{"goa-unpruned", "DFS over every simple path with Algorithm 1 on each",
                  solve_goa_unpruned, true, false},
    AlgorithmInfo{"heuristic", "Algorithm 4: Equation 26 candidate paths, each with DG-CTA",
                  solve_heuristic, false, true},
    AlgorithmInfo{"dg-cta", "Algorithm 3 on a given path (default: shortest distance)",
                  solve_dg_cta, false, true},
    AlgorithmInfo{"cta", "Algorithm 1 on a given path (default: shortest distance)", solve_cta,
                  true, true},
    AlgorithmInfo{"d-dij", "shortest-distance Dijkstra path, charging to full", solve_d_dij, true,
                  true},
    AlgorithmInfo{"w-dij", "flight + recharge time Dijkstra path, charging to full", solve_w_dij,
                  true, true},
};

}  // namespace

std::span<const AlgorithmInfo> algorithms() {
  return kAlgorithms;
}

const AlgorithmInfo* find_algorithm(std::string_view name) {
  for (const AlgorithmInfo& info : kAlgorithms)
    if (info.name == name) return &info;
  return nullptr;
}

Plan solve(const Instance& instance, std::string_view algorithm) {
  const AlgorithmInfo* info = find_algorithm(algorithm);
  if (!info) throw std::invalid_argument("unknown algorithm \"" + std::string(algorithm) + "\"");
  if (const auto problem = constraint_problem(instance))
    throw std::invalid_argument(problem->field + ": " + problem->message);
  const auto charging = make_charging_model(instance);
  if (!charging)
    throw std::invalid_argument("unknown charging model \"" + instance.charging_model + "\"");
  const Graph graph(instance);
  return info->solve(graph, *charging);
}

}  // namespace sunroute
