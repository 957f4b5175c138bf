#pragma once
// The sun of a real place and date: the solar-position charging model, and the solar geometry it
// is built on.
//
// Geometry: NOAA's "General Solar Position Calculations" (fractional year, equation of time,
// declination, hour angle, zenith; the Spencer 1971 series), about 0.03 degrees in declination and
// half a minute in the equation of time. Irradiance: the clear-sky global horizontal irradiance
// of Haurwitz (1945), GHI = 1098 cos z exp(-0.059 / cos z) W/m^2 for cos z > 0, else 0.
//
// Times are minutes: instants as minutes since 1970-01-01T00:00Z ("UTC minutes"), or minutes on
// the instance's clock (0 = 06:00 local time of day 0); angles are degrees.
#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/charging.hpp"
#include "core/model.hpp"

namespace sunroute {

// The sun's centre this far below the horizon is the published sunrise and sunset: 34' of
// refraction at the horizon plus 16' of solar radius. The charging model does not use it: its
// day is where the geometric elevation is above 0 (Haurwitz gives no irradiance below), which
// starts some 3-5 minutes after the published sunrise and ends as much before the published
// sunset (more at high latitudes, where the sun crosses the horizon at a shallow angle).
inline constexpr double kPublishedHorizonDeg = -0.833;

// The UTC instant `minute_of_day` minutes after 00:00 UTC of `date`, in UTC minutes.
Minutes utc_minutes(std::chrono::year_month_day date, Minutes minute_of_day = 0);

// The NOAA quantities at one instant and place.
struct SolarAngles {
  double declination_deg = 0;
  Minutes equation_of_time_min = 0;  // apparent minus mean solar time
  double hour_angle_deg = 0;         // 0 at solar noon, negative before it, 15 degrees an hour
  double cos_zenith = 0;             // in [-1, 1]
  double elevation_deg = 0;          // geometric (no refraction): 90 - zenith, in [-90, 90]
};
SolarAngles solar_angles(double latitude_deg, double longitude_deg, Minutes utc_min);

// The sun's geometric elevation above the horizon in degrees (negative at night).
double solar_elevation_deg(double latitude_deg, double longitude_deg, Minutes utc_min);

// Haurwitz clear-sky global horizontal irradiance in W/m^2; 0 when cos_zenith <= 0.
double haurwitz_ghi(double cos_zenith);

// One local calendar day's sun, in UTC minutes.
struct SunEvents {
  Minutes noon_utc_min = 0;  // solar noon (the highest sun) within the local date
  // When the sun's centre crosses `horizon_deg` rising before noon and setting after it. Both or
  // neither: neither when the sun stays above it all day (sun_up_all_day) or below it.
  std::optional<Minutes> sunrise_utc_min, sunset_utc_min;
  bool sun_up_all_day = false;
};

// Sunrise, solar noon and sunset of `local_date` at a place whose local time is UTC +
// utc_offset_min. The NOAA sunrise equation, with the declination and equation of time taken at
// the event itself (iterated), not at noon. The default horizon gives the published times; 0
// gives the geometric ones that bound the charging model's day.
SunEvents sunrise_sunset(double latitude_deg, double longitude_deg,
                         std::chrono::year_month_day local_date, Minutes utc_offset_min,
                         double horizon_deg = kPublishedHorizonDeg);

// What is wrong with a site, for input checks: the SolarSite field and why.
struct SiteProblem {
  std::string field;  // "latitude_deg", "longitude_deg", "origin_utc_min" or "utc_offset_min"
  std::string message;
};
// The first problem of `site`, or nothing when the solar-position model can use it: latitude in
// [-90, 90], longitude in [-180, 180], offset within +-18 h, an origin in 1900-2099 (where the
// NOAA series holds) that falls at 06:00 local time, all finite.
std::optional<SiteProblem> solar_site_problem(const SolarSite& site);

// The sun of instance.site on the instance's dates. A place's efficiency at time t is
// rho * GHI(t) / GHI_max(day), GHI_max(day) the highest GHI of t's local calendar day, so rho is
// the efficiency at each day's highest sun; sunrise and sunset follow the real date and
// latitude, and days lengthen, shorten and drift with the equation of time.
//
// One sun for the whole map: the sun's elevation differs by about 0.1-0.2 degrees across a 20 km
// city (0.18 degrees of latitude), which this model ignores. One UTC offset too: a daylight
// saving change within the horizon moves where local days begin by an hour, which only matters
// for the day's GHI_max where the sun is up at midnight. That keeps every place's rate at
// peak_rate(place) * shape(t) with one shared shape, which ChargeBound and earliest_gain_bound
// rely on (the best place's sun bounds every place's).
//
// The shape is precomputed on nodes kNodeMin apart over kHorizonDays local days: the day before
// the start day (room for look-ups a step before the start), the start day and 30 more. Between
// two positive nodes the shape is the geometric interpolant (its log linear), so that the shape
// is log-concave wherever the nodes' logs are (the sun ladder needs it); cumulative energy is its
// exact integral (so energy_gained is exactly the difference of cumulative energies), and
// time_to_gain solves it within one node interval in closed form. An interval with a node at or
// below the horizon is dark, so daylight begins at the first node after the geometric sunrise
// and ends at the last node before the geometric sunset, at most kNodeMin late and early, where
// the sun is below 0.25 degrees (it rises at most 0.25 degrees a minute) and the Haurwitz
// irradiance below 1e-5 W/m^2.
// Outside the horizon the sun does not shine: the rate is 0, time_to_gain and
// next_daylight_flight return +inf when the charge or the take-off would fall beyond its end, so
// a trip that needs more than about 30 days of sun has no route.
class SolarPositionCharging final : public ChargingModel {
 public:
  static constexpr Minutes kNodeMin = 1;   // node spacing of the precomputed shape
  static constexpr int kHorizonDays = 32;  // local days precomputed
  static constexpr Minutes kDay = 1440;    // minutes per local day

