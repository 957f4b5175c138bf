// Algorithm 2 (GOA with pruning) and the unpruned DFS baseline of Section 4.2: depth-first
// enumeration of simple paths, Algorithm 1 on each, and, for goa, the paper's two pruning rules.
#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/common.hpp"
#include "core/constraints.hpp"
#include "core/schedule.hpp"
#include "core/search_meter.hpp"

namespace sunroute {
namespace {

struct DfsRules {
  bool lemma_pruning;  // Lemma 4.1, as Algorithms 1 and 2 state it
  bool meft_bound;     // prune prefixes slower than the best known mission (initially W-Dij)
};

class DepthFirstSearch {
 public:
  DepthFirstSearch(const Graph& graph, const StaticCharging& charging, DfsRules rules,
                   SearchMeter& meter)
      : graph_(graph),
        instance_(graph.instance()),
        charging_(charging),
        rules_(rules),
        windows_(has_time_windows(instance_)),
        on_path_(graph.size(), false),
        children_(graph.size()),
        children_ready_(graph.size(), false),
        meter_(meter) {}

  void set_incumbent(std::vector<PlaceIndex> path, Minutes total) {
    best_path_ = std::move(path);
    best_total_ = total;
  }

  // Runs until every path is enumerated or the budget ends; returns false if the budget ended.
  bool run() {
    const SearchBudget& budget = instance_.budget;
    std::vector<std::size_t> next_child{0};
    path_.assign(1, instance_.source);
    on_path_[instance_.source] = true;
    while (!path_.empty()) {
      const PlaceIndex at = path_.back();
      const auto& children = children_of(at);
      if (next_child.back() == children.size()) {
        on_path_[at] = false;
        path_.pop_back();
        next_child.pop_back();
        continue;
      }
      const PlaceIndex child = children[next_child.back()++];
      if (on_path_[child]) continue;
      if (++stats_.expansions > budget.max_expansions) return false;
      // An extension costs Lemma 4.1's look back along the path, or Algorithm 1 on all of it.
      if (meter_.out_of_time(path_.size()) || meter_.out_of_memory()) return false;
      path_.push_back(child);
      if (child == instance_.target) {
        consider_complete_path();
        path_.pop_back();
      } else if (pruned()) {
        path_.pop_back();
      } else {
        on_path_[child] = true;
        next_child.push_back(0);
      }
    }
    return true;
  }

  const std::vector<PlaceIndex>& best_path() const { return best_path_; }
  std::uint64_t complete_paths() const { return complete_paths_; }
  const SearchStats& stats() const { return stats_; }

 private:
  // Out-neighbours in the order the DFS tries them: nearest to the target first, so that good
  // complete paths (and a tight bound) come early.
  const std::vector<PlaceIndex>& children_of(PlaceIndex place) {
    if (!children_ready_[place]) {
      const auto edges = graph_.out_edges(place);
      meter_.add_bytes(edges.size() * sizeof(PlaceIndex));
      meter_.out_of_time(edges.size());
      for (const Edge& edge : edges)
        children_[place].push_back(edge.to);
      std::sort(children_[place].begin(), children_[place].end(), [&](PlaceIndex a, PlaceIndex b) {
        return graph_.distance(a, instance_.target) < graph_.distance(b, instance_.target);
      });
      children_ready_[place] = true;
    }
    return children_[place];
  }

  Minutes cta_minutes(std::span<const PlaceIndex> path) const {
    const std::vector<Energy> levels = cta_levels(graph_, path);
    return static_route_minutes(graph_, charging_, path, levels);
  }

  // A complete path's mission time with Algorithm 1's levels. Under blocks and no-fly zones it
  // is the schedule's (which waits for them, or fails: +inf), so the path kept is one whose plan
  // honours them; the prefix bound keeps the static time, which waiting can only lengthen.
  Minutes complete_minutes(std::span<const PlaceIndex> path) const {
    if (!windows_) return cta_minutes(path);
    const std::vector<PlaceIndex> places(path.begin(), path.end());
    const Plan plan = schedule_route(graph_, charging_, Route{places, cta_levels(graph_, path)});
    return plan.status == Status::ok ? plan.total_min : std::numeric_limits<Minutes>::infinity();
  }

  void consider_complete_path() {
    ++complete_paths_;
    const Minutes total = complete_minutes(path_);
    // Algorithm 2 step 11 keeps a path whose time equals the bound; the unpruned search keeps
    // only strict improvements. Either way the best time is the same.
    const bool better = rules_.meft_bound ? total <= best_total_ : total < best_total_;
    if (better && total < std::numeric_limits<Minutes>::infinity()) set_incumbent(path_, total);
  }

