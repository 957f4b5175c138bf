#include "tests/core/dispatch/fleet_fixtures.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "tests/core/core_fixtures.hpp"

namespace sunroute::test {

using namespace dispatch;

FleetMap fleet_map(const std::vector<std::string>& rows, Km km_per_cell,
                   const std::map<char, Efficiency>& rho,
                   const std::map<char, std::uint32_t>& stores,
                   const std::map<char, std::uint32_t>& capacity, std::uint32_t default_capacity) {
  // ascii_map wants an efficiency for every letter and a source and target: give it both.
  std::map<char, Efficiency> all;
  for (const std::string& row : rows)
    for (char c : row)
      if (c != '.' && c != ' ') all[c] = rho.count(c) ? rho.at(c) : 1.0;
  const char any = all.begin()->first;
  const Instance drawn = ascii_map(rows, km_per_cell, all, any, any);
  FleetMap map;
  for (const Place& p : drawn.places) {
    const char c = p.id[0];
    map.places.push_back(
        {p.id, p.x_km, p.y_km, p.rho, capacity.count(c) ? capacity.at(c) : default_capacity, {}});
  }
  for (const auto& [c, uavs] : stores)
    map.stores.push_back({place_of(map, c), uavs});
  for (const FleetPlace& p : map.places)
    map.region.push_back(nearest_store(map, p.x_km, p.y_km));
  return map;
}

PlaceIndex place_of(const FleetMap& map, char id) {
  for (PlaceIndex p = 0; p < map.places.size(); ++p)
    if (map.places[p].id == std::string(1, id)) return p;
  throw std::invalid_argument(std::string("no place ") + id);
}

StoreIndex store_at(const FleetMap& map, char id) {
  const PlaceIndex p = place_of(map, id);
  for (StoreIndex s = 0; s < map.stores.size(); ++s)
    if (map.stores[s].place == p) return s;
  throw std::invalid_argument(std::string("no store at ") + id);
}

RoutingSettings static_settings(Planner planner) {
  RoutingSettings settings;
  settings.charging_model = "static";
  settings.planner = planner;
  settings.time_step_min = 0.1;
  settings.horizon_km = 0;  // small maps: search them whole
  return settings;
}

Mission mission(const std::string& id, PlaceIndex destination, Minutes release, double weight) {
  Mission m;
  m.id = id;
  m.destination = destination;
  m.release_min = release;
  m.weight = weight;
  return m;
}

std::string path_of(const FleetMap& map, const std::vector<Stop>& stops) {
  std::string out;
  for (const Stop& s : stops)
    out += map.places[s.place].id;
  return out;
}

void require_consistent(const FleetMap& map, const RoutingSettings& settings,
                        const std::vector<MissionResult>& rows) {
  const Uav& uav = settings.uav;
  for (const MissionResult& row : rows) {
    if (row.status != MissionStatus::planned) continue;
    INFO("mission " << row.id << ": " << path_of(map, row.outbound) << " then "
                    << path_of(map, row.inbound));
    const PlaceIndex store = map.stores[row.store].place;
    REQUIRE(row.outbound.size() >= 2);
    REQUIRE(row.inbound.size() >= 2);
    REQUIRE(row.outbound.front().place == store);
    REQUIRE(row.inbound.back().place == store);
    REQUIRE(row.outbound.back().place == row.inbound.front().place);
    REQUIRE(row.departure_min >= row.release_min - 1e-9);
    REQUIRE(row.inbound.front().arrive_min == Approx(row.delivery_min));
    for (const auto* stops : {&row.outbound, &row.inbound})
      for (std::size_t k = 0; k < stops->size(); ++k) {
        const Stop& s = (*stops)[k];
        REQUIRE(s.depart_min >= s.arrive_min - 1e-9);
        REQUIRE(s.energy_in >= uav.reserve - 1e-6);
        REQUIRE(s.energy_out <= 1 + 1e-9);
        if (k + 1 == stops->size()) continue;
        const Stop& next = (*stops)[k + 1];
        const FleetPlace& a = map.places[s.place];
        const FleetPlace& b = map.places[next.place];
        const Km km = std::hypot(a.x_km - b.x_km, a.y_km - b.y_km);
        REQUIRE(next.arrive_min == Approx(s.depart_min + uav.flight_min(km)).margin(1e-6));
        REQUIRE(next.energy_in == Approx(s.energy_out - uav.flight_energy(km)).margin(1e-6));
      }
  }
}

}  // namespace sunroute::test
