// The dispatcher: UAV timelines, the reservation ledger, the two capacity planners, re-planning
// from where a UAV will be, reports, and the region update. docs/FLEET.md explains the choices.
#include "core/dispatch/dispatcher.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/dispatch/geometry.hpp"
#include "core/dispatch/ledger.hpp"
#include "core/dispatch/leg_search.hpp"
#include "core/graph.hpp"

namespace sunroute::dispatch {
namespace {

constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();
constexpr PlaceIndex kNoPlace = std::numeric_limits<PlaceIndex>::max();

std::uint32_t day_of(Minutes t) {
  return static_cast<std::uint32_t>(std::floor(t / kDayMin));
}

// A UAV is busy with a mission from the start of its outbound plan (it is committed then, at the
// store) to its landing back at the store.
struct Busy {
  Minutes from_min;
  Minutes to_min;
  MissionIndex mission;
};

struct Slot {
  Mission mission;
  MissionResult row;
  bool placed = false;    // has plans and a UAV
  bool done = false;      // undeliverable: never planned again
  Minutes t_initial = 0;  // T_MP(initial) of Equation 27
  Minutes earliest = 0;   // no departure before (the release, or a later day after a delay)
  std::uint32_t day = 0;  // the day it leaves on
  std::vector<PlaceBlock> own_blocks;  // the rank protocol's accumulated avoidances
};

// How a search treats the others: capacity-free (the rank protocol's first plans and repairs,
// which see only their own blocks) or honouring every reservation (prioritized, reports).
struct Mode {
  bool honour_ledger = true;
  std::string algorithm = "exact";
  std::uint32_t nop_max = 0;
};

// Where a UAV is on its mission at some time.
struct Position {
  enum Kind { before, grounded, flying, done } kind = before;
  bool outbound = true;
  std::size_t stop = 0;  // grounded: the stop; flying: the stop it took off from
};

// A take-off at exactly t has not happened yet (a plan made at t may still change it); a landing
// at exactly t has.
Position position_at(const MissionResult& row, Minutes t) {
  const auto& out = row.outbound;
  const auto& in = row.inbound;
  if (t <= out.front().depart_min) return {Position::before, true, 0};
  auto locate = [t](const std::vector<Stop>& stops, bool outbound, Position& found) -> bool {
    for (std::size_t k = 0; k + 1 < stops.size(); ++k) {
      if (k > 0 && stops[k].arrive_min <= t && t <= stops[k].depart_min) {
        found = {Position::grounded, outbound, k};
        return true;
      }
      if (stops[k].depart_min < t && t < stops[k + 1].arrive_min) {
        found = {Position::flying, outbound, k};
        return true;
      }
    }
    return false;
  };
  Position found;
  if (locate(out, true, found)) return found;
  if (t <= in.front().depart_min) return {Position::grounded, false, 0};
  if (locate(in, false, found)) return found;
  return {Position::done, false, in.size() - 1};
}

// The stop at which a UAV was on the ground until `t`, continued by `next` (which starts at t at
// the same place): one stop from the first landing to the new take-off.
Stop merged(const Stop& before, const Stop& next, Minutes t, const LegSearch& legs) {
  Stop stop = next;
  stop.arrive_min = before.arrive_min;
  stop.energy_in = before.energy_in;
  const Minutes charged_before =
      std::min(before.charge_min, legs.daylight_minutes(before.arrive_min, t));
  stop.charge_min = charged_before + next.charge_min;
  stop.wait_min = std::max(0.0, stop.depart_min - stop.arrive_min - stop.charge_min);
  return stop;
}

template <typename F>
void parallel_for(std::size_t n, unsigned threads, const F& f) {
  if (threads <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i)
      f(i);
    return;
  }
  std::vector<std::future<void>> workers;
  std::atomic<std::size_t> next{0};
  const unsigned count = static_cast<unsigned>(std::min<std::size_t>(threads, n));
  for (unsigned w = 0; w < count; ++w)
    workers.push_back(std::async(std::launch::async, [&] {
      for (std::size_t i = next++; i < n; i = next++)
        f(i);
    }));
  for (auto& worker : workers)
    worker.get();
}

}  // namespace

std::vector<std::string> fleet_problems(const FleetMap& map, const RoutingSettings& settings) {
  std::vector<std::string> out;
  const std::size_t n = map.places.size();
  if (map.stores.empty()) out.push_back("the map has no store");
  if (map.region.size() != n) out.push_back("region must name a store for every place");
  for (std::size_t p = 0; p < n; ++p) {
    const FleetPlace& place = map.places[p];
    if (!(place.rho > 0 && place.rho <= 1))
      out.push_back("place " + place.id + ": rho must be in (0, 1]");
    if (place.capacity < 1) out.push_back("place " + place.id + ": capacity must be at least 1");
    if (p < map.region.size() && map.region[p] >= map.stores.size())
      out.push_back("place " + place.id + ": its region names no store");
  }
  for (std::size_t s = 0; s < map.stores.size(); ++s) {
    if (map.stores[s].place >= n) {
      out.push_back("store " + std::to_string(s) + " is at no place");
      continue;
    }
    for (std::size_t t = 0; t < s; ++t)
      if (map.stores[t].place == map.stores[s].place)
        out.push_back("two stores share place " + map.places[map.stores[s].place].id);
  }
  if (!find_algorithm(settings.algorithm))
    out.push_back("unknown algorithm \"" + settings.algorithm + "\"");
  if (settings.emergency_algorithm != "heuristic" && settings.emergency_algorithm != "exact")
    out.push_back("the emergency algorithm is \"heuristic\" or \"exact\"");
  if (!(settings.tau1 >= 0 && settings.tau1 <= 1)) out.push_back("tau1 must be in [0, 1]");
  if (!(settings.time_step_min > 0)) out.push_back("the time step must be positive");
  if (settings.horizon_km < 0) out.push_back("the horizon must not be negative");
  bool known = false;
  for (std::string_view name : charging_model_names())
    known = known || name == settings.charging_model;
  if (!known) out.push_back("unknown charging model \"" + settings.charging_model + "\"");
  return out;
}

struct Dispatcher::State {
  State(FleetMap m, RoutingSettings s)
      : map(std::move(m)),
        settings(std::move(s)),
        legs(map, settings),
        world(map),
        ledger(map.places.size()) {
    for (StoreIndex s = 0; s < map.stores.size(); ++s)
      for (std::uint32_t k = 0; k < map.stores[s].uavs; ++k) {
        uav_store.push_back(s);
        uav_number.push_back(k + 1);
      }
    busy.resize(uav_store.size());
    for (const FleetPlace& p : map.places)
      if (!p.destination_only) best_rho = std::max(best_rho, p.rho);
    compute_neighbours();
  }

