#pragma once
// Charging models behind one interface (Equations 3 and 11-13 of the paper). Algorithms and the
// schedule builder see only ChargingModel, so time-dependent models plug in without touching them.
// Rates are battery fractions per minute; times are minutes on the instance's clock.
#include <memory>
#include <string_view>
#include <vector>

#include "core/model.hpp"

namespace sunroute {

class ChargingModel {
 public:
  virtual ~ChargingModel() = default;
  virtual std::string_view name() const = 0;
  // Charging rate at `place` at time t (battery fraction per minute, >= 0).
  virtual double rate(PlaceIndex place, Minutes t) const = 0;
  // Energy gained by charging at `place` from t0 to t1 (t1 >= t0).
  virtual Energy energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const = 0;
  // The time t1 >= t0 at which charging from t0 has gained `energy` (>= 0); +infinity if never.
  virtual Minutes time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const = 0;
  // True when rate() does not depend on time (the static algorithms of Section 4 need this).
  virtual bool is_static() const = 0;
};

// Equation 3: gaining e of the battery at place i takes e * full_charge_min / rho_i minutes.
class StaticCharging final : public ChargingModel {
 public:
  explicit StaticCharging(const Instance& instance);
  std::string_view name() const override { return "static"; }
  double rate(PlaceIndex place, Minutes) const override { return rate_[place]; }
  Energy energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const override;
  Minutes time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const override;
  bool is_static() const override { return true; }
  // Minutes per unit of energy at `place`: the "price" of the gas station problem.
  Minutes minutes_per_energy(PlaceIndex place) const { return 1.0 / rate_[place]; }

 private:
  std::vector<double> rate_;  // rho_i / full_charge_min
};

// The model the instance names ("static"); nullptr for an unknown name.
std::unique_ptr<ChargingModel> make_charging_model(const Instance& instance);

}  // namespace sunroute
