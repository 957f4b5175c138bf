#include "tests/core/core_fixtures.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/constraints.hpp"
#include "core/graph.hpp"
#include "core/schedule.hpp"
#include "core/validator.hpp"

namespace sunroute::test {

Instance ascii_map(const std::vector<std::string>& rows, Km km_per_cell,
                   const std::map<char, Efficiency>& rho, char source, char target) {
  Instance instance;
  std::map<char, PlaceIndex> seen;
  for (std::size_t row = 0; row < rows.size(); ++row) {
    for (std::size_t col = 0; col < rows[row].size(); ++col) {
      const char c = rows[row][col];
      if (c == '.' || c == ' ') continue;
      if (!std::isalpha(static_cast<unsigned char>(c)))
        throw std::invalid_argument(std::string("unexpected character '") + c + "' in the map");
      if (seen.count(c)) throw std::invalid_argument(std::string("place ") + c + " drawn twice");
      const auto efficiency = rho.find(c);
      if (efficiency == rho.end())
        throw std::invalid_argument(std::string("place ") + c + " has no efficiency");
      seen[c] = static_cast<PlaceIndex>(instance.places.size());
      instance.places.push_back({std::string(1, c), static_cast<double>(col) * km_per_cell,
                                 static_cast<double>(rows.size() - 1 - row) * km_per_cell,
                                 efficiency->second});
    }
  }
  if (!seen.count(source) || !seen.count(target))
    throw std::invalid_argument("the source or the target is not drawn");
  instance.source = seen[source];
  instance.target = seen[target];
  return instance;
}

PlaceIndex index_of(const Instance& instance, const std::string& id) {
  for (PlaceIndex i = 0; i < instance.places.size(); ++i)
    if (instance.places[i].id == id) return i;
  throw std::invalid_argument("no place " + id);
}

std::vector<PlaceIndex> path_through(const Instance& instance, std::string_view letters) {
  std::vector<PlaceIndex> path;
  for (const char letter : letters)
    path.push_back(index_of(instance, std::string(1, letter)));
  return path;
}

std::vector<std::string> stop_ids(const Instance& instance, const Plan& plan) {
  std::vector<std::string> ids;
  for (const Stop& stop : plan.stops)
    ids.push_back(instance.places[stop.place].id);
  return ids;
}

std::vector<PlaceIndex> places_of(const Plan& plan) {
  std::vector<PlaceIndex> path;
  for (const Stop& stop : plan.stops)
    path.push_back(stop.place);
  return path;
}

void require_valid(const Instance& instance, const Plan& plan) {
  const auto charging = make_charging_model(instance);
  REQUIRE(charging != nullptr);
  const std::vector<std::string> violations = validate_plan(instance, *charging, plan);
  std::ostringstream listing;
  for (const std::string& violation : violations)
    listing << "\n  " << violation;
  INFO("plan status " << to_string(plan.status) << ", " << plan.stops.size() << " stops, "
                      << violations.size() << " violations:" << listing.str());
  REQUIRE(violations.empty());
}

Plan run(const Instance& instance, std::string_view algorithm) {
  INFO("algorithm " << algorithm);
  const Plan plan = solve(instance, algorithm);
  require_valid(instance, plan);
  return plan;
}

bool reports(const std::vector<std::string>& found, const std::string& words) {
  for (const std::string& line : found)
    if (line.find(words) != std::string::npos) return true;
  return false;
}

bool not_worse(double a, double b) {
  return a <= b + 1e-6 * std::max(1.0, std::abs(b));
}

double uniform(std::mt19937_64& bits, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(bits() >> 11) * 0x1.0p-53;
}

double integrate_rate(const ChargingModel& model, PlaceIndex place, Minutes t0, Minutes t1) {
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / 0.001)));
  const double h = (t1 - t0) / n;
  double sum = (model.rate(place, t0) + model.rate(place, t1)) / 2;
  for (int i = 1; i < n; ++i)
    sum += model.rate(place, t0 + i * h);
  return sum * h;
}

