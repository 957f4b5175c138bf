#include "core/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/constraints.hpp"

namespace sunroute {

Energy fill_level(const Uav& uav, Km rest_km) {
  return std::min(1.0, uav.reserve + uav.flight_energy(rest_km));
}

std::vector<Km> cumulative_km(const Graph& graph, const std::vector<PlaceIndex>& places) {
  std::vector<Km> km(places.size(), 0.0);
  for (std::size_t i = 1; i < places.size(); ++i)
    km[i] = km[i - 1] + graph.distance(places[i - 1], places[i]);
  return km;
}

namespace {

Plan no_route(std::string reason) {
  Plan plan;
  plan.status = Status::no_route;
  plan.reason = std::move(reason);
  return plan;
}

// The take-off time whose landing, a flight of `flight` minutes later, is `open` (a block's end)
// and not before it: `open - flight`, nudged up where rounding would land a hair early.
Minutes take_off_to_land_at(Minutes open, Minutes flight) {
  Minutes departure = open - flight;
  while (departure + flight < open)
    departure = std::nextafter(departure, std::numeric_limits<Minutes>::infinity());
  return departure;
}

std::string span(Minutes from, Minutes to) {
  std::ostringstream text;
  text << "from " << from << " to " << to << " min";
  return text.str();
}

}  // namespace

Plan schedule_route(const Graph& graph, const ChargingModel& charging, const Route& route,
                    std::span<const Minutes> depart_not_before) {
  const Instance& instance = graph.instance();
  const Uav& uav = instance.uav;
  if (route.places.empty()) return no_route("the route is empty");
  auto name = [&](PlaceIndex place) { return instance.places[place].id; };
  const bool windows = has_time_windows(instance);
  // Each take-off rule moves the take-off to the end of a window or to a morning, and a window
  // can move it once only, so this many rounds always settle it.
  const std::size_t max_rounds = 2 * (instance.no_fly.size() + instance.blocks.size()) + 4;

  Plan plan;
  plan.status = Status::ok;
  Minutes clock = instance.start_min;
  Energy energy = instance.start_energy;  // Assumption 3.2.2 when it is 1
  for (std::size_t i = 0; i < route.places.size(); ++i) {
    const PlaceIndex place = route.places[i];
    Stop stop{place, clock, clock, 0.0, 0.0, energy, energy};
    if (i + 1 == route.places.size()) {
      plan.stops.push_back(stop);
      break;
    }
    const PlaceIndex next = route.places[i + 1];
    const Km km = graph.distance(place, next);
    const Minutes flight = uav.flight_min(km);
    // Words for the reasons of a failure, built only then (this is the heuristic's inner loop).
    auto leg = [&] { return "leg " + name(place) + " -> " + name(next); };
    const Energy wanted = std::min(1.0, route.depart_energy[i]);
    const Minutes ready =
        wanted > energy + kEpsilon ? charging.time_to_gain(place, clock, wanted - energy) : clock;
    if (!std::isfinite(ready))
      return no_route("charging at " + name(place) + " never reaches the battery level needed");
    Minutes departure = ready;
    if (i < depart_not_before.size()) departure = std::max(departure, depart_not_before[i]);
    // What the take-off waits for beyond the charge (the last rule that moved it), for the
    // reason of a failure.
    enum class Wait { charge, daylight, zone, landing } waiting = Wait::charge;
    std::size_t waiting_zone = 0;
    const PlaceBlock* waiting_block = nullptr;
    auto waiting_for = [&]() -> std::string {
      switch (waiting) {
        case Wait::charge:
          return "charging for " + leg();
        case Wait::daylight:
          return "waiting for daylight to fly " + leg();
        case Wait::zone: {
          const TimeWindow& active = instance.no_fly[waiting_zone].window;
          return "waiting for no-fly zone " + std::to_string(waiting_zone) + " (" +
                 span(active.from_min, active.to_min) + ") to clear " + leg();
        }
        case Wait::landing:
          return "waiting for " + name(next) + " to open (blocked " +
                 span(waiting_block->window.from_min, waiting_block->window.to_min) + ")";
      }
      return {};
    };
    const std::vector<std::size_t> zones =
        instance.no_fly.empty() ? std::vector<std::size_t>{} : zones_on_leg(instance, place, next);
    for (std::size_t round = 0;; ++round) {
      if (round == max_rounds)
        return no_route(leg() + ": no take-off time satisfies daylight, zones and blocks");
      const Minutes before = departure;
      if (!instance.night_flight) {
        departure = charging.next_daylight_flight(departure, flight);
        if (!std::isfinite(departure)) {
          std::ostringstream why;
          why << leg() << " takes " << flight << " min, longer than any daylight";
          if (before > ready) why << " after " << before << " min (" << waiting_for() << ")";
          return no_route(why.str());
        }
        if (departure > before) waiting = Wait::daylight;
      }
      for (const std::size_t z : zones) {
        const TimeWindow& active = instance.no_fly[z].window;
        if (!active.meets(departure, departure + flight)) continue;
        departure = active.to_min;
        waiting = Wait::zone;
        waiting_zone = z;
      }
      if (windows)
        if (const PlaceBlock* block =
                block_meeting(instance, next, departure + flight, departure + flight)) {
          departure = take_off_to_land_at(block->window.to_min, flight);
          waiting = Wait::landing;
          waiting_block = block;
        }
      if (departure == before) break;
    }
    if (windows)
      if (const PlaceBlock* block = block_meeting(instance, place, clock, departure)) {
        std::ostringstream why;
        why << name(place) << " is blocked " << span(block->window.from_min, block->window.to_min)
            << ": ";
        if (block->window.meets(clock, clock))
          why << "the UAV " << (i == 0 ? "starts" : "lands") << " there at " << clock << " min";
        else
          why << "the UAV on the ground there since " << clock << " min cannot take off before "
              << departure << " min (" << waiting_for() << ")";
        return no_route(why.str());
      }
    // On the ground the panels charge whenever the sun shines, up to a full battery.
    stop.energy_out =
        std::max(energy, std::min(1.0, energy + charging.energy_gained(place, clock, departure)));
    const Minutes charged_until =
        std::min(departure, charging.time_to_gain(place, clock, stop.energy_out - energy));
    stop.depart_min = departure;
    stop.charge_min = charging.daylight_minutes(clock, charged_until);
    stop.wait_min = std::max(0.0, departure - clock - stop.charge_min);
    const Energy landing = stop.energy_out - uav.flight_energy(km);
    if (landing < uav.reserve - kEpsilon) {
      std::ostringstream why;
      why << leg() << " is " << km << " km: leaving with " << stop.energy_out
          << " of the battery lands with " << landing << ", below the reserve " << uav.reserve;
      return no_route(why.str());
    }
    plan.charge_min += stop.charge_min;
    plan.wait_min += stop.wait_min;
    plan.flight_min += flight;
    plan.distance_km += km;
    clock = departure + flight;
    energy = std::max(landing, uav.reserve);  // clamp rounding below the reserve
    plan.stops.push_back(stop);
  }
  plan.total_min = plan.stops.back().arrive_min - instance.start_min;
  return plan;
}

}  // namespace sunroute
