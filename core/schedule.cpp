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

  Plan plan;
  plan.status = Status::ok;
  Minutes clock = instance.start_min;
  Energy energy = 1.0;  // the UAV leaves the source full (Assumption 3.2.2)
  for (std::size_t i = 0; i < route.places.size(); ++i) {
    const PlaceIndex place = route.places[i];
    Stop stop{place, clock, clock, 0.0, energy, energy};
    const bool last = i + 1 == route.places.size();
    if (!last) {
      const Energy wanted = std::min(1.0, route.depart_energy[i]);
      if (wanted > energy + kEpsilon) {
        const Minutes done = charging.time_to_gain(place, clock, wanted - energy);
        if (!std::isfinite(done)) {
          std::ostringstream why;
          why << "charging at " << instance.places[place].id << " never reaches " << wanted;
          return no_route(why.str());
        }
        stop.charge_min = done - clock;
        stop.depart_min = done;
        stop.energy_out = wanted;
      }
      const PlaceIndex next = route.places[i + 1];
      const Km km = graph.distance(place, next);
      const Energy landing = stop.energy_out - uav.flight_energy(km);
      if (landing < uav.reserve - kEpsilon) {
        std::ostringstream why;
        why << "leg " << instance.places[place].id << " -> " << instance.places[next].id << " is "
            << km << " km: leaving with " << stop.energy_out << " of the battery lands with "
            << landing << ", below the reserve " << uav.reserve;
        return no_route(why.str());
      }
      plan.charge_min += stop.charge_min;
      plan.flight_min += uav.flight_min(km);
      plan.distance_km += km;
      clock = stop.depart_min + uav.flight_min(km);
      energy = std::max(landing, uav.reserve);  // clamp rounding below the reserve
    }
    plan.stops.push_back(stop);
  }
  plan.total_min = plan.stops.back().arrive_min - instance.start_min;
  return plan;
}

}  // namespace sunroute