  FleetMap map;
  RoutingSettings settings;
  LegSearch legs;
  World world;
  Ledger ledger;
  std::vector<Slot> slots;
  std::vector<StoreIndex> uav_store;
  std::vector<std::uint32_t> uav_number;
  std::vector<std::vector<Busy>> busy;  // per UAV, sorted by from_min
  std::vector<std::vector<StoreIndex>> neighbours;
  std::uint32_t repair_rounds = 0;
  ProgressCallback progress;
  mutable std::vector<std::vector<Minutes>> bound_cache;  // [store][place], NaN: not yet
  // The best efficiency of the offered places (delivery points, which may come later, left out;
  // a bound takes the one it starts or ends at in with max_rho_at).
  double best_rho = 0;
  double max_rho_at(PlaceIndex p) const { return std::max(best_rho, map.places[p].rho); }
  // Cloud reports so far, as applied (the window from the report on), for places added later.
  struct Cloud {
    std::vector<std::pair<Km, Km>> ring;
    TimeWindow window;
    double factor = 1;
  };
  std::vector<Cloud> clouds;

  // LegSearch::static_bound from store s to place p, cached (not thread-safe: filled before any
  // parallel search).
  Minutes bound(StoreIndex s, PlaceIndex p) const {
    if (bound_cache.empty())
      bound_cache.assign(map.stores.size(), std::vector<Minutes>(map.places.size(), std::nan("")));
    Minutes& cached = bound_cache[s][p];
    if (std::isnan(cached)) cached = legs.static_bound(map.stores[s].place, p);
    return cached;
  }

  PlaceIndex home(UavIndex uav) const { return map.stores[uav_store[uav]].place; }

  // Neighbouring regions share a border: some place of one has a place of the other among its
  // kBorder nearest places (within the usable range).
  static constexpr std::size_t kBorder = 4;
  void compute_neighbours() {
    neighbours.assign(map.stores.size(), {});
    // On the offered places only: delivery points (added at any time) must not change it.
    Instance instance;
    instance.uav = settings.uav;
    std::vector<PlaceIndex> fleet_index;
    for (PlaceIndex p = 0; p < map.places.size(); ++p) {
      if (map.places[p].destination_only) continue;
      fleet_index.push_back(p);
      const FleetPlace& place = map.places[p];
      instance.places.push_back({place.id, place.x_km, place.y_km, place.rho});
    }
    if (instance.places.empty()) return;
    const Graph graph(instance);
    std::vector<std::vector<bool>> adjacent(map.stores.size(),
                                            std::vector<bool>(map.stores.size(), false));
    for (PlaceIndex a = 0; a < fleet_index.size(); ++a) {
      const auto edges = graph.out_edges(a);  // nearest first
      for (std::size_t i = 0; i < std::min(kBorder, edges.size()); ++i)
        adjacent[map.region[fleet_index[a]]][map.region[fleet_index[edges[i].to]]] = true;
    }
    for (StoreIndex s = 0; s < map.stores.size(); ++s)
      for (StoreIndex t = 0; t < map.stores.size(); ++t)
        if (s != t && adjacent[s][t]) neighbours[s].push_back(t);
  }

  double rank(const Slot& slot) const {
    const Minutes realtime =
        slot.placed ? slot.row.delivery_min - slot.mission.release_min : slot.t_initial;
    return slot.mission.weight * (settings.tau1 * slot.t_initial + (1 - settings.tau1) * realtime);
  }
  // Higher rank first; ties by release, then input order.
  bool before_in_rank(MissionIndex a, MissionIndex b) const {
    const double ra = rank(slots[a]), rb = rank(slots[b]);
    if (ra != rb) return ra > rb;
    if (slots[a].mission.release_min != slots[b].mission.release_min)
      return slots[a].mission.release_min < slots[b].mission.release_min;
    return a < b;
  }

  // --- UAV timelines and the ledger ----------------------------------------------------------

  void commit(MissionIndex m, UavIndex uav, std::vector<Stop> out, std::vector<Stop> in) {
    Slot& slot = slots[m];
    slot.placed = true;
    MissionResult& row = slot.row;
    row.status = MissionStatus::planned;
    row.reason.clear();
    row.uav = uav;
    row.store = uav_store[uav];
    row.outbound = std::move(out);
    row.inbound = std::move(in);
    refresh_row(slot);
    auto& line = busy[uav];
    const Busy span{row.outbound.front().arrive_min, row.return_min, m};
    line.insert(
        std::upper_bound(line.begin(), line.end(), span,
                         [](const Busy& a, const Busy& b) { return a.from_min < b.from_min; }),
        span);
    const PlaceIndex own = home(uav);
    for (const auto* stops : {&row.outbound, &row.inbound})
      for (std::size_t i = 0; i < stops->size(); ++i) {
        const Stop& stop = (*stops)[i];
        if (stop.place == own) continue;  // a UAV at its own store takes no capacity
        ledger.add(m, uav, stop.place, stop.arrive_min,
                   i + 1 == stops->size() ? stop.arrive_min : stop.depart_min);
      }
  }

  void uncommit(MissionIndex m) {
    Slot& slot = slots[m];
    if (!slot.placed) return;
    ledger.remove(m);
    auto& line = busy[slot.row.uav];
    line.erase(
        std::remove_if(line.begin(), line.end(), [m](const Busy& b) { return b.mission == m; }),
        line.end());
    slot.placed = false;
  }

  void refresh_row(Slot& slot) {
    MissionResult& row = slot.row;
    row.departure_min = row.outbound.front().depart_min;
    row.delivery_min = row.outbound.back().arrive_min;
    row.return_min = row.inbound.back().arrive_min;
    row.waiting_min = row.departure_min - row.release_min;
    row.mission_min = row.delivery_min - row.departure_min;
    row.charge_min = 0;
    for (const Stop& s : row.outbound)
      row.charge_min += s.charge_min;
    for (const Stop& s : row.inbound)
      row.charge_min += s.charge_min;
    row.delay_days = day_of(row.departure_min) - day_of(row.release_min);
    row.rank = rank(slot);
  }

  void mark_undeliverable(MissionIndex m, std::string reason) {
    uncommit(m);
    Slot& slot = slots[m];
    slot.done = true;
    slot.row.status = MissionStatus::undeliverable;
    slot.row.reason = std::move(reason);
    slot.row.outbound.clear();
    slot.row.inbound.clear();
  }

