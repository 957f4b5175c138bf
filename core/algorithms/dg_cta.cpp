// Algorithm 3 (DG-CTA, Section 5.3): Algorithm 1 with peak efficiencies on a path reduced to the
// places where it charges, then Operation 5.4 on each adjacent pair of charging stops of mixed
// type, evaluating the candidate departure times exactly with schedule_route.
#include "core/algorithms/dg_cta.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

#include "core/algorithms/algorithms.hpp"
#include "core/algorithms/common.hpp"
#include "core/constraints.hpp"
#include "core/schedule.hpp"

namespace sunroute {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr Minutes kDay = KaplanisCharging::kDay;
constexpr Minutes kDaylight = KaplanisCharging::kDaylight;
// A candidate replaces the current plan only when it is faster by more than rounding, so that
// equal plans do not flip on the last bit.
constexpr Minutes kImprovementMin = 1e-9;

// Where Algorithm 1 charges at all under `levels`, in its own static view: the level asked for
// exceeds the battery on landing. (Under a dynamic model a stop can also gain energy while waiting
// for the morning; that is the schedule's doing, not Algorithm 1's, so it does not count here.)
std::vector<bool> charging_stops(const Graph& graph, std::span<const PlaceIndex> path,
                                 std::span<const Energy> levels) {
  const Uav& uav = graph.instance().uav;
  std::vector<bool> charges(path.size(), false);
  Energy energy = graph.instance().start_energy;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (levels[i] > energy + kEpsilon) {
      charges[i] = true;
      energy = levels[i];
    }
    energy -= uav.flight_energy(graph.distance(path[i], path[i + 1]));
  }
  return charges;
}

// Algorithm 3 step 1, "find all stayed nodes in path P_k as a new path P'_k": drop the places
// where Algorithm 1 charges nothing and fly straight past them. A straight leg is never longer
// than the legs it replaces (and, under monotone, still forward), so the reduced path stays
// feasible. The levels are recomputed on the shorter path, which can leave another place charging
// nothing (its landing battery grew), so this repeats until every intermediate place charges; each
// round drops a place, so it ends. Returns Algorithm 1's levels on the final path.
std::vector<Energy> reduce_to_stayed(const Graph& graph, std::vector<PlaceIndex>& path) {
  for (;;) {
    std::vector<Energy> levels = cta_levels(graph, path);
    const std::vector<bool> charges = charging_stops(graph, path, levels);
    std::vector<PlaceIndex> kept;
    for (std::size_t i = 0; i < path.size(); ++i)
      if (i == 0 || i + 1 == path.size() || charges[i]) kept.push_back(path[i]);
    if (kept.size() == path.size()) return levels;
    path = std::move(kept);
  }
}

// True where Algorithm 1 takes its "just enough" branch at path[i]: a strictly more efficient
// stop (not the target) lies ahead within one usable range along the path. Otherwise it takes the
// fill branch ("full" in Section 5.3, black bars of Fig. 9), even when the fill is capped at what
// the rest of the trip needs. Must agree with the test in cta_levels.
bool charges_just_enough(const Graph& graph, std::span<const PlaceIndex> path,
                         std::span<const Km> along, std::size_t i) {
  const Instance& instance = graph.instance();
  const std::size_t last = path.size() - 1;
  for (std::size_t j = i + 1;
       j < last && along[j] - along[i] <= instance.uav.usable_range_km() + kEpsilon; ++j)
    if (instance.places[path[j]].rho > instance.places[path[i]].rho) return true;
  return false;
}

}  // namespace

std::vector<Minutes> equal_rate_departures(Efficiency rho_here, Efficiency rho_next, Minutes flight,
                                           Minutes lo, Minutes hi) {
  std::vector<Minutes> times;
  const double phi = kPi * flight / kDaylight;
  // A zero-length leg has no singular point (the rates are equal everywhere or nowhere), and a
  // leg of a whole daylight or more cannot land in the same daylight.
  if (!(rho_here > 0) || !(rho_next > 0) || !(phi > 0) || !(phi < kPi)) return times;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo) return times;
  // theta is in (-pi/2, pi/2), so cos(theta) > 0 and the equality forces cos(theta + phi) > 0:
  // the landing lies in the same daylight, where the cosine formula is the rate.
  const double theta = std::atan((std::cos(phi) - rho_here / rho_next) / std::sin(phi));
  const Minutes in_day = 360 + kDaylight / kPi * theta;
  for (double day = std::floor(lo / kDay); day <= std::floor(hi / kDay); ++day) {
    const Minutes t = day * kDay + in_day;
    if (t >= lo && t <= hi) times.push_back(t);
  }
  return times;
}

