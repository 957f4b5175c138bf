#pragma once
// A dispatcher's whole state as plain data: what Dispatcher::checkpoint() gives and
// Dispatcher::restore() takes back. A server that persists its calls (core/dispatch/dispatcher.hpp)
// stores one of these now and then, so that a restart restores it and replays only the calls
// after it instead of the whole log (docs/FLEET.md, "Restart").
//
// The invariant: restore(checkpoint()) is the dispatcher it was taken from. The same calls made to
// both give the same answers and the same state again, to the last bit of every double (nothing
// here is rounded). What is left out is what the dispatcher derives from the rest: the route
// search's instances (from the map and settings), the neighbouring regions (from the map's
// regions), the best rate on the map and the UAVs' numbering (from its places and stores), and the
// cache of lower bounds (refilled as searches ask).
#include <cstdint>
#include <utility>
#include <vector>

#include "core/dispatch/fleet.hpp"
#include "core/model.hpp"

namespace sunroute::dispatch {

// A UAV is busy with a mission from the start of its outbound plan (it is committed then, at the
// store) to its landing back at the store.
struct Busy {
  Minutes from_min = 0;
  Minutes to_min = 0;
  MissionIndex mission = 0;
};

// A mission as the dispatcher keeps it: the caller's mission, its result row, and the planners'
// own bookkeeping.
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

// A cloud report as applied (the window from the report's arrival on), kept for delivery points
// added later, which get its factor when they are inside it.
struct AppliedCloud {
  std::vector<std::pair<Km, Km>> ring;
  TimeWindow window;
  double factor = 1;
};

struct DispatcherCheckpoint {
  FleetMap map;  // as it is now: delivery points added, regions updated
  RoutingSettings settings;
  // What the searches know of the world, per place of the map: closures (known and reported) and
  // cloud factors; and the no-fly zones.
  std::vector<std::vector<TimeWindow>> closed;
  std::vector<std::vector<std::pair<TimeWindow, double>>> factors;
  std::vector<NoFlyZone> no_fly;
  std::vector<AppliedCloud> clouds;
  // Every ground span of the reservation ledger, by place and in the ledger's order at each place.
  std::vector<Reservation> ledger;
  std::vector<Slot> slots;              // per mission index
  std::vector<std::vector<Busy>> busy;  // per UAV, in the timeline's order
  std::uint32_t repair_rounds = 0;      // rank protocol rounds so far
};

}  // namespace sunroute::dispatch