  // --- Route searches --------------------------------------------------------------------------

  Plan route(PlaceIndex from, PlaceIndex to, Minutes t, Energy energy, UavIndex uav,
             const Mode& mode, const std::vector<PlaceBlock>* blocks,
             bool free_source = false) const {
    LegRequest request;
    request.free_source = free_source;
    request.source = from;
    request.target = to;
    request.start_min = t;
    request.start_energy = energy;
    request.algorithm = mode.algorithm;
    request.nop_max = mode.nop_max;
    request.own_blocks = blocks;
    request.ledger = mode.honour_ledger ? &ledger : nullptr;
    request.uav = uav;
    request.home = home(uav);
    return legs.route(request, world);
  }

  struct Trip {
    bool ok = false;
    bool late = false;  // would not be home by the deadline
    std::string reason;
    std::vector<Stop> outbound;  // from the start place to the destination (empty: unchanged)
    std::vector<Stop> inbound;   // from the destination home
  };

  // The windows in which the UAV may not stay at the destination: the others' full windows (when
  // honoured) and its own blocks there.
  std::vector<TimeWindow> stay_blocks(PlaceIndex dest, UavIndex uav, Minutes from, const Mode& mode,
                                      const std::vector<PlaceBlock>& own) const {
    std::vector<TimeWindow> out;
    if (mode.honour_ledger && dest != home(uav))
      ledger.full_windows(dest, map.places[dest].capacity, uav, from, settings.slot_margin_min,
                          out);
    for (const TimeWindow& w : world.closed[dest])
      out.push_back(w);
    for (const PlaceBlock& b : own)
      if (b.place == dest) out.push_back(b.window);
    return out;
  }

  // Plans the rest of a mission from (place, t, energy): to the destination and home if
  // `outbound`, else home only. The stay at the destination (landing to the return's take-off)
  // is outside either search, so when it meets a window in which the UAV may not be there, the
  // outbound search is repeated with that window (stretched back by the stay) blocked at the
  // destination.
  // The rank protocol's own blocks count only where the others' reservations are not honoured:
  // where they are, the ledger says where the others are now.
  // With a `deadline` (the end of a UAV's gap), a trip that cannot be home by then is given up
  // as soon as a bound says so (trip.late), before the return is searched.
  Trip plan_trip(MissionIndex m, UavIndex uav, PlaceIndex from, Minutes t, Energy energy,
                 bool outbound, const Mode& mode, bool free_source = false,
                 Minutes deadline = kInf) const {
    const Slot& slot = slots[m];
    const PlaceIndex dest = slot.mission.destination;
    const PlaceIndex store = home(uav);
    static const std::vector<PlaceBlock> kNone;
    const std::vector<PlaceBlock>& own = mode.honour_ledger ? kNone : slot.own_blocks;
    Trip trip;
    if (!outbound) {
      Plan back = route(from, store, t, energy, uav, mode, &own, free_source);
      if (back.status != Status::ok) {
        trip.reason = back.reason;
        return trip;
      }
      trip.ok = true;
      trip.inbound = std::move(back.stops);
      return trip;
    }
    std::vector<PlaceBlock> blocks = own;
    for (int attempt = 0; attempt < 12; ++attempt) {
      Plan out = route(from, dest, t, energy, uav, mode, &blocks, free_source);
      if (out.status != Status::ok) {
        trip.reason = out.reason;
        return trip;
      }
      const Stop& last = out.stops.back();
      const Minutes arrive = last.arrive_min;
      if (std::isfinite(deadline) &&
          legs.after_working_minutes(arrive, return_bound(dest, store, last.energy_in)) >
              deadline) {
        trip.late = true;
        trip.reason = "the UAV would not be back in time for its next mission";
        return trip;
      }
      Plan back = route(dest, store, arrive, last.energy_in, uav, mode, &own);
      const auto windows = stay_blocks(dest, uav, t, mode, own);
      if (back.status != Status::ok) {
        // The return cannot leave before a window in which it may not be there begins: arrive
        // after that window instead.
        std::optional<TimeWindow> next;
        for (const TimeWindow& w : windows)
          if (w.to_min > arrive && (!next || w.from_min < next->from_min)) next = w;
        if (!next) {
          trip.reason = back.reason;
          return trip;
        }
        blocks.push_back({dest, {arrive - settings.slot_margin_min, next->to_min}});
        continue;
      }
      const Minutes leave = back.stops.front().depart_min;
      std::optional<TimeWindow> hit;
      for (const TimeWindow& w : windows)
        if (w.meets(arrive, leave) && (!hit || w.from_min < hit->from_min)) hit = w;
      if (!hit) {
        trip.ok = true;
        trip.outbound = std::move(out.stops);
        trip.inbound = std::move(back.stops);
        return trip;
      }
      // Arrive after the window, or early enough to leave before it: for a stay of this length,
      // every window from this one on, each stretched back by the stay.
      const Minutes stay = leave - arrive;
      for (const TimeWindow& w : windows)
        if (w.to_min > hit->from_min - 1e-9)
          blocks.push_back({dest, {w.from_min - stay - settings.slot_margin_min, w.to_min}});
    }
    trip.reason = "no stay at the destination fits between the windows it is full or closed";
    return trip;
  }

  // --- Dispatch --------------------------------------------------------------------------------

  struct Choice {
    bool ok = false;
    UavIndex uav = 0;
    Trip trip;
    Minutes delivery = kInf;
    std::string reason;
  };

  // The earliest a UAV of store s can leave for the mission at or after t0: the start of each
  // UAV's first gap that is long enough for the round trip's flying, with the gap's end.
  struct Gap {
    Minutes start;
    Minutes end;
    UavIndex uav;
  };
  std::vector<Gap> gaps(StoreIndex s, Minutes t0, Minutes min_length) const {
    std::vector<Gap> out;
    UavIndex first = 0;
    for (StoreIndex k = 0; k < s; ++k)
      first += map.stores[k].uavs;
    for (UavIndex u = first; u < first + map.stores[s].uavs; ++u) {
      Minutes free = -kInf;
      for (const Busy& b : busy[u]) {
        const Minutes start = std::max(t0, free);
        if (b.from_min - start >= min_length) out.push_back({start, b.from_min, u});
        free = std::max(free, b.to_min);
      }
      out.push_back({std::max(t0, free), kInf, u});
    }
    // Earliest first; at one start the longest gap first (if the trip does not fit it, it fits
    // no other gap starting then).
    std::sort(out.begin(), out.end(), [](const Gap& a, const Gap& b) {
      if (a.start != b.start) return a.start < b.start;
      if (a.end != b.end) return a.end > b.end;
      return a.uav < b.uav;
    });
    return out;
  }