Plan dg_cta_on_path(const Graph& graph, const ChargingModel& charging,
                    std::vector<PlaceIndex> path) {
  if (path.empty()) return finish(graph, charging, {}, {}, {});  // schedule_route says why
  const Uav& uav = graph.instance().uav;
  // Algorithm 1 on the path as given. A path it cannot fly (a leg beyond the battery) cannot be
  // reduced meaningfully: report its reason. Under blocks and no-fly zones its schedule can also
  // fail where the reduced path, with other landing times, still flies: then the reduced path is
  // tried before giving up.
  Plan cta = finish(graph, charging, path, cta_levels(graph, path), {});
  if (cta.status != Status::ok && !has_time_windows(graph.instance())) return cta;
  std::vector<Energy> levels = reduce_to_stayed(graph, path);

  // Section 5.3: Algorithm 1's type of every intermediate stop, fixed before any adjustment (an
  // adjustment of pair (i, i+1) changes the level at i only).
  const std::vector<Km> along = cumulative_km(graph, path);
  std::vector<bool> just_enough(path.size(), false);
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
    just_enough[i] = charges_just_enough(graph, path, along, i);

  SearchStats stats;
  Plan current = schedule_route(graph, charging, Route{path, levels});
  // The reduced path does not fly (under blocks or zones, or a straight leg longer than any
  // daylight): Algorithm 1's plan on the given path, or its reason.
  if (current.status != Status::ok) return cta;

  // Operation 5.4 on each pair (i, i+1) of intermediate stops, in order. "If the two adjacent
  // nodes were both assigned ... full ... or both ... only enough ... we could not apply any
  // changes", so only mixed pairs move. The energy charged at i and i+1 together stays constant:
  // the level leaving i+1 is kept, and the level leaving i, R'_i, moves in [R'_min, R'_max].
  for (std::size_t i = 1; i + 2 < path.size(); ++i) {
    if (just_enough[i] == just_enough[i + 1]) continue;
    const PlaceIndex place = path[i];
    const PlaceIndex next = path[i + 1];
    // Copies: `current` is replaced below. Upstream levels do not change within this pair, so the
    // landing at i is the same for every candidate.
    const Minutes arrive = current.stops[i].arrive_min;
    const Energy landed = current.stops[i].energy_in;
    const Km km = graph.distance(place, next);
    const Energy leg = uav.flight_energy(km);
    // R'_min: at least the landing level, and enough to reach i+1 with the reserve. R'_max: no more
    // than i+1 leaves with (so i+1 never has to lose energy), and a full battery.
    const Energy lowest = std::max(landed, uav.reserve + leg);
    const Energy highest = std::min(1.0, levels[i + 1] + leg);
    if (highest <= lowest + kEpsilon) continue;
    // t_i1(min) and t_i1(max): the times at which charging at i from the landing reaches them.
    // t_i1 is a monotone function of R'_i, so the interval of levels is an interval of times.
    const Minutes t_min = charging.time_to_gain(place, arrive, lowest - landed);
    const Minutes t_max = charging.time_to_gain(place, arrive, highest - landed);
    std::vector<Energy> candidates{lowest, highest};
    // The singular point of Equation 20 (Equation 21) on every day the interval overlaps. Only
    // the ratio of the peak efficiencies matters, so the model's peak rates do.
    for (const Minutes t : equal_rate_departures(
             charging.peak_rate(place), charging.peak_rate(next), uav.flight_min(km), t_min, t_max))
      candidates.push_back(
          std::clamp(landed + charging.energy_gained(place, arrive, t), lowest, highest));
    // Reading: Remarks 5.4-5.11 say which candidate wins from the signs of the rate difference;
    // we evaluate every candidate instead (exact and cheap; where the rules and the evaluation
    // disagreed, the rules would be wrong, e.g. the singular point can be a maximum, Remark 5.3).
    // The objective is the whole route's arrival at the target. With the level leaving i+1 fixed,
    // that is the paper's T_total(i,(i+1)) (the departure from i+1) pushed through a schedule that
    // is monotone in it, except when a wait for daylight at i+1 charges beyond its level; the
    // arrival is what the mission minimises, so it decides there. The current plan competes too,
    // so no pair ever makes the plan slower than Algorithm 1's on the reduced path.
    for (const Energy level : candidates) {
      std::vector<Energy> trial = levels;
      trial[i] = level;
      Plan plan = schedule_route(graph, charging, Route{path, trial});
      ++stats.expansions;
      if (plan.status == Status::ok && plan.total_min < current.total_min - kImprovementMin) {
        current = std::move(plan);
        levels = std::move(trial);
      }
    }
  }
  Plan plan = finish(graph, charging, std::move(path), std::move(levels), stats);
  // Reading: step 1 relies on Theorem 4.1 (skipping a place never hurts), which holds for static
  // charging only. Under the sun a place Algorithm 1 does not charge at can still help: reached
  // before sunset, it lets the UAV spend the night there, closer to its next stop, than at the
  // place before it (seen on about 1 in 1,300 random paths, by up to 2 minutes). Algorithm 1's plan
  // on the given path is then kept, so DG-CTA is never slower than Algorithm 1 on its input.
  if (cta.status == Status::ok && cta.total_min < plan.total_min - kImprovementMin) {
    cta.stats = stats;
    return cta;
  }
  return plan;
}

Plan solve_dg_cta(const Graph& graph, const ChargingModel& charging) {
  const Instance& instance = graph.instance();
  if (instance.path) return dg_cta_on_path(graph, charging, *instance.path);
  SearchStats unused;  // expansions report the Operation 5.4 candidates, not the Dijkstra
  SearchMeter meter(graph);
  auto shortest = shortest_distance_path(graph, unused, meter);
  if (!shortest) return meter.stopped() ? stopped_plan(meter) : unreachable_plan(graph);
  Plan plan = dg_cta_on_path(graph, charging, std::move(*shortest));
  meter.record(plan.stats);
  return plan;
}

}  // namespace sunroute
