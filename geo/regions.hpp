#pragma once
// Service regions (Section 6.2): which store serves which landing place. A place belongs to the
// store whose region polygon contains it; a place outside every region goes to the store that
// reaches it in the shortest mission time (the exact solver, static charging); a place no store
// can reach is reported, never dropped. Without region polygons, the Voronoi cells of the stores
// (GEOS) clipped to the map's extent serve as regions.
#include <string>
#include <vector>

#include "core/model.hpp"
#include "geo/frame.hpp"
#include "geo/geo_map.hpp"

namespace sunroute::geo {

// One cell per store, computed in the local frame and clipped to the bounding box of every
// store and place grown by `margin_km`; positions back in WGS84.
std::vector<Region> voronoi_regions(const GeoMap& map, const LocalFrame& frame, Km margin_km = 1.0);

enum class AssignedBy { data, region, mission_time, unreachable };
std::string_view to_string(AssignedBy how);

struct Assignment {
  std::string place_id;
  std::string store_id;  // "" when unreachable
  AssignedBy how = AssignedBy::unreachable;
  Minutes mission_min = 0;  // for mission_time: the winning store's static mission time
};

struct Partition {
  std::vector<Assignment> assignments;   // one per landing place, in map order
  std::vector<std::string> unreachable;  // ids of places no store reaches
  std::vector<std::string> warnings;     // places in more than one region, and the like
};

// Assigns every landing place of `map` (and writes store_id into it). A place that already has a
// store_id from the data keeps it. If the map has no regions, Voronoi regions are generated and
// added to it first (marked generated).
Partition partition(GeoMap& map, const LocalFrame& frame, const Uav& uav = {});

}  // namespace sunroute::geo