  Minutes earliest_start(StoreIndex s, Minutes t0) const {
    const auto found = gaps(s, t0, 0);
    return found.empty() ? kInf : found.front().start;
  }

  // The first gap of store s in which the round trip fits, or why there is none.
  // A lower bound on the flying and charging minutes home from `from` with `energy`: the direct
  // flight, and charging what it needs beyond the battery at the best rate on the map.
  Minutes return_bound(PlaceIndex from, PlaceIndex store, Energy energy) const {
    const Uav& uav = settings.uav;
    const Km km = legs.distance(from, store);
    const Energy charge = std::max(0.0, uav.flight_energy(km) + uav.reserve - energy);
    return uav.flight_min(km) + charge * uav.full_charge_min / max_rho_at(from);
  }

  // A lower bound on a round trip's flying and charging minutes from store s: the outbound's
  // bound and the flight back, or twice the flight and the charge a round trip needs at the best
  // rate on the map.
  Minutes round_trip_bound(StoreIndex s, PlaceIndex dest) const {
    const Uav& uav = settings.uav;
    const Km km = legs.distance(map.stores[s].place, dest);
    const Energy charge = std::max(0.0, 2 * uav.flight_energy(km) + uav.reserve - 1);
    const Minutes flight = uav.flight_min(km);
    return std::max(bound(s, dest) + flight,
                    2 * flight + charge * uav.full_charge_min / max_rho_at(dest));
  }

  // The first gap of store s in which the round trip fits, or why there is none. Gaps whose
  // start cannot deliver before `cutoff` end the search (later ones are later still).
  Choice best_at_store(MissionIndex m, StoreIndex s, Minutes t0, const Mode& mode,
                       Minutes cutoff = kInf) const {
    const Slot& slot = slots[m];
    const PlaceIndex dest = slot.mission.destination;
    Choice choice;
    if (map.stores[s].uavs == 0) {
      choice.reason = "the store has no UAV";
      return choice;
    }
    const Minutes reach = bound(s, dest), round_trip = round_trip_bound(s, dest);
    const Minutes last_start = (slot.day + settings.max_delay_days + 1) * kDayMin;
    Minutes tried = -kInf;
    for (const Gap& gap : gaps(s, t0, 2 * legs.flight_min(map.stores[s].place, dest))) {
      if (gap.start == tried) continue;  // the longest gap at this start did not fit
      if (gap.start >= last_start) {
        choice.reason = "no UAV is free within the days a mission may wait";
        break;
      }
      if (legs.after_working_minutes(gap.start, reach) > cutoff) {
        choice.reason = "another store delivers sooner";
        break;
      }
      if (legs.after_working_minutes(gap.start, round_trip) > gap.end) continue;  // too short
      tried = gap.start;
      Trip trip =
          plan_trip(m, gap.uav, map.stores[s].place, gap.start, 1.0, true, mode, false, gap.end);
      if (trip.late) continue;
      if (!trip.ok) {
        choice.reason = trip.reason;
        break;  // nothing flies from this store
      }
      if (trip.inbound.back().arrive_min <= gap.end) {
        choice.ok = true;
        choice.uav = gap.uav;
        choice.delivery = trip.outbound.back().arrive_min;
        choice.trip = std::move(trip);
        return choice;
      }
    }
    if (choice.reason.empty()) choice.reason = "no gap of any UAV fits the trip";
    return choice;
  }

  // Dispatches a mission: the store and UAV that deliver it soonest (its region's store first,
  // then neighbouring stores that could deliver sooner), or undeliverable.
  void dispatch(MissionIndex m, Minutes now, const Mode& mode) {
    Slot& slot = slots[m];
    const PlaceIndex dest = slot.mission.destination;
    const Minutes t0 = std::max(now, slot.earliest);
    std::vector<StoreIndex> candidates;
    if (slot.mission.store) {
      candidates.push_back(*slot.mission.store);
    } else {
      candidates.push_back(map.region[dest]);
      for (StoreIndex s : neighbours[map.region[dest]])
        candidates.push_back(s);
    }
    std::vector<Choice> choices(candidates.size());
    choices[0] = best_at_store(m, candidates[0], t0, mode);
    // Neighbours that could beat it (free early enough to fly there sooner), most promising
    // first, `threads` at a time; each batch prunes with the best delivery so far. A store is
    // skipped only when its bound is strictly later, so the choice is the same for any number of
    // threads (ties go to the earlier candidate).
    std::vector<std::pair<Minutes, std::size_t>> others;
    for (std::size_t i = 1; i < candidates.size(); ++i) {
      const Minutes reach = bound(candidates[i], dest);
      if (!std::isfinite(reach)) continue;  // cannot reach it at all
      others.push_back({legs.after_working_minutes(earliest_start(candidates[i], t0), reach), i});
    }
    std::sort(others.begin(), others.end());
    const std::size_t batch = std::max(1u, settings.threads);
    for (std::size_t from = 0; from < others.size(); from += batch) {
      Minutes cutoff = kInf;
      for (const Choice& c : choices)
        if (c.ok) cutoff = std::min(cutoff, c.delivery);
      std::vector<std::size_t> run;
      for (std::size_t k = from; k < std::min(others.size(), from + batch); ++k)
        if (others[k].first <= cutoff) run.push_back(others[k].second);
      if (run.empty()) break;  // sorted: the rest are later still
      parallel_for(run.size(), settings.threads, [&](std::size_t k) {
        choices[run[k]] = best_at_store(m, candidates[run[k]], t0, mode, cutoff);
      });
    }
    std::size_t best = choices.size();
    for (std::size_t i = 0; i < choices.size(); ++i)
      if (choices[i].ok && (best == choices.size() || choices[i].delivery < choices[best].delivery))
        best = i;
    if (best == choices.size()) {
      mark_undeliverable(
          m, choices[0].reason.empty() ? "no store reaches the destination" : choices[0].reason);
      return;
    }
    Choice& chosen = choices[best];
    commit(m, chosen.uav, std::move(chosen.trip.outbound), std::move(chosen.trip.inbound));
    slot.day = day_of(slot.row.departure_min);
    if (slot.row.delay_days > settings.max_delay_days)
      mark_undeliverable(m, "no plan leaves within the days a mission may wait");
  }

  // --- Re-planning from where a UAV will be ----------------------------------------------------

