// The sun ladder (sun_ladder.hpp; docs/ALGORITHMS.md, "The sun ladder"). Times are minutes of
// the instance clock, batteries fractions of a full one.
//
// The ladder of a place u is that of exact.cpp: rung k (k < degree) is the level reserve +
// energy(u -> v_k) for its k-th out-edge (edges sorted by length, so the rungs ascend), the top
// rung is a full battery. A rung label is the earliest time the battery at u reaches the rung's
// level; a landing label is a landing (place, time, battery). Moves:
//  - a landing charges to the lowest rung above its battery;
//  - rung k charges to rung k + 1, and takes off for v_k (landing with the reserve, or more when
//    it waited for daylight); the top takes off for every neighbour;
//  - every ground span (a landing or a rung up to the next rung) takes off, for each leg its
//    battery already covers, at the ends of the daylight runs inside it: at sunrise (when the
//    span began at night), and at the last take-off that lands by sunset (with night flight: at
//    sunset). Those are the stops that wait through a night or up to one.
// Edges are first-in-first-out (charging longer or later never ends earlier), and one label per
// rung suffices: an earlier label at the same rung has at least its battery at every later time.
// The key is an admissible bound on the arrival (A*, with re-opening when a rung gets earlier), so
// the search stops, exact, once the least key reaches the best arrival.
#include "core/algorithms/sun_ladder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <span>
#include <vector>

#include "core/schedule.hpp"
#include "core/solar_position.hpp"

namespace sunroute {
namespace {

constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();
using LabelId = std::uint32_t;
constexpr LabelId kNoLabel = std::numeric_limits<LabelId>::max();
constexpr std::uint32_t kLanding = std::numeric_limits<std::uint32_t>::max();
// Battery levels closer than this are the same rung (the levels are sums of a few doubles).
constexpr Energy kLevelTolerance = 1e-12;

struct Label {
  Minutes time;     // on the ground at `place` from then: landed, or reached the rung's level
  Energy energy;    // the battery then
  Minutes takeoff;  // a landing: when it took off from its parent's place
  LabelId parent;   // a rung: the label it charged from (same place); a landing: the label it
                    // took off from (the previous place); kNoLabel for the start
  PlaceIndex place;
  std::uint32_t rung;  // the rung's index in the ladder of `place`, or kLanding
};

class SunLadder {
 public:
  SunLadder(const Graph& graph, const ChargingModel& charging, Minutes incumbent_arrival,
            SearchMeter& meter)
      : meter_(meter),
        graph_(graph),
        instance_(graph.instance()),
        uav_(instance_.uav),
        charging_(charging),
        best_arrival_(incumbent_arrival),
        ladder_begin_(graph.size(), kUnset) {
    for (PlaceIndex p = 0; p < graph.size(); ++p) {
      best_peak_rate_ = std::max(best_peak_rate_, charging.peak_rate(p));
      to_target_[p] = graph.distance(p, instance_.target);
    }
  }
  ~SunLadder() { meter_.hold(held_, 0); }
  SunLadder(const SunLadder&) = delete;
  SunLadder& operator=(const SunLadder&) = delete;

  SunLadderResult run() {
    SunLadderResult result;
    const LabelId start = add_label(
        {instance_.start_min, instance_.start_energy, kInf, kNoLabel, instance_.source, kLanding});
    if (start != kNoLabel)
      land_at(start, first_rung_above(instance_.source, instance_.start_energy));
    // Stopped by the meter, the least key left bounds every plan not yet found.
    Minutes stopped_at = kInf;
    while (!open_.empty()) {
      const Entry entry = open_.top();
      if (entry.key >= best_arrival_) break;  // nothing left can arrive earlier: exact
      open_.pop();
      const Label label = labels_[entry.id];
      const bool landing = label.rung == kLanding;
      if (!landing && rung_best_[ladder_begin_[label.place] + label.rung] != entry.id)
        continue;  // stale
      const std::size_t degree = graph_.out_edges(label.place).size();
      if (!meter_.out_of_time(1 + degree) && !meter_.stopped()) {
        if (landing)
          expand_landing_span(entry.id);
        else
          expand_rung(entry.id);
        if (!meter_.stopped()) continue;
      }
      result.complete = false;
      stopped_at = entry.key;
      break;
    }
    result.lower_bound = std::min(stopped_at, best_arrival_);
    result.labels = labels_.size();
    if (best_ != kNoLabel) {
      result.plan = plan_of(best_);
      result.found = result.plan.status == Status::ok;
    }
    return result;
  }

