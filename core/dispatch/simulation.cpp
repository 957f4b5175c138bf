// The day simulation: one event queue for what arrives from outside (mission batches, weather
// and closure reports) and for what the plans make happen (departures, landings, deliveries,
// returns). Plans change only when something arrives; every mission's events carry the version
// of the plan they came from, and a changed plan's old events are dropped as they come up.
#include "core/dispatch/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <tuple>

#include "core/dispatch/occupancy.hpp"

namespace sunroute::dispatch {
namespace {

enum class Source { closure, weather, missions, plan };
constexpr std::uint64_t kAlways = std::numeric_limits<std::uint64_t>::max();  // never stale

struct Queued {
  Minutes t;
  int order;  // at one time: reports before mission batches before plan events
  std::uint64_t seq;
  Source source;
  std::size_t index;  // closure, weather, batch or mission index
  std::uint64_t version = 0;
  SimEvent event;
  bool operator>(const Queued& other) const {
    return std::tie(t, order, seq) > std::tie(other.t, other.order, other.seq);
  }
};

// What identifies a mission's plan, to see whether it changed.
struct Fingerprint {
  MissionStatus status;
  Minutes departure, delivery, back;
  std::size_t reroutes, stops;
  bool operator==(const Fingerprint&) const = default;
};
Fingerprint fingerprint(const MissionResult& row) {
  return {row.status,     row.departure_min,   row.delivery_min,
          row.return_min, row.reroutes.size(), row.outbound.size() + row.inbound.size()};
}

// The plan's events from `from_min` on.
std::vector<SimEvent> plan_events(const MissionResult& row, Minutes from_min) {
  std::vector<SimEvent> out;
  if (row.status != MissionStatus::planned) return out;
  auto add = [&](Minutes t, EventKind kind, PlaceIndex place) {
    if (t < from_min) return;
    SimEvent e;
    e.t_min = t;
    e.kind = kind;
    e.mission = row.mission;
    e.uav = row.uav;
    e.place = place;
    out.push_back(e);
  };
  for (std::size_t k = 0; k < row.outbound.size(); ++k) {
    const Stop& s = row.outbound[k];
    if (k > 0)
      add(s.arrive_min, k + 1 == row.outbound.size() ? EventKind::delivery : EventKind::landing,
          s.place);
    if (k + 1 < row.outbound.size()) add(s.depart_min, EventKind::departure, s.place);
  }
  for (std::size_t k = 0; k < row.inbound.size(); ++k) {
    const Stop& s = row.inbound[k];
    if (k > 0)
      add(s.arrive_min, k + 1 == row.inbound.size() ? EventKind::return_home : EventKind::landing,
          s.place);
    if (k + 1 < row.inbound.size()) add(s.depart_min, EventKind::departure, s.place);
  }
  return out;
}

UavState ground_state(const Stop& stop) {
  return stop.charge_min > 0 ? UavState::charging : UavState::waiting;
}

std::vector<UavTrack> tracks_of(const Dispatcher& dispatcher,
                                const std::vector<MissionResult>& rows) {
  const FleetMap& map = dispatcher.map();
  std::vector<UavTrack> tracks(dispatcher.uav_count());
  std::vector<std::vector<const MissionResult*>> by_uav(tracks.size());
  for (const MissionResult& row : rows)
    if (row.status == MissionStatus::planned) by_uav[row.uav].push_back(&row);
  for (UavIndex u = 0; u < tracks.size(); ++u) {
    UavTrack& track = tracks[u];
    track.uav = u;
    track.store = dispatcher.store_of(u);
    track.id = dispatcher.uav_id(u);
    const PlaceIndex home = map.stores[track.store].place;
    auto point = [&](Minutes t, PlaceIndex at, UavState state, std::optional<MissionIndex> m,
                     bool on_ground) {
      TrackPoint p;
      p.t_min = t;
      p.x_km = map.places[at].x_km;
      p.y_km = map.places[at].y_km;
      p.state = state;
      p.mission = m;
      if (on_ground) p.place = at;
      track.points.push_back(p);
    };
    auto& missions = by_uav[u];
    std::sort(missions.begin(), missions.end(), [](const MissionResult* a, const MissionResult* b) {
      return a->departure_min < b->departure_min;
    });
    point(missions.empty() ? 0.0 : std::min(0.0, missions.front()->outbound.front().arrive_min),
          home, UavState::idle, std::nullopt, true);
    for (const MissionResult* row : missions) {
      std::vector<Stop> stops = row->outbound;
      // The destination: from the delivery to the return's take-off, one stay.
      Stop stay = row->inbound.front();
      stay.arrive_min = row->outbound.back().arrive_min;
      stops.back() = stay;
      stops.insert(stops.end(), row->inbound.begin() + 1, row->inbound.end());
      for (std::size_t k = 0; k < stops.size(); ++k) {
        const Stop& s = stops[k];
        if (k + 1 == stops.size()) {
          point(s.arrive_min, s.place, UavState::idle, std::nullopt, true);
          break;
        }
        if (k > 0) {
          point(s.arrive_min, s.place, ground_state(s), row->mission, true);
          if (s.charge_min > 0 && s.wait_min > 0)
            point(s.arrive_min + s.charge_min, s.place, UavState::waiting, row->mission, true);
        } else if (s.depart_min > s.arrive_min) {
          point(s.arrive_min, s.place, UavState::waiting, row->mission, true);
        }
        point(s.depart_min, s.place, UavState::flying, row->mission, false);
      }
    }
  }
  return tracks;
}

}  // namespace

Totals totals_of(const FleetMap& map, std::span<const MissionResult> rows, std::uint32_t fleet_size,
                 std::uint32_t repair_rounds) {
  Totals totals;
  totals.missions = static_cast<std::uint32_t>(rows.size());
  totals.repair_rounds = repair_rounds;
  std::vector<Minutes> delivery;
  Minutes busy = 0, first = std::numeric_limits<Minutes>::infinity(), last = -first;
  for (const MissionResult& row : rows) {
    totals.reroutes += static_cast<std::uint32_t>(row.reroutes.size());
    if (row.status != MissionStatus::planned) {
      ++totals.undeliverable;
      continue;
    }
    ++totals.planned;
    if (row.delay_days > 0) ++totals.delayed;
    totals.total_mission_min += row.mission_min;
    totals.total_charge_min += row.charge_min;
    totals.total_waiting_min += row.waiting_min;
    delivery.push_back(row.delivery_time_min());
    busy += row.return_min - row.departure_min;
    first = std::min(first, row.release_min);
    last = std::max(last, row.return_min);
  }
  if (!delivery.empty()) {
    Minutes sum = 0;
    for (Minutes d : delivery)
      sum += d;
    totals.mean_delivery_min = sum / static_cast<double>(delivery.size());
    std::sort(delivery.begin(), delivery.end());
    const auto rank =
        static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(delivery.size())));
    totals.p95_delivery_min = delivery[std::max<std::size_t>(rank, 1) - 1];
  }
  totals.max_occupancy = max_occupancy(map, rows);
  if (fleet_size > 0 && last > first)
    totals.uav_utilisation = busy / (static_cast<double>(fleet_size) * (last - first));
  return totals;
}