  // Re-plans mission m at time `now` from where its UAV is then (or lands next), keeping the
  // UAV. Returns false when nothing changes (the mission is over, or its UAV is on its last leg
  // home). The missions its UAV then comes back too late for are re-dispatched (uav_busy).
  bool replan(MissionIndex m, Minutes now, const Mode& mode, RerouteReason reason,
              const std::string& detail) {
    Slot& slot = slots[m];
    if (!slot.placed) return false;
    const MissionResult& row = slot.row;
    const UavIndex uav = row.uav;
    const Position at = position_at(row, now);
    PlaceIndex from = kNoPlace;
    Minutes t = now;
    Energy energy = 1;
    bool outbound = at.outbound;
    std::vector<Stop> kept_out, kept_in;  // stops flown before the new plan
    std::optional<Stop> split;            // the stop the UAV is on, until now
    switch (at.kind) {
      case Position::done:
        return false;
      case Position::before:
        from = home(uav);
        t = std::max(now, row.outbound.front().arrive_min);
        break;
      case Position::grounded: {
        const auto& stops = at.outbound ? row.outbound : row.inbound;
        const Stop& stop = stops[at.stop];
        from = stop.place;
        energy = legs.battery_at(stop.place, stop.arrive_min, stop.energy_in, now, world);
        split = stop;
        auto& kept = at.outbound ? kept_out : kept_in;
        kept.assign(stops.begin(), stops.begin() + static_cast<std::ptrdiff_t>(at.stop));
        if (!at.outbound) kept_out = row.outbound;
        break;
      }
      case Position::flying: {
        const auto& stops = at.outbound ? row.outbound : row.inbound;
        const Stop& next = stops[at.stop + 1];
        if (!at.outbound && at.stop + 2 == stops.size()) return false;  // on its way home
        from = next.place;
        t = next.arrive_min;
        energy = next.energy_in;
        if (at.outbound && at.stop + 2 == stops.size()) {
          // Landing at the destination next: the delivery stands, the return is re-planned.
          outbound = false;
          kept_out = row.outbound;
          break;
        }
        auto& kept = at.outbound ? kept_out : kept_in;
        kept.assign(stops.begin(), stops.begin() + static_cast<std::ptrdiff_t>(at.stop + 1));
        if (!at.outbound) kept_out = row.outbound;
        break;
      }
    }
    std::string note = detail;
    Trip trip = plan_trip(m, uav, from, t, energy, outbound, mode);
    if (!trip.ok && at.kind != Position::before) {
      // On the ground there (or landing there next) and unable to leave before the place fills
      // or closes: it stays until it can leave, and the others make room (settle()).
      trip = plan_trip(m, uav, from, t, energy, outbound, mode, true);
      note += "; it cannot leave " + map.places[from].id + " in time and stays until it can";
    }
    if (!trip.ok) return false;  // nothing flies: the plan stands
    auto stitch = [&](std::vector<Stop> kept, std::vector<Stop> fresh) {
      if (split && !fresh.empty()) fresh.front() = merged(*split, fresh.front(), now, legs);
      kept.insert(kept.end(), fresh.begin(), fresh.end());
      return kept;
    };
    std::vector<Stop> new_out, new_in;
    if (outbound) {
      new_out = stitch(std::move(kept_out), std::move(trip.outbound));
      split.reset();
      new_in = std::move(trip.inbound);
    } else {
      new_out = std::move(kept_out);
      new_in = stitch(std::move(kept_in), std::move(trip.inbound));
    }
    Reroute record;
    record.at_min = now;
    record.reason = reason;
    record.detail = note;
    record.from_place = from;
    record.from_min = t;
    record.from_energy = energy;
    record.outbound = outbound;
    std::vector<Reroute> history = std::move(slot.row.reroutes);
    history.push_back(record);
    uncommit(m);
    commit(m, uav, std::move(new_out), std::move(new_in));
    slot.row.reroutes = std::move(history);
    bump_followers(m, now, mode);
    return true;
  }

  // After m's plan changed: the UAV's later missions that now start before it is back are
  // re-dispatched.
  std::vector<MissionIndex> bumped_;
  void bump_followers(MissionIndex m, Minutes now, const Mode& mode) {
    const Slot& slot = slots[m];
    const UavIndex uav = slot.row.uav;
    std::vector<MissionIndex> late;
    for (const Busy& b : busy[uav])
      if (b.mission != m && b.from_min >= slot.row.outbound.front().arrive_min &&
          b.from_min <= slot.row.return_min)
        late.push_back(b.mission);
    for (MissionIndex k : late) {
      Slot& other = slots[k];
      Reroute record;
      record.at_min = now;
      record.reason = RerouteReason::uav_busy;
      record.detail = "its UAV comes back from mission " + slot.mission.id + " later";
      record.from_place = home(uav);
      record.from_min = std::max(now, other.earliest);
      record.from_energy = 1;
      std::vector<Reroute> history = std::move(other.row.reroutes);
      uncommit(k);
      dispatch(k, now, mode);
      other.row.reroutes = std::move(history);
      other.row.reroutes.push_back(record);
      bumped_.push_back(k);
    }
  }

  // --- The planners ----------------------------------------------------------------------------

  Mode planning_mode(bool honour) const {
    Mode mode;
    mode.honour_ledger = honour;
    mode.algorithm = honour ? "exact" : settings.algorithm;
    return mode;
  }
  Mode emergency_mode() const {
    Mode mode;
    mode.honour_ledger = true;
    mode.algorithm = settings.emergency_algorithm;
    mode.nop_max = settings.emergency_algorithm == "heuristic" ? settings.emergency_nop_max : 0;
    return mode;
  }

  // T_MP(initial): the mission from its region's (or fixed) store leaving at its release, on
  // the map as it is but without other UAVs, by W-Dij (fast, and an upper bound of the optimum).
  void estimate(MissionIndex m) {
    Slot& slot = slots[m];
    const StoreIndex s =
        slot.mission.store ? *slot.mission.store : map.region[slot.mission.destination];
    const PlaceIndex from = map.stores[s].place, to = slot.mission.destination;
    slot.t_initial = legs.flight_min(from, to);
    if (from == to) return;
    LegRequest request;
    request.source = from;
    request.target = to;
    request.start_min = slot.mission.release_min;
    request.algorithm = "w-dij";
    request.fallback_to_exact = false;
    const Plan plan = legs.route(request, world);
    if (plan.status == Status::ok)
      slot.t_initial = plan.stops.back().arrive_min - request.start_min;
  }

  void report(std::string_view phase, std::size_t done, std::size_t total, Minutes clock) const {
    if (progress) progress({phase, done, total, clock});
  }