 private:
  static constexpr std::size_t kUnset = std::numeric_limits<std::size_t>::max();

  struct Entry {
    Minutes key;
    LabelId id;
    bool operator>(const Entry& other) const { return key > other.key; }
  };

  // The battery level of rung `rung` in a ladder whose place has these out-edges.
  Energy level(std::span<const Edge> edges, std::uint32_t rung) const {
    if (rung >= edges.size()) return 1.0;
    return std::min(1.0, uav_.reserve + uav_.flight_energy(edges[rung].km));
  }
  // The battery at time t >= from of a place that had `energy` at `from` and charged since.
  Energy battery(PlaceIndex place, Minutes from, Energy energy, Minutes t) const {
    if (energy >= 1.0 || t <= from) return std::min(1.0, energy);
    return std::min(1.0, energy + charging_.energy_gained(place, from, t));
  }
  Minutes takeoff_time(Minutes t, Minutes flight) const {
    return instance_.night_flight ? t : charging_.next_daylight_flight(t, flight);
  }

  // A lower bound on the arrival from `place` at time t with `energy`: the straight line to the
  // target flown, and the energy it needs beyond the battery gathered at the best peak rate
  // (ground time; the sun is at most its peak), or, tighter in the morning, the earliest time the
  // best place could gather it from t.
  // Without night flight both happen in daylight, so the daylight they need must have passed.
  Minutes key(PlaceIndex place, Minutes t, Energy energy) const {
    const Km km = to_target_[place];
    const Energy missing = std::max(0.0, uav_.reserve + uav_.flight_energy(km) - energy);
    const Minutes busy = uav_.flight_min(km) + missing / best_peak_rate_;
    const Minutes done = instance_.night_flight ? t + busy : daylight_passed(t, busy);
    // The sun's bound costs a sine and an arcsine: not needed for a label pruned anyway.
    if (missing <= 0 || done >= best_arrival_) return done;
    return std::max(done, charging_.earliest_gain_bound(t, missing));
  }
  // The earliest time by which `minutes` of daylight have passed since t.
  Minutes daylight_passed(Minutes t, Minutes minutes) const {
    for (Daylight run = charging_.daylight_run(t); run.rise < kInf;
         run = charging_.daylight_run(run.set)) {
      const Minutes from = std::max(t, run.rise);
      if (run.set - from >= minutes) return from + minutes;
      minutes -= run.set - from;
    }
    return kInf;
  }

  LabelId add_label(const Label& label) {
    if (labels_.size() == labels_.capacity()) {
      // A first block of 64 labels a place (what dense maps take) saves the copies of doubling.
      const std::size_t grown = std::max<std::size_t>(labels_.empty() ? 64 * graph_.size() : 1024,
                                                      2 * labels_.capacity());
      if (!meter_.fits((grown - labels_.capacity()) * sizeof(Label))) return kNoLabel;
      labels_.reserve(grown);
    }
    labels_.push_back(label);
    count_memory();
    return static_cast<LabelId>(labels_.size() - 1);
  }
  void count_memory() {
    meter_.hold(held_, labels_.capacity() * sizeof(Label) +
                           rung_best_.capacity() * (sizeof(LabelId) + sizeof(Minutes)) +
                           open_.size() * sizeof(Entry) +
                           graph_.size() * (sizeof(Km) + sizeof(std::size_t)));
  }
  // The first index of the ladder of `place` in rung_best_ and rung_time_, made on first use.
  bool ensure_ladder(PlaceIndex place) {
    if (ladder_begin_[place] != kUnset) return true;
    const std::size_t rungs = graph_.out_edges(place).size() + 1;
    if (rung_best_.size() + rungs > rung_best_.capacity()) {
      const std::size_t grown = std::max(rung_best_.size() + rungs, 2 * rung_best_.capacity());
      if (!meter_.fits((grown - rung_best_.capacity()) * (sizeof(LabelId) + sizeof(Minutes))))
        return false;
      rung_best_.reserve(grown);
      rung_time_.reserve(grown);
    }
    ladder_begin_[place] = rung_best_.size();
    rung_best_.resize(rung_best_.size() + rungs, kNoLabel);
    rung_time_.resize(rung_time_.size() + rungs, kInf);
    count_memory();
    return true;
  }