Instance showcase_map() {
  return ascii_map(
      {
          "...............M...............",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "S........P...........Q........D",
      },
      0.08, {{'S', 0.1}, {'P', 0.1}, {'M', 0.5}, {'Q', 1.0}, {'D', 0.1}}, 'S', 'D');
}

std::optional<Minutes> check_exact_dynamic(const Instance& instance) {
  const Plan exact = solve(instance, "exact");
  require_valid(instance, exact);  // the validator integrates the rate numerically
  if (exact.status != Status::ok) return std::nullopt;
  REQUIRE(exact.stats.lower_bound_min.has_value());
  const double gap = exact.total_min - *exact.stats.lower_bound_min;
  CHECK(gap >= -1e-9);
  CHECK(gap <= 0.5);
  // Without the certificate the plan is the same, stop for stop, and carries no bound.
  Instance uncertified = instance;
  uncertified.budget.certify = false;
  const Plan same = solve(uncertified, "exact");
  CHECK_FALSE(same.stats.lower_bound_min.has_value());
  CHECK(same.status == exact.status);
  CHECK(same.total_min == exact.total_min);
  REQUIRE(same.stops.size() == exact.stops.size());
  for (std::size_t i = 0; i < same.stops.size(); ++i) {
    CHECK(same.stops[i].place == exact.stops[i].place);
    CHECK(same.stops[i].depart_min == exact.stops[i].depart_min);
    CHECK(same.stops[i].energy_out == exact.stops[i].energy_out);
  }
  // Without fleet-dispatch constraints polishing recovers the off-grid timing of every path it
  // tries, and exact is never worse than anything. Blocks, zones and factors end off the grid,
  // where the grid plan may take off up to a step late and polishing need not recover it: exact
  // is then within its certified gap of every plan (none beats its lower bound).
  const bool plain = instance.blocks.empty() && instance.no_fly.empty() &&
                     instance.charge_factors.empty() && instance.start_energy == 1;
  for (const AlgorithmInfo& info : algorithms()) {
    if (!info.dynamic_charging || info.name == "exact") continue;
    const Plan plan = solve(instance, info.name);
    INFO(info.name);
    require_valid(instance, plan);
    if (plan.status == Status::ok) {
      CHECK(exact.total_min <= plan.total_min + (plain ? 0.0 : gap) + 1e-6);
      CHECK(*exact.stats.lower_bound_min <= plan.total_min + 1e-6);
    }
  }
  return gap;
}

Minutes brute_force_two_stops(const Instance& instance) {
  const Graph graph(instance);
  const auto charging = make_charging_model(instance);
  const Uav& uav = instance.uav;
  double brute = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<PlaceIndex>> paths{
      {0, 1}, {0, 2, 1}, {0, 3, 1}, {0, 2, 3, 1}, {0, 3, 2, 1}};
  for (const auto& path : paths) {
    bool flyable = true;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      flyable = flyable && graph.is_edge(path[i], path[i + 1]);
    if (!flyable) continue;
    auto enough = [&](std::size_t i) {
      return uav.reserve + uav.flight_energy(graph.distance(path[i], path[i + 1]));
    };
    std::vector<Energy> levels(path.size(), 0.0);
    levels[0] = 1.0;
    if (path.size() == 3) levels[1] = enough(1);
    const int scan = path.size() == 4 ? 4000 : 1;
    for (int k = 0; k <= scan; ++k) {
      if (path.size() == 4) {
        levels[1] = enough(1) + (1.0 - enough(1)) * k / scan;
        levels[2] = enough(2);
      }
      const Plan plan = schedule_route(graph, *charging, {path, levels});
      if (plan.status == Status::ok) brute = std::min(brute, plan.total_min);
    }
  }
  return brute;
}

