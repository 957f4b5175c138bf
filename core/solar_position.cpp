#include "core/solar_position.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace sunroute {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadPerDeg = kPi / 180;
constexpr Minutes kInf = std::numeric_limits<Minutes>::infinity();
constexpr Minutes kMinPerDay = 1440;

// The NOAA terms that depend on the instant only (not on the place).
struct SunTerms {
  double declination_rad;
  Minutes equation_of_time_min;
};

// Fractional year gamma = 2 pi / days_in_year * (day_of_year - 1 + (hour - 12) / 24), in
// radians, of the UTC instant. (NOAA's page takes the hour on the local clock; the sun's
// declination at an instant does not depend on the observer's time zone, so we take UTC, which
// is also what its spreadsheet's Julian day does.)
double fractional_year(Minutes utc_min) {
  using namespace std::chrono;
  const double day_number = std::floor(utc_min / kMinPerDay);
  const sys_days day{days{static_cast<int>(day_number)}};
  const year_month_day date{day};
  const sys_days new_year{date.year() / January / 1};
  const double day_of_year = static_cast<double>((day - new_year).count()) + 1;
  const double hour = (utc_min - day_number * kMinPerDay) / 60;
  const double days_in_year = date.year().is_leap() ? 366 : 365;
  return 2 * kPi / days_in_year * (day_of_year - 1 + (hour - 12) / 24);
}

SunTerms sun_terms(Minutes utc_min) {
  const double g = fractional_year(utc_min);
  // Multiple angles from one sine and cosine.
  const double s1 = std::sin(g), c1 = std::cos(g);
  const double s2 = 2 * s1 * c1, c2 = c1 * c1 - s1 * s1;
  const double s3 = s2 * c1 + c2 * s1, c3 = c2 * c1 - s2 * s1;
  const Minutes eqtime =
      229.18 * (0.000075 + 0.001868 * c1 - 0.032077 * s1 - 0.014615 * c2 - 0.040849 * s2);
  const double declination = 0.006918 - 0.399912 * c1 + 0.070257 * s1 - 0.006758 * c2 +
                             0.000907 * s2 - 0.002697 * c3 + 0.00148 * s3;
  return {declination, eqtime};
}

// The hour angle in degrees: true solar time tst = UTC minutes of the day + eqtime + 4 longitude
// (4 minutes per degree east), ha = tst / 4 - 180, wrapped to [-180, 180).
double hour_angle_deg(double longitude_deg, Minutes utc_min, Minutes eqtime) {
  const Minutes of_day = utc_min - kMinPerDay * std::floor(utc_min / kMinPerDay);
  const double ha = (of_day + eqtime + 4 * longitude_deg) / 4 - 180;
  return ha - 360 * std::floor((ha + 180) / 360);
}

// The place's constant part of cos z = sin(lat) sin(decl) + cos(lat) cos(decl) cos(ha).
struct Latitude {
  double sin, cos;
  explicit Latitude(double latitude_deg)
      : sin(std::sin(latitude_deg * kRadPerDeg)), cos(std::cos(latitude_deg * kRadPerDeg)) {}
  double cos_zenith(const SunTerms& terms, double hour_angle_deg) const {
    const double value =
        sin * std::sin(terms.declination_rad) +
        cos * std::cos(terms.declination_rad) * std::cos(hour_angle_deg * kRadPerDeg);
    return std::clamp(value, -1.0, 1.0);
  }
};

std::string format(double value) {
  std::ostringstream text;
  text.precision(10);
  text << value;
  return text.str();
}

// The earliest index j in [first, last) with values[j] >= value (values non-decreasing).
std::size_t first_at_least(const std::vector<double>& values, std::size_t first, double value) {
  return static_cast<std::size_t>(
      std::lower_bound(values.begin() + static_cast<std::ptrdiff_t>(first), values.end(), value) -
      values.begin());
}

