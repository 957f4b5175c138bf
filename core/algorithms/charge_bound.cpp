#include "core/algorithms/charge_bound.hpp"

#include <algorithm>
#include <limits>
#include <queue>

namespace sunroute {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Bytes per rung of the ladders while they are built: level and to-go (kept), the reversed moves
// (one vector per rung and up to two moves of 16 bytes, with the allocator's overhead).
constexpr std::uint64_t kBuildBytesPerRung = 2 * sizeof(double) + sizeof(std::vector<int>) + 64;
constexpr std::uint64_t kKeptBytesPerRung = 2 * sizeof(double);
// What a time-dependent exact search needs per edge of the map at least: the graph's cached
// edge, the reversed edge while distances are found, a rung while the ladders are built, and a
// label search's per-edge dominance state (time_grid_search.hpp, Column::sent and the two
// checked_ values). Labels per time step come on top and are counted as they grow.
constexpr std::uint64_t kBytesPerEdge = 2 * sizeof(Edge) + kBuildBytesPerRung + 3 * sizeof(double);

// Dijkstra from the target over reversed edges: the shortest flyable distance of every place.
// Every place's out-edges are computed here (each read of the clock covers the edges since the
// last); empty when the meter stopped it.
std::vector<Km> distances_to_target(const Graph& graph, SearchMeter& meter) {
  const std::size_t n = graph.size();
  // First count the edges (without keeping them): the graph's cache, the reversed edges, the
  // ladders and the searches' per-edge state are asked of the meter before any of it exists.
  std::uint64_t edges = 0;
  for (PlaceIndex from = 0; from < n; ++from) {
    const std::size_t count = graph.count_out_edges(from);
    edges += count;
    if (meter.out_of_time(count + 1)) return {};
  }
  const std::uint64_t reversed = edges * sizeof(Edge) + n * (sizeof(std::vector<Edge>) + 32);
  if (!meter.fits(edges * kBytesPerEdge)) return {};
  for (PlaceIndex from = 0; from < n; ++from)
    if (meter.out_of_time(graph.out_edges(from).size() + 1) || meter.out_of_memory()) return {};
  if (!meter.fits(reversed)) return {};
  meter.add_bytes(reversed);
  std::vector<std::vector<Edge>> incoming(n);
  for (PlaceIndex from = 0; from < n; ++from)
    for (const Edge& edge : graph.out_edges(from))
      incoming[edge.to].push_back({from, edge.km});
  std::vector<Km> km(n, kInf);
  using Entry = std::pair<Km, PlaceIndex>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  km[graph.instance().target] = 0;
  open.push({0, graph.instance().target});
  while (!open.empty()) {
    const auto [dist, place] = open.top();
    open.pop();
    if (dist > km[place]) continue;
    if (meter.out_of_time(incoming[place].size() + 1)) break;
    for (const Edge& edge : incoming[place])
      if (dist + edge.km < km[edge.to]) {
        km[edge.to] = dist + edge.km;
        open.push({km[edge.to], edge.to});
      }
  }
  meter.release_bytes(reversed);
  if (meter.timed_out()) return {};
  return km;
}

}  // namespace