Minutes brute_force_grid(const Instance& instance, Minutes step, Minutes horizon_min) {
  const Graph graph(instance);
  const auto charging = make_charging_model(instance);
  const Uav& uav = instance.uav;
  const auto steps = static_cast<std::size_t>(std::ceil(horizon_min / step));
  auto time = [&](std::size_t k) { return instance.start_min + static_cast<double>(k) * step; };
  const std::size_t n = instance.places.size();
  std::vector<std::vector<TimeWindow>> blocks(n);
  for (const PlaceBlock& block : instance.blocks)
    blocks[block.place].push_back(block.window);
  auto blocked = [&](PlaceIndex place, Minutes a, Minutes b) {
    for (const TimeWindow& window : blocks[place])
      if (window.meets(a, b)) return true;
    return false;
  };
  // Per leg, the windows of the zones it crosses or touches.
  std::vector<std::vector<std::vector<TimeWindow>>> zones(n,
                                                          std::vector<std::vector<TimeWindow>>(n));
  for (PlaceIndex p = 0; p < n; ++p)
    for (PlaceIndex q = 0; q < n; ++q)
      for (const NoFlyZone& zone : instance.no_fly)
        if (p != q && leg_meets_zone(instance, p, q, zone)) zones[p][q].push_back(zone.window);
  std::vector<std::vector<double>> best(n, std::vector<double>(steps + 1, -1.0));
  Minutes arrival = std::numeric_limits<Minutes>::infinity();
  if (blocked(instance.source, instance.start_min, instance.start_min)) return arrival;
  best[instance.source][0] = instance.start_energy;
  for (std::size_t k = 0; k < steps; ++k) {
    const Minutes t = time(k);
    for (PlaceIndex p = 0; p < n; ++p) {
      const double energy = best[p][k];
      if (energy < 0 || p == instance.target) continue;
      if (!blocked(p, t, time(k + 1))) {
        const double waited = std::min(1.0, energy + charging->energy_gained(p, t, time(k + 1)));
        best[p][k + 1] = std::max(best[p][k + 1], waited);
      }
      for (PlaceIndex q = 0; q < n; ++q) {
        if (!graph.is_edge(p, q)) continue;
        const Km km = graph.distance(p, q);
        const double landed = energy - uav.flight_energy(km);
        if (landed < uav.reserve - kEpsilon) continue;
        const Minutes flight = uav.flight_min(km), landing = t + flight;
        if (!instance.night_flight && charging->next_daylight_flight(t, flight) > t) continue;
        bool zone = false;
        for (const TimeWindow& window : zones[p][q])
          zone = zone || window.meets(t, landing);
        if (zone) continue;
        if (q == instance.target) {
          if (!blocked(q, landing, landing)) arrival = std::min(arrival, landing);
          continue;
        }
        const auto enter =
            static_cast<std::size_t>(std::ceil((landing - instance.start_min) / step - 1e-9));
        if (enter > steps || blocked(q, landing, time(enter))) continue;
        const double charged =
            std::min(1.0, landed + charging->energy_gained(q, landing, time(enter)));
        best[q][enter] = std::max(best[q][enter], charged);
      }
    }
  }
  return arrival - instance.start_min;
}

Instance corridor(std::uint32_t places, Km length_km, std::uint64_t seed) {
  Instance instance;
  std::mt19937_64 bits(seed);
  instance.places.push_back({"S", 0, 0.5, 1.0});
  instance.places.push_back({"D", length_km, 0.5, 1.0});
  for (std::uint32_t i = 0; i < places; ++i)
    instance.places.push_back({"L" + std::to_string(i), uniform(bits, 0, length_km),
                               uniform(bits, 0, 1), uniform(bits, 0.1, 1)});
  instance.source = 0;
  instance.target = 1;
  return instance;
}

Instance building_map(const std::vector<Efficiency>& roofs) {
  Instance instance;
  instance.places = {{"S", 0, 0, 0.6}, {"D", 2.4, 0, 0.5}};
  for (std::size_t i = 0; i < roofs.size(); ++i)
    instance.places.push_back({"R" + std::to_string(i), 1.2, 0, roofs[i]});
  instance.target = 1;
  instance.charging_model = "kaplanis";
  return instance;
}

}  // namespace sunroute::test