// The integral of piece i from its start over u minutes (0 <= u <= kNodeMin): s0 h (r^(u/h) - 1)
// / ln r for r = s1 / s0, the limit s0 u when r is 1. Monotone in u in floating point: expm1 is,
// and the factors are of one sign.
// `log_ratio` is log(s1 / s0), computed once per interval (SunTable::log_ratio).
Minutes piece_integral(double s0, double s1, double log_ratio, Minutes u) {
  constexpr Minutes kNodeMin = SolarPositionCharging::kNodeMin;
  if (!(s0 > 0 && s1 > 0) || !(u > 0)) return 0.0;
  if (std::abs(log_ratio) < 1e-9) return s0 * u * (1 + 0.5 * log_ratio * u / kNodeMin);
  return s0 * kNodeMin * std::expm1(log_ratio * u / kNodeMin) / log_ratio;
}

}  // namespace

Minutes utc_minutes(std::chrono::year_month_day date, Minutes minute_of_day) {
  const auto days = std::chrono::sys_days{date}.time_since_epoch().count();
  return static_cast<double>(days) * kMinPerDay + minute_of_day;
}

SolarAngles solar_angles(double latitude_deg, double longitude_deg, Minutes utc_min) {
  const SunTerms terms = sun_terms(utc_min);
  SolarAngles angles;
  angles.declination_deg = terms.declination_rad / kRadPerDeg;
  angles.equation_of_time_min = terms.equation_of_time_min;
  angles.hour_angle_deg = hour_angle_deg(longitude_deg, utc_min, terms.equation_of_time_min);
  angles.cos_zenith = Latitude(latitude_deg).cos_zenith(terms, angles.hour_angle_deg);
  angles.elevation_deg = 90 - std::acos(angles.cos_zenith) / kRadPerDeg;
  return angles;
}

double solar_elevation_deg(double latitude_deg, double longitude_deg, Minutes utc_min) {
  return solar_angles(latitude_deg, longitude_deg, utc_min).elevation_deg;
}

double haurwitz_ghi(double cos_zenith) {
  return cos_zenith > 0 ? 1098 * cos_zenith * std::exp(-0.059 / cos_zenith) : 0.0;
}

SunEvents sunrise_sunset(double latitude_deg, double longitude_deg,
                         std::chrono::year_month_day local_date, Minutes utc_offset_min,
                         double horizon_deg) {
  // NOAA: solar noon = 720 - 4 longitude - eqtime and the event = noon -+ 4 ha minutes after
  // 00:00 UTC, with cos(ha) = (sin(h0) - sin(lat) sin(decl)) / (cos(lat) cos(decl)) (their
  // cos(90.833) / (cos(lat) cos(decl)) - tan(lat) tan(decl) for h0 = -0.833). The UTC day is
  // shifted by whole days so that solar noon falls within the local date.
  const Latitude lat(latitude_deg);
  Minutes base = utc_minutes(local_date);  // 00:00 UTC of the day whose noon we take
  const Minutes local_midnight = base - utc_offset_min;
  auto noon_near = [&](Minutes t) {
    return base + 720 - 4 * longitude_deg - sun_terms(t).equation_of_time_min;
  };
  Minutes noon = base + 720 - 4 * longitude_deg;
  for (int round = 0; round < 2; ++round) {
    const double shift = std::floor((noon - local_midnight) / kMinPerDay);
    base -= kMinPerDay * shift;
    noon -= kMinPerDay * shift;
    for (int step = 0; step < 3; ++step)  // eqtime changes by under a minute a day
      noon = noon_near(noon);
  }
  SunEvents events;
  events.noon_utc_min = noon;
  const double sin_h0 = std::sin(horizon_deg * kRadPerDeg);
  // cos(ha) of the event near time t; beyond [-1, 1] the sun stays below (> 1) or above (< -1).
  auto cos_event = [&](Minutes t) {
    const double decl = sun_terms(t).declination_rad;
    const double value = (sin_h0 - lat.sin * std::sin(decl)) / (lat.cos * std::cos(decl));
    // At a pole cos(lat) is 0 to rounding: the sign of the numerator decides.
    return std::isfinite(value) ? value : (sin_h0 - lat.sin * std::sin(decl) > 0 ? 2.0 : -2.0);
  };
  // Polar day or night at noon: no crossing this day.
  const double at_noon = cos_event(noon);
  if (at_noon >= 1 || at_noon <= -1) {
    events.sun_up_all_day = at_noon <= -1;
    return events;
  }
  auto event = [&](double sign) -> std::optional<Minutes> {
    Minutes t = noon;
    for (int round = 0; round < 4; ++round) {
      const double c = cos_event(t);
      if (c >= 1 || c <= -1) return std::nullopt;
      t = noon_near(t) + sign * 4 * std::acos(c) / kRadPerDeg;
    }
    return t;
  };
  events.sunrise_utc_min = event(-1);
  events.sunset_utc_min = event(1);
  if (!events.sunrise_utc_min || !events.sunset_utc_min) {
    // A crossing at noon but not at the event time: a day at the edge of the polar day or
    // night. Reported as neither, by the noon elevation.
    events.sunrise_utc_min.reset();
    events.sunset_utc_min.reset();
    events.sun_up_all_day = solar_elevation_deg(latitude_deg, longitude_deg, noon) > horizon_deg;
  }
  return events;
}

