#pragma once
// A day (or several) as a discrete-event simulation: missions released over time,
// UAVs dispatched, charging, deliveries, returns, weather and closure reports arriving, reroutes.
// Pure core: no I/O; the CLI writes the rows, totals and tracks as CSV, JSON and GeoJSON.
#include <span>
#include <vector>

#include "core/dispatch/dispatcher.hpp"
#include "core/dispatch/fleet.hpp"

namespace sunroute::dispatch {

enum class Lookahead {
  day,      // a day's missions are known at 06:00 of that day and planned together (Section 6.1)
  release,  // each mission becomes known at its release time
};

struct SimulationInput {
  FleetMap map;
  std::vector<Mission> missions;
  std::vector<WeatherReport> weather;
  std::vector<ClosureReport> closures;
  RoutingSettings settings;
  Lookahead lookahead = Lookahead::day;
  bool update_regions = false;  // run Section 6.2's region update at minute 0 first
};

struct SimulationResult {
  std::vector<MissionResult> missions;  // in input order
  Totals totals;
  std::vector<UavTrack> tracks;  // one per UAV, points in time order
  std::vector<SimEvent> events;  // in time order (ties: the order they happened)
  std::vector<Reservation> reservations;
  std::vector<RegionChange> region_changes;
  // The independent validator's findings over the final plans (core/dispatch/occupancy.hpp):
  // empty when no place is ever over capacity.
  std::vector<std::string> capacity_violations;
};

SimulationResult simulate(const SimulationInput& input, const ProgressCallback& progress = {});

// Totals of a set of rows (what simulate() puts in SimulationResult::totals).
Totals totals_of(const FleetMap& map, std::span<const MissionResult> rows, std::uint32_t fleet_size,
                 std::uint32_t repair_rounds);

}  // namespace sunroute::dispatch