ChargeBound::ChargeBound(const Graph& graph, const ChargingModel& charging, SearchMeter& meter)
    : graph_(graph),
      uav_(graph.instance().uav),
      km_to_target_(distances_to_target(graph, meter)),
      target_(graph.instance().target),
      meter_(meter) {
  const Instance& instance = graph.instance();
  const Uav& uav = instance.uav;
  const std::size_t n = graph.size();
  if (km_to_target_.size() != n) return;  // the meter stopped it
  // Every out-edge is a rung (and each place its top): ask for the memory before allocating it.
  std::uint64_t rungs = n;
  for (PlaceIndex v = 0; v < n; ++v)
    rungs += graph.out_edges(v).size();
  const std::uint64_t building = rungs * kBuildBytesPerRung, kept = rungs * kKeptBytesPerRung;
  if (!meter.fits(building)) return;
  meter.hold(held_, building + n * (3 * sizeof(double) + sizeof(std::size_t)));
  const PlaceIndex target = instance.target;
  double best = 0;
  for (PlaceIndex v = 0; v < n; ++v)
    best = std::max(best, charging.peak_rate(v));
  price_.resize(n);
  direct_.assign(n, kInf);
  begin_.assign(n + 1, 0);
  for (PlaceIndex v = 0; v < n; ++v) {
    price_[v] = best / charging.peak_rate(v);
    begin_[v + 1] = begin_[v] + graph.out_edges(v).size() + 1;
    if (graph.is_edge(v, target))
      direct_[v] = uav.reserve + uav.flight_energy(graph.distance(v, target));
  }
  level_.resize(begin_[n]);
  for (PlaceIndex v = 0; v < n; ++v) {
    const auto edges = graph.out_edges(v);
    for (std::size_t i = 0; i < edges.size(); ++i)
      level_[begin_[v] + i] = std::min(1.0, uav.reserve + uav.flight_energy(edges[i].km));
    level_[begin_[v + 1] - 1] = 1.0;
  }
  // The rung a landing with `energy` at w enters: the lowest at or above it.
  auto entry = [&](PlaceIndex w, Energy energy) {
    const auto first = level_.begin() + static_cast<std::ptrdiff_t>(begin_[w]);
    const auto last = level_.begin() + static_cast<std::ptrdiff_t>(begin_[w + 1]);
    return static_cast<std::size_t>(std::lower_bound(first, last - 1, energy - kEpsilon) -
                                    level_.begin());
  };
  // Reversed moves: a take-off from rung (u, j) that lands at w and enters w's rung r costs the
  // charge from the landing level up to r; climbing costs the step between rungs.
  struct Incoming {
    std::size_t from;
    double cost;
  };
  std::vector<std::vector<Incoming>> incoming(level_.size());
  to_go_.assign(level_.size(), kInf);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto reach = [&](std::size_t rung, double cost) {
    if (cost < to_go_[rung]) {
      to_go_[rung] = cost;
      open.push({cost, rung});
    }
  };
  for (PlaceIndex u = 0; u < n; ++u) {
    const auto edges = graph.out_edges(u);
    const std::size_t top = begin_[u + 1] - 1;
    for (std::size_t j = 0; j < edges.size(); ++j) {
      const PlaceIndex w = edges[j].to;
      if (w == target) {
        reach(begin_[u] + j, 0);
        reach(top, 0);
        continue;
      }
      const std::size_t low = entry(w, uav.reserve);
      incoming[low].push_back({begin_[u] + j, (level_[low] - uav.reserve) * price_[w]});
      const Energy landing = 1.0 - uav.flight_energy(edges[j].km);
      if (landing >= direct_[w] - kEpsilon) {
        reach(top, 0);
      } else {
        const std::size_t enter = entry(w, landing);
        incoming[enter].push_back({top, std::max(0.0, level_[enter] - landing) * price_[w]});
      }
    }
    // Rungs high enough to fly straight to the target need nothing more.
    for (std::size_t r = begin_[u]; r <= top; ++r)
      if (level_[r] >= direct_[u] - kEpsilon) reach(r, 0);
    if (meter.out_of_time(edges.size() + 1)) return;
  }
  while (!open.empty()) {
    const auto [cost, rung] = open.top();
    open.pop();
    if (cost > to_go_[rung]) continue;
    if (meter.out_of_time(incoming[rung].size() + 1)) return;
    for (const Incoming& move : incoming[rung])
      reach(move.from, cost + move.cost);
    // Climbing into this rung from the one below it at the same place.
    const auto place = static_cast<PlaceIndex>(
        std::upper_bound(begin_.begin(), begin_.end(), rung) - begin_.begin() - 1);
    if (rung > begin_[place])
      reach(rung - 1, cost + (level_[rung] - level_[rung - 1]) * price_[place]);
  }
  // The reversed moves go with this scope; the ladders stay for the searches.
  meter.hold(held_, kept + n * (3 * sizeof(double) + sizeof(std::size_t)));
  complete_ = true;
}

ChargeBound::~ChargeBound() {
  meter_.hold(held_, 0);
}

// Charging at `place` from `energy` and going on by the ladder: a place that charges at all leaves
// on a rung (it fills up or takes just enough for its next leg), so the lowest rung at or above
// the battery, and climbing from there, covers every such plan.
Energy ChargeBound::charging_here(PlaceIndex place, Energy energy) const {
  if (place == target_ || energy >= direct_[place] - kEpsilon) return 0;
  const auto first = level_.begin() + static_cast<std::ptrdiff_t>(begin_[place]);
  const auto last = level_.begin() + static_cast<std::ptrdiff_t>(begin_[place + 1]);
  const auto rung = std::lower_bound(first, last - 1, energy - kEpsilon);
  const std::size_t index = static_cast<std::size_t>(rung - level_.begin());
  return std::max(0.0, *rung - energy) * price_[place] + to_go_[index];
}

Energy ChargeBound::needed(PlaceIndex place, Energy energy) const {
  if (place == target_ || energy >= direct_[place] - kEpsilon) return 0;
  // Either the UAV charges here, or it leaves without charging for a neighbour and charges there
  // (leaving without charging twice in a row is never needed: the straight leg is no longer).
  Energy best = charging_here(place, energy);
  for (const Edge& edge : graph_.out_edges(place)) {
    const Energy landing = energy - uav_.flight_energy(edge.km);
    if (landing < uav_.reserve - kEpsilon) break;  // edges are sorted by length
    if (edge.to == target_ || landing >= direct_[edge.to] - kEpsilon) return 0;
    best = std::min(best, charging_here(edge.to, landing));
  }
  return best;
}

}  // namespace sunroute
