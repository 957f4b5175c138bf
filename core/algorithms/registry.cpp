#include "core/algorithms/registry.hpp"

#include <array>

#include "core/algorithms/algorithms.hpp"

namespace sunroute {
namespace {

constexpr std::array kAlgorithms{
    AlgorithmInfo{"exact", "globally optimal label-setting search (default)", solve_exact},
    AlgorithmInfo{"goa", "Algorithm 2: DFS with Lemma 4.1 pruning and the Dijkstra bound",
                  solve_goa},
    AlgorithmInfo{"goa-unpruned", "DFS over every simple path with Algorithm 1 on each",
                  solve_goa_unpruned},
    AlgorithmInfo{"cta", "Algorithm 1 on a given path (default: shortest distance)", solve_cta},
    AlgorithmInfo{"d-dij", "shortest-distance Dijkstra path, charging to full", solve_d_dij},
    AlgorithmInfo{"w-dij", "flight + recharge time Dijkstra path, charging to full", solve_w_dij},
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
  const Graph graph(instance);
  const auto charging = make_charging_model(instance);
  return find_algorithm(algorithm)->solve(graph, *charging);
}

}  // namespace sunroute