std::optional<SiteProblem> solar_site_problem(const SolarSite& site) {
  if (!(site.latitude_deg >= -90 && site.latitude_deg <= 90))
    return SiteProblem{"latitude_deg",
                       "latitude_deg must be in [-90, 90], not " + format(site.latitude_deg)};
  if (!(site.longitude_deg >= -180 && site.longitude_deg <= 180))
    return SiteProblem{"longitude_deg",
                       "longitude_deg must be in [-180, 180], not " + format(site.longitude_deg)};
  if (!(site.utc_offset_min >= -18 * 60 && site.utc_offset_min <= 18 * 60))
    return SiteProblem{
        "utc_offset_min",
        "utc_offset_min must be within +-1080 minutes (18 h), not " + format(site.utc_offset_min)};
  using namespace std::chrono;
  const Minutes from = utc_minutes(year{1900} / January / 1);
  const Minutes to = utc_minutes(year{2100} / January / 1);
  if (!(site.origin_utc_min >= from && site.origin_utc_min < to))
    return SiteProblem{"origin_utc_min",
                       "origin_utc_min must be minutes since 1970-01-01T00:00Z in 1900-2099 "
                       "(from " +
                           format(from) + " to below " + format(to) + "), not " +
                           format(site.origin_utc_min)};
  // Clock minute 0 is 06:00 local time (core/charging.hpp).
  const Minutes local = site.origin_utc_min + site.utc_offset_min;
  const Minutes of_day = local - kMinPerDay * std::floor(local / kMinPerDay);
  if (std::abs(of_day - 360) > 1e-6) {
    std::ostringstream message;
    message << "origin_utc_min must be 06:00 local time (clock minute 0 is 06:00 of day 0), but "
               "origin_utc_min + utc_offset_min is "
            << format(of_day) << " minutes after local midnight";
    return SiteProblem{"origin_utc_min", message.str()};
  }
  return std::nullopt;
}

SolarPositionCharging::SolarPositionCharging(const Instance& instance) {
  if (!instance.site)
    throw std::invalid_argument(
        "charging model \"solar-position\" needs the instance's site (latitude, longitude, "
        "origin_utc_min, utc_offset_min)");
  const SolarSite& site = *instance.site;
  if (const auto problem = solar_site_problem(site))
    throw std::invalid_argument("site: " + problem->message);
  peak_rate_.reserve(instance.places.size());
  for (const Place& place : instance.places)
    peak_rate_.push_back(place.rho / instance.uav.full_charge_min);
  best_peak_rate_ =
      peak_rate_.empty() ? 0.0 : *std::max_element(peak_rate_.begin(), peak_rate_.end());

  // Node 0 is the local midnight that begins the day before the start day.
  const Minutes local_start = site.origin_utc_min + site.utc_offset_min + instance.start_min;
  const double first_day = std::floor(local_start / kDay) - 1;  // local days since 1970-01-01
  table_ = shared_table(site, first_day);
  sun_at_zero_ = sun_from_begin(0);
}

