#pragma once
// Charging models behind one interface (Equations 3, 5 and 11-13 of the paper). Algorithms and the
// schedule builder see only ChargingModel, so later models plug in without touching them (the sun
// of a real place and date: SolarPositionCharging, core/solar_position.hpp). Rates are battery
// fractions per minute; times are minutes on the instance's clock (0 = 06:00 of day 0, 1440
// minutes a day).
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "core/model.hpp"

namespace sunroute {

// A maximal run of daylight on the instance's clock: the sun charges on (rise, set).
struct Daylight {
  Minutes rise, set;
};

class ChargingModel {
 public:
  virtual ~ChargingModel() = default;
  virtual std::string_view name() const = 0;
  // Charging rate at `place` at time t (battery fraction per minute, >= 0).
  virtual double rate(PlaceIndex place, Minutes t) const = 0;
  // Energy gained by charging at `place` from t0 to t1 (t1 >= t0), ignoring the full battery.
  virtual Energy energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const = 0;
  // Energy gained from time 0 to t, ignoring the full battery: non-decreasing in t, and
  // energy_gained(p, t0, t1) = cumulative_energy(p, t1) - cumulative_energy(p, t0).
  virtual Energy cumulative_energy(PlaceIndex place, Minutes t) const = 0;
  // The earliest t1 >= t0 at which charging from t0 has gained `energy` (>= 0); +inf if never.
  virtual Minutes time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const = 0;
  // Minutes of [t0, t1] in which the sun charges at all (daylight).
  virtual Minutes daylight_minutes(Minutes t0, Minutes t1) const = 0;
  // The earliest t' >= t such that a flight of `flight` minutes from t' lies in daylight; +inf if
  // no day is long enough. Used unless the instance allows night flight.
  virtual Minutes next_daylight_flight(Minutes t, Minutes flight) const = 0;
  // The first run of daylight that ends after t (t may lie inside it); {-inf, +inf} when the sun
  // never sets (static charging), {+inf, +inf} when no daylight is left.
  virtual Daylight daylight_run(Minutes t) const = 0;
  // The highest rate this place ever reaches (for admissible bounds).
  virtual double peak_rate(PlaceIndex place) const = 0;
  // A lower bound on the time at which ANY place, charging from t, could have gained `energy`
  // (for the exact solver's pruning). +inf if never.
  virtual Minutes earliest_gain_bound(Minutes t, Energy energy) const = 0;
  // True when rate() does not depend on time (the static algorithms of Section 4 need this; they
  // take the model through plain_static below).
  virtual bool is_static() const = 0;
};

// Equation 3: gaining e of the battery at place i takes e * full_charge_min / rho_i minutes, at
// any time of day (no night).
class StaticCharging final : public ChargingModel {
 public:
  explicit StaticCharging(const Instance& instance);
  std::string_view name() const override { return "static"; }
  double rate(PlaceIndex place, Minutes) const override { return rate_[place]; }
  Energy energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const override;
  Energy cumulative_energy(PlaceIndex place, Minutes t) const override { return t * rate_[place]; }
  Minutes time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const override;
  Minutes daylight_minutes(Minutes t0, Minutes t1) const override { return t1 - t0; }
  Minutes next_daylight_flight(Minutes t, Minutes) const override { return t; }
  Daylight daylight_run(Minutes) const override;
  double peak_rate(PlaceIndex place) const override { return rate_[place]; }
  Minutes earliest_gain_bound(Minutes t, Energy energy) const override;
  bool is_static() const override { return true; }
  // Minutes per unit of energy at `place`: the "price" of the gas station problem.
  Minutes minutes_per_energy(PlaceIndex place) const { return 1.0 / rate_[place]; }

 private:
  std::vector<double> rate_;  // rho_i / full_charge_min
  double best_rate_ = 0;
};

// The paper's model (Equation 5 with a1 = 0, a2 = rho_peak): efficiency
// rho_peak * cos(pi (tau - 360) / 720) for tau = t mod 1440 in the daylight [0, 720] (06:00 to
// 18:00), zero at night. Its integral and the asin inverse (Equations 11 and 12) are closed forms
// that run across nights: a charge not done by sunset goes on next morning.
class KaplanisCharging final : public ChargingModel {
 public:
  static constexpr Minutes kDay = 1440;      // minutes per day
  static constexpr Minutes kDaylight = 720;  // 06:00 to 18:00
  explicit KaplanisCharging(const Instance& instance);
  std::string_view name() const override { return "kaplanis"; }
  double rate(PlaceIndex place, Minutes t) const override;
  Energy energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const override;
  Energy cumulative_energy(PlaceIndex place, Minutes t) const override {
    return peak_rate_[place] * sun(t);
  }
  Minutes time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const override;
  Minutes daylight_minutes(Minutes t0, Minutes t1) const override;
  Minutes next_daylight_flight(Minutes t, Minutes flight) const override;
  Daylight daylight_run(Minutes t) const override;
  double peak_rate(PlaceIndex place) const override { return peak_rate_[place]; }
  Minutes earliest_gain_bound(Minutes t, Energy energy) const override;
  bool is_static() const override { return false; }