  // The battery at `place` reaches rung `rung` at time t (from label `parent`).
  void reach_rung(PlaceIndex place, std::uint32_t rung, Minutes t, LabelId parent) {
    if (!(t < kInf) || !ensure_ladder(place)) return;
    const std::size_t slot = ladder_begin_[place] + rung;
    if (t >= rung_time_[slot]) return;
    // Later labels at this rung are no better: remember the time even when this one is hopeless.
    rung_time_[slot] = t;
    rung_best_[slot] = kNoLabel;
    const Energy energy = level(graph_.out_edges(place), rung);
    const Minutes bound = key(place, t, energy);
    if (bound >= best_arrival_) return;
    const LabelId id = add_label({t, energy, kInf, parent, place, rung});
    if (id == kNoLabel) return;
    rung_best_[slot] = id;
    open_.push({bound, id});
  }

  // Takes off from label `from` (at its place) for out-edge `edge` at time `takeoff`.
  void take_off(LabelId from, std::size_t edge, Minutes takeoff) {
    if (!(takeoff < kInf)) return;
    const Label label = labels_[from];
    const Edge leg = graph_.out_edges(label.place)[edge];
    const Energy on_board = battery(label.place, label.time, label.energy, takeoff);
    const Energy landing = on_board - uav_.flight_energy(leg.km);
    if (landing < uav_.reserve - kLevelTolerance) return;
    const Minutes arrival = takeoff + uav_.flight_min(leg.km);
    if (leg.to == instance_.target) {
      if (arrival < best_arrival_) {
        const LabelId id = add_label({arrival, landing, takeoff, from, leg.to, kLanding});
        if (id == kNoLabel) return;
        best_arrival_ = arrival;
        best_ = id;
      }
      return;
    }
    // A rung above the landing's battery reached no later than the landing is at least its
    // battery from then on, with the same daylight take-offs: the landing adds nothing.
    // (The key first: it needs no out-edges of the landing place, which a pruned landing would
    // otherwise make the graph compute and sort.)
    if (key(leg.to, arrival, landing) >= best_arrival_) return;
    const std::uint32_t rung = first_rung_above(leg.to, landing);
    if (ladder_begin_[leg.to] != kUnset && rung_time_[ladder_begin_[leg.to] + rung] <= arrival)
      return;
    const LabelId id = add_label({arrival, landing, takeoff, from, leg.to, kLanding});
    if (id != kNoLabel) land_at(id, rung);
  }

  // The lowest rung of `place` above `energy` (the top when none is).
  std::uint32_t first_rung_above(PlaceIndex place, Energy energy) const {
    const auto edges = graph_.out_edges(place);
    // The rungs ascend with the edges' lengths: the first rung above the battery is the first
    // edge longer than what the battery covers (then corrected for the levels' rounding).
    const Km covered = (energy + kLevelTolerance - uav_.reserve) * uav_.max_range_km;
    auto rung = static_cast<std::uint32_t>(
        std::upper_bound(edges.begin(), edges.end(), covered,
                         [](Km km, const Edge& edge) { return km < edge.km; }) -
        edges.begin());
    while (rung > 0 && level(edges, rung - 1) > energy + kLevelTolerance)
      --rung;
    while (rung < edges.size() && level(edges, rung) <= energy + kLevelTolerance)
      ++rung;
    return rung;
  }

