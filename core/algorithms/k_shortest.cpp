// Yen's k shortest simple paths by flight distance, for the fixed-path comparisons of Fig. 12
// ("the ten paths with the smallest Dijkstra distance per map").
#include <algorithm>
#include <limits>
#include <queue>
#include <set>

#include "core/algorithms/algorithms.hpp"

namespace sunroute {
namespace {

struct Candidate {
  Km km;
  std::vector<PlaceIndex> path;
  bool operator<(const Candidate& other) const {
    return km != other.km ? km < other.km : path < other.path;
  }
};

// Dijkstra from `from` to the target avoiding the `banned` places and the `cut` legs.
std::vector<PlaceIndex> spur_path(const Graph& graph, PlaceIndex from,
                                  const std::vector<bool>& banned,
                                  const std::set<std::pair<PlaceIndex, PlaceIndex>>& cut) {
  const PlaceIndex target = graph.instance().target;
  constexpr Km kInf = std::numeric_limits<Km>::infinity();
  constexpr PlaceIndex kNone = std::numeric_limits<PlaceIndex>::max();
  std::vector<Km> best(graph.size(), kInf);
  std::vector<PlaceIndex> parent(graph.size(), kNone);
  using Entry = std::pair<Km, PlaceIndex>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  best[from] = 0;
  open.push({0, from});
  while (!open.empty()) {
    const auto [km, place] = open.top();
    open.pop();
    if (km > best[place]) continue;
    if (place == target) break;
    for (const Edge& edge : graph.out_edges(place)) {
      if (banned[edge.to] || cut.count({place, edge.to})) continue;
      if (km + edge.km < best[edge.to]) {
        best[edge.to] = km + edge.km;
        parent[edge.to] = place;
        open.push({best[edge.to], edge.to});
      }
    }
  }
  if (best[target] == kInf) return {};
  std::vector<PlaceIndex> path;
  for (PlaceIndex p = target; p != kNone; p = parent[p])
    path.push_back(p);
  std::reverse(path.begin(), path.end());
  return path;
}

Km length(const Graph& graph, const std::vector<PlaceIndex>& path) {
  Km km = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    km += graph.distance(path[i - 1], path[i]);
  return km;
}

}  // namespace

std::vector<std::vector<PlaceIndex>> k_shortest_paths(const Graph& graph, std::size_t k) {
  std::vector<std::vector<PlaceIndex>> found;
  std::vector<bool> banned(graph.size(), false);
  const std::vector<PlaceIndex> first = spur_path(graph, graph.instance().source, banned, {});
  if (first.empty() || k == 0) return found;
  found.push_back(first);
  std::set<Candidate> candidates;
  while (found.size() < k) {
    const std::vector<PlaceIndex>& last = found.back();
    for (std::size_t i = 0; i + 1 < last.size(); ++i) {
      const std::vector<PlaceIndex> root(last.begin(), last.begin() + static_cast<long>(i) + 1);
      // Legs that paths found so far take from this root, and the root's places, are off limits.
      std::set<std::pair<PlaceIndex, PlaceIndex>> cut;
      for (const auto& path : found)
        if (path.size() > i + 1 && std::equal(root.begin(), root.end(), path.begin()))
          cut.insert({path[i], path[i + 1]});
      std::fill(banned.begin(), banned.end(), false);
      for (std::size_t j = 0; j < i; ++j)
        banned[root[j]] = true;
      const std::vector<PlaceIndex> spur = spur_path(graph, root.back(), banned, cut);
      if (spur.empty()) continue;
      std::vector<PlaceIndex> path = root;
      path.insert(path.end(), spur.begin() + 1, spur.end());
      candidates.insert({length(graph, path), std::move(path)});
    }
    // The shortest candidate not already found.
    while (!candidates.empty() &&
           std::find(found.begin(), found.end(), candidates.begin()->path) != found.end())
      candidates.erase(candidates.begin());
    if (candidates.empty()) break;
    found.push_back(candidates.begin()->path);
    candidates.erase(candidates.begin());
  }
  return found;
}

}  // namespace sunroute
