#pragma once
// Test helpers for the dispatcher: fleet maps drawn as text (the drawing rules of
// tests/core/core_fixtures.hpp) and small checks.
#include <map>
#include <string>
#include <vector>

#include "core/dispatch/dispatcher.hpp"
#include "core/dispatch/fleet.hpp"

namespace sunroute::test {

// Every letter is a place (efficiency from `rho`, default 1; capacity from `capacity`, default
// `default_capacity`); the letters in `stores` are stores with that many UAVs. Regions: the
// nearest store (ties: the first store in alphabetical order).
dispatch::FleetMap fleet_map(const std::vector<std::string>& rows, Km km_per_cell,
                             const std::map<char, Efficiency>& rho,
                             const std::map<char, std::uint32_t>& stores,
                             const std::map<char, std::uint32_t>& capacity = {},
                             std::uint32_t default_capacity = 1);

PlaceIndex place_of(const dispatch::FleetMap& map, char id);
dispatch::StoreIndex store_at(const dispatch::FleetMap& map, char id);

// Static charging (Equation 3, no nights) and the paper's UAV: times a reader can check by hand.
dispatch::RoutingSettings static_settings(dispatch::Planner planner);

dispatch::Mission mission(const std::string& id, PlaceIndex destination, Minutes release,
                          double weight = 1);

// The ids of a plan's places ("S", "A", "D").
std::string path_of(const dispatch::FleetMap& map, const std::vector<Stop>& stops);

// Every row must be continuous: times non-decreasing, the outbound from the store to the
// destination, the return from there back to the store, batteries within [reserve, 1] and legs
// that the battery allows. Catch2 REQUIREs inside.
void require_consistent(const dispatch::FleetMap& map, const dispatch::RoutingSettings& settings,
                        const std::vector<dispatch::MissionResult>& rows);

}  // namespace sunroute::test