  void plan_prioritized(std::vector<MissionIndex> order, Minutes now) {
    std::sort(order.begin(), order.end(),
              [this](MissionIndex a, MissionIndex b) { return before_in_rank(a, b); });
    const Mode mode = planning_mode(true);
    for (std::size_t i = 0; i < order.size(); ++i) {
      dispatch(order[i], now, mode);
      report("plan", i + 1, order.size(), now);
    }
  }

  void plan_rank(std::vector<MissionIndex> order, Minutes now) {
    std::sort(order.begin(), order.end(), [this](MissionIndex a, MissionIndex b) {
      const Minutes ra = slots[a].mission.release_min, rb = slots[b].mission.release_min;
      return ra != rb ? ra < rb : a < b;
    });
    const Mode mode = planning_mode(false);
    for (std::size_t i = 0; i < order.size(); ++i) {
      dispatch(order[i], now, mode);
      report("plan", i + 1, order.size(), now);
    }
    repair(now);
  }

  bool still_over(PlaceIndex p, Minutes t) const {
    const auto over = ledger.first_overfull(p, map.places[p].capacity, t);
    if (!over) return false;
    return over->at_min <= t + 1e-9 && t <= over->until_min + 1e-9;
  }

  // Section 6.1's protocol, steps 2 to 6, in rounds until no place is over capacity from `now`
  // on (what has happened cannot be re-planned, and was within capacity when it was planned).
  void repair(Minutes now) {
    const Mode mode = planning_mode(false);
    for (std::uint32_t rounds = 0; rounds < settings.max_repair_rounds; ++rounds) {
      std::vector<PlaceIndex> crowded;
      for (PlaceIndex p = 0; p < map.places.size(); ++p)
        if (ledger.first_overfull(p, map.places[p].capacity, now)) crowded.push_back(p);
      if (crowded.empty()) break;
      ++repair_rounds;
      report("repair", rounds + 1, settings.max_repair_rounds, now);
      bool moved = false;
      for (PlaceIndex p : crowded)
        moved = repair_place(p, now, mode) || moved;
      if (!moved) break;  // the same conflicts again: left to the fall-back
    }
    settle(now);
  }

  // Every place over capacity from `now` on: the lower-ranked missions of each conflict that
  // can still move are planned again against every reservation, which cannot conflict. Returns
  // the missions re-planned.
  std::vector<MissionIndex> settle(Minutes now) {
    std::vector<MissionIndex> moved_missions;
    for (PlaceIndex p = 0; p < map.places.size(); ++p) {
      for (int guard = 0; guard < 1000; ++guard) {
        const auto over = ledger.first_overfull(p, map.places[p].capacity, now);
        if (!over) break;
        const auto order = keep_order(p, over->present, now);
        if (order.size() <= map.places[p].capacity) break;
        std::ostringstream why;
        why << map.places[p].id << " over capacity at minute " << over->at_min;
        bool moved = false;
        for (std::size_t i = order.size(); i-- > map.places[p].capacity && !moved;) {
          if (pinned_at(order[i], p, now)) continue;
          moved = replan(order[i], now, planning_mode(true), RerouteReason::capacity, why.str());
          if (moved) moved_missions.push_back(order[i]);
        }
        if (!moved) break;
      }
    }
    return moved_missions;
  }

  // True when mission m's UAV is on the ground at p at `now`, or in the air to it: it will be
  // there whatever a new plan says.
  bool pinned_at(MissionIndex m, PlaceIndex p, Minutes now) const {
    const MissionResult& row = slots[m].row;
    const Position at = position_at(row, now);
    const auto& stops = at.outbound ? row.outbound : row.inbound;
    if (at.kind == Position::grounded) return stops[at.stop].place == p;
    if (at.kind == Position::flying) return stops[at.stop + 1].place == p;
    return false;
  }

  // The missions of a conflict in the order they keep their slots: those pinned there first,
  // then by rank.
  std::vector<MissionIndex> keep_order(PlaceIndex p, std::vector<MissionIndex> present,
                                       Minutes now) const {
    std::sort(present.begin(), present.end(), [&](MissionIndex a, MissionIndex b) {
      const bool pa = pinned_at(a, p, now), pb = pinned_at(b, p, now);
      if (pa != pb) return pa;
      return before_in_rank(a, b);
    });
    return present;
  }

  // Returns true when some mission was re-planned.
  bool repair_place(PlaceIndex p, Minutes now, const Mode& mode) {
    const std::uint32_t capacity = map.places[p].capacity;
    bool any = false;
    for (std::size_t guard = 0; guard < 4 * slots.size() + 16; ++guard) {
      const auto over = ledger.first_overfull(p, capacity, now);
      if (!over) return any;
      const auto present = keep_order(p, over->present, now);
      bool moved = false;
      // Keep the C highest; move the others, higher rank first, while still over capacity.
      for (std::size_t i = capacity; i < present.size(); ++i) {
        if (!still_over(p, over->at_min)) break;
        const MissionIndex j = present[i];
        Slot& slot = slots[j];
        if (!slot.placed || pinned_at(j, p, now)) continue;
        std::vector<TimeWindow> full;
        ledger.full_windows(p, capacity, slot.row.uav, -kInf, settings.slot_margin_min, full);
        for (const TimeWindow& w : full) {
          const bool known =
              std::any_of(slot.own_blocks.begin(), slot.own_blocks.end(), [&](const PlaceBlock& b) {
                return b.place == p && b.window.from_min == w.from_min &&
                       b.window.to_min == w.to_min;
              });
          if (!known) slot.own_blocks.push_back({p, w});
        }
        std::ostringstream why;
        why << map.places[p].id << " over capacity at minute " << over->at_min;
        const std::uint32_t day = slot.day;
        const bool started = position_at(slot.row, now).kind != Position::before;
        if (!replan(j, now, mode, RerouteReason::capacity, why.str())) continue;
        moved = true;
        if (!started && day_of(slot.row.departure_min) > day) delay(j, now, mode);
      }
      if (!moved) return any;  // nothing can move: left to the fall-back after the rounds
      any = true;
    }
    return any;
  }

