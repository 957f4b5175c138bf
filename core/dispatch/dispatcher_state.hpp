#pragma once
// Dispatcher::State, private to core/dispatch: what the dispatcher knows (the map, the world's
// reports, the UAVs' timelines, the reservation ledger, the missions) and what changes it. Its
// member functions are defined by idea, one file each (named with each group below); docs/FLEET.md
// explains the choices. Times are minutes of the instance clock, batteries fractions of a full one.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/dispatch/checkpoint.hpp"
#include "core/dispatch/dispatcher.hpp"
#include "core/dispatch/geometry.hpp"
#include "core/dispatch/ledger.hpp"
#include "core/dispatch/leg_search.hpp"

namespace sunroute::dispatch {

inline constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();

inline std::uint32_t day_of(Minutes t) {
  return static_cast<std::uint32_t>(std::floor(t / kDayMin));
}

// How a search treats the others: capacity-free (the rank protocol's first plans and repairs,
// which see only their own blocks) or honouring every reservation (prioritized, reports).
struct Mode {
  bool honour_ledger = true;
  std::string algorithm = "exact";
  std::uint32_t nop_max = 0;  // 0: the settings' own
};

// Where a UAV is on its mission at some time.
struct Position {
  enum Kind { before, grounded, flying, done } kind = before;
  bool outbound = true;
  std::size_t stop = 0;  // grounded: the stop; flying: the stop it took off from
};
Position position_at(const MissionResult& row, Minutes t);  // positions.cpp

// f(0) .. f(n - 1), on up to `threads` threads (each index once, in no particular order).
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

struct Dispatcher::State {
  State(FleetMap m, RoutingSettings s);  // dispatcher.cpp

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
  Efficiency best_rho = 0;
  Efficiency max_rho_at(PlaceIndex p) const { return std::max(best_rho, map.places[p].rho); }
  // Cloud reports so far, as applied (the window from the report on), for places added later.
  using Cloud = AppliedCloud;
  std::vector<Cloud> clouds;
  // The missions bump_followers re-dispatched since replan_all began.
  std::vector<MissionIndex> bumped_;

  PlaceIndex home(UavIndex uav) const { return map.stores[uav_store[uav]].place; }

  // A mission's round trip from where its UAV is (plan_trip).
  struct Trip {
    bool ok = false;
    bool late = false;  // would not be home by the deadline
    std::string reason;
    std::vector<Stop> outbound;  // from the start place to the destination (empty: unchanged)
    std::vector<Stop> inbound;   // from the destination home
  };
  // A store's UAV and trip for a mission (best_at_store).
  struct Choice {
    bool ok = false;
    UavIndex uav = 0;
    Trip trip;
    Minutes delivery = kInf;
    std::string reason;
  };
  // A UAV free at the store from `start` to `end` (gaps).
  struct Gap {
    Minutes start;
    Minutes end;
    UavIndex uav;
  };

  // UAV timelines and the ledger (timelines.cpp).
  void commit(MissionIndex m, UavIndex uav, std::vector<Stop> out, std::vector<Stop> in);
  void uncommit(MissionIndex m);
  void refresh_row(Slot& slot);
  void mark_undeliverable(MissionIndex m, std::string reason);

  // Route searches, the round trip and lower bounds on mission times (trip_search.cpp).
  Minutes bound(StoreIndex s, PlaceIndex p) const;
  Minutes return_bound(PlaceIndex from, PlaceIndex store, Energy energy) const;
  Minutes round_trip_bound(StoreIndex s, PlaceIndex dest) const;
  Plan route(PlaceIndex from, PlaceIndex to, Minutes t, Energy energy, UavIndex uav,
             const Mode& mode, const std::vector<PlaceBlock>* blocks,
             bool free_source = false) const;
  std::vector<TimeWindow> stay_blocks(PlaceIndex dest, UavIndex uav, Minutes from, const Mode& mode,
                                      const std::vector<PlaceBlock>& own) const;
  Trip plan_trip(MissionIndex m, UavIndex uav, PlaceIndex from, Minutes t, Energy energy,
                 bool outbound, const Mode& mode, bool free_source = false,
                 Minutes deadline = kInf) const;

  // Dispatch: the store and UAV that deliver a mission soonest (uav_choice.cpp).
  std::vector<Gap> gaps(StoreIndex s, Minutes t0, Minutes min_length) const;
  Minutes earliest_start(StoreIndex s, Minutes t0) const;
  Choice best_at_store(MissionIndex m, StoreIndex s, Minutes t0, const Mode& mode,
                       Minutes cutoff = kInf) const;
  void dispatch(MissionIndex m, Minutes now, const Mode& mode);

  // Re-planning from where a UAV will be (replan.cpp).
  bool replan(MissionIndex m, Minutes now, const Mode& mode, RerouteReason reason,
              const std::string& detail);
  void bump_followers(MissionIndex m, Minutes now, const Mode& mode);

  // The rank, the search modes and the two planners (planners.cpp).
  double rank(const Slot& slot) const;
  bool before_in_rank(MissionIndex a, MissionIndex b) const;
  Mode planning_mode(bool honour) const;
  Mode emergency_mode() const;
  void estimate(MissionIndex m, Minutes now);
  void report_progress(std::string_view phase, std::size_t done, std::size_t total,
                       Minutes clock) const;
  void plan_prioritized(std::vector<MissionIndex> order, Minutes now);
  void plan_rank(std::vector<MissionIndex> order, Minutes now);

  // The rank protocol's repair of places over capacity, Section 6.1 (rank_repair.cpp).
  bool still_over(PlaceIndex p, Minutes t) const;
  void repair(Minutes now);
  std::vector<MissionIndex> settle(Minutes now);
  bool pinned_at(MissionIndex m, PlaceIndex p, Minutes now) const;
  std::vector<MissionIndex> keep_order(PlaceIndex p, std::vector<MissionIndex> present,
                                       Minutes now) const;
  bool repair_place(PlaceIndex p, Minutes now, const Mode& mode);
  void delay(MissionIndex m, Minutes now, const Mode& mode);

  // Weather and closure reports, Section 6.3 (reports.cpp).
  bool crosses(const MissionResult& row, const Ring& ring, const TimeWindow& window,
               Minutes now) const;
  bool charges_in(const MissionResult& row, const std::vector<bool>& inside,
                  const TimeWindow& window, Minutes now) const;
  std::vector<MissionIndex> replan_all(const std::vector<MissionIndex>& affected, Minutes now,
                                       RerouteReason reason, const std::string& detail);
  std::vector<MissionIndex> weather(const WeatherReport& w);
  std::vector<MissionIndex> closure(const ClosureReport& c);

  // Regions and their neighbours, Section 6.2 (regions.cpp).
  void compute_neighbours();
  std::vector<RegionChange> update_regions(Minutes at);

  // Where the UAVs are (positions.cpp).
  UavStatus status_at(UavIndex u, Minutes t) const;
};

}  // namespace sunroute::dispatch
