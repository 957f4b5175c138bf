#include "core/charging.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/solar_position.hpp"

namespace sunroute {
namespace {

constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();
constexpr double kPi = std::numbers::pi;
// Integral of cos(pi (tau - 360) / 720) over one daylight: 720 * 2 / pi minutes.
constexpr Minutes kSunPerDay = 2 * KaplanisCharging::kDaylight / kPi;

// rho / full_charge_min per place: the static rate, or the peak rate of a dynamic model.
std::vector<double> rates_at_rho(const Instance& instance) {
  std::vector<double> rates;
  rates.reserve(instance.places.size());
  for (const Place& place : instance.places)
    rates.push_back(place.rho / instance.uav.full_charge_min);
  return rates;
}

double highest(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

}  // namespace

StaticCharging::StaticCharging(const Instance& instance)
    : rate_(rates_at_rho(instance)), best_rate_(highest(rate_)) {}

Minutes StaticCharging::earliest_gain_bound(Minutes t, Energy energy) const {
  return energy <= 0 ? t : t + energy / best_rate_;
}

Energy StaticCharging::energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const {
  return t1 > t0 ? (t1 - t0) * rate_[place] : 0.0;
}

Minutes StaticCharging::time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const {
  if (energy <= 0) return t0;
  if (rate_[place] <= 0) return kInf;
  return t0 + energy / rate_[place];
}

KaplanisCharging::KaplanisCharging(const Instance& instance)
    : peak_rate_(rates_at_rho(instance)), best_peak_rate_(highest(peak_rate_)) {}

// Every place's rate is its peak times the same daily shape, so the best place bounds them all.
Minutes KaplanisCharging::earliest_gain_bound(Minutes t, Energy energy) const {
  if (energy <= 0) return t;
  return std::max(t, sun_inverse(sun(t) + energy / best_peak_rate_));
}

double KaplanisCharging::rate(PlaceIndex place, Minutes t) const {
  const Minutes tau = t - kDay * std::floor(t / kDay);
  if (tau > kDaylight) return 0.0;
  return peak_rate_[place] * std::max(0.0, std::cos(kPi * (tau - 360) / kDaylight));
}

Minutes KaplanisCharging::sun(Minutes t) {
  const double day = std::floor(t / kDay);
  const Minutes tau = t - kDay * day;
  const Minutes today = tau >= kDaylight
                            ? kSunPerDay
                            : kDaylight / kPi * (std::sin(kPi * (tau - 360) / kDaylight) + 1.0);
  return day * kSunPerDay + today;
}

Minutes KaplanisCharging::sun_inverse(Minutes value) {
  if (value <= 0) return 0;
  // The day in which the value is reached, and what is left of it then (in (0, kSunPerDay]).
  const double day = std::ceil(value / kSunPerDay) - 1;
  const Minutes left = std::clamp(value - day * kSunPerDay, 0.0, kSunPerDay);
  const double unit = std::clamp(left * kPi / kDaylight - 1.0, -1.0, 1.0);
  return day * kDay + 360 + kDaylight / kPi * std::asin(unit);  // Equation 12
}

Energy KaplanisCharging::energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const {
  return t1 > t0 ? peak_rate_[place] * (sun(t1) - sun(t0)) : 0.0;
}

Minutes KaplanisCharging::time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const {
  if (energy <= 0) return t0;
  if (peak_rate_[place] <= 0) return kInf;
  return std::max(t0, sun_inverse(sun(t0) + energy / peak_rate_[place]));
}

Minutes KaplanisCharging::daylight_minutes(Minutes t0, Minutes t1) const {
  auto elapsed = [](Minutes t) {
    const double day = std::floor(t / kDay);
    return day * kDaylight + std::min(t - day * kDay, kDaylight);
  };
  return t1 > t0 ? elapsed(t1) - elapsed(t0) : 0.0;
}

Daylight StaticCharging::daylight_run(Minutes) const {
  return {-kInf, kInf};
}

Daylight KaplanisCharging::daylight_run(Minutes t) const {
  const double day = std::floor(t / kDay);
  const double first = t - day * kDay < kDaylight ? day : day + 1;
  return {first * kDay, first * kDay + kDaylight};
}

Minutes KaplanisCharging::next_daylight_flight(Minutes t, Minutes flight) const {
  if (flight > kDaylight) return kInf;
  const double day = std::floor(t / kDay);
  const Minutes tau = t - day * kDay;
  if (tau + flight <= kDaylight + kEpsilon) return t;
  return (day + 1) * kDay;  // next sunrise
}

FactoredCharging::FactoredCharging(std::unique_ptr<ChargingModel> base, const Instance& instance)
    : base_(std::move(base)), pieces_(instance.places.size()) {
  std::vector<std::vector<const ChargeFactor*>> by_place(instance.places.size());
  for (const ChargeFactor& factor : instance.charge_factors)
    if (factor.place < instance.places.size() && factor.factor != 1 &&
        factor.window.to_min > factor.window.from_min)
      by_place[factor.place].push_back(&factor);
  for (PlaceIndex place = 0; place < by_place.size(); ++place) {
    const auto& factors = by_place[place];
    if (factors.empty()) continue;
    // Between two consecutive window ends the product is constant: a window contains such a
    // span exactly when it starts at or before its start and ends at or after its end.
    std::vector<Minutes> ends;
    for (const ChargeFactor* factor : factors)
      ends.insert(ends.end(), {factor->window.from_min, factor->window.to_min});
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    std::vector<Piece>& pieces = pieces_[place];
    for (std::size_t k = 0; k + 1 < ends.size(); ++k) {
      double product = 1;
      for (const ChargeFactor* factor : factors)
        if (factor->window.from_min <= ends[k] && factor->window.to_min >= ends[k + 1])
          product *= factor->factor;
      if (product == 1) continue;
      if (!pieces.empty() && pieces.back().to == ends[k] && pieces.back().factor == product)
        pieces.back().to = ends[k + 1];
      else
        pieces.push_back({ends[k], ends[k + 1], product, 0.0});
    }
    Energy offset = 0;
    for (Piece& piece : pieces) {
      piece.offset = offset;
      offset += (piece.factor - 1) * base_->energy_gained(place, piece.from, piece.to);
    }
    any_piece_ = any_piece_ || !pieces.empty();
  }
}

const FactoredCharging::Piece* FactoredCharging::piece_at_or_before(PlaceIndex place,
                                                                    Minutes t) const {
  const std::vector<Piece>& pieces = pieces_[place];
  auto after =
      std::upper_bound(pieces.begin(), pieces.end(), t,
                       [](Minutes value, const Piece& piece) { return value < piece.from; });
  return after == pieces.begin() ? nullptr : &*(after - 1);
}

double FactoredCharging::factor(PlaceIndex place, Minutes t) const {
  const Piece* piece = piece_at_or_before(place, t);
  return piece && t < piece->to ? piece->factor : 1.0;
}

double FactoredCharging::rate(PlaceIndex place, Minutes t) const {
  return base_->rate(place, t) * factor(place, t);
}

Energy FactoredCharging::cumulative_energy(PlaceIndex place, Minutes t) const {
  const Energy base = base_->cumulative_energy(place, t);
  const Piece* piece = piece_at_or_before(place, t);
  if (!piece) return base;
  const Minutes until = std::min(t, piece->to);
  return base + piece->offset +
         (piece->factor - 1) * base_->energy_gained(place, piece->from, until);
}

Energy FactoredCharging::energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const {
  if (!(t1 > t0)) return 0.0;
  Energy gained = base_->energy_gained(place, t0, t1);
  const std::vector<Piece>& pieces = pieces_[place];
  auto piece = std::upper_bound(pieces.begin(), pieces.end(), t0,
                                [](Minutes value, const Piece& p) { return value < p.to; });
  for (; piece != pieces.end() && piece->from < t1; ++piece)
    gained += (piece->factor - 1) *
              base_->energy_gained(place, std::max(t0, piece->from), std::min(t1, piece->to));
  return std::max(0.0, gained);
}

// Walks the pieces from t0: where the factor is f the base gains energy / f in the same time.
Minutes FactoredCharging::time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const {
  if (energy <= 0) return t0;
  const std::vector<Piece>& pieces = pieces_[place];
  auto piece = std::upper_bound(pieces.begin(), pieces.end(), t0,
                                [](Minutes value, const Piece& p) { return value < p.to; });
  Minutes cursor = t0;
  Energy left = energy;
  for (; piece != pieces.end(); ++piece) {
    if (cursor < piece->from) {  // at factor 1 up to the piece
      const Energy gain = base_->energy_gained(place, cursor, piece->from);
      if (gain >= left) return std::min(piece->from, base_->time_to_gain(place, cursor, left));
      left -= gain;
      cursor = piece->from;
    }
    if (piece->factor > 0) {
      const Energy gain = piece->factor * base_->energy_gained(place, cursor, piece->to);
      if (gain >= left)
        return std::clamp(base_->time_to_gain(place, cursor, left / piece->factor), cursor,
                          piece->to);
      left -= gain;
    }
    cursor = piece->to;
  }
  return base_->time_to_gain(place, cursor, left);
}

const ChargingModel& sun_model(const ChargingModel& model) {
  if (const auto* factored = dynamic_cast<const FactoredCharging*>(&model)) return factored->base();
  return model;
}

const StaticCharging* plain_static(const ChargingModel& model) {
  if (!model.is_static()) return nullptr;
  return dynamic_cast<const StaticCharging*>(&sun_model(model));
}

std::span<const std::string_view> charging_model_names() {
  static constexpr std::array<std::string_view, 3> kNames{"static", "kaplanis", "solar-position"};
  return kNames;
}

std::unique_ptr<ChargingModel> make_charging_model(const Instance& instance) {
  std::unique_ptr<ChargingModel> model;
  if (instance.charging_model == "static")
    model = std::make_unique<StaticCharging>(instance);
  else if (instance.charging_model == "kaplanis")
    model = std::make_unique<KaplanisCharging>(instance);
  else if (instance.charging_model == "solar-position")
    model = std::make_unique<SolarPositionCharging>(instance);  // throws without a valid site
  else
    return nullptr;
  const bool factors = std::any_of(instance.charge_factors.begin(), instance.charge_factors.end(),
                                   [&](const ChargeFactor& f) {
                                     return f.place < instance.places.size() && f.factor != 1 &&
                                            f.window.to_min > f.window.from_min;
                                   });
  if (!factors) return model;
  return std::make_unique<FactoredCharging>(std::move(model), instance);
}

}  // namespace sunroute
