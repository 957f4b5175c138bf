// The exact static solver: the gas station problem (Khuller, Malekian, Mestre 2011; Lin,
// Gertsch, Russell 2007) with flight time added per leg, solved by A* over battery states.
//
// Why the state space is small: some optimal plan, at every place where it charges, either fills
// up or charges just enough to land at the next place with the reserve (exchange argument; a
// place where nothing is charged can be skipped, since a straight leg is never longer, and under
// monotone it is still forward). So the UAV lands at v either with the reserve, or with
// 1 - d(u,v)/d_max after filling up at u, or, leaving the source s without charging there (a
// start battery below full), with start_energy - d(s,v)/d_max.
//
// Each place u gets an energy "ladder": the levels reserve + d(u,v)/d_max at which it can leave
// for each out-neighbour v, sorted, topped by a full battery. Climbing a rung costs the charging
// time of the energy difference; leaving from rung i flies to v_i and lands with the reserve;
// leaving from the top flies to any v and lands with 1 - d(u,v)/d_max. Landing with energy e
// enters the ladder at the lowest rung >= e. That is O(k) states and edges per place (k
// out-neighbours), O(m) for the map, instead of one edge per pair of (landing, departure).
//
// A* heuristic at (place, level): flight time of the straight line to the target plus the energy
// still missing for it charged at the best efficiency on the map. It is consistent, so the first
// time the target is settled its cost is optimal.
#include <algorithm>
#include <limits>
#include <queue>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/common.hpp"
#include "core/constraints.hpp"
#include "core/search_meter.hpp"

namespace sunroute {
namespace {

using NodeId = std::int32_t;
constexpr NodeId kNoNode = -1;

enum class Kind : std::uint8_t {
  landing,  // on the ground at `place` with battery `level`, before charging
  rung,     // charged up to `level` at `place`; rung index `rung` of its ladder
  target,   // arrived at the target
};

struct Node {
  PlaceIndex place;
  Kind kind;
  std::uint32_t rung;  // for Kind::rung: index into the ladder (== out-degree for the top)
  Energy level;
  Minutes cost;
  NodeId parent;
  bool settled;
};

class ExactSearch {
 public:
  ExactSearch(const Graph& graph, const StaticCharging& charging, SearchMeter& meter)
      : meter_(meter),
        graph_(graph),
        instance_(graph.instance()),
        uav_(instance_.uav),
        charging_(charging),
        ladder_begin_(graph.size(), kNoNode),
        reserve_landing_(graph.size(), kNoNode) {
    Efficiency best = 0;
    for (const Place& place : instance_.places)
      best = std::max(best, place.rho);
    best_minutes_per_energy_ = uav_.full_charge_min / best;
    target_node_ =
        add_node({instance_.target, Kind::target, 0, uav_.reserve, kInf, kNoNode, false});
  }

  // Returns the target node if it can be reached, kNoNode otherwise (or when the meter stopped
  // the search: its time limit or memory bound).
  NodeId run() {
    const NodeId start =
        add_node({instance_.source, Kind::landing, 0, instance_.start_energy, 0, kNoNode, false});
    start_ = start;
    push(start);
    while (!open_.empty()) {
      const auto [f, cost, id] = open_.top();
      open_.pop();
      if (nodes_[id].settled || cost > nodes_[id].cost) continue;  // stale entry
      nodes_[id].settled = true;
      ++stats_.expansions;
      // An expansion adds at most a ladder or a landing per out-edge: the work and the memory
      // grow with the degree. The node table's next doubling is asked of the meter before it
      // happens.
      const std::size_t degree = graph_.out_edges(nodes_[id].place).size();
      if (nodes_.size() + 2 * degree + 2 > nodes_.capacity()) {
        const std::size_t grown = std::max(nodes_.size() + 2 * degree + 2, 2 * nodes_.capacity());
        if (!meter_.fits((grown - nodes_.capacity()) * sizeof(Node))) return kNoNode;
        nodes_.reserve(grown);
      }
      meter_.hold(held_, nodes_.capacity() * sizeof(Node) + open_.size() * sizeof(Entry));
      if (meter_.out_of_time(1 + degree) || meter_.out_of_memory()) return kNoNode;
      switch (nodes_[id].kind) {
        case Kind::target:
          return id;
        case Kind::landing:
          expand_landing(id);
          break;
        case Kind::rung:
          expand_rung(id);
          break;
      }
    }
    return kNoNode;
  }