  // Nothing fitted on the mission's day: it moves to the next day, dispatched afresh (Section 6.1
  // step 4; the rank's T_MP(realtime) grows with the wait).
  void delay(MissionIndex m, Minutes now, const Mode& mode) {
    Slot& slot = slots[m];
    std::vector<Reroute> history = std::move(slot.row.reroutes);
    const std::uint32_t next_day = slot.day + 1;
    uncommit(m);
    slot.earliest = std::max(slot.earliest, next_day * kDayMin);
    Reroute record;
    record.at_min = now;
    record.reason = RerouteReason::delayed;
    record.detail = "nothing fits on day " + std::to_string(slot.day) + ": moved to day " +
                    std::to_string(next_day);
    record.from_min = slot.earliest;
    dispatch(m, now, mode);
    record.from_place =
        slot.row.outbound.empty() ? slot.mission.destination : slot.row.outbound.front().place;
    slot.row.reroutes = std::move(history);
    slot.row.reroutes.push_back(record);
  }

  // --- Reports ---------------------------------------------------------------------------------

  // Missions whose plans, from `now` on, fly through the zone or are on the ground in it while
  // it is active.
  bool crosses(const MissionResult& row, const Ring& ring, const TimeWindow& window,
               Minutes now) const {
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

  bool charges_in(const MissionResult& row, const std::vector<bool>& inside,
                  const TimeWindow& window, Minutes now) const {
    for (const auto* stops : {&row.outbound, &row.inbound})
      for (std::size_t k = 0; k + 1 < stops->size(); ++k) {
        const Stop& s = (*stops)[k];
        if (!inside[s.place] || s.depart_min <= now || s.charge_min <= 0) continue;
        if (window.meets(s.arrive_min, s.depart_min)) return true;
      }
    return false;
  }

  std::vector<MissionIndex> replan_all(const std::vector<MissionIndex>& affected, Minutes now,
                                       RerouteReason reason, const std::string& detail) {
    std::vector<MissionIndex> changed;
    bumped_.clear();
    const Mode mode = emergency_mode();
    auto order = affected;
    std::sort(order.begin(), order.end(),
              [this](MissionIndex a, MissionIndex b) { return before_in_rank(a, b); });
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (replan(order[i], now, mode, reason, detail)) changed.push_back(order[i]);
      report("reroute", i + 1, order.size(), now);
    }
    for (MissionIndex m : settle(now))
      changed.push_back(m);
    changed.insert(changed.end(), bumped_.begin(), bumped_.end());
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    return changed;
  }

