// Algorithm 4 (Section 5.4): rank the simple source->target paths by the Equation 26 cost, keep the
// nop_max cheapest, schedule each with DG-CTA (Algorithm 3), and keep the fastest that is no
// slower than W-Dij (T_total(MEFT)); otherwise W-Dij's plan.
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <tuple>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/common.hpp"
#include "core/algorithms/dg_cta.hpp"
#include "core/search_meter.hpp"

namespace sunroute {
namespace {

struct Candidate {
  double cost;        // Equation 26
  std::uint64_t seq;  // DFS order: ties go to the path found first, independent of pruning
  std::vector<PlaceIndex> path;
  bool operator<(const Candidate& other) const {
    return std::tie(cost, seq) < std::tie(other.cost, other.seq);
  }
};

// Equation 26: h = 2 (gamma1 T_flight + gamma2 T_cm (T_flight - T_fm) / (rho_avg T_fm)).
// Reading: the charging term estimates the time to recharge what the trip uses beyond one battery
// (Equation 14, whose sum the paper sets to 0 when the trip needs no charging), so it is clamped at
// 0: as printed it goes negative for a trip shorter than one battery and would then rank paths
// through poor places first. A path without intermediate places charges nowhere: term 0. With a
// start battery below full "one battery" is the one it starts with: T_fm times
// start_energy in the numerator (the same ranking when it is full).
class Eq26 {
 public:
  explicit Eq26(const Instance& instance)
      : uav_(instance.uav),
        start_flight_min_(instance.start_energy * instance.uav.max_flight_min),
        gamma1_(instance.heuristic.gamma1),
        gamma2_(1.0 - instance.heuristic.gamma1) {}

  double cost(Minutes flight, double rho_sum, std::size_t intermediates) const {
    if (intermediates == 0) return 2 * gamma1_ * flight;
    return cost_at(flight, rho_sum / static_cast<double>(intermediates));
  }
  // A lower bound of the cost of every path with at least one intermediate place, at least
  // `flight` minutes of flight and intermediate efficiencies at most `best_rho`: the charging term
  // grows with the flight and shrinks with rho_avg <= best_rho (and is >= 0, so no sign flips).
  double lower_bound(Minutes flight, Efficiency best_rho) const {
    return cost_at(flight, best_rho);
  }

 private:
  double cost_at(Minutes flight, Efficiency rho_avg) const {
    const Minutes beyond = std::max(0.0, flight - start_flight_min_);
    return 2 * (gamma1_ * flight +
                gamma2_ * uav_.full_charge_min * beyond / (rho_avg * uav_.max_flight_min));
  }

  const Uav& uav_;
  Minutes start_flight_min_;  // flight minutes in the battery at the start
  double gamma1_, gamma2_;
};

// Algorithm 4 steps 1-3: depth-first generation of the simple paths, keeping the nop_max of least
// cost. A branch is cut when a lower bound of every completion exceeds the current nop_max-th
// cost; such a path could never enter the set, so the cut changes nothing but the time.
class CandidateSearch {
 public:
  CandidateSearch(const Graph& graph, SearchMeter& meter)
      : meter_(meter),
        graph_(graph),
        instance_(graph.instance()),
        cost_(instance_),
        on_path_(graph.size(), false),
        children_(graph.size()),
        children_ready_(graph.size(), false) {
    for (PlaceIndex p = 0; p < graph.size(); ++p)
      if (p != instance_.source && p != instance_.target)
        best_rho_ = std::max(best_rho_, instance_.places[p].rho);
  }

  // Returns false when the path budget or the time limit ended the enumeration.
  bool run() {
    const std::uint32_t keep = instance_.heuristic.nop_max;
    if (keep == 0) return true;
    const Uav& uav = instance_.uav;
    // The bound needs both weights >= 0 (the instance reader checks gamma1 in [0, 1]).
    const double gamma1 = instance_.heuristic.gamma1;
    const bool can_cut = gamma1 >= 0 && gamma1 <= 1;
    // The prefix: places, km flown, and the sum of the efficiencies of its intermediate places.
    std::vector<PlaceIndex> path{instance_.source};
    std::vector<Km> km{0.0};
    std::vector<double> rho_sum{0.0};
    std::vector<std::size_t> next_child{0};
    on_path_[instance_.source] = true;
    std::uint64_t extensions = 0;
    while (!path.empty()) {
      const PlaceIndex at = path.back();
      const auto& children = children_of(at);
      if (next_child.back() == children.size()) {
        on_path_[at] = false;
        path.pop_back();
        km.pop_back();
        rho_sum.pop_back();
        next_child.pop_back();
        continue;
      }
      const PlaceIndex child = children[next_child.back()++];
      if (on_path_[child]) continue;
      // Both budgets bound the enumeration: paths that never reach the target (a far target
      // on a dense map) are not counted by max_paths.
      if (++extensions > instance_.budget.max_expansions) {
        extensions_ran_out_ = true;
        return false;
      }
      if (meter_.out_of_time() || meter_.out_of_memory()) return false;
      const Km reached = km.back() + graph_.distance(at, child);
      if (child == instance_.target) {
        if (generated_ == instance_.heuristic.max_paths) return false;
        ++generated_;
        path.push_back(child);
        offer(cost_.cost(uav.flight_min(reached), rho_sum.back(), path.size() - 2), path);
        path.pop_back();
        continue;
      }
      const Minutes at_least = uav.flight_min(reached + graph_.distance(child, instance_.target));
      if (can_cut && best_.size() == keep && cuts(cost_.lower_bound(at_least, best_rho_))) continue;
      path.push_back(child);
      km.push_back(reached);
      rho_sum.push_back(rho_sum.back() + instance_.places[child].rho);
      next_child.push_back(0);
      on_path_[child] = true;
    }
    return true;
  }

