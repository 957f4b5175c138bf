#pragma once
// A lower bound on the charge a UAV still needs from a place and battery level to the target,
// for pruning the time-dependent exact solver (internal to core/algorithms).
//
// It is the static gas-station problem of exact.cpp solved backwards from the target, with no
// flight cost and each place's charge priced at best_peak / peak (energy at the best place of the
// map that the same sun-time would give): the energy ladder of every place, Dijkstra on its
// reversed edges. The ladder assumes the UAV lands with the reserve or after filling up; the
// search asks about any battery level, so a query also looks one leg ahead (leave without
// charging, charge at the neighbour). Any real plan must charge at least this much best-place
// energy, whatever the clock, so the earliest time the best place could gather it bounds the
// arrival from below.
#include <vector>

#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/search_meter.hpp"

namespace sunroute {

class ChargeBound {
 public:
  // Builds the ladders of every place (so every out-edge of the map) within the meter's limits:
  // it asks the meter for the ladders' memory before allocating them and reads the clock as it
  // goes. When the meter stops it, the bound is unusable (complete() is false).
  ChargeBound(const Graph& graph, const ChargingModel& charging, SearchMeter& meter);
  ~ChargeBound();
  ChargeBound(const ChargeBound&) = delete;
  ChargeBound& operator=(const ChargeBound&) = delete;
  bool complete() const { return complete_; }
  // Best-place energy still to charge from `place` with `energy` on board; +inf if the target
  // cannot be reached from there. Exact for static charging with no flight cost.
  Energy needed(PlaceIndex place, Energy energy) const;
  // The shortest flyable distance from `place` to the target; +inf if none.
  Km km_to_target(PlaceIndex place) const { return km_to_target_[place]; }

  // The part of needed() that charges at `place` itself: never below needed(), and cheaper.
  Energy charging_here(PlaceIndex place, Energy energy) const;

 private:
  const Graph& graph_;
  const Uav& uav_;
  std::vector<std::size_t> begin_;  // rungs of place v: begin_[v] .. begin_[v + 1] - 1
  std::vector<Energy> level_;       // per rung: battery level, ascending per place, top = 1
  std::vector<double> to_go_;       // per rung: best-place energy still needed from it
  std::vector<double> price_;       // per place: best peak rate / its peak rate (>= 1)
  std::vector<Energy> direct_;      // per place: level to fly straight to the target (+inf)
  std::vector<Km> km_to_target_;
  PlaceIndex target_;
  SearchMeter& meter_;
  std::uint64_t held_ = 0;  // bytes of the tables above, counted by the meter
  bool complete_ = false;
};

}  // namespace sunroute
