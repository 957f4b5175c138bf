// Dispatcher::checkpoint and Dispatcher::restore: the state out as plain data and back in, with
// the derived parts (searches, neighbours, numbering) rebuilt by the constructor.
#include <stdexcept>
#include <string>

#include "core/dispatch/dispatcher_state.hpp"

namespace sunroute::dispatch {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("the checkpoint does not fit together: " + what);
}

void check_stops(const std::vector<Stop>& stops, std::size_t places, const std::string& where) {
  for (const Stop& stop : stops)
    require(stop.place < places, where + " stops at a place the map does not have");
}

// Every index points into the map, the fleet and the missions; sizes are one per place or UAV.
void check_fits(const DispatcherCheckpoint& c) {
  const std::size_t places = c.map.places.size();
  const std::size_t missions = c.slots.size();
  std::size_t uavs = 0;
  for (const FleetStore& store : c.map.stores)
    uavs += store.uavs;
  require(c.closed.size() == places, "closures for " + std::to_string(c.closed.size()) +
                                         " places, the map has " + std::to_string(places));
  require(c.factors.size() == places, "cloud factors for " + std::to_string(c.factors.size()) +
                                          " places, the map has " + std::to_string(places));
  require(c.busy.size() == uavs, "timelines of " + std::to_string(c.busy.size()) +
                                     " UAVs, the fleet has " + std::to_string(uavs));
  for (const Reservation& r : c.ledger)
    require(r.place < places && r.mission < missions && r.uav < uavs,
            "a reservation names a place, mission or UAV that is not there");
  for (const auto& line : c.busy)
    for (const Busy& b : line)
      require(b.mission < missions, "a UAV is busy with a mission that is not there");
  for (std::size_t m = 0; m < missions; ++m) {
    const Slot& slot = c.slots[m];
    const std::string where = "mission " + std::to_string(m);
    require(slot.row.mission == m,
            where + " has the row of mission " + std::to_string(slot.row.mission));
    require(slot.mission.destination < places, where + " goes to a place the map does not have");
    require(!slot.mission.store || *slot.mission.store < c.map.stores.size(),
            where + " names a store the map does not have");
    require(!slot.placed || (slot.row.store < c.map.stores.size() && slot.row.uav < uavs),
            where + " is placed with a store or UAV the fleet does not have");
    require(!slot.placed || (!slot.row.outbound.empty() && !slot.row.inbound.empty()),
            where + " is placed without plans");
    check_stops(slot.row.outbound, places, where);
    check_stops(slot.row.inbound, places, where);
    for (const PlaceBlock& block : slot.own_blocks)
      require(block.place < places, where + " avoids a place the map does not have");
    for (const Reroute& reroute : slot.row.reroutes)
      require(reroute.from_place < places, where + " was re-planned from a place not on the map");
  }
}

}  // namespace

DispatcherCheckpoint Dispatcher::checkpoint() const {
  const State& s = *state_;
  DispatcherCheckpoint c;
  c.map = s.map;
  c.settings = s.settings;
  c.closed = s.world.closed;
  c.factors = s.world.factors;
  c.no_fly = s.world.no_fly;
  c.clouds = s.clouds;
  for (PlaceIndex p = 0; p < s.map.places.size(); ++p)
    for (const LedgerEntry& e : s.ledger.at(p))
      c.ledger.push_back({p, e.from_min, e.to_min, e.mission, e.uav});
  c.slots = s.slots;
  c.busy = s.busy;
  c.repair_rounds = s.repair_rounds;
  return c;
}

Dispatcher Dispatcher::restore(DispatcherCheckpoint c) {
  const auto problems = fleet_problems(c.map, c.settings);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  check_fits(c);
  Dispatcher restored;
  restored.state_ = std::make_unique<State>(std::move(c.map), std::move(c.settings));
  State& s = *restored.state_;
  s.world.closed = std::move(c.closed);
  s.world.factors = std::move(c.factors);
  s.world.no_fly = std::move(c.no_fly);
  s.clouds = std::move(c.clouds);
  // In the stored order: at each place the ledger then holds its entries as it did.
  for (const Reservation& r : c.ledger)
    s.ledger.add(r.mission, r.uav, r.place, r.from_min, r.to_min);
  s.slots = std::move(c.slots);
  s.busy = std::move(c.busy);
  s.repair_rounds = c.repair_rounds;
  return restored;
}

}  // namespace sunroute::dispatch
