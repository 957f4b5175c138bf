#include "core/algorithms/shortest_path.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace sunroute {

std::optional<std::vector<PlaceIndex>> shortest_path(const Graph& graph, const LegCost& cost,
                                                     const CostToGo& cost_to_go, SearchStats& stats,
                                                     SearchMeter& meter) {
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
  std::uint64_t held = 0;
  meter.hold(held, graph.size() * (2 * sizeof(double) + 1));
  while (!open.empty()) {
    const PlaceIndex place = open.top().second;
    open.pop();
    if (settled[place]) continue;
    settled[place] = true;
    ++stats.expansions;
    if (place == instance.target) break;
    const auto edges = graph.out_edges(place);
    meter.hold(held, graph.size() * (2 * sizeof(double) + 1) + open.size() * sizeof(Entry));
    if (meter.out_of_time(edges.size() + 1) || meter.out_of_memory()) break;
    for (const Edge& edge : edges) {
      const double candidate = best[place] + cost(place, edge);
      if (candidate < best[edge.to]) {
        best[edge.to] = candidate;
        parent[edge.to] = place;
        open.push({candidate + cost_to_go(edge.to), edge.to});
      }
    }
  }
  meter.hold(held, 0);
  if (!settled[instance.target] || meter.stopped()) return std::nullopt;
  std::vector<PlaceIndex> path;
  for (PlaceIndex p = instance.target; p != kNone; p = parent[p])
    path.push_back(p);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace sunroute
