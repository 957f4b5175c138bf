// The reachability graph (Section 3.2): which legs exist, in which order out_edges lists them,
// and a brute-force comparison over all pairs on random maps.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/graph.hpp"
#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {
namespace {

// (id, km) pairs of a place's out-edges, in the order out_edges gives them.
std::vector<std::pair<std::string, Km>> edges_of(const Graph& graph, const std::string& from) {
  std::vector<std::pair<std::string, Km>> out;
  for (const Edge& edge : graph.out_edges(index_of(graph.instance(), from)))
    out.emplace_back(graph.instance().places[edge.to].id, edge.km);
  return out;
}

std::vector<std::string> ids_of(const std::vector<std::pair<std::string, Km>>& edges) {
  std::vector<std::string> ids;
  for (const auto& edge : edges)
    ids.push_back(edge.first);
  return ids;
}

std::set<std::string> id_set(const std::vector<std::pair<std::string, Km>>& edges) {
  const std::vector<std::string> ids = ids_of(edges);
  return {ids.begin(), ids.end()};
}

// The showcase map of test_algorithms.cpp, 0.08 km cells:
//   S(0, 0)  P(0.72, 0)  M(1.2, 0.64)  Q(1.68, 0)  D(2.4, 0)
// Legs: S-P 0.72, P-Q 0.96, Q-D 0.72, P-M 0.8, M-Q 0.8, S-M 1.36 (15-8-17 cells), M-D 1.36.
// Too long: S-Q 1.68, P-D 1.68, S-D 2.4.
Instance showcase() {
  return showcase_map();
}

TEST_CASE("ascii_map places letters at column and row times the cell size", "[graph][ascii]") {
  const Instance instance = showcase();
  REQUIRE(instance.places.size() == 5);
  const Place& m = instance.places[index_of(instance, "M")];
  CHECK(m.x_km == Approx(1.2));
  CHECK(m.y_km == Approx(0.64));
  CHECK(m.rho == 0.5);
  const Place& d = instance.places[index_of(instance, "D")];
  CHECK(d.x_km == Approx(2.4));
  CHECK(d.y_km == 0.0);
  CHECK(instance.source == index_of(instance, "S"));
  CHECK(instance.target == index_of(instance, "D"));
  CHECK_THROWS(ascii_map({"S.X.D"}, 1.0, {{'S', 1.0}, {'D', 1.0}}, 'S', 'D'));  // X has no rho
  CHECK_THROWS(ascii_map({"S.#.D"}, 1.0, {{'S', 1.0}, {'D', 1.0}}, 'S', 'D'));
  CHECK_THROWS(ascii_map({"S...."}, 1.0, {{'S', 1.0}, {'D', 1.0}}, 'S', 'D'));  // no target
}

TEST_CASE("edges stop at the range, sorted by distance", "[graph]") {
  Instance instance = showcase();
  instance.monotone = true;
  const Graph graph(instance);
  using Edges = std::vector<std::pair<std::string, Km>>;
  // Monotone along S->D (the x axis): every leg goes east or straight north/south.
  CHECK(ids_of(edges_of(graph, "S")) == std::vector<std::string>{"P", "M"});
  CHECK(ids_of(edges_of(graph, "P")) == std::vector<std::string>{"M", "Q"});  // 0.8 < 0.96
  CHECK(ids_of(edges_of(graph, "M")) == std::vector<std::string>{"Q", "D"});  // 0.8 < 1.36
  CHECK(ids_of(edges_of(graph, "Q")) == std::vector<std::string>{"D"});
  CHECK(edges_of(graph, "D").empty());
  const Edges from_s = edges_of(graph, "S");
  CHECK(from_s[0].second == Approx(0.72));
  CHECK(from_s[1].second == Approx(1.36));
  const Edges from_p = edges_of(graph, "P");
  CHECK(from_p[0].second == Approx(0.8));
  CHECK(from_p[1].second == Approx(0.96));
  const PlaceIndex s = index_of(instance, "S"), q = index_of(instance, "Q"),
                   p = index_of(instance, "P"), d = index_of(instance, "D");
  CHECK_FALSE(graph.is_edge(s, q));  // 1.68 km
  CHECK_FALSE(graph.is_edge(p, d));  // 1.68 km
  CHECK_FALSE(graph.is_edge(s, s));
  CHECK(graph.distance(s, d) == Approx(2.4));
}

TEST_CASE("without monotone, every leg within range goes both ways", "[graph]") {
  Instance instance = showcase();
  instance.monotone = false;
  const Graph graph(instance);
  CHECK(ids_of(edges_of(graph, "S")) == std::vector<std::string>{"P", "M"});
  CHECK(ids_of(edges_of(graph, "P")) == std::vector<std::string>{"S", "M", "Q"});  // .72 .8 .96
  // M-P and M-Q are both 0.8 km, M-S and M-D both 1.36 km (up to rounding), so only the set.
  CHECK(id_set(edges_of(graph, "M")) == std::set<std::string>{"P", "Q", "S", "D"});
  CHECK(ids_of(edges_of(graph, "Q")) == std::vector<std::string>{"D", "M", "P"});
  CHECK(ids_of(edges_of(graph, "D")) == std::vector<std::string>{"Q", "M"});
}

TEST_CASE("the reserve shrinks the usable range", "[graph]") {
  Instance instance = showcase();
  instance.monotone = true;
  instance.uav.reserve = 0.1;  // usable range 0.9 * 1.5 = 1.35 km: S-M and M-D (1.36) drop out
  const Graph graph(instance);
  CHECK(ids_of(edges_of(graph, "S")) == std::vector<std::string>{"P"});
  CHECK(ids_of(edges_of(graph, "M")) == std::vector<std::string>{"Q"});
  CHECK(ids_of(edges_of(graph, "P")) == std::vector<std::string>{"M", "Q"});
  instance.uav.reserve = 0.09;  // usable 1.365 km: 1.36 is back in
  const Graph wider(instance);
  CHECK(ids_of(edges_of(wider, "S")) == std::vector<std::string>{"P", "M"});
}

TEST_CASE("a leg of exactly the range is an edge, a longer one is not", "[graph]") {
  // 0.5 km cells: A(0) B(1.5) C(2.5). A-B = 1.5 exactly, A-C 2.5, B-C 1.0.
  const Instance instance =
      ascii_map({"A..B.C"}, 0.5, {{'A', 1.0}, {'B', 1.0}, {'C', 1.0}}, 'A', 'C');
  const Graph graph(instance);
  CHECK(ids_of(edges_of(graph, "A")) == std::vector<std::string>{"B"});
  CHECK(ids_of(edges_of(graph, "B")) == std::vector<std::string>{"C", "A"});
  CHECK(ids_of(edges_of(graph, "C")) == std::vector<std::string>{"B"});
}

TEST_CASE("monotone forbids only backward legs along a diagonal axis", "[graph]") {
  // 0.3 km cells, axis S(0,0) -> D(0.9,0.9). B(0.3,0.6) and C(0.6,0.3) lie at the same position
  // along the axis (0.9/sqrt 2), so B-C is perpendicular to it and allowed both ways; nothing
  // leads back to S, and nothing leaves D. S-D is 1.27 km, within range.
  Instance instance = ascii_map(
      {
          "...D",
          ".B..",
          "..C.",
          "S...",
      },
      0.3, {{'S', 1.0}, {'B', 1.0}, {'C', 1.0}, {'D', 1.0}}, 'S', 'D');
  instance.monotone = true;
  const Graph graph(instance);
  // B and C are both 0.3*sqrt(5) = 0.671 km from S, ties broken by index (B is drawn first).
  CHECK(ids_of(edges_of(graph, "S")) == std::vector<std::string>{"B", "C", "D"});
  CHECK(ids_of(edges_of(graph, "B")) == std::vector<std::string>{"C", "D"});  // .424 < .671
  CHECK(ids_of(edges_of(graph, "C")) == std::vector<std::string>{"B", "D"});
  CHECK(edges_of(graph, "D").empty());
  const PlaceIndex s = index_of(instance, "S"), b = index_of(instance, "B"),
                   c = index_of(instance, "C");
  CHECK(graph.is_edge(b, c));
  CHECK(graph.is_edge(c, b));
  CHECK_FALSE(graph.is_edge(b, s));
  CHECK(graph.is_edge(s, b));
  instance.monotone = false;
  const Graph free_graph(instance);
  CHECK(id_set(edges_of(free_graph, "B")) == std::set<std::string>{"C", "S", "D"});
  CHECK(id_set(edges_of(free_graph, "D")) == std::set<std::string>{"B", "C", "S"});
}

// Out-edges by brute force over all places: the definition of Section 3.2, written out.
std::vector<Edge> brute_force_edges(const Instance& instance, PlaceIndex from) {
  const Km range = (1.0 - instance.uav.reserve) * instance.uav.max_range_km;
  const Place& s = instance.places[instance.source];
  const Place& t = instance.places[instance.target];
  const Place& a = instance.places[from];
  std::vector<Edge> out;
  for (PlaceIndex to = 0; to < instance.places.size(); ++to) {
    if (to == from) continue;
    const Place& b = instance.places[to];
    const Km km = std::hypot(b.x_km - a.x_km, b.y_km - a.y_km);
    if (km > range + kEpsilon) continue;  // the graph's documented slack
    const double along =
        (b.x_km - a.x_km) * (t.x_km - s.x_km) + (b.y_km - a.y_km) * (t.y_km - s.y_km);
    if (instance.monotone && along < 0) continue;
    out.push_back({to, km});
  }
  std::sort(out.begin(), out.end(),
            [](const Edge& x, const Edge& y) { return x.km != y.km ? x.km < y.km : x.to < y.to; });
  return out;
}

// 300 places in a 10 x 10 km square straddling the origin (negative cells too), or on a
// 0.25 km lattice: exact coordinates, so legs of exactly the range, places on cell borders,
// repeated places and ties along the axis, with the source and the target on one row so that
// positions along the axis are exact too.
Instance random_map(std::mt19937_64& bits, bool lattice) {
  Instance instance;
  const auto coordinate = [&] {
    return lattice ? 0.25 * static_cast<double>(bits() % 41) - 5 : uniform(bits, -5, 5);
  };
  for (int i = 0; i < 300; ++i) {
    const double x = coordinate(), y = coordinate();
    instance.places.push_back({"p" + std::to_string(i), x, y, uniform(bits, 0.1, 1)});
  }
  instance.source = static_cast<PlaceIndex>(bits() % 300);
  instance.target = static_cast<PlaceIndex>((instance.source + 1 + bits() % 299) % 300);
  if (lattice) {
    const Place& s = instance.places[instance.source];
    Place& t = instance.places[instance.target];
    t.y_km = s.y_km;
    if (t.x_km == s.x_km) t.x_km += 0.25;
  }
  return instance;
}

TEST_CASE("out_edges equals brute force over all pairs on random maps", "[graph][random]") {
  std::mt19937_64 bits(20220517);
  int configurations = 0;
  std::size_t edges_seen = 0;
  for (const Km range : {0.3, 0.75, 1.5, 2.6}) {
    for (const Energy reserve : {0.0, 0.25}) {
      for (const bool monotone : {false, true}) {
        for (const bool lattice : {false, true}) {
          Instance instance = random_map(bits, lattice);
          instance.uav.max_range_km = range;
          instance.uav.reserve = reserve;
          instance.monotone = monotone;
          const Graph graph(instance);
          ++configurations;
          for (PlaceIndex from = 0; from < graph.size(); ++from) {
            const std::vector<Edge> expected = brute_force_edges(instance, from);
            const auto actual = graph.out_edges(from);
            INFO("range " << range << ", reserve " << reserve << ", monotone " << monotone
                          << ", lattice " << lattice << ", place " << from);
            REQUIRE(actual.size() == expected.size());
            for (std::size_t k = 0; k < expected.size(); ++k) {
              REQUIRE(actual[k].to == expected[k].to);
              REQUIRE(actual[k].km == Approx(expected[k].km).epsilon(1e-12));
              if (k > 0) REQUIRE(actual[k - 1].km <= actual[k].km);
            }
            REQUIRE(graph.out_edges(from).size() == expected.size());  // the cached list
            edges_seen += expected.size();
            for (PlaceIndex to = 0; to < graph.size(); ++to) {
              const bool listed = std::any_of(expected.begin(), expected.end(),
                                              [to](const Edge& e) { return e.to == to; });
              REQUIRE(graph.is_edge(from, to) == listed);
            }
          }
        }
      }
    }
  }
  CHECK(configurations == 32);
  CHECK(edges_seen > 20000);  // the maps are dense enough for the comparison to mean something
}

TEST_CASE("out_edges lists every leg is_edge accepts, also within kEpsilon of the range",
          "[graph]") {
  // is_edge accepts legs up to range + kEpsilon. A leg that long can span three grid cells
  // (cells are one range wide): A sits just below the first cell boundary, B just above the
  // second one, 1.5 + 6e-10 km apart.
  Instance instance;
  instance.places = {{"A", 1.5 - 1e-10, 0, 1.0}, {"B", 3.0 + 5e-10, 0, 1.0}};
  instance.source = 0;
  instance.target = 1;
  const Graph graph(instance);
  REQUIRE(graph.is_edge(0, 1));
  REQUIRE(graph.is_edge(1, 0));
  CHECK(graph.out_edges(0).size() == 1);
  CHECK(graph.out_edges(1).size() == 1);
}

TEST_CASE("monotone: legs exactly perpendicular to a diagonal axis go both ways", "[graph]") {
  // A 0.25 km lattice (exact binary coordinates), S(0,0) -> D(1.5,1.5). Places with the same
  // x + y are exactly side by side across the axis: neither is behind the other, so the leg
  // between them is allowed both ways (graph.hpp; the validator agrees). For example
  // A(0.25,1.5) and B(0.5,1.25).
  Instance instance;
  instance.monotone = true;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j)
      instance.places.push_back(
          {std::to_string(i) + "," + std::to_string(j), 0.25 * i, 0.25 * j, 1.0});
  instance.source = 0;   // (0,0)
  instance.target = 48;  // (1.5,1.5)
  const Graph graph(instance);
  int perpendicular = 0;
  for (PlaceIndex a = 0; a < graph.size(); ++a) {
    for (PlaceIndex b = 0; b < graph.size(); ++b) {
      const int sum_a = static_cast<int>(a / 7 + a % 7), sum_b = static_cast<int>(b / 7 + b % 7);
      if (a == b || sum_a != sum_b || graph.distance(a, b) > 1.5) continue;
      ++perpendicular;
      INFO(instance.places[a].id << " -> " << instance.places[b].id);
      CHECK(graph.is_edge(a, b));
    }
  }
  CHECK(perpendicular == 172);
}

}  // namespace
}  // namespace sunroute::test