  // The cumulative sun of one unit of peak efficiency: integral of max(0, cos(...)) from 0 to t,
  // in minutes (720 * 2 / pi per day). energy_gained = peak_rate * (sun(t1) - sun(t0)).
  static Minutes sun(Minutes t);
  // Its inverse: the earliest t with sun(t) >= value.
  static Minutes sun_inverse(Minutes value);

 private:
  std::vector<double> peak_rate_;  // rho_peak / full_charge_min
  double best_peak_rate_ = 0;
};

// Charge factors (Section 6.3: cloud cover) on any model: the base model's rate times the product
// of the factors whose windows contain t, per place. Since every factor is in [0, 1] the base's
// peak_rate stays an upper bound and its earliest_gain_bound a lower bound, so both are passed
// through; so are the sun's daylight and flying hours, which clouds do not change. Energy,
// cumulative energy and time_to_gain are exact over the pieces: on each piece the factor is a
// constant, so they are the base's closed forms scaled. The model is static only when its base is
// and no factor changes any rate (make_charging_model then returns the base itself).
class FactoredCharging final : public ChargingModel {
 public:
  FactoredCharging(std::unique_ptr<ChargingModel> base, const Instance& instance);
  const ChargingModel& base() const { return *base_; }

  std::string_view name() const override { return base_->name(); }
  double rate(PlaceIndex place, Minutes t) const override;
  Energy energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const override;
  Energy cumulative_energy(PlaceIndex place, Minutes t) const override;
  Minutes time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const override;
  Minutes daylight_minutes(Minutes t0, Minutes t1) const override {
    return base_->daylight_minutes(t0, t1);
  }
  Minutes next_daylight_flight(Minutes t, Minutes flight) const override {
    return base_->next_daylight_flight(t, flight);
  }
  Daylight daylight_run(Minutes t) const override { return base_->daylight_run(t); }
  double peak_rate(PlaceIndex place) const override { return base_->peak_rate(place); }
  Minutes earliest_gain_bound(Minutes t, Energy energy) const override {
    return base_->earliest_gain_bound(t, energy);
  }
  bool is_static() const override { return base_->is_static() && !any_piece_; }

  // The product of the factors of `place` in force at t (1 outside every window).
  double factor(PlaceIndex place, Minutes t) const;

 private:
  // A maximal span [from, to) of one place over which the product of its factors is a constant
  // other than 1. `offset`: cumulative_energy minus the base's at `from`.
  struct Piece {
    Minutes from, to;
    double factor;
    Energy offset;
  };
  // The piece of `place` that contains t or is the last one before it; nullptr if none.
  const Piece* piece_at_or_before(PlaceIndex place, Minutes t) const;

  std::unique_ptr<ChargingModel> base_;
  std::vector<std::vector<Piece>> pieces_;  // per place, sorted and disjoint
  bool any_piece_ = false;
};

// The model without its charge factors: the base of a FactoredCharging, else the model itself.
// The sun's daylight is the base's (the validator checks night flights against it).
const ChargingModel& sun_model(const ChargingModel& model);
// The static model of Equation 3 when `model` is one (possibly wrapped with factors that change
// nothing): what the static algorithms of Section 4 need. nullptr otherwise.
const StaticCharging* plain_static(const ChargingModel& model);

// The charging models by name, for input checks and listings.
std::span<const std::string_view> charging_model_names();
// The model the instance names (instance.charging_model), wrapped in a FactoredCharging when
// some instance.charge_factors entry changes a rate (a factor below 1 over a non-empty window);
// nullptr for an unknown name. Throws std::invalid_argument when the instance lacks what the
// model needs ("solar-position" without a valid instance.site; solar_site_problem in
// core/solar_position.hpp says what is wrong).
std::unique_ptr<ChargingModel> make_charging_model(const Instance& instance);

}  // namespace sunroute