SimulationResult simulate(const SimulationInput& input, const ProgressCallback& progress) {
  Dispatcher dispatcher(input.map, input.settings);
  SimulationResult result;
  if (progress) dispatcher.set_progress(progress);
  if (input.update_regions) result.region_changes = dispatcher.update_regions(0);

  // Mission batches: per day at its 06:00, or per release time.
  std::map<Minutes, std::vector<std::size_t>> batches;  // positions in input.missions
  for (std::size_t i = 0; i < input.missions.size(); ++i) {
    const Minutes release = input.missions[i].release_min;
    batches[input.lookahead == Lookahead::day ? kDayMin * std::floor(release / kDayMin) : release]
        .push_back(i);
  }
  std::vector<std::pair<Minutes, std::vector<std::size_t>>> batch_list(batches.begin(),
                                                                       batches.end());

  std::priority_queue<Queued, std::vector<Queued>, std::greater<>> queue;
  std::uint64_t seq = 0;
  for (std::size_t i = 0; i < input.closures.size(); ++i)
    queue.push({input.closures[i].arrival_min, 0, seq++, Source::closure, i, 0, {}});
  for (std::size_t i = 0; i < input.weather.size(); ++i)
    queue.push({input.weather[i].arrival_min, 0, seq++, Source::weather, i, 0, {}});
  for (std::size_t i = 0; i < batch_list.size(); ++i)
    queue.push({batch_list[i].first, 1, seq++, Source::missions, i, 0, {}});

  // Missions get their indices in input order, batch by batch.
  std::vector<std::uint64_t> version;
  std::vector<Fingerprint> seen;
  std::vector<MissionIndex> input_index;  // dispatcher index -> position in input.missions
  std::map<const Mission*, std::size_t> position;
  for (std::size_t i = 0; i < input.missions.size(); ++i)
    position[&input.missions[i]] = i;

  auto push_plan = [&](MissionIndex m, Minutes now) {
    const MissionResult& row = dispatcher.mission(m);
    for (SimEvent& e : plan_events(row, now))
      queue.push({e.t_min, 2, seq++, Source::plan, m, version[m], std::move(e)});
  };
  // After anything arrived: every mission whose plan changed gets its future events again.
  auto refresh = [&](Minutes now) {
    for (MissionIndex m = 0; m < dispatcher.mission_count(); ++m) {
      const MissionResult& row = dispatcher.mission(m);
      if (m >= seen.size()) {
        seen.push_back(fingerprint(row));
        version.push_back(0);
        push_plan(m, now);
        continue;
      }
      const Fingerprint now_print = fingerprint(row);
      if (now_print == seen[m]) continue;
      for (std::size_t r = 0; r < row.reroutes.size(); ++r)
        if (r >= seen[m].reroutes) {
          SimEvent e;
          e.t_min = row.reroutes[r].at_min;
          e.kind = EventKind::reroute;
          e.mission = m;
          e.uav = row.uav;
          e.place = row.reroutes[r].from_place;
          e.detail = std::string(to_string(row.reroutes[r].reason)) + ": " + row.reroutes[r].detail;
          result.events.push_back(e);
        }
      seen[m] = now_print;
      ++version[m];
      push_plan(m, now);
    }
  };

  std::size_t handled = 0;
  const std::size_t external = input.closures.size() + input.weather.size() + batch_list.size();
  while (!queue.empty()) {
    Queued item = queue.top();
    queue.pop();
    const Minutes now = item.t;
    switch (item.source) {
      case Source::plan:
        if (item.version == kAlways || item.version == version[item.index])
          result.events.push_back(std::move(item.event));
        continue;
      case Source::closure: {
        const ClosureReport& c = input.closures[item.index];
        SimEvent e{now, EventKind::closure, std::nullopt, std::nullopt, c.place, "closure " + c.id};
        result.events.push_back(e);
        dispatcher.report_closure(c);
        break;
      }
      case Source::weather: {
        const WeatherReport& w = input.weather[item.index];
        SimEvent e{now,          EventKind::weather,
                   std::nullopt, std::nullopt,
                   std::nullopt, std::string(to_string(w.kind)) + " report " + w.id};
        result.events.push_back(e);
        dispatcher.report_weather(w);
        break;
      }
      case Source::missions: {
        const auto& batch = batch_list[item.index].second;
        std::vector<Mission> missions;
        for (std::size_t i : batch)
          missions.push_back(input.missions[i]);
        const auto added = dispatcher.add_missions(missions, now);
        for (std::size_t k = 0; k < added.size(); ++k) {
          if (input_index.size() <= added[k]) input_index.resize(added[k] + 1);
          input_index[added[k]] = batch[k];
          SimEvent e{missions[k].release_min,
                     EventKind::release,
                     added[k],
                     std::nullopt,
                     missions[k].destination,
                     ""};
          queue.push({e.t_min, 2, seq++, Source::plan, added[k], kAlways, e});
        }
        break;
      }
    }
    refresh(now);
    ++handled;
    if (progress) progress({"simulate", handled, external, now});
  }
  std::stable_sort(result.events.begin(), result.events.end(),
                   [](const SimEvent& a, const SimEvent& b) { return a.t_min < b.t_min; });

  // Everything in input order: rows, and the mission indices of events, tracks, reservations.
  auto rows = dispatcher.missions();
  auto to_input = [&](MissionIndex m) { return static_cast<MissionIndex>(input_index[m]); };
  result.tracks = tracks_of(dispatcher, rows);
  for (UavTrack& track : result.tracks)
    for (TrackPoint& p : track.points)
      if (p.mission) p.mission = to_input(*p.mission);
  for (SimEvent& e : result.events)
    if (e.mission) e.mission = to_input(*e.mission);
  result.reservations = dispatcher.reservations(-std::numeric_limits<Minutes>::infinity(),
                                                std::numeric_limits<Minutes>::infinity());
  for (Reservation& r : result.reservations)
    r.mission = to_input(r.mission);
  result.missions.resize(rows.size());
  for (MissionIndex m = 0; m < rows.size(); ++m) {
    rows[m].mission = to_input(m);
    result.missions[to_input(m)] = std::move(rows[m]);
  }
  result.totals = totals_of(dispatcher.map(), result.missions, dispatcher.uav_count(),
                            dispatcher.repair_rounds());
  FleetMap checked = dispatcher.map();
  for (const ClosureReport& c : input.closures)
    checked.places[c.place].closed.push_back(c.window);
  result.capacity_violations = capacity_violations(checked, result.missions);
  return result;
}

}  // namespace sunroute::dispatch
