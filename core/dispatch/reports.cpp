// Weather and closure reports (Section 6.3): the world changes from the report on, and every
// mission it affects is re-planned from where its UAV will be.
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>
#include <string>

#include "core/constraints.hpp"

namespace sunroute::dispatch {

// Missions whose plans, from `now` on, fly through the zone or are on the ground in it while
// it is active.
bool Dispatcher::State::crosses(const MissionResult& row, const Ring& ring,
                                const TimeWindow& window, Minutes now) const {
  for (const auto* stops : {&row.outbound, &row.inbound})
    for (std::size_t k = 0; k + 1 < stops->size(); ++k) {
      const Stop& a = (*stops)[k];
      const Stop& b = (*stops)[k + 1];
      if (b.arrive_min <= now) continue;  // flown already
      if (a.depart_min < now) continue;   // in the air now: it lands first
      if (!window.meets(a.depart_min, b.arrive_min)) continue;
      const FleetPlace& pa = map.places[a.place];
      const FleetPlace& pb = map.places[b.place];
      if (segment_meets(ring, pa.x_km, pa.y_km, pb.x_km, pb.y_km)) return true;
    }
  return false;
}

bool Dispatcher::State::charges_in(const MissionResult& row, const std::vector<bool>& inside,
                                   const TimeWindow& window, Minutes now) const {
  for (const auto* stops : {&row.outbound, &row.inbound})
    for (std::size_t k = 0; k + 1 < stops->size(); ++k) {
      const Stop& s = (*stops)[k];
      if (!inside[s.place] || s.depart_min <= now || s.charge_min <= 0) continue;
      if (window.meets(s.arrive_min, s.depart_min)) return true;
    }
  return false;
}

std::vector<MissionIndex> Dispatcher::State::replan_all(const std::vector<MissionIndex>& affected,
                                                        Minutes now, RerouteReason reason,
                                                        const std::string& detail) {
  std::vector<MissionIndex> changed;
  bumped_.clear();
  const Mode mode = emergency_mode();
  auto order = affected;
  std::sort(order.begin(), order.end(),
            [this](MissionIndex a, MissionIndex b) { return before_in_rank(a, b); });
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (replan(order[i], now, mode, reason, detail)) changed.push_back(order[i]);
    report_progress("reroute", i + 1, order.size(), now);
  }
  for (MissionIndex m : settle(now))
    changed.push_back(m);
  changed.insert(changed.end(), bumped_.begin(), bumped_.end());
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

std::vector<MissionIndex> Dispatcher::State::weather(const WeatherReport& w) {
  const Minutes now = w.arrival_min;
  std::vector<bool> inside(map.places.size(), false);
  for (PlaceIndex p = 0; p < map.places.size(); ++p)
    inside[p] = inside_or_on(w.ring, map.places[p].x_km, map.places[p].y_km);
  std::vector<MissionIndex> affected;
  if (w.kind == WeatherKind::cloud) {
    // The past has charged as it did: the factor counts from the report on.
    const TimeWindow window{std::max(w.window.from_min, now), w.window.to_min};
    if (window.to_min <= window.from_min) return {};
    for (PlaceIndex p = 0; p < map.places.size(); ++p)
      if (inside[p]) world.factors[p].push_back({window, w.factor});
    clouds.push_back({w.ring, window, w.factor});
    for (MissionIndex m = 0; m < slots.size(); ++m)
      if (slots[m].placed && charges_in(slots[m].row, inside, window, now)) affected.push_back(m);
    return replan_all(affected, now, RerouteReason::cloud, "cloud report " + w.id);
  }
  world.no_fly.push_back({w.ring, w.window});
  for (MissionIndex m = 0; m < slots.size(); ++m)
    if (slots[m].placed && crosses(slots[m].row, w.ring, w.window, now)) affected.push_back(m);
  const RerouteReason reason =
      w.kind == WeatherKind::rain ? RerouteReason::rain : RerouteReason::wind;
  return replan_all(affected, now, reason, std::string(to_string(w.kind)) + " report " + w.id);
}

std::vector<MissionIndex> Dispatcher::State::closure(const ClosureReport& c) {
  const Minutes now = c.arrival_min;
  world.closed[c.place].push_back(c.window);
  std::vector<MissionIndex> affected;
  for (MissionIndex m = 0; m < slots.size(); ++m) {
    if (!slots[m].placed) continue;
    bool hit = false;
    for (const auto* stops : {&slots[m].row.outbound, &slots[m].row.inbound})
      for (std::size_t k = 0; k < stops->size() && !hit; ++k) {
        const Stop& s = (*stops)[k];
        const Minutes to = k + 1 == stops->size() ? s.arrive_min : s.depart_min;
        hit = s.place == c.place && to >= now && c.window.meets(s.arrive_min, to);
      }
    if (hit) affected.push_back(m);
  }
  return replan_all(affected, now, RerouteReason::closure,
                    "closure " + c.id + " of " + map.places[c.place].id);
}

namespace {

std::string over(std::size_t count, const std::string& what, std::size_t bound,
                 const std::string& why) {
  return std::to_string(count) + " " + what + " would be in force at once" + why +
         "; the route searches take at most " + std::to_string(bound);
}

// A cloud report's factor window as State::weather records it: from its arrival on.
TimeWindow factor_window(const WeatherReport& w) {
  return {std::max(w.window.from_min, w.arrival_min), w.window.to_min};
}

// Things reported so far, by the end of their window: sorted ends, so that "not over at t" is
// a count from a binary search.
struct Ends {
  std::vector<std::pair<Minutes, std::size_t>> items;  // (end, weight), sorted by end
  std::vector<std::size_t> after;                      // weight of items[i..]
  void add(Minutes end, std::size_t weight) { items.emplace_back(end, weight); }
  void sort() {
    std::sort(items.begin(), items.end());
    after.assign(items.size() + 1, 0);
    for (std::size_t i = items.size(); i-- > 0;)
      after[i] = after[i + 1] + items[i].second;
  }
  std::size_t over(Minutes t) const {  // the weight of the items that end after t
    const auto first =
        std::upper_bound(items.begin(), items.end(), t,
                         [](Minutes value, const std::pair<Minutes, std::size_t>& item) {
                           return value < item.first;
                         });
    return after[static_cast<std::size_t>(first - items.begin())];
  }
};

// The same for things added one by one (the reports being checked), each known in advance by its
// end: a Fenwick tree over the sorted ends.
class Added {
 public:
  explicit Added(std::vector<Minutes> ends) : ends_(std::move(ends)) {
    std::sort(ends_.begin(), ends_.end());
    ends_.erase(std::unique(ends_.begin(), ends_.end()), ends_.end());
    tree_.assign(ends_.size() + 1, 0);
  }
  void add(Minutes end, std::size_t weight) {
    total_ += weight;
    for (std::size_t i = rank(end) + 1; i < tree_.size(); i += i & (~i + 1))
      tree_[i] += weight;
  }
  std::size_t over(Minutes t) const {  // the weight of those added that end after t
    std::size_t at_or_before = 0;      // ends <= t: the first `count` keys
    const auto count =
        static_cast<std::size_t>(std::upper_bound(ends_.begin(), ends_.end(), t) - ends_.begin());
    for (std::size_t i = count; i > 0; i -= i & (~i + 1))
      at_or_before += tree_[i];
    return total_ - at_or_before;
  }