  // The kept paths, cheapest first.
  std::vector<std::vector<PlaceIndex>> candidates() {
    std::vector<Candidate> sorted;
    while (!best_.empty()) {
      sorted.push_back(best_.top());
      best_.pop();
    }
    std::reverse(sorted.begin(), sorted.end());
    std::vector<std::vector<PlaceIndex>> paths;
    for (Candidate& candidate : sorted)
      paths.push_back(std::move(candidate.path));
    return paths;
  }
  std::uint64_t generated() const { return generated_; }
  bool extensions_ran_out() const { return extensions_ran_out_; }

 private:
  // Out-neighbours nearest to the target first (as goa does), so that cheap complete paths come
  // early and the cut bites soon.
  const std::vector<PlaceIndex>& children_of(PlaceIndex place) {
    if (!children_ready_[place]) {
      const auto edges = graph_.out_edges(place);
      meter_.add_bytes(edges.size() * sizeof(PlaceIndex));
      meter_.out_of_time(edges.size());
      for (const Edge& edge : edges)
        children_[place].push_back(edge.to);
      std::stable_sort(
          children_[place].begin(), children_[place].end(), [&](PlaceIndex a, PlaceIndex b) {
            return graph_.distance(a, instance_.target) < graph_.distance(b, instance_.target);
          });
      children_ready_[place] = true;
    }
    return children_[place];
  }

  // Strictly above the nop_max-th cost (with slack for the rounding of the bound's own sums): an
  // equal-cost path would lose its tie to the earlier one anyway.
  bool cuts(double bound) const {
    const double worst = best_.top().cost;
    return bound > worst + 1e-9 * std::max(1.0, std::abs(worst));
  }

  void offer(double cost, const std::vector<PlaceIndex>& path) {
    const std::uint64_t seq = generated_;
    if (best_.size() < instance_.heuristic.nop_max) {
      best_.push({cost, seq, path});
      meter_.add_bytes(path.size() * sizeof(PlaceIndex) + sizeof(Candidate));
    } else if (Candidate{cost, seq, {}} < best_.top()) {
      meter_.release_bytes(best_.top().path.size() * sizeof(PlaceIndex));
      best_.pop();
      best_.push({cost, seq, path});
      meter_.add_bytes(path.size() * sizeof(PlaceIndex));
    }
  }

  SearchMeter& meter_;
  const Graph& graph_;
  const Instance& instance_;
  Eq26 cost_;
  Efficiency best_rho_ = 0;
  std::vector<bool> on_path_;
  std::vector<std::vector<PlaceIndex>> children_;
  std::vector<bool> children_ready_;
  std::priority_queue<Candidate> best_;  // the nop_max cheapest so far, the most expensive on top
  std::uint64_t generated_ = 0;
  bool extensions_ran_out_ = false;
};

}  // namespace

Plan solve_heuristic(const Graph& graph, const ChargingModel& charging) {
  const Instance& instance = graph.instance();
  // T_total(MEFT) = T_total(Dijkstra): the W-Dij plan, also the answer if no candidate beats it.
  SearchMeter meter(graph);
  Plan best = w_dij_plan(graph, charging, meter);
  if (meter.stopped()) return best;  // budget_exceeded, with the reason
  const Minutes meft =
      best.status == Status::ok ? best.total_min : std::numeric_limits<Minutes>::infinity();
  CandidateSearch search(graph, meter);
  bool complete = search.run();
  // Algorithm 4 steps 4-9: a candidate no slower than the bound becomes the bound ("If
  // T_total(a) > T_total(MEFT), P_k is pruned. Else, T_total(MEFT) = T_total(a)").
  Minutes bound = meft;
  for (std::vector<PlaceIndex>& path : search.candidates()) {
    // Each candidate's DG-CTA schedules its path a few times over (nop_max may be 100,000).
    if (meter.out_of_time(path.size() * path.size())) {
      complete = false;
      break;
    }
    Plan plan = dg_cta_on_path(graph, charging, std::move(path));
    if (plan.status == Status::ok && plan.total_min <= bound) {
      bound = plan.total_min;
      best = std::move(plan);
    }
  }
  if (best.status == Status::no_route && search.generated() == 0 && complete)
    best = unreachable_plan(graph);
  best.stats = SearchStats{};
  best.stats.expansions = search.generated();
  if (!complete && best.status == Status::ok) {
    // Reading: like goa's budget, a cut-short enumeration is reported as budget_exceeded with the
    // best plan found. The plan is valid and never slower than W-Dij; only the candidate set may
    // differ from the one a full enumeration would rank.
    std::ostringstream why;
    why << "the candidate set is from a truncated enumeration: ";
    if (meter.stopped())
      why << meter.reason();
    else if (search.extensions_ran_out())
      why << "the extension budget (" << instance.budget.max_expansions
          << " path extensions) ran out";
    else
      why << "the path budget (" << instance.heuristic.max_paths << " paths) ran out";
    why << " after " << search.generated() << " paths; the plan is the best of W-Dij and the "
        << instance.heuristic.nop_max << " cheapest of those by Equation 26";
    best.status = Status::budget_exceeded;
    best.reason = why.str();
  } else if (!complete && best.status != Status::ok && meter.stopped()) {
    best = stopped_plan(meter);
  }
  meter.record(best.stats);
  return best;
}

}  // namespace sunroute
