#pragma once
// Fleet dispatch on a real map: the GIS side of core/dispatch. A GeoMap (landing places,
// stores, the stored partition, closures in UTC) becomes a dispatch::FleetMap in km on the
// core's clock; missions and weather reports given with WGS84 positions and ISO 8601 times
// become the core's Missions and WeatherReports; and a simulated day comes back as GIS features
// with date-times, for QGIS's Temporal Controller. docs/FLEET.md describes the formats.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/dispatch/fleet.hpp"
#include "core/dispatch/simulation.hpp"
#include "geo/clock.hpp"
#include "geo/export.hpp"
#include "geo/frame.hpp"
#include "geo/geo_map.hpp"
#include "geo/route.hpp"

namespace sunroute::geo {

// A mission as a file or a request gives it, before it meets a map.
struct MissionSpec {
  std::string id;               // the client's id (unique within a file or a map)
  std::string to;               // a landing place id, or "" for a point
  std::optional<LonLat> point;  // the destination when `to` is ""
  UtcSeconds release = 0;       // the package is ready
  double weight = 1;            // the Equation 27 factor, > 0 (dispatch::Mission::weight)
  std::string store;            // a store id the mission must start from; "" = dispatch chooses
  std::string where;            // for errors: "missions.csv, line 4" or a JSON pointer
};

// A weather report as GeoJSON gives it: a (multi)polygon in WGS84 and times in UTC.
struct WeatherArea {
  std::string id;
  bool id_given = true;  // false: `id` is the reader's default ("W1", "W2", ... by position)
  dispatch::WeatherKind kind = dispatch::WeatherKind::rain;
  std::vector<Polygon> polygons;  // rings closed (first position repeated last)
  UtcSeconds from = 0, to = 0;    // the window [from, to)
  // When the dispatcher hears of it (<= to); without it, at `from`.
  std::optional<UtcSeconds> arrival;
  double factor = 1;  // cloud: charging rates inside times this, in [0, 1]
  std::string where;  // for errors: "weather.geojson, /features/2"
};

struct FleetOptions {
  // UAVs per store; without it each store's fleet_size from the map.
  std::optional<std::uint32_t> uavs_per_store;
};

// A real map as the dispatcher sees it, with what it takes to go back: ids, WGS84 positions and
// the clock. Places: every store, then every landing place (the order of a RoutingMap's
// projection), then point destinations as they are added.
struct FleetGeoMap {
  dispatch::FleetMap fleet;
  std::vector<LonLat> positions;       // per fleet place
  std::vector<bool> is_store;          // per fleet place
  std::vector<bool> is_point;          // per fleet place: a [lon, lat] destination
  std::vector<std::string> store_ids;  // per StoreIndex
  std::size_t map_places = 0;          // stores and landing places of the map (no points)
  CoreClock clock;                     // minute 0 = 06:00 local time of day 0
  std::string time_zone;               // the map's IANA zone
  int epsg = 0;                        // the local frame: 0 = UTM zone of the map's centroid
  LonLat frame_centre;                 // the centroid the frame was built for
  std::vector<std::string> warnings;   // places without a store that were given the nearest
  std::unordered_map<std::string, PlaceIndex> index;  // place or store id -> place

  std::optional<PlaceIndex> place(std::string_view id) const;
  std::optional<dispatch::StoreIndex> store(std::string_view id) const;
  const std::string& id(PlaceIndex place) const { return fleet.places[place].id; }
  Minutes to_core(UtcSeconds time) const { return clock.to_core(time); }
  UtcSeconds to_utc(Minutes core_min) const { return clock.to_utc(core_min); }
  // The sun of the map's centroid on the fleet's clock (for "solar-position").
  SolarSite solar_site() const;
};

// The map's stores (with `options.uavs_per_store`, else their fleet_size, UAVs each; a store
// place holds its whole fleet), landing places (rho, capacity, closures on the clock of `day`),
// and regions from the stored partition (a place without a store_id goes to the nearest store,
// with a warning). Day 0 is the local day of (`day` - 6 h), as for a route departing at `day`.
FleetGeoMap fleet_map(const RoutingMap& map, UtcSeconds day, const FleetOptions& options = {});

// Adds a point destination as a place "@lon,lat" (7 decimals; capacity 1, the rho of the nearest
// landing place, the region of the nearest store) and returns it; the same position twice is the
// same place.
PlaceIndex add_point(FleetGeoMap& map, LonLat point);

// The core's mission for `spec`: its destination place (a point is added with add_point), its
// release on the clock and its store. Throws GeoError(unknown_place) for an unknown place or store,
// GeoError(invalid_data) for a release before day 0 or a destination that is a store; the
// message starts with spec.where.
dispatch::Mission to_mission(FleetGeoMap& map, const MissionSpec& spec);

// The core's reports for `area`: one per polygon (holes are filled: a storm area with a hole
// forbids its hole too, a cloud slows it), rings projected into the local frame. Throws
// GeoError(invalid_data) naming area.where for a polygon that is not valid (GEOS's reason), or
// one that is not on the map's side of the world.
std::vector<dispatch::WeatherReport> to_weather_reports(const FleetGeoMap& map,
                                                        const WeatherArea& area);

// A simulated day as one GeoJSON-ready layer "day" (mixed geometries), every feature with
// `start_time` and `end_time` date-times (UTC), for QGIS's Temporal Controller:
//  - kind "flight": a LineString per leg a UAV flies (uav, mission, from_id, to_id);
//  - kind "ground": a Point per span a UAV is on the ground (uav, mission, place_id, state:
//    charging, waiting or idle at its store);
//  - kind "reservation": a Point per ground span holding a slot of a place's capacity (uav,
//    mission, place_id, capacity);
//  - kind "delivery": a Point at each destination at the moment of delivery (mission, place_id).
// `end` closes the spans that have no end (UAVs parked at home after their last mission).
FeatureLayer fleet_day_layer(const FleetGeoMap& map, const dispatch::SimulationResult& result,
                             Minutes end);

}  // namespace sunroute::geo