 private:
  std::size_t rank(Minutes end) const {
    return static_cast<std::size_t>(std::lower_bound(ends_.begin(), ends_.end(), end) -
                                    ends_.begin());
  }
  std::vector<Minutes> ends_;
  std::vector<std::size_t> tree_;
  std::size_t total_ = 0;
};

}  // namespace

std::optional<ReportProblem> Dispatcher::weather_problem(
    std::span<const WeatherReport> reports) const {
  const State& s = *state_;
  // What is reported so far, by the end of its window. A delivery point is in a search only as
  // its end, with at most one factor per cloud, so the factors counted are the landing places'
  // and one per cloud.
  Ends zones, vertices, factors;
  for (const NoFlyZone& z : s.world.no_fly) {
    zones.add(z.window.to_min, 1);
    vertices.add(z.window.to_min, z.ring.size());
  }
  for (PlaceIndex p = 0; p < s.map.places.size(); ++p)
    if (!s.map.places[p].destination_only)
      for (const auto& [window, factor] : s.world.factors[p])
        if (window.from_min < window.to_min) factors.add(window.to_min, 1);
  for (const State::Cloud& cloud : s.clouds)
    factors.add(cloud.window.to_min, 1);
  zones.sort();
  vertices.sort();
  factors.sort();
  // The reports' own, in order: what each adds (a cloud's factors: the landing places inside).
  std::vector<std::size_t> adds(reports.size(), 0);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const WeatherReport& r = reports[k];
    if (r.ring.size() < 3 || r.ring.size() > kMaxRingVertices)
      return ReportProblem{k, "area",
                           "the polygon has " + std::to_string(r.ring.size()) +
                               " vertices; the route searches take 3 to " +
                               std::to_string(kMaxRingVertices) + " per polygon"};
    if (r.kind != WeatherKind::cloud) continue;
    adds[k] = 1;  // its delivery-point factor
    for (PlaceIndex p = 0; p < s.map.places.size(); ++p)
      if (!s.map.places[p].destination_only &&
          inside_or_on(r.ring, s.map.places[p].x_km, s.map.places[p].y_km))
        ++adds[k];
  }
  const std::string why = " from the report's arrival on (every one not over yet counts)";
  std::vector<Minutes> ends;
  for (const WeatherReport& r : reports)
    ends.push_back(r.window.to_min);
  Added new_zones(ends), new_vertices(ends), new_factors(ends);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const WeatherReport& r = reports[k];
    if (r.kind != WeatherKind::cloud) {
      new_zones.add(r.window.to_min, 1);
      new_vertices.add(r.window.to_min, r.ring.size());
    } else if (const TimeWindow window = factor_window(r); window.from_min < window.to_min) {
      new_factors.add(r.window.to_min, adds[k]);
    }
    const Minutes t = r.arrival_min;
    const std::size_t zone_count = zones.over(t) + new_zones.over(t);
    const std::size_t vertex_count = vertices.over(t) + new_vertices.over(t);
    const std::size_t factor_count = factors.over(t) + new_factors.over(t);
    if (zone_count > kMaxZones)
      return ReportProblem{k, "window", over(zone_count, "no-fly zones", kMaxZones, why)};
    if (vertex_count > kMaxZoneVertices)
      return ReportProblem{k, "window",
                           over(vertex_count, "vertices of no-fly zones", kMaxZoneVertices, why)};
    if (factor_count > kMaxChargeFactors)
      return ReportProblem{k, "window",
                           over(factor_count, "cloud factors (landing places under a cloud)",
                                kMaxChargeFactors, why)};
  }
  return std::nullopt;
}

std::optional<ReportProblem> Dispatcher::closure_problem(
    std::span<const ClosureReport> reports) const {
  const State& s = *state_;
  constexpr std::size_t kMaxClosures = kMaxBlocks / 2;
  Ends closures;
  for (const std::vector<TimeWindow>& windows : s.world.closed)
    for (const TimeWindow& window : windows)
      if (window.from_min < window.to_min) closures.add(window.to_min, 1);
  closures.sort();
  std::vector<Minutes> ends;
  for (const ClosureReport& r : reports)
    ends.push_back(r.window.to_min);
  Added added(ends);
  for (std::size_t k = 0; k < reports.size(); ++k) {
    added.add(reports[k].window.to_min, 1);
    const Minutes t = reports[k].arrival_min;
    const std::size_t count = closures.over(t) + added.over(t);
    if (count > kMaxClosures)
      return ReportProblem{
          k, "window",
          over(count, "closures", kMaxClosures,
               " from the closure's arrival on (every closure not over yet counts; the other "
               "half of the searches' " +
                   std::to_string(kMaxBlocks) + " blocks is left to the places UAVs fill)")};
  }
  return std::nullopt;
}

}  // namespace sunroute::dispatch