std::shared_ptr<const SolarPositionCharging::SunTable> SolarPositionCharging::build_table(
    const SolarSite& site, double first_day) {
  auto table = std::make_shared<SunTable>();
  std::vector<double>& shape = table->shape;
  const Minutes utc_begin = first_day * kDay - site.utc_offset_min;
  table->begin = utc_begin - site.origin_utc_min;

  const auto per_day = static_cast<std::size_t>(kDay / kNodeMin);
  const std::size_t nodes = per_day * kHorizonDays + 1;
  shape.resize(nodes);
  // GHI per node. The declination and the equation of time change by under 0.01 degrees and 0.02
  // minutes an hour, smoothly: they are evaluated every kTermsEvery nodes and interpolated
  // linearly (error under 1e-5 degrees and 1e-5 minutes), so a node costs one cosine and one
  // exponential and the table about a millisecond.
  constexpr std::size_t kTermsEvery = 60;
  struct Terms {
    double sin_declination, cos_declination;
    Minutes eqtime;
  };
  std::vector<Terms> terms((nodes - 1) / kTermsEvery + 2);
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const SunTerms at = sun_terms(utc_begin + static_cast<double>(k * kTermsEvery) * kNodeMin);
    terms[k] = {std::sin(at.declination_rad), std::cos(at.declination_rad),
                at.equation_of_time_min};
  }
  const Latitude lat(site.latitude_deg);
  for (std::size_t i = 0; i < nodes; ++i) {
    const std::size_t k = i / kTermsEvery;
    const double w = static_cast<double>(i % kTermsEvery) / kTermsEvery;
    const Terms& a = terms[k];
    const Terms& b = terms[k + 1];
    const double sin_decl = a.sin_declination + w * (b.sin_declination - a.sin_declination);
    const double cos_decl = a.cos_declination + w * (b.cos_declination - a.cos_declination);
    const Minutes eqtime = a.eqtime + w * (b.eqtime - a.eqtime);
    const Minutes utc = utc_begin + static_cast<double>(i) * kNodeMin;
    const double hour_angle = hour_angle_deg(site.longitude_deg, utc, eqtime) * kRadPerDeg;
    const double cos_zenith = lat.sin * sin_decl + lat.cos * cos_decl * std::cos(hour_angle);
    shape[i] = haurwitz_ghi(std::min(1.0, cos_zenith));
  }
  // GHI / GHI_max of the node's local day (a polar night's day stays 0). Node `per_day * d`, the
  // midnight that begins day d, belongs to day d. The first and the last node are set to 0, so
  // that the rate is continuous where the horizon cuts a midnight sun.
  for (std::size_t day = 0; day < static_cast<std::size_t>(kHorizonDays); ++day) {
    const auto first = shape.begin() + static_cast<std::ptrdiff_t>(day * per_day);
    const auto last = first + static_cast<std::ptrdiff_t>(per_day);
    const double highest = *std::max_element(first, last);
    for (auto node = first; node != last; ++node)
      *node = highest > 0 ? *node / highest : 0.0;
  }
  shape.front() = 0;
  shape.back() = 0;

  // The interpolant is geometric between two positive nodes (log-linear: its log is the polyline
  // of the nodes' logs) and 0 on an interval with a zero end, so the day begins at the first node
  // above the horizon and ends at the last. Where the nodes' logs are concave, so is the log of
  // the interpolant: the sun ladder needs that (core/algorithms/sun_ladder.hpp).
  std::vector<double>& log_ratio = table->log_ratio;
  log_ratio.assign(nodes - 1, 0.0);
  for (std::size_t i = 0; i + 1 < nodes; ++i)
    if (shape[i] > 0 && shape[i + 1] > 0) log_ratio[i] = std::log(shape[i + 1] / shape[i]);
  std::vector<double>& cumulative = table->cumulative;
  cumulative.resize(nodes);
  cumulative[0] = 0;
  for (std::size_t i = 0; i + 1 < nodes; ++i)
    cumulative[i + 1] =
        cumulative[i] + piece_integral(shape[i], shape[i + 1], log_ratio[i], kNodeMin);
  // log s(i+1) + log s(i-1) <= 2 log s(i), without a logarithm per node.
  for (std::size_t i = 1; i + 1 < nodes && table->log_concave; ++i)
    if (shape[i - 1] > 0 && shape[i] > 0 && shape[i + 1] > 0)
      table->log_concave =
          shape[i + 1] * shape[i - 1] <= shape[i] * shape[i] * (1 + kLogConcaveTolerance);

  // Daylight: the node intervals with two positive ends, merged into runs.
  for (std::size_t i = 0; i + 1 < nodes; ++i) {
    if (!(shape[i] > 0 && shape[i + 1] > 0)) continue;
    const Minutes rise = table->begin + static_cast<double>(i) * kNodeMin;
    const Minutes set = table->begin + static_cast<double>(i + 1) * kNodeMin;
    if (!table->daylight.empty() && table->daylight.back().set == rise)
      table->daylight.back().set = set;
    else
      table->daylight.push_back({rise, set});
  }
  Minutes total = 0;
  for (const Daylight& run : table->daylight) {
    table->daylight_before.push_back(total);
    total += run.set - run.rise;
    table->longest_daylight = std::max(table->longest_daylight, run.set - run.rise);
  }
  return table;
}

