#include "geo/missions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "geo/clock.hpp"
#include "geo/frame.hpp"
#include "geo/geo_error.hpp"
#include "geo/text.hpp"

namespace sunroute::geo {
namespace {

// Uniform and normal numbers from mt19937_64's bits by our own mappings: std's distributions
// differ between standard libraries, and a seed must give the same day everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : bits_(seed) {}
  double uniform() { return static_cast<double>(bits_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal(double mean, double sd) {  // Box-Muller
    const double u = 1.0 - uniform(), v = uniform();
    return mean + sd * std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  std::mt19937_64 bits_;
};

// Orders per day by kind of place: a rooftop serves a block of flats or offices, a garden one
// house, a park corner passers-by.
double kind_factor(const std::string& name) {
  const std::string kind = lower(name);
  if (kind.starts_with("rooftop")) return 3.0;
  if (kind.starts_with("garden")) return 1.5;
  if (kind.starts_with("park")) return 0.5;
  return 1.0;
}

}  // namespace

std::vector<MissionSpec> generate_missions(const GeoMap& map, const MissionGenerator& spec) {
  if (map.places.empty() || map.stores.empty())
    throw GeoError(ErrorCode::invalid_data, {},
                   "missions need a map with landing places and stores");
  if (!(spec.open_hour >= 0 && spec.open_hour < spec.close_hour && spec.close_hour <= 24))
    throw GeoError(ErrorCode::invalid_argument, {}, "opening hours must lie within 0..24");
  if (!(spec.point_share >= 0 && spec.point_share <= 1) ||
      !(spec.express_share >= 0 && spec.express_share <= 1))
    throw GeoError(ErrorCode::invalid_argument, {}, "shares are fractions in [0, 1]");
  // The date must be YYYY-MM-DD, a day the time zone has.
  const bool date_shape = spec.date.size() == 10 && spec.date[4] == '-' && spec.date[7] == '-';
  try {
    if (!date_shape) throw GeoError(ErrorCode::invalid_argument, {}, "");
    parse_iso8601(spec.date + "T00:00:00", map.time_zone);
  } catch (const GeoError&) {
    throw GeoError(ErrorCode::invalid_argument, {},
                   "\"" + spec.date + "\" is not a date YYYY-MM-DD");
  }

  Random random(spec.seed);
  // Demand per place: kind x popularity (log-normal) x nearness to the store that serves it.
  std::vector<double> cumulative;
  double total = 0;
  for (const LandingPlace& place : map.places) {
    double nearest_km = 1e9;
    for (const Store& store : map.stores)
      if (place.store_id.empty() || store.id == place.store_id)
        nearest_km = std::min(nearest_km, geodesic_km(place.position, store.position));
    const double popularity = std::exp(random.normal(0, 0.75));
    total += kind_factor(place.name) * popularity * std::exp(-nearest_km / 4.0);
    cumulative.push_back(total);
  }

  const double open_min = spec.open_hour * 60, close_min = spec.close_hour * 60;
  std::vector<std::pair<double, MissionSpec>> drawn;  // (local minute of the day, mission)
  for (std::uint32_t i = 0; i < spec.count; ++i) {
    // Releases: 40% a morning peak at 10:00, 35% an evening peak at 17:00, 25% spread evenly.
    double minute = 0;
    for (int tries = 0;; ++tries) {
      const double pick = random.uniform();
      minute = pick < 0.40   ? random.normal(600, 70)
               : pick < 0.75 ? random.normal(1020, 75)
                             : random.uniform(open_min, close_min);
      if ((minute >= open_min && minute < close_min) || tries > 100) break;
    }
    minute = std::clamp(std::floor(minute), open_min, std::ceil(close_min) - 1);
    const double place_pick = random.uniform(0, total);
    const std::size_t p = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), place_pick) - cumulative.begin(),
        static_cast<std::ptrdiff_t>(map.places.size()) - 1));
    MissionSpec mission;
    const LandingPlace& place = map.places[p];
    if (random.uniform() < spec.point_share) {
      // A customer's own garden within 150 m of the place.
      const double metres = random.uniform(30, 150),
                   angle = random.uniform(0, 2 * std::numbers::pi);
      const double lat = place.position.lat + metres * std::sin(angle) / 111'320.0;
      const double lon = place.position.lon +
                         metres * std::cos(angle) /
                             (111'320.0 * std::cos(place.position.lat * std::numbers::pi / 180));
      mission.point = LonLat{std::round(lon * 1e7) / 1e7, std::round(lat * 1e7) / 1e7};
    } else {
      mission.to = place.id;
    }
    mission.weight = random.uniform() < spec.express_share ? 2.0 : 1.0;
    drawn.emplace_back(minute, std::move(mission));
  }
  std::stable_sort(drawn.begin(), drawn.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<MissionSpec> out;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    MissionSpec mission = std::move(drawn[i].second);
    std::string number = std::to_string(i + 1);
    mission.id = "M" + std::string(number.size() < 5 ? 5 - number.size() : 0, '0') + number;
    const int minute = static_cast<int>(drawn[i].first);
    char local[32];
    std::snprintf(local, sizeof local, "%sT%02d:%02d:00", spec.date.c_str(), minute / 60,
                  minute % 60);
    mission.release = parse_iso8601(local, map.time_zone);  // local time, DST included
    out.push_back(std::move(mission));
  }
  return out;
}

}  // namespace sunroute::geo
