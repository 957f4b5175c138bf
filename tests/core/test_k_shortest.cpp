// Yen's k shortest simple paths against a drawn map and against enumeration of every path.
#include <algorithm>
#include <catch2/catch.hpp>
#include <functional>
#include <set>

#include "core/algorithms/algorithms.hpp"
#include "core/generator.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

Km length(const Graph& graph, const std::vector<PlaceIndex>& path) {
  Km km = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    km += graph.distance(path[i - 1], path[i]);
  return km;
}

std::string ids(const Instance& instance, const std::vector<PlaceIndex>& path) {
  std::string text;
  for (PlaceIndex p : path)
    text += instance.places[p].id;
  return text;
}

}  // namespace

TEST_CASE("k shortest paths on the showcase map", "[k-shortest]") {
  // Monotone showcase: S-P-Q-D 2.40, S-M-D 2.72, S-M-Q-D and S-P-M-D 2.88, S-P-M-Q-D 3.04 km.
  Instance instance = showcase_map();
  instance.monotone = true;
  const Graph graph(instance);
  const auto paths = k_shortest_paths(graph, 10);
  REQUIRE(paths.size() == 5);
  CHECK(ids(instance, paths[0]) == "SPQD");
  CHECK(ids(instance, paths[1]) == "SMD");
  CHECK(std::set<std::string>{ids(instance, paths[2]), ids(instance, paths[3])} ==
        std::set<std::string>{"SMQD", "SPMD"});
  CHECK(ids(instance, paths[4]) == "SPMQD");
  CHECK(length(graph, paths[4]) == Approx(3.04));
  CHECK(k_shortest_paths(graph, 2).size() == 2);
}

TEST_CASE("k shortest paths equal the shortest of all simple paths", "[k-shortest][random]") {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Instance instance = paper_map({.side_km = 3.0,
                                   .landing_places = 7,
                                   .min_efficiency = 0.5,
                                   .seed = 300 + seed,
                                   .monotone = seed % 2 == 0});
    const Graph graph(instance);
    std::vector<Km> all;
    std::vector<PlaceIndex> path{instance.source};
    std::vector<bool> on(graph.size(), false);
    on[instance.source] = true;
    std::function<void()> walk = [&] {
      if (path.back() == instance.target) {
        all.push_back(length(graph, path));
        return;
      }
      for (const Edge& edge : graph.out_edges(path.back())) {
        if (on[edge.to]) continue;
        on[edge.to] = true;
        path.push_back(edge.to);
        walk();
        path.pop_back();
        on[edge.to] = false;
      }
    };
    walk();
    std::sort(all.begin(), all.end());
    const auto found = k_shortest_paths(graph, 10);
    INFO("seed " << seed << ": " << all.size() << " simple paths");
    REQUIRE(found.size() == std::min<std::size_t>(10, all.size()));
    for (std::size_t i = 0; i < found.size(); ++i) {
      CHECK(length(graph, found[i]) == Approx(all[i]));
      CHECK(found[i].front() == instance.source);
      CHECK(found[i].back() == instance.target);
    }
  }
}

}  // namespace sunroute::test