// The last few tables, most recently used first. A table is about 0.75 MB; eight cover a city's
// routes over a week of departure dates, or several sites.
std::shared_ptr<const SolarPositionCharging::SunTable> SolarPositionCharging::shared_table(
    const SolarSite& site, double first_day) {
  struct Entry {
    double latitude_deg, longitude_deg, origin_utc_min, utc_offset_min, first_day;
    std::shared_ptr<const SunTable> table;
    bool same(const SolarSite& s, double day) const {
      return latitude_deg == s.latitude_deg && longitude_deg == s.longitude_deg &&
             origin_utc_min == s.origin_utc_min && utc_offset_min == s.utc_offset_min &&
             first_day == day;
    }
  };
  constexpr std::size_t kCached = 8;
  static std::mutex mutex;
  static std::vector<Entry> cache;  // most recently used first
  {
    const std::lock_guard lock(mutex);
    for (auto entry = cache.begin(); entry != cache.end(); ++entry)
      if (entry->same(site, first_day)) {
        std::rotate(cache.begin(), entry, entry + 1);
        return cache.front().table;
      }
  }
  // Built outside the lock: two threads that miss at once both build, and the second insert
  // finds the first's entry.
  std::shared_ptr<const SunTable> table = build_table(site, first_day);
  const std::lock_guard lock(mutex);
  for (const Entry& entry : cache)
    if (entry.same(site, first_day)) return entry.table;
  cache.insert(cache.begin(), Entry{site.latitude_deg, site.longitude_deg, site.origin_utc_min,
                                    site.utc_offset_min, first_day, table});
  if (cache.size() > kCached) cache.pop_back();
  return table;
}

double SolarPositionCharging::shape(Minutes t) const {
  const double x = (t - table_->begin) / kNodeMin;
  if (!(x > 0) || x >= static_cast<double>(table_->shape.size() - 1)) return 0.0;
  const auto i = static_cast<std::size_t>(x);
  const double s0 = table_->shape[i], s1 = table_->shape[i + 1];
  if (!(s0 > 0 && s1 > 0)) return 0.0;
  return s0 * std::exp((x - static_cast<double>(i)) * table_->log_ratio[i]);
}

Minutes SolarPositionCharging::sun_from_begin(Minutes t) const {
  const double x = (t - table_->begin) / kNodeMin;
  if (!(x > 0)) return 0.0;
  if (x >= static_cast<double>(table_->shape.size() - 1)) return table_->cumulative.back();
  const auto i = static_cast<std::size_t>(x);
  const Minutes u = t - (table_->begin + static_cast<double>(i) * kNodeMin);
  // Monotone in u (piece_integral), and the clamp keeps it within the node values, so it never
  // decreases as t grows, across nodes too.
  const SunTable& sun = *table_;
  return std::clamp(
      sun.cumulative[i] + piece_integral(sun.shape[i], sun.shape[i + 1], sun.log_ratio[i], u),
      sun.cumulative[i], sun.cumulative[i + 1]);
}

