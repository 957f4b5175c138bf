#pragma once
// One leg's route search for the dispatcher (internal to core/dispatch): a core Instance built from
// the fleet map around one leg, with the constraints of the moment (closures, no-fly zones,
// charge factors, the places other UAVs fill), solved by name, and the plan mapped back to
// fleet place indices.
//
// Speed: the search sees only the places inside an ellipse around the leg (RoutingSettings::
// horizon_km), and the whole map only when nothing flies inside it. Thread-safe: every query
// builds its own instance, graph and charging model.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "core/charging.hpp"
#include "core/dispatch/fleet.hpp"
#include "core/dispatch/ledger.hpp"

namespace sunroute::dispatch {

// What the dispatcher knows of the world at the moment, in fleet place indices.
struct World {
  explicit World(const FleetMap& map);
  std::vector<std::vector<TimeWindow>> closed;  // per place: known and reported closures
  std::vector<NoFlyZone> no_fly;
  std::vector<std::vector<std::pair<TimeWindow, double>>> factors;  // per place: cloud factors
};

struct LegRequest {
  PlaceIndex source = 0;
  PlaceIndex target = 0;
  Minutes start_min = 0;
  Energy start_energy = 1;
  std::string algorithm = "exact";
  std::uint32_t nop_max = 0;                            // 0: the settings' own
  const std::vector<PlaceBlock>* own_blocks = nullptr;  // a mission's own blocks (rank protocol)
  const Ledger* ledger = nullptr;                       // others' reservations, when honoured
  UavIndex uav = 0;                                     // whose reservations are its own
  // The UAV's own store: it always has room there, whatever visitors reserved.
  PlaceIndex home = static_cast<PlaceIndex>(-1);
  bool fallback_to_exact = true;  // a heuristic that finds nothing is followed by exact
  // The UAV is on the ground at the source (or lands there next) and cannot leave in time for a
  // block there: no block at the source applies, it leaves when it can.
  bool free_source = false;
};

struct LegSearchStats {
  std::atomic<std::uint64_t> queries{0};
  std::atomic<std::uint64_t> widened{0};    // queries retried on the whole map
  std::atomic<std::uint64_t> fallbacks{0};  // emergency heuristic that fell back to exact
  std::atomic<std::uint64_t> solve_us{0};   // time in the solver
  std::atomic<std::uint64_t> places{0};     // places per query, summed
};

class LegSearch {
 public:
  LegSearch(const FleetMap& map, const RoutingSettings& settings);

  // The plan, stops in fleet indices; status no_route (with a reason) when nothing flies.
  Plan route(const LegRequest& request, const World& world) const;

  // A lower bound on the mission time from `from` to `to` leaving full at any time under any
  // constraints: the static exact optimum on the whole map with every place charging at its
  // peak rate all day (no model charges faster, constraints only add time).
  Minutes static_bound(PlaceIndex from, PlaceIndex to) const;

  // The earliest time at which [t0, t] holds `minutes` of flying and charging time: daylight
  // minutes without night flight (no UAV flies or charges in the dark), plain minutes otherwise.
  // Turns a bound on flight and charge minutes into a bound on the arrival.
  Minutes after_working_minutes(Minutes t0, Minutes minutes) const;

  Km distance(PlaceIndex a, PlaceIndex b) const;
  Minutes flight_min(PlaceIndex a, PlaceIndex b) const;
  // The battery at time t of a UAV that landed at `place` at `arrive_min` with `energy_in` and
  // has stayed on the ground since, charging by the model and the world's factors, up to full.
  Energy battery_at(PlaceIndex place, Minutes arrive_min, Energy energy_in, Minutes t,
                    const World& world) const;
  // Daylight minutes in [t0, t1] (for splitting a stop's charging at a reroute).
  Minutes daylight_minutes(Minutes t0, Minutes t1) const;
  const RoutingSettings& settings() const { return settings_; }
  LegSearchStats& stats() const { return stats_; }
  // The map gained its last place (Dispatcher::add_place): the whole-map models take it in.
  void place_added();

 private:
  Plan solve_on(const LegRequest& request, const World& world, bool whole_map,
                const std::string& algorithm) const;

  const FleetMap& map_;
  const RoutingSettings& settings_;
  Instance base_;         // every field but the places and the query's own
  Instance static_base_;  // the whole map under static charging at peak rates, for bounds
  std::unique_ptr<ChargingModel> charging_;  // on the whole map, for battery_at
  std::vector<std::uint32_t> capacity_;
  mutable LegSearchStats stats_;
};

}  // namespace sunroute::dispatch