  std::vector<MissionIndex> weather(const WeatherReport& w) {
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

  std::vector<MissionIndex> closure(const ClosureReport& c) {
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

  // --- Section 6.2 -----------------------------------------------------------------------------

  std::vector<RegionChange> update_regions(Minutes at) {
    const std::size_t n = map.places.size();
    std::vector<bool> is_store(n, false);
    for (const FleetStore& s : map.stores)
      is_store[s.place] = true;
    std::vector<StoreIndex> best(n);
    std::vector<Minutes> best_min(n, kInf);
    // Candidates and their bounds first (the bound cache is filled serially), then the searches.
    std::vector<std::vector<std::pair<Minutes, StoreIndex>>> candidates(n);
    for (PlaceIndex p = 0; p < n; ++p) {
      best[p] = map.region[p];
      // A delivery point keeps the region it came with (it may come after this call).
      if (is_store[p] || map.places[p].destination_only) continue;
      candidates[p].push_back({bound(map.region[p], p), map.region[p]});
      for (StoreIndex s : neighbours[map.region[p]])
        candidates[p].push_back({bound(s, p), s});
      // The current store first, then the others by bound.
      std::stable_sort(candidates[p].begin() + 1, candidates[p].end());
    }
    parallel_for(n, settings.threads, [&](std::size_t i) {
      const PlaceIndex p = static_cast<PlaceIndex>(i);
      for (const auto& [reach, s] : candidates[p]) {
        if (!std::isfinite(reach) || legs.after_working_minutes(at, reach) - at >= best_min[p])
          continue;
        LegRequest request;
        request.source = map.stores[s].place;
        request.target = p;
        request.start_min = at;
        request.algorithm = settings.algorithm;
        const Plan plan = legs.route(request, world);
        if (plan.status != Status::ok) continue;
        const Minutes minutes = plan.stops.back().arrive_min - at;
        if (minutes < best_min[p] - 1e-9) best_min[p] = minutes, best[p] = s;
      }
    });
    std::vector<RegionChange> changes;
    for (PlaceIndex p = 0; p < n; ++p)
      if (best[p] != map.region[p]) {
        changes.push_back({p, map.region[p], best[p], best_min[p]});
        map.region[p] = best[p];
      }
    if (!changes.empty()) compute_neighbours();
    return changes;
  }

  // --- Where the UAVs are ----------------------------------------------------------------------

  UavStatus status_at(UavIndex u, Minutes t) const {
    UavStatus status;
    status.uav = u;
    status.store = uav_store[u];
    const FleetPlace& home_place = map.places[home(u)];
    status.x_km = home_place.x_km;
    status.y_km = home_place.y_km;
    status.place = home(u);
    for (const Busy& b : busy[u]) {
      if (t < b.from_min || t >= b.to_min) continue;
      const MissionResult& row = slots[b.mission].row;
      status.mission = b.mission;
      const Position at = position_at(row, t);
      const auto& stops = at.outbound ? row.outbound : row.inbound;
      if (at.kind == Position::before || at.kind == Position::grounded) {
        const Stop& s = at.kind == Position::before ? row.outbound.front() : stops[at.stop];
        const FleetPlace& place = map.places[s.place];
        status.x_km = place.x_km;
        status.y_km = place.y_km;
        status.place = s.place;
        status.energy = at.kind == Position::before
                            ? 1.0
                            : legs.battery_at(s.place, s.arrive_min, s.energy_in, t, world);
        status.state = s.charge_min > 0 && status.energy < s.energy_out - 1e-9 ? UavState::charging
                                                                               : UavState::waiting;
      } else if (at.kind == Position::flying) {
        const Stop& a = stops[at.stop];
        const Stop& b2 = stops[at.stop + 1];
        const double f = (t - a.depart_min) / std::max(1e-9, b2.arrive_min - a.depart_min);
        const FleetPlace& pa = map.places[a.place];
        const FleetPlace& pb = map.places[b2.place];
        status.x_km = pa.x_km + f * (pb.x_km - pa.x_km);
        status.y_km = pa.y_km + f * (pb.y_km - pa.y_km);
        status.place.reset();
        status.state = UavState::flying;
        status.energy = a.energy_out;
      }
      return status;
    }
    return status;
  }
};

Dispatcher::Dispatcher(FleetMap map, RoutingSettings settings) {
  const auto problems = fleet_problems(map, settings);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  state_ = std::make_unique<State>(std::move(map), std::move(settings));
}
Dispatcher::~Dispatcher() = default;
Dispatcher::Dispatcher(Dispatcher&&) noexcept = default;
Dispatcher& Dispatcher::operator=(Dispatcher&&) noexcept = default;

const FleetMap& Dispatcher::map() const {
  return state_->map;
}
const RoutingSettings& Dispatcher::settings() const {
  return state_->settings;
}

std::vector<MissionIndex> Dispatcher::add_missions(std::span<const Mission> missions,
                                                   Minutes now_min) {
  State& s = *state_;
  std::vector<MissionIndex> added;
  for (const Mission& mission : missions) {
    if (mission.destination >= s.map.places.size())
      throw std::invalid_argument("mission " + mission.id + ": no such destination");
    if (mission.store && *mission.store >= s.map.stores.size())
      throw std::invalid_argument("mission " + mission.id + ": no such store");
    if (!(mission.weight > 0))
      throw std::invalid_argument("mission " + mission.id + ": the weight must be positive");
    const MissionIndex m = static_cast<MissionIndex>(s.slots.size());
    Slot slot;
    slot.mission = mission;
    slot.row.mission = m;
    slot.row.id = mission.id;
    slot.row.release_min = mission.release_min;
    slot.earliest = mission.release_min;
    slot.day = day_of(std::max(now_min, mission.release_min));
    s.slots.push_back(std::move(slot));
    added.push_back(m);
  }
  std::vector<MissionIndex> to_plan;
  for (MissionIndex m : added) {
    Slot& slot = s.slots[m];
    const PlaceIndex dest = slot.mission.destination;
    s.estimate(m);
    bool at_store = false;
    for (const FleetStore& store : s.map.stores)
      at_store = at_store || store.place == dest;
    if (at_store) {
      s.mark_undeliverable(m, "the destination is a store");
      continue;
    }
    to_plan.push_back(m);
  }
  if (s.settings.planner == Planner::prioritized)
    s.plan_prioritized(to_plan, now_min);
  else
    s.plan_rank(to_plan, now_min);
  return added;
}

std::vector<MissionIndex> Dispatcher::report_weather(const WeatherReport& report) {
  return state_->weather(report);
}
std::vector<MissionIndex> Dispatcher::report_closure(const ClosureReport& report) {
  if (report.place >= state_->map.places.size())
    throw std::invalid_argument("closure " + report.id + ": no such place");
  return state_->closure(report);
}
std::vector<RegionChange> Dispatcher::update_regions(Minutes at_min) {
  return state_->update_regions(at_min);
}

PlaceIndex Dispatcher::add_place(FleetPlace place, StoreIndex region) {
  State& s = *state_;
  if (!place.destination_only)
    throw std::invalid_argument("place " + place.id +
                                ": only delivery points (destination_only) are added later");
  FleetMap grown = s.map;  // checked as the map it would make
  grown.places.push_back(place);
  grown.region.push_back(region);
  const auto problems = fleet_problems(grown, s.settings);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  const auto index = static_cast<PlaceIndex>(s.map.places.size());
  s.map.places.push_back(std::move(place));
  s.map.region.push_back(region);
  const FleetPlace& added = s.map.places.back();
  s.world.closed.push_back(added.closed);
  s.world.factors.emplace_back();
  for (const State::Cloud& cloud : s.clouds)
    if (inside_or_on(cloud.ring, added.x_km, added.y_km))
      s.world.factors.back().push_back({cloud.window, cloud.factor});
  s.ledger.add_place();
  for (auto& row : s.bound_cache)
    row.push_back(std::nan(""));
  s.legs.place_added();
  return index;
}

std::size_t Dispatcher::mission_count() const {
  return state_->slots.size();
}
const MissionResult& Dispatcher::mission(MissionIndex index) const {
  return state_->slots.at(index).row;
}
std::vector<MissionResult> Dispatcher::missions() const {
  std::vector<MissionResult> rows;
  rows.reserve(state_->slots.size());
  for (const Slot& slot : state_->slots)
    rows.push_back(slot.row);
  return rows;
}

std::vector<Reservation> Dispatcher::reservations(Minutes from_min, Minutes to_min) const {
  const State& s = *state_;
  std::vector<Reservation> out;
  for (PlaceIndex p = 0; p < s.map.places.size(); ++p) {
    // One span per stay: a UAV's touching spans at a place (the delivery instant and the stay
    // before the return, say) become one, under the mission that began it.
    std::vector<Reservation> here;
    for (const LedgerEntry& e : s.ledger.at(p))
      here.push_back({p, e.from_min, e.to_min, e.mission, e.uav});
    std::sort(here.begin(), here.end(), [](const Reservation& a, const Reservation& b) {
      if (a.uav != b.uav) return a.uav < b.uav;
      if (a.from_min != b.from_min) return a.from_min < b.from_min;
      return a.mission < b.mission;
    });
    std::vector<Reservation> merged;
    for (const Reservation& r : here) {
      if (!merged.empty() && merged.back().uav == r.uav && r.from_min <= merged.back().to_min) {
        merged.back().to_min = std::max(merged.back().to_min, r.to_min);
        continue;
      }
      merged.push_back(r);
    }
    for (const Reservation& r : merged)
      if (r.from_min <= to_min && r.to_min >= from_min) out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const Reservation& a, const Reservation& b) {
    if (a.place != b.place) return a.place < b.place;
    if (a.from_min != b.from_min) return a.from_min < b.from_min;
    return a.uav < b.uav;
  });
  return out;
}

std::vector<UavStatus> Dispatcher::uavs(Minutes at_min) const {
  std::vector<UavStatus> out;
  for (UavIndex u = 0; u < state_->uav_store.size(); ++u)
    out.push_back(state_->status_at(u, at_min));
  return out;
}
std::uint32_t Dispatcher::uav_count() const {
  return static_cast<std::uint32_t>(state_->uav_store.size());
}
StoreIndex Dispatcher::store_of(UavIndex uav) const {
  return state_->uav_store.at(uav);
}
std::string Dispatcher::uav_id(UavIndex uav) const {
  const State& s = *state_;
  return s.map.places[s.map.stores[s.uav_store.at(uav)].place].id + "-" +
         std::to_string(s.uav_number[uav]);
}
std::uint32_t Dispatcher::repair_rounds() const {
  return state_->repair_rounds;
}
void Dispatcher::set_progress(ProgressCallback progress) {
  state_->progress = std::move(progress);
}
const LegSearchStats& Dispatcher::leg_search_stats() const {
  return state_->legs.stats();
}

}  // namespace sunroute::dispatch
