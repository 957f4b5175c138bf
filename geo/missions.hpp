#pragma once
// A realistic day of deliveries on a real map, reproducible by seed (sunroute missions): releases
// over the opening hours with a morning and an evening peak, destinations weighted by place
// (what kind of place it is, how popular, how near a store). docs/FLEET.md gives the model.
#include <cstdint>
#include <string>
#include <vector>

#include "geo/fleet.hpp"
#include "geo/geo_map.hpp"

namespace sunroute::geo {

struct MissionGenerator {
  std::uint32_t count = 200;
  std::uint64_t seed = 1;
  std::string date = "2025-03-20";  // the local day, YYYY-MM-DD
  double open_hour = 7;             // releases in [open_hour, close_hour) local time
  double close_hour = 19;
  double point_share = 0;      // this fraction of destinations are [lon, lat] points near a place
  double express_share = 0.1;  // this fraction of missions have weight 2 (the rest 1)
};

// Missions "M00001", ... in order of release. Throws GeoError(invalid_argument) for a bad date or
// hours, GeoError(invalid_data) for a map without landing places or stores. The same map, spec
// and seed give the same missions on every platform (mt19937_64 and our own distributions).
std::vector<MissionSpec> generate_missions(const GeoMap& map, const MissionGenerator& spec);

}  // namespace sunroute::geo