  const Node& node(NodeId id) const { return nodes_[static_cast<std::size_t>(id)]; }
  const SearchStats& stats() const { return stats_; }

 private:
  static constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();

  struct Entry {
    Minutes f, cost;
    NodeId id;
    bool operator>(const Entry& other) const { return f > other.f; }
  };

  NodeId add_node(Node node) {
    nodes_.push_back(node);
    return static_cast<NodeId>(nodes_.size() - 1);
  }

  Minutes cost_to_go(PlaceIndex place, Energy level) const {
    const Km km = graph_.distance(place, instance_.target);
    const Energy missing = std::max(0.0, uav_.reserve + uav_.flight_energy(km) - level);
    return uav_.flight_min(km) + missing * best_minutes_per_energy_;
  }

  void push(NodeId id) {
    const Node& n = nodes_[id];
    open_.push({n.cost + cost_to_go(n.place, n.level), n.cost, id});
  }

  void relax(NodeId id, Minutes cost, NodeId parent) {
    Node& n = nodes_[id];
    if (n.settled || cost >= n.cost) return;
    n.cost = cost;
    n.parent = parent;
    push(id);
  }

  // The ladder of `place`: one rung per out-edge at reserve + d/d_max, then the full battery.
  NodeId ladder(PlaceIndex place) {
    if (ladder_begin_[place] == kNoNode) {
      const auto edges = graph_.out_edges(place);
      ladder_begin_[place] = static_cast<NodeId>(nodes_.size());
      for (std::uint32_t i = 0; i < edges.size(); ++i) {
        const Energy level = std::min(1.0, uav_.reserve + uav_.flight_energy(edges[i].km));
        add_node({place, Kind::rung, i, level, kInf, kNoNode, false});
      }
      add_node(
          {place, Kind::rung, static_cast<std::uint32_t>(edges.size()), 1.0, kInf, kNoNode, false});
    }
    return ladder_begin_[place];
  }

  void fly(NodeId from, PlaceIndex to, Km km, NodeId landing) {
    const Minutes cost = nodes_[from].cost + uav_.flight_min(km);
    relax(to == instance_.target ? target_node_ : landing, cost, from);
  }

  NodeId reserve_landing(PlaceIndex place) {
    if (reserve_landing_[place] == kNoNode)
      reserve_landing_[place] =
          add_node({place, Kind::landing, 0, uav_.reserve, kInf, kNoNode, false});
    return reserve_landing_[place];
  }

  void expand_landing(NodeId id) {
    const PlaceIndex place = nodes_[id].place;
    const Energy level = nodes_[id].level;
    const NodeId first = ladder(place);
    const std::uint32_t rungs = static_cast<std::uint32_t>(graph_.out_edges(place).size()) + 1;
    // The lowest rung at or above the landing level (the top, 1.0, always qualifies).
    std::uint32_t lo = 0, hi = rungs - 1;
    while (lo < hi) {
      const std::uint32_t mid = (lo + hi) / 2;
      if (nodes_[first + mid].level >= level - kEpsilon)
        hi = mid;
      else
        lo = mid + 1;
    }
    const Node& rung = nodes_[first + lo];
    const Minutes charge = std::max(0.0, rung.level - level) * charging_.minutes_per_energy(place);
    relax(first + static_cast<NodeId>(lo), nodes_[id].cost + charge, id);
    // Flying on to the target without charging is the one move the ladder does not cover.
    const Km to_target = graph_.distance(place, instance_.target);
    if (graph_.is_edge(place, instance_.target) &&
        uav_.reserve + uav_.flight_energy(to_target) <= level + kEpsilon)
      fly(id, instance_.target, to_target, target_node_);
    // From the source a battery below full may also leave without charging for any
    // place it reaches: elsewhere a place that charges nothing is skipped (the straight leg is no
    // longer), but the source cannot be skipped, and its start level is on no rung.
    if (id == start_ && level < 1.0)
      for (const Edge& edge : graph_.out_edges(place)) {
        if (uav_.reserve + uav_.flight_energy(edge.km) > level + kEpsilon) break;  // sorted
        if (edge.to == instance_.target) continue;                                 // done above
        const NodeId landing = add_node(
            {edge.to, Kind::landing, 0, level - uav_.flight_energy(edge.km), kInf, kNoNode, false});
        fly(id, edge.to, edge.km, landing);
      }
  }