  // A landing (or the start): charge to the lowest rung above the battery, and the ground span's
  // daylight take-offs for the legs the battery already covers. The start may also take off at
  // once (a place landed at and left without charging is skipped by a straight leg instead).
  void land_at(LabelId id, std::uint32_t rung) {
    const Label label = labels_[id];
    const auto edges = graph_.out_edges(label.place);
    if (label.parent == kNoLabel)
      for (std::uint32_t edge = 0; edge < rung; ++edge)
        take_off(id, edge, takeoff_time(label.time, uav_.flight_min(edges[edge].km)));
    charge_to(id, edges, rung);
  }

  // The time label `id` reaches rung `rung` of its place (out-edges `edges`) by charging.
  Minutes time_to_reach(const Label& label, std::span<const Edge> edges, std::uint32_t rung) const {
    const Energy to = level(edges, rung);
    return to <= label.energy + kLevelTolerance
               ? label.time
               : charging_.time_to_gain(label.place, label.time, to - label.energy);
  }

  // Label `id` charges on to rung `rung` of its place (out-edges `edges`), and its ground span
  // until then takes off at the ends of the daylight runs in it. A landing's take-offs wait in
  // the queue (expand_landing_span): taken at once, each landing they make could take off again
  // a day later, a recursion as deep as the days the search looks ahead.
  void charge_to(LabelId id, std::span<const Edge> edges, std::uint32_t rung) {
    const Label label = labels_[id];
    const Minutes reached = time_to_reach(label, edges, rung);
    reach_rung(label.place, rung, reached, id);
    if (label.rung != kLanding) {
      daylight_takeoffs(id, rung, reached, false);
    } else if (spans_daylight_end(label, edges, rung, reached)) {
      open_.push({key(label.place, label.time, label.energy), id});
      count_memory();
    }
  }

  // A landing's ground span, from the queue: its daylight take-offs, unless a rung at or above
  // its battery was reached no later meanwhile (then that rung's own take-offs cover them).
  void expand_landing_span(LabelId id) {
    const Label label = labels_[id];
    const auto edges = graph_.out_edges(label.place);
    const std::uint32_t rung = first_rung_above(label.place, label.energy);
    if (ladder_begin_[label.place] == kUnset ||
        rung_time_[ladder_begin_[label.place] + rung] < label.time)
      return;
    daylight_takeoffs(id, rung, time_to_reach(label, edges, rung), label.parent == kNoLabel);
  }

  // Whether the span of `label` until `until` reaches the end (or starts before the beginning) of
  // a daylight run, for its first `legs` legs: the common case is a span inside one run that ends
  // before its last landing, with nothing to take off.
  bool spans_daylight_end(const Label& label, std::span<const Edge> edges, std::uint32_t legs,
                          Minutes until) const {
    if (legs == 0) return false;
    const Minutes longest = uav_.flight_min(edges[legs - 1].km);
    const Daylight run = charging_.daylight_run(label.time);
    return !(run.rise <= label.time && run.set - (instance_.night_flight ? 0 : longest) >= until);
  }

  void expand_rung(LabelId id) {
    const Label label = labels_[id];
    const auto edges = graph_.out_edges(label.place);
    if (label.rung >= edges.size()) {  // full: take off for every neighbour
      for (std::size_t edge = 0; edge < edges.size(); ++edge)
        take_off(id, edge, takeoff_time(label.time, uav_.flight_min(edges[edge].km)));
      return;
    }
    take_off(id, label.rung, takeoff_time(label.time, uav_.flight_min(edges[label.rung].km)));
    charge_to(id, edges, label.rung + 1);
  }

