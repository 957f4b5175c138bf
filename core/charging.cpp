#include "core/charging.hpp"

#include <limits>

namespace sunroute {

StaticCharging::StaticCharging(const Instance& instance) {
  rate_.reserve(instance.places.size());
  for (const Place& place : instance.places)
    rate_.push_back(place.rho / instance.uav.full_charge_min);
}

Energy StaticCharging::energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const {
  return t1 > t0 ? (t1 - t0) * rate_[place] : 0.0;
}

Minutes StaticCharging::time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const {
  if (energy <= 0) return t0;
  if (rate_[place] <= 0) return std::numeric_limits<Minutes>::infinity();
  return t0 + energy / rate_[place];
}

std::unique_ptr<ChargingModel> make_charging_model(const Instance& instance) {
  if (instance.charging == "static") return std::make_unique<StaticCharging>(instance);
  return nullptr;
}

}  // namespace sunroute