  // Lemma 4.1 as Algorithms 1 and 2 state it: the new place N = path[j] is pruned when an earlier
  // place path[v], v <= j - 2, reaches N directly and N is more efficient than every place on
  // path[v..j-1]. Then the MEFT bound: the prefix's best time (N as its destination) may not
  // exceed the best mission known.
  bool pruned() const {
    const std::size_t j = path_.size() - 1;
    const PlaceIndex added = path_[j];
    if (rules_.lemma_pruning && j >= 2) {
      const Efficiency rho = instance_.places[added].rho;
      Efficiency best_between = instance_.places[path_[j - 1]].rho;
      for (std::size_t v = j - 1; v-- > 0;) {
        best_between = std::max(best_between, instance_.places[path_[v]].rho);
        if (rho <= best_between) break;  // the maximum only grows further back
        if (graph_.is_edge(path_[v], added)) return true;
      }
    }
    return rules_.meft_bound && cta_minutes(path_) > best_total_;
  }

  const Graph& graph_;
  const Instance& instance_;
  const StaticCharging& charging_;
  DfsRules rules_;
  bool windows_;  // blocks or no-fly zones: complete paths are timed by the schedule
  std::vector<PlaceIndex> path_;
  std::vector<bool> on_path_;
  std::vector<std::vector<PlaceIndex>> children_;
  std::vector<bool> children_ready_;
  std::vector<PlaceIndex> best_path_;
  Minutes best_total_ = std::numeric_limits<Minutes>::infinity();
  std::uint64_t complete_paths_ = 0;  // reached the target, flyable or not
  SearchStats stats_;
  SearchMeter& meter_;
};

Plan depth_first(const Graph& graph, const ChargingModel& charging, DfsRules rules) {
  const StaticCharging* static_charging = plain_static(charging);
  if (!static_charging)
    throw std::invalid_argument(
        "goa and goa-unpruned need the static charging model without charge factors");
  // Lemma 4.1 replaces a detour by the direct leg. Its exchange argument needs that leg to be
  // flyable whenever the detour is and the earlier landing to be as good, which a no-fly zone on
  // the leg or a block at the place reached earlier can break: under blocks and zones the lemma
  // does not prune.
  const bool windows = has_time_windows(graph.instance());
  rules.lemma_pruning = rules.lemma_pruning && !windows;
  SearchMeter meter(graph);
  DepthFirstSearch search(graph, *static_charging, rules, meter);
  Plan dijkstra;
  if (rules.meft_bound) {
    // MEFT = T_total(Dijkstra): the W-Dij plan, which is also the answer if nothing beats it.
    // Without blocks and zones a W-Dij that fails means no route at all; with them, only that its
    // schedule fails, and the search goes on without a bound.
    dijkstra = w_dij_plan(graph, charging, meter);
    if (dijkstra.status != Status::ok && !windows) return dijkstra;
    if (dijkstra.status == Status::ok) {
      std::vector<PlaceIndex> path;
      for (const Stop& stop : dijkstra.stops)
        path.push_back(stop.place);
      search.set_incumbent(std::move(path), dijkstra.total_min);
    }
  }
  const bool complete = search.run();
  if (search.best_path().empty()) {
    // Under blocks and zones the schedules of every path may fail: W-Dij's reason says why.
    if (complete && windows && search.complete_paths() > 0) {
      if (!dijkstra.reason.empty()) return dijkstra;
      Plan plan;
      plan.reason = "no path's schedule honours the blocks and no-fly zones (" +
                    std::to_string(search.complete_paths()) + " paths tried)";
      plan.stats = search.stats();
      return plan;
    }
    if (complete) return unreachable_plan(graph);
    Plan plan;
    plan.status = Status::budget_exceeded;
    plan.reason = meter.stopped() ? meter.reason() + " before any route was found"
                                  : "the search budget ran out before any route was found";
    plan.stats = search.stats();
    meter.record(plan.stats);
    return plan;
  }
  std::vector<PlaceIndex> path = search.best_path();
  std::vector<Energy> levels = cta_levels(graph, path);
  Plan plan = finish(graph, charging, std::move(path), std::move(levels), search.stats());
  // The incumbent's path is kept with Algorithm 1's levels, never slower than W-Dij's own
  // full charging without windows; with them W-Dij's plan can still be the faster (or the only)
  // one that flies.
  if (windows && dijkstra.status == Status::ok &&
      (plan.status != Status::ok || dijkstra.total_min < plan.total_min - 1e-9)) {
    dijkstra.stats = plan.stats;
    plan = std::move(dijkstra);
  }
  if (!complete) {
    std::ostringstream why;
    if (meter.stopped())
      why << meter.reason() << "; this is the best plan found";
    else
      why << "the search budget (" << graph.instance().budget.max_expansions << " expansions, "
          << graph.instance().budget.time_limit_ms << " ms) ran out; this is the best plan found";
    plan.status = Status::budget_exceeded;
    plan.reason = why.str();
  }
  meter.record(plan.stats);
  return plan;
}

}  // namespace

Plan solve_goa_unpruned(const Graph& graph, const ChargingModel& charging) {
  return depth_first(graph, charging, {.lemma_pruning = false, .meft_bound = false});
}

Plan solve_goa(const Graph& graph, const ChargingModel& charging) {
  return depth_first(graph, charging, {.lemma_pruning = true, .meft_bound = true});
}

}  // namespace sunroute
