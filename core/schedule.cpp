#include "core/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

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

}  // namespace

Plan schedule_route(const Graph& graph, const ChargingModel& charging, const Route& route) {
  const Instance& instance = graph.instance();
  const Uav& uav = instance.uav;
  if (route.places.empty()) return no_route("the route is empty");
  auto name = [&](PlaceIndex place) { return instance.places[place].id; };

  Plan plan;
  plan.status = Status::ok;
  Minutes clock = instance.start_min;
  Energy energy = 1.0;  // the UAV leaves the source full (Assumption 3.2.2)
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
    const Energy wanted = std::min(1.0, route.depart_energy[i]);
    const Minutes ready =
        wanted > energy + kEpsilon ? charging.time_to_gain(place, clock, wanted - energy) : clock;
    if (!std::isfinite(ready))
      return no_route("charging at " + name(place) + " never reaches the battery level needed");
    const Minutes departure =
        instance.night_flight ? ready : charging.next_daylight_flight(ready, flight);
    if (!std::isfinite(departure)) {
      std::ostringstream why;
      why << "leg " << name(place) << " -> " << name(next) << " takes " << flight
          << " min, longer than any daylight";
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
      why << "leg " << name(place) << " -> " << name(next) << " is " << km << " km: leaving with "
          << stop.energy_out << " of the battery lands with " << landing << ", below the reserve "
          << uav.reserve;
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
