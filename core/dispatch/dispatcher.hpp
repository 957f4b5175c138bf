#pragma once
// The dispatcher: missions in, plans and reservations out, as a state that changes
// only through the calls below, in the order they are made. The same calls in the same order
// give the same state (no clocks, no randomness, threads only for independent searches), so a
// server may persist its inputs and replay them after a restart.
//
// What it does (docs/FLEET.md):
//  - dispatch: each mission gets the UAV that delivers it soonest among its region's store and
//    the neighbouring stores (regions that share a reachable leg), counting the time until the
//    UAV is free; it flies store -> destination, charges there if it must, flies back home;
//  - capacity (Section 6.1): the rank protocol or the prioritized planner (RoutingSettings);
//  - local map updating (Section 6.2): update_regions, and closures as PlaceBlocks;
//  - weather (Section 6.3): every affected mission re-planned from where it will be.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/dispatch/checkpoint.hpp"
#include "core/dispatch/fleet.hpp"

namespace sunroute::dispatch {

struct LegSearchStats;  // core/dispatch/leg_search.hpp

// Where a UAV is at some time.
struct UavStatus {
  UavIndex uav = 0;
  StoreIndex store = 0;
  UavState state = UavState::idle;
  Km x_km = 0;
  Km y_km = 0;
  std::optional<MissionIndex> mission;  // the mission it is busy with
  std::optional<PlaceIndex> place;      // on the ground: where
  Energy energy = 1;                    // battery (on the ground: now; flying: at take-off)
};

// A place that moved to another store's region (Section 6.2).
struct RegionChange {
  PlaceIndex place = 0;
  StoreIndex from = 0;
  StoreIndex to = 0;
  Minutes mission_min = 0;  // the new store's mission time to the place at the reference time
};

// A report the route searches could not carry (Dispatcher::weather_problem, closure_problem).
struct ReportProblem {
  std::size_t index = 0;  // the report, of those checked together, that goes over a bound
  std::string field;      // what is over: "area" (the polygon) or "window" (what is in force)
  std::string message;    // what is over, with the count and the bound
};

// Problems with a map or settings, in words; empty when the dispatcher can use them.
std::vector<std::string> fleet_problems(const FleetMap& map, const RoutingSettings& settings);

class Dispatcher {
 public:
  // Throws std::invalid_argument when fleet_problems() reports anything.
  Dispatcher(FleetMap map, RoutingSettings settings);
  // The dispatcher whose checkpoint() this is (core/dispatch/checkpoint.hpp). Throws
  // std::invalid_argument when fleet_problems() reports anything or the parts do not fit together
  // (sizes, indices out of range): a checkpoint from elsewhere is checked, not trusted.
  static Dispatcher restore(DispatcherCheckpoint checkpoint);
  ~Dispatcher();
  Dispatcher(Dispatcher&&) noexcept;
  Dispatcher& operator=(Dispatcher&&) noexcept;

  const FleetMap& map() const;
  const RoutingSettings& settings() const;

  // Adds missions and plans them with the configured planner at clock `now_min`: no plan departs
  // before max(now_min, release). Missions planned before keep their plans unless the rank
  // protocol's repair moves them. Returns the new missions' indices (in the order given).
  std::vector<MissionIndex> add_missions(std::span<const Mission> missions, Minutes now_min);

  // A report arriving at report.arrival_min: future planning honours it, and every mission it
  // affects is re-planned from where it will be (Section 6.3). Returns the missions whose plans
  // changed (those affected, and those whose UAV then came back too late for them).
  std::vector<MissionIndex> report_weather(const WeatherReport& report);
  std::vector<MissionIndex> report_closure(const ClosureReport& report);

  // Whether reports would take the route searches over the core's bounds (core/constraints.hpp),
  // which would make every search from then on fail. A search from time t gives the core every
  // no-fly zone and cloud factor, and every closure of its places, whose window is not over at
  // t: not only those active at one moment, those still to come too. No search starts before the
  // clock, and a report arrives at or after it, so `reports`, taken in order after everything
  // reported so far, are each checked with everything not over at its arrival: at most kMaxZones
  // zones with kMaxZoneVertices vertices (kMaxRingVertices per ring), kMaxChargeFactors factors
  // over the landing places (a search sees its own delivery point's too), and kMaxBlocks / 2
  // closures (the other half is left to the reservations that fill places). Changes nothing;
  // nothing when they fit.
  std::optional<ReportProblem> weather_problem(std::span<const WeatherReport> reports) const;
  std::optional<ReportProblem> closure_problem(std::span<const ClosureReport> reports) const;

  // Section 6.2: every place moves to the store (its own or a neighbouring region's) that
  // serves it in the shortest mission time, leaving at `at_min` with a full battery on an empty
  // map. Missions already planned keep their stores. Returns what moved.
  std::vector<RegionChange> update_regions(Minutes at_min);

  // Adds a delivery point (place.destination_only) to the map in `region` and returns its
  // index, for missions to it that come later. The state is then the one a dispatcher given the
  // point from the start would reach by the same calls (no other route uses it; cloud reports
  // so far apply to it), so a server adds points as missions bring them without a replay.
  // Throws std::invalid_argument for a place that is not destination_only or is not valid.
  PlaceIndex add_place(FleetPlace place, StoreIndex region);

  std::size_t mission_count() const;
  const MissionResult& mission(MissionIndex index) const;
  std::vector<MissionResult> missions() const;  // a copy of every row, by index
  // Every ground span meeting [from_min, to_min], sorted by place then time (a UAV at its own
  // store is left out: it takes no capacity there).
  std::vector<Reservation> reservations(Minutes from_min, Minutes to_min) const;
  std::vector<UavStatus> uavs(Minutes at_min) const;
  std::uint32_t uav_count() const;
  StoreIndex store_of(UavIndex uav) const;
  std::string uav_id(UavIndex uav) const;  // "<store place id>-<k>", k from 1
  std::uint32_t repair_rounds() const;     // rank protocol rounds so far

  // The whole state, for restore(): a copy (the missions' rows and plans, the ledger, the reports).
  DispatcherCheckpoint checkpoint() const;

  void set_progress(ProgressCallback progress);
  // Route searches so far: how many, and the time in the solver (for benchmarks).
  const LegSearchStats& leg_search_stats() const;

 private:
  struct State;
  Dispatcher() = default;
  std::unique_ptr<State> state_;
};

}  // namespace sunroute::dispatch