Minutes SolarPositionCharging::sun(Minutes t) const {
  return sun_from_begin(t) - sun_at_zero_;
}

Minutes SolarPositionCharging::sun_inverse(Minutes value) const {
  const Minutes target = value + sun_at_zero_;  // from node 0
  if (!(target > 0)) return table_->begin;      // reached before the sun ever shines
  if (target > table_->cumulative.back()) return kInf;
  // The first node at or past the target; the target is reached in the interval before it.
  const std::size_t j = first_at_least(table_->cumulative, 1, target);
  const std::size_t i = j - 1;
  const double s0 = table_->shape[i];
  // In (0, cumulative[j] - cumulative[i]]: the piece is positive.
  const double need = target - table_->cumulative[i];
  // piece_integral(s0, s1, ln r, u) = need: u = h ln(1 + need ln r / (s0 h)) / ln r, or need / s0
  // at r = 1.
  const double log_ratio = table_->log_ratio[i];
  const Minutes u = std::abs(log_ratio) < 1e-9
                        ? need / s0
                        : kNodeMin * std::log1p(need * log_ratio / (s0 * kNodeMin)) / log_ratio;
  return table_->begin + static_cast<double>(i) * kNodeMin + std::clamp(u, 0.0, kNodeMin);
}

Energy SolarPositionCharging::energy_gained(PlaceIndex place, Minutes t0, Minutes t1) const {
  return t1 > t0 ? peak_rate_[place] * (sun_from_begin(t1) - sun_from_begin(t0)) : 0.0;
}

Minutes SolarPositionCharging::time_to_gain(PlaceIndex place, Minutes t0, Energy energy) const {
  if (energy <= 0) return t0;
  if (!(peak_rate_[place] > 0)) return kInf;
  return std::max(t0, sun_inverse(sun(t0) + energy / peak_rate_[place]));
}

// Every place's rate is its peak times the same shape, so the best place bounds them all.
Minutes SolarPositionCharging::earliest_gain_bound(Minutes t, Energy energy) const {
  if (energy <= 0) return t;
  if (!(best_peak_rate_ > 0)) return kInf;
  return std::max(t, sun_inverse(sun(t) + energy / best_peak_rate_));
}

Minutes SolarPositionCharging::daylight_minutes(Minutes t0, Minutes t1) const {
  // Daylight minutes from the horizon's start to t.
  auto elapsed = [&](Minutes t) {
    const auto after =
        std::upper_bound(table_->daylight.begin(), table_->daylight.end(), t,
                         [](Minutes x, const Daylight& run) { return x < run.rise; });
    if (after == table_->daylight.begin()) return 0.0;
    const auto k = static_cast<std::size_t>(after - table_->daylight.begin()) - 1;
    return table_->daylight_before[k] + std::min(t, table_->daylight[k].set) -
           table_->daylight[k].rise;
  };
  return t1 > t0 ? elapsed(t1) - elapsed(t0) : 0.0;
}

Daylight SolarPositionCharging::daylight_run(Minutes t) const {
  const auto run = std::upper_bound(table_->daylight.begin(), table_->daylight.end(), t,
                                    [](Minutes x, const Daylight& day) { return x < day.set; });
  return run != table_->daylight.end() ? *run : Daylight{kInf, kInf};
}

Minutes SolarPositionCharging::next_daylight_flight(Minutes t, Minutes flight) const {
  if (flight > table_->longest_daylight + kEpsilon) return kInf;
  // The first run that has not ended by t, then on until one holds the whole flight.
  auto run = std::lower_bound(table_->daylight.begin(), table_->daylight.end(), t,
                              [](const Daylight& day, Minutes x) { return day.set < x; });
  for (; run != table_->daylight.end(); ++run) {
    const Minutes take_off = std::max(t, run->rise);
    if (take_off + flight <= run->set + kEpsilon) return take_off;
  }
  return kInf;
}

}  // namespace sunroute
