#pragma once
// The planners' reservation ledger (internal to core/dispatch): every ground span of every
// plan, per place, with the UAV and the mission, and the two questions the planners ask: when
// is a place full for a UAV (blocks for its next search), and where is it over capacity.
// The validator in occupancy.cpp answers the second question again with its own code.
#include <optional>
#include <span>
#include <vector>

#include "core/dispatch/fleet.hpp"

namespace sunroute::dispatch {

struct LedgerEntry {
  Minutes from_min = 0;  // closed span [from_min, to_min]
  Minutes to_min = 0;
  MissionIndex mission = 0;
  UavIndex uav = 0;
};

struct Overfull {
  Minutes at_min = 0;                 // the earliest moment over capacity
  Minutes until_min = 0;              // the end of that over-capacity stretch
  std::vector<MissionIndex> present;  // missions on the ground then (distinct, by index)
};

class Ledger {
 public:
  explicit Ledger(std::size_t places) : places_(places), by_mission_() {}

  void add(MissionIndex mission, UavIndex uav, PlaceIndex place, Minutes from_min, Minutes to_min);
  void remove(MissionIndex mission);
  std::span<const LedgerEntry> at(PlaceIndex place) const { return places_[place]; }
  void add_place() { places_.emplace_back(); }  // the map gained a place (empty so far)

  // Windows in which `place` already holds `capacity` UAVs other than `uav` (touching spans of
  // one UAV count once), from `from_min` on, each grown by `margin` on both sides, as half-open
  // windows [start - margin, end + margin).
  void full_windows(PlaceIndex place, std::uint32_t capacity, UavIndex uav, Minutes from_min,
                    Minutes margin, std::vector<TimeWindow>& out) const;
  // The earliest moment at or after `from_min` at which `place` holds more than `capacity` UAVs,
  // or nothing.
  std::optional<Overfull> first_overfull(PlaceIndex place, std::uint32_t capacity,
                                         Minutes from_min) const;

 private:
  std::vector<std::vector<LedgerEntry>> places_;
  std::vector<std::vector<PlaceIndex>> by_mission_;  // places each mission has entries at
};

}  // namespace sunroute::dispatch