  void expand_rung(NodeId id) {
    const PlaceIndex place = nodes_[id].place;
    const auto edges = graph_.out_edges(place);
    const std::uint32_t rung = nodes_[id].rung;
    if (rung < edges.size()) {
      const NodeId up = id + 1;
      relax(up,
            nodes_[id].cost +
                (nodes_[up].level - nodes_[id].level) * charging_.minutes_per_energy(place),
            id);
      const Edge& edge = edges[rung];
      if (edge.to == instance_.target)
        fly(id, edge.to, edge.km, target_node_);
      else
        fly(id, edge.to, edge.km, reserve_landing(edge.to));
      return;
    }
    // Full battery: fly anywhere in range and land with 1 - d/d_max.
    for (const Edge& edge : edges) {
      if (edge.to == instance_.target) {
        fly(id, edge.to, edge.km, target_node_);
        continue;
      }
      const NodeId landing = add_node(
          {edge.to, Kind::landing, 0, 1.0 - uav_.flight_energy(edge.km), kInf, kNoNode, false});
      fly(id, edge.to, edge.km, landing);
    }
  }

  SearchMeter& meter_;
  std::uint64_t held_ = 0;  // bytes of nodes_ and open_ the meter counts
  const Graph& graph_;
  const Instance& instance_;
  const Uav& uav_;
  const StaticCharging& charging_;
  Minutes best_minutes_per_energy_ = 0;
  std::vector<Node> nodes_;
  std::vector<NodeId> ladder_begin_;
  std::vector<NodeId> reserve_landing_;
  NodeId target_node_ = kNoNode;
  NodeId start_ = kNoNode;  // the landing at the source with the start battery
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
  SearchStats stats_;
};

}  // namespace

// The gas-station search needs rates that do not change with time and plans whose timing does
// not matter: the plain static model, no blocks and no zones. Anything else, the static model
// with charge factors, blocks or no-fly zones included, is the time-dependent solver's.
Plan solve_exact(const Graph& graph, const ChargingModel& charging) {
  const StaticCharging* plain = plain_static(charging);
  if (!plain || has_time_windows(graph.instance())) return solve_exact_dynamic(graph, charging);
  return solve_exact_static(graph, *plain);
}

Plan solve_exact_static(const Graph& graph, const StaticCharging& charging) {
  SearchMeter meter(graph);
  ExactSearch search(graph, charging, meter);
  const NodeId found = search.run();
  if (found == kNoNode && meter.stopped()) {
    // A label-setting search has no route before it settles the target: nothing to answer but
    // the limit (docs/ALGORITHMS.md, "Limits of one search").
    Plan plan = stopped_plan(meter);
    plan.stats.expansions = search.stats().expansions;
    return plan;
  }
  if (found == kNoNode) return unreachable_plan(graph);

  // Walk back to the start; each landing (and the target) begins a visit, and the highest rung
  // climbed during a visit is the level the UAV leaves that place with.
  std::vector<NodeId> chain;
  for (NodeId id = found; id != kNoNode; id = search.node(id).parent)
    chain.push_back(id);
  std::reverse(chain.begin(), chain.end());
  std::vector<PlaceIndex> path;
  std::vector<Energy> levels;
  for (NodeId id : chain) {
    const Node& n = search.node(id);
    if (n.kind == Kind::rung) {
      levels.back() = std::max(levels.back(), n.level);
    } else {
      path.push_back(n.place);
      levels.push_back(n.level);
    }
  }
  SearchStats stats = search.stats();
  meter.record(stats);
  return finish(graph, charging, std::move(path), std::move(levels), stats);
}

}  // namespace sunroute
