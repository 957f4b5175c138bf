#pragma once
// A map as the routing core sees it: stores and landing places as core places in the local
// metric frame, with the ids and WGS84 positions to turn core results back into GIS features.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.hpp"
#include "geo/frame.hpp"
#include "geo/geo_map.hpp"

namespace sunroute::geo {

struct MapInstance {
  Instance instance;              // places: every store, then every landing place kept
  std::vector<std::string> ids;   // per core place
  std::vector<LonLat> positions;  // per core place, WGS84
  std::vector<bool> is_store;     // per core place
  std::vector<int> capacity;      // per core place (stores: their fleet size)

  std::optional<PlaceIndex> index_of(std::string_view id) const;
};

// Every store, then every landing place, projected with `frame`. The instance's source and
// target are left at 0; the caller sets them and the clock.
MapInstance build_instance(const GeoMap& map, const LocalFrame& frame, const Uav& uav);

}  // namespace sunroute::geo