  // The ground span of label `id` until `until` (when it reaches its next rung): for each of the
  // first `legs` out-edges (the battery covers them), the take-offs at the ends of the daylight
  // runs inside the span. `skip_first_sunrise`: the start took off at once already, which at
  // night is the first sunrise.
  void daylight_takeoffs(LabelId id, std::uint32_t legs, Minutes until, bool skip_first_sunrise) {
    const Label label = labels_[id];
    const auto edges = graph_.out_edges(label.place);
    if (!spans_daylight_end(label, edges, legs, until)) return;
    Daylight run = charging_.daylight_run(label.time);
    bool first = true;
    while (run.rise < until) {
      if (meter_.out_of_time(legs)) return;
      for (std::uint32_t edge = 0; edge < legs; ++edge) {
        const Minutes flight = uav_.flight_min(edges[edge].km);
        if (instance_.night_flight) {
          if (run.set >= label.time && run.set < until) take_off(id, edge, run.set);
          continue;
        }
        if (run.rise > label.time && !(first && skip_first_sunrise) && run.rise + flight <= run.set)
          take_off(id, edge, run.rise);
        const Minutes last = run.set - flight;
        if (last >= std::max(label.time, run.rise) && last < until) take_off(id, edge, last);
      }
      if (!(run.set < kInf)) return;
      run = charging_.daylight_run(run.set);
      first = false;
    }
  }

  // The plan of the target landing `id`, timed by schedule_route with the searched take-offs.
  Plan plan_of(LabelId id) const {
    std::vector<PlaceIndex> places{instance_.target};
    std::vector<Energy> levels{0.0};
    std::vector<Minutes> takeoffs;
    LabelId landing = id;
    while (labels_[landing].parent != kNoLabel) {
      const Label& arrived = labels_[landing];
      const Label& from = labels_[arrived.parent];
      const bool full = from.rung != kLanding && from.rung >= graph_.out_edges(from.place).size();
      places.push_back(from.place);
      levels.push_back(full ? 1.0
                            : std::min(1.0, uav_.reserve + uav_.flight_energy(graph_.distance(
                                                               from.place, arrived.place))));
      takeoffs.push_back(arrived.takeoff);
      landing = arrived.parent;
      while (labels_[landing].rung != kLanding)
        landing = labels_[landing].parent;
    }
    std::reverse(places.begin(), places.end());
    std::reverse(levels.begin(), levels.end());
    std::reverse(takeoffs.begin(), takeoffs.end());
    return schedule_route(graph_, charging_, {std::move(places), std::move(levels)}, takeoffs);
  }

  SearchMeter& meter_;
  std::uint64_t held_ = 0;
  const Graph& graph_;
  const Instance& instance_;
  const Uav& uav_;
  const ChargingModel& charging_;
  double best_peak_rate_ = 0;
  std::vector<Km> to_target_ = std::vector<Km>(graph_.size());  // straight, per place
  Minutes best_arrival_;
  LabelId best_ = kNoLabel;
  std::vector<Label> labels_;
  std::vector<std::size_t> ladder_begin_;  // per place: its rungs in the two below, or kUnset
  std::vector<LabelId> rung_best_;         // per rung: its label, or kNoLabel
  std::vector<Minutes> rung_time_;         // per rung: the earliest time it was reached
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
};

}  // namespace

bool sun_ladder_applies(const Graph& graph, const ChargingModel& charging) {
  const Instance& instance = graph.instance();
  if (!instance.blocks.empty() || !instance.no_fly.empty()) return false;
  if (dynamic_cast<const KaplanisCharging*>(&charging)) return true;
  const auto* solar = dynamic_cast<const SolarPositionCharging*>(&charging);
  return solar && solar->log_concave();
}

SunLadderResult sun_ladder_search(const Graph& graph, const ChargingModel& charging,
                                  Minutes incumbent_arrival, SearchMeter& meter) {
  SunLadder search(graph, charging, incumbent_arrival, meter);
  return search.run();
}

}  // namespace sunroute
