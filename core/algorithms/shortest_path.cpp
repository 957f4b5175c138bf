#include "core/algorithms/shortest_path.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace sunroute {

std::optional<std::vector<PlaceIndex>> shortest_path(const Graph& graph, const LegCost& cost,
                                                     const CostToGo& cost_to_go,
                                                     SearchStats& stats) {
  const Instance& instance = graph.instance();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr PlaceIndex kNone = std::numeric_limits<PlaceIndex>::max();
  std::vector<double> best(graph.size(), kInf);
  std::vector<PlaceIndex> parent(graph.size(), kNone);
  std::vector<bool> settled(graph.size(), false);
  using Entry = std::pair<double, PlaceIndex>;  // (cost + cost_to_go, place)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  best[instance.source] = 0;
  open.push({cost_to_go(instance.source), instance.source});
  while (!open.empty()) {
    const PlaceIndex place = open.top().second;
    open.pop();
    if (settled[place]) continue;
    settled[place] = true;
    ++stats.expansions;
    if (place == instance.target) break;
    for (const Edge& edge : graph.out_edges(place)) {
      const double candidate = best[place] + cost(place, edge);
      if (candidate < best[edge.to]) {
        best[edge.to] = candidate;
        parent[edge.to] = place;
        open.push({candidate + cost_to_go(edge.to), edge.to});
      }
    }
  }
  if (!settled[instance.target]) return std::nullopt;
  std::vector<PlaceIndex> path;
  for (PlaceIndex p = instance.target; p != kNone; p = parent[p])
    path.push_back(p);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace sunroute
