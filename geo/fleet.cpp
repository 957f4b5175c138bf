#include "geo/fleet.hpp"

#include <geos_c.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "geo/geo_error.hpp"

namespace sunroute::geo {
namespace {

using dispatch::StoreIndex;

// The frame a fleet map was projected in, kept per thread (building one costs PROJ look-ups;
// a frame is not thread-safe).
const LocalFrame& frame_of(const FleetGeoMap& map) {
  struct Entry {
    int epsg;
    double lon, lat;
    LocalFrame frame;
  };
  thread_local std::vector<Entry> cache;
  const LonLat c = map.frame_centre;
  for (const Entry& entry : cache)
    if (entry.epsg == map.epsg && entry.lon == c.lon && entry.lat == c.lat) return entry.frame;
  if (cache.size() >= 4) cache.erase(cache.begin());
  cache.push_back({map.epsg, c.lon, c.lat,
                   map.epsg > 0 ? LocalFrame::from_epsg(map.epsg, c) : LocalFrame::utm_for(c)});
  return cache.back().frame;
}

double distance_km(const dispatch::FleetPlace& a, double x, double y) {
  return std::hypot(a.x_km - x, a.y_km - y);
}

std::string format_degrees(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.7f", value);
  return text;
}

[[noreturn]] void fail(ErrorCode code, const std::string& where, const std::string& field,
                       const std::string& message) {
  throw GeoError(code, Location{where, "", -1, field}, message);
}

// GEOS's verdict on a ring in the local frame: "" when it is a valid polygon.
// GEOS's reason a ring (lon/lat as given, so that the place it names is the user's) is not a
// valid polygon, "" when it is: "Self-intersection at [-111.95, 33.45]".
std::string invalid_reason(const std::vector<LonLat>& ring) {
  GEOSContextHandle_t geos = GEOS_init_r();
  std::string reason;
  GEOSCoordSequence* sequence =
      GEOSCoordSeq_create_r(geos, static_cast<unsigned>(ring.size() + 1), 2);
  for (std::size_t i = 0; i <= ring.size(); ++i) {
    const LonLat& at = ring[i % ring.size()];
    GEOSCoordSeq_setXY_r(geos, sequence, static_cast<unsigned>(i), at.lon, at.lat);
  }
  GEOSGeometry* shell = GEOSGeom_createLinearRing_r(geos, sequence);
  GEOSGeometry* polygon =
      shell ? GEOSGeom_createPolygon_r(geos, shell, nullptr, 0) : nullptr;  // owns the shell
  if (!polygon) {
    reason = "not a closed ring of at least three positions";
  } else {
    char* why = nullptr;
    GEOSGeometry* location = nullptr;
    if (GEOSisValidDetail_r(geos, polygon, 0, &why, &location) != 1) {
      reason = why ? why : "invalid polygon";
      double lon = 0, lat = 0;
      if (location && GEOSGeomGetX_r(geos, location, &lon) == 1 &&
          GEOSGeomGetY_r(geos, location, &lat) == 1) {
        char text[64];
        std::snprintf(text, sizeof text, " at [%.6f, %.6f]", lon, lat);
        reason += text;
      }
    }
    if (why) GEOSFree_r(geos, why);
    if (location) GEOSGeom_destroy_r(geos, location);
  }
  if (polygon) GEOSGeom_destroy_r(geos, polygon);
  GEOS_finish_r(geos);
  return reason;
}

}  // namespace

std::optional<PlaceIndex> FleetGeoMap::place(std::string_view id) const {
  const auto found = index.find(std::string(id));
  if (found == index.end()) return std::nullopt;
  return found->second;
}

std::optional<StoreIndex> FleetGeoMap::store(std::string_view id) const {
  for (StoreIndex s = 0; s < store_ids.size(); ++s)
    if (store_ids[s] == id) return s;
  return std::nullopt;
}

SolarSite FleetGeoMap::solar_site() const {
  return SolarSite{frame_centre.lat, frame_centre.lon, clock.origin / 60.0, clock.utc_offset_min};
}

FleetGeoMap fleet_map(const RoutingMap& map, UtcSeconds day, const FleetOptions& options) {
  FleetGeoMap out;
  out.clock = core_clock_for(day, map.map.time_zone);
  out.time_zone = map.map.time_zone;
  out.epsg = map.epsg;
  {
    std::vector<LonLat> positions;  // the frame's centroid, as LocalFrame::for_map takes it
    for (const Store& store : map.map.stores)
      positions.push_back(store.position);
    for (const LandingPlace& place : map.map.places)
      positions.push_back(place.position);
    out.frame_centre = centroid_of(positions);
  }
  const MapInstance& projected = map.projected;
  const std::size_t stores = map.map.stores.size();
  std::map<std::string, StoreIndex> store_of;
  for (std::size_t i = 0; i < projected.ids.size(); ++i) {
    const Place& core = projected.instance.places[i];
    dispatch::FleetPlace place;
    place.id = projected.ids[i];
    place.x_km = core.x_km;
    place.y_km = core.y_km;
    place.rho = core.rho;
    if (i < stores) {
      const Store& store = map.map.stores[i];
      const std::uint32_t uavs = options.uavs_per_store.value_or(
          static_cast<std::uint32_t>(std::max(0, store.fleet_size)));
      place.capacity = std::max<std::uint32_t>(1, uavs);
      out.fleet.stores.push_back({static_cast<PlaceIndex>(i), uavs});
      out.store_ids.push_back(store.id);
      store_of[store.id] = static_cast<StoreIndex>(i);
    } else {
      const LandingPlace& landing = map.map.places[i - stores];
      place.capacity = static_cast<std::uint32_t>(std::max(1, landing.capacity));
      for (const ClosedInterval& closed : landing.closed)
        place.closed.push_back({out.to_core(closed.from_utc_s), out.to_core(closed.to_utc_s)});
    }
    out.index.emplace(place.id, static_cast<PlaceIndex>(i));
    out.fleet.places.push_back(std::move(place));
    out.positions.push_back(projected.positions[i]);
    out.is_store.push_back(i < stores);
    out.is_point.push_back(false);
  }
  out.map_places = out.fleet.places.size();
  for (PlaceIndex p = 0; p < out.fleet.places.size(); ++p) {
    if (p < stores) {
      out.fleet.region.push_back(p);
      continue;
    }
    const std::string& store_id = map.map.places[p - stores].store_id;
    const auto found = store_of.find(store_id);
    if (found != store_of.end()) {
      out.fleet.region.push_back(found->second);
      continue;
    }
    const dispatch::FleetPlace& place = out.fleet.places[p];
    const StoreIndex nearest =
        stores ? dispatch::nearest_store(out.fleet, place.x_km, place.y_km) : 0;
    out.fleet.region.push_back(nearest);
    if (stores)
      out.warnings.push_back("place " + place.id + " has no store in the partition: " +
                             out.store_ids[nearest] + ", the nearest, serves it");
  }
  return out;
}

PlaceIndex add_point(FleetGeoMap& map, LonLat point) {
  const std::string id = "@" + format_degrees(point.lon) + "," + format_degrees(point.lat);
  if (const auto known = map.place(id)) return *known;
  const XyKm local = frame_of(map).to_local(point);
  dispatch::FleetPlace place;
  place.id = id;
  place.x_km = local.x_km;
  place.y_km = local.y_km;
  place.capacity = 1;
  place.destination_only = true;  // a customer's point, not an offered landing place
  // The sun there is the sun of the nearest landing place (a point has no measured rho).
  double best_km = std::numeric_limits<double>::infinity();
  for (PlaceIndex p = 0; p < map.map_places; ++p) {
    if (map.is_store[p]) continue;
    const double km = distance_km(map.fleet.places[p], local.x_km, local.y_km);
    if (km < best_km) best_km = km, place.rho = map.fleet.places[p].rho;
  }
  const auto index = static_cast<PlaceIndex>(map.fleet.places.size());
  map.fleet.region.push_back(
      map.fleet.stores.empty() ? 0 : dispatch::nearest_store(map.fleet, local.x_km, local.y_km));
  map.fleet.places.push_back(std::move(place));
  map.positions.push_back(point);
  map.is_store.push_back(false);
  map.is_point.push_back(true);
  map.index.emplace(id, index);
  return index;
}

dispatch::Mission to_mission(FleetGeoMap& map, const MissionSpec& spec) {
  dispatch::Mission mission;
  mission.id = spec.id;
  if (!spec.to.empty()) {
    const auto place = map.place(spec.to);
    if (!place)
      fail(ErrorCode::unknown_place, spec.where, "to", "no landing place \"" + spec.to + "\"");
    if (map.is_store[*place])
      fail(ErrorCode::invalid_data, spec.where, "to",
           "\"" + spec.to + "\" is a store, not a landing place to deliver to");
    mission.destination = *place;
  } else if (spec.point) {
    mission.destination = add_point(map, *spec.point);
  } else {
    fail(ErrorCode::invalid_data, spec.where, "to", "a mission needs a destination");
  }
  mission.release_min = map.to_core(spec.release);
  if (mission.release_min < 0)
    fail(ErrorCode::invalid_data, spec.where, "release",
         "the release " + format_iso8601_utc(spec.release) + " is before the fleet's first day (" +
             format_iso8601_utc(map.clock.origin) + ", 06:00 local time)");
  if (!(spec.weight > 0) || !std::isfinite(spec.weight))
    fail(ErrorCode::invalid_data, spec.where, "weight", "the weight must be a number > 0");
  mission.weight = spec.weight;
  if (!spec.store.empty()) {
    const auto store = map.store(spec.store);
    if (!store)
      fail(ErrorCode::unknown_place, spec.where, "store", "no store \"" + spec.store + "\"");
    mission.store = *store;
  }
  return mission;
}

std::vector<dispatch::WeatherReport> to_weather_reports(const FleetGeoMap& map,
                                                        const WeatherArea& area) {
  if (area.polygons.empty())
    fail(ErrorCode::invalid_data, area.where, "geometry", "a weather report needs an area");
  if (!(area.to > area.from))
    fail(ErrorCode::invalid_data, area.where, "to", "the window must end after it starts");
  const UtcSeconds arrival = area.arrival.value_or(area.from);
  if (arrival > area.to)
    fail(ErrorCode::invalid_data, area.where, "arrival",
         "a report cannot arrive after its window ends");
  const LocalFrame& frame = frame_of(map);
  std::vector<dispatch::WeatherReport> out;
  for (std::size_t k = 0; k < area.polygons.size(); ++k) {
    const Polygon& polygon = area.polygons[k];
    if (polygon.rings.empty() || polygon.rings.front().size() < 4)
      fail(ErrorCode::invalid_data, area.where, "geometry",
           "a polygon's ring needs at least four positions (the first repeated last)");
    const Ring& ring = polygon.rings.front();
    dispatch::WeatherReport report;
    report.id = area.id + (area.polygons.size() > 1 ? "#" + std::to_string(k + 1) : "");
    report.kind = area.kind;
    report.factor = area.kind == dispatch::WeatherKind::cloud ? area.factor : 1.0;
    report.window = {map.to_core(area.from), map.to_core(area.to)};
    report.arrival_min = map.to_core(arrival);
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
      const LonLat at = ring[i];
      if (std::abs(at.lon - map.frame_centre.lon) > 3 ||
          std::abs(at.lat - map.frame_centre.lat) > 3)
        fail(ErrorCode::invalid_data, area.where, "geometry",
             "the area is more than 3 degrees from the map (is it [lon, lat]?)");
      const XyKm xy = frame.to_local(at);
      report.ring.emplace_back(xy.x_km, xy.y_km);
    }
    const LonLat first = ring.front(), last = ring.back();
    if (first.lon != last.lon || first.lat != last.lat)
      fail(ErrorCode::invalid_data, area.where, "geometry",
           "a polygon's ring must end where it starts (RFC 7946)");
    // The ring without its closing position, as given (projection keeps its topology).
    const std::string reason = invalid_reason({ring.begin(), ring.end() - 1});
    if (!reason.empty())
      fail(ErrorCode::invalid_data, area.where, "geometry",
           "the area is not a valid polygon: " + reason);
    out.push_back(std::move(report));
  }
  return out;
}