  // Throws std::invalid_argument when the instance has no site or solar_site_problem finds one.
  explicit SolarPositionCharging(const Instance& instance);

  std::string_view name() const override { return "solar-position"; }
  double rate(PlaceIndex place, Minutes t) const override { return peak_rate_[place] * shape(t); }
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

  // The shared shape at clock time t: GHI(t) / GHI_max(day) interpolated, in [0, 1]; 1 at the
  // node of each local day's highest sun, 0 at night and outside the horizon.
  double shape(Minutes t) const;
  // Its integral from clock 0 to t, in minutes of peak sun (<= 0 for t < 0). Non-decreasing, also
  // in floating point.
  Minutes sun(Minutes t) const;
  // The earliest t with sun(t) >= value; +inf when the horizon ends first, horizon_begin() when
  // the value is already reached there (sun is constant before it).
  Minutes sun_inverse(Minutes value) const;

  // Whether the log of the shape is concave over every run of daylight (the nodes' logs are, to
  // kLogConcaveTolerance): true wherever the sun rises and sets every day, since the Haurwitz
  // irradiance of a sun whose cos z is A + B cos(hour angle) with |A| < B is log-concave. The sun
  // ladder relies on it.
  bool log_concave() const { return table_->log_concave; }
  static constexpr double kLogConcaveTolerance = 1e-12;

  // The runs of daylight: the interpolant is > 0 on each (rise, set).
  std::span<const Daylight> daylight() const { return table_->daylight; }
  // The precomputed clock span [horizon_begin, horizon_end]: local midnights.
  Minutes horizon_begin() const { return table_->begin; }
  Minutes horizon_end() const {
    return table_->begin + static_cast<double>(table_->shape.size() - 1) * kNodeMin;
  }

 private:
  // Everything that depends only on the site, its origin and the first local day, not on the
  // places: built once and shared by every model of that site and day (a process-wide cache of
  // the last few, since building one costs 1-3 ms, more than a city route's search).
  struct SunTable {
    Minutes begin = 0;                     // clock time of node 0
    std::vector<double> shape;             // per node
    std::vector<double> log_ratio;         // per interval: log(shape[i + 1] / shape[i]), or 0
                                           // where either end is dark (so each is taken once)
    std::vector<double> cumulative;        // per node: the integral of the interpolant from node 0
    std::vector<Daylight> daylight;        // sorted, disjoint
    std::vector<Minutes> daylight_before;  // per run: daylight minutes of the runs before it
    Minutes longest_daylight = 0;
    bool log_concave = true;
  };
  static std::shared_ptr<const SunTable> build_table(const SolarSite& site, double first_day);
  static std::shared_ptr<const SunTable> shared_table(const SolarSite& site, double first_day);

  // The integral of the interpolant from horizon_begin to t (clamped to the horizon).
  Minutes sun_from_begin(Minutes t) const;

  std::vector<double> peak_rate_;  // rho / full_charge_min
  double best_peak_rate_ = 0;
  std::shared_ptr<const SunTable> table_;  // never null
  Minutes sun_at_zero_ = 0;                // sun_from_begin(0), so that sun(0) = 0
};

}  // namespace sunroute