FeatureLayer fleet_day_layer(const FleetGeoMap& map, const dispatch::SimulationResult& result,
                             Minutes end) {
  FeatureLayer layer{"day",
                     GeometryKind::mixed,
                     {{"kind", FieldType::string},
                      {"uav", FieldType::string},
                      {"mission", FieldType::string},
                      {"place_id", FieldType::string},
                      {"from_id", FieldType::string},
                      {"to_id", FieldType::string},
                      {"state", FieldType::string},
                      {"capacity", FieldType::integer},
                      {"start_time", FieldType::date_time},
                      {"end_time", FieldType::date_time}},
                     {},
                     "uav",
                     "start_time"};
  auto at = [&map](Minutes t) { return UtcTime{map.to_utc(t)}; };
  auto mission_id = [&result](std::optional<dispatch::MissionIndex> m) -> FieldValue {
    if (!m || *m >= result.missions.size()) return std::monostate{};
    return result.missions[*m].id;
  };
  // Track points carry positions in km; a place's own position in WGS84 when it is one.
  std::map<std::pair<double, double>, PlaceIndex> by_xy;
  for (PlaceIndex p = 0; p < map.fleet.places.size(); ++p)
    by_xy.emplace(std::make_pair(map.fleet.places[p].x_km, map.fleet.places[p].y_km), p);
  auto place_at = [&](const dispatch::TrackPoint& point) -> std::optional<PlaceIndex> {
    if (point.place) return point.place;
    const auto found = by_xy.find({point.x_km, point.y_km});
    if (found == by_xy.end()) return std::nullopt;
    return found->second;
  };
  auto position = [&](const dispatch::TrackPoint& point) {
    if (const auto p = place_at(point)) return map.positions[*p];
    return frame_of(map).to_lon_lat({point.x_km, point.y_km});
  };
  auto id_of = [&](std::optional<PlaceIndex> p) -> FieldValue {
    if (!p) return std::monostate{};
    return map.fleet.places[*p].id;
  };
  const std::monostate none;
  for (const dispatch::UavTrack& track : result.tracks) {
    for (std::size_t k = 0; k < track.points.size(); ++k) {
      const dispatch::TrackPoint& point = track.points[k];
      const bool last = k + 1 == track.points.size();
      const Minutes until = last ? std::max(end, point.t_min) : track.points[k + 1].t_min;
      if (point.state == dispatch::UavState::flying) {
        if (last) continue;
        const dispatch::TrackPoint& next = track.points[k + 1];
        layer.features.push_back({GeometryKind::line,
                                  {{}, {position(point), position(next)}, {}},
                                  {std::string("flight"), track.id, mission_id(point.mission), none,
                                   id_of(place_at(point)), id_of(place_at(next)),
                                   std::string("flying"), none, at(point.t_min), at(until)}});
        continue;
      }
      if (until <= point.t_min) continue;  // an instant on the ground: the next span shows it
      layer.features.push_back(
          {GeometryKind::point,
           {position(point), {}, {}},
           {std::string("ground"), track.id, mission_id(point.mission), id_of(place_at(point)),
            none, none, std::string(dispatch::to_string(point.state)), none, at(point.t_min),
            at(until)}});
    }
  }
  for (const dispatch::Reservation& r : result.reservations) {
    const std::string uav = r.uav < result.tracks.size() ? result.tracks[r.uav].id : "";
    layer.features.push_back(
        {GeometryKind::point,
         {map.positions[r.place], {}, {}},
         {std::string("reservation"), uav, mission_id(r.mission), map.fleet.places[r.place].id,
          none, none, none, static_cast<long long>(map.fleet.places[r.place].capacity),
          at(r.from_min), at(r.to_min)}});
  }
  for (const dispatch::MissionResult& row : result.missions) {
    if (row.status != dispatch::MissionStatus::planned || row.outbound.empty()) continue;
    const PlaceIndex p = row.outbound.back().place;
    const std::string uav = row.uav < result.tracks.size() ? result.tracks[row.uav].id : "";
    layer.features.push_back({GeometryKind::point,
                              {map.positions[p], {}, {}},
                              {std::string("delivery"), uav, row.id, map.fleet.places[p].id, none,
                               none, none, none, at(row.delivery_min), at(row.delivery_min)}});
  }
  return layer;
}

}  // namespace sunroute::geo
