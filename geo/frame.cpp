#include "geo/frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <geodesic.h>

#include "geo/gdal_support.hpp"

namespace sunroute::geo {

struct LocalFrame::Transforms {
  detail::TransformPtr forward;  // WGS84 lon/lat -> projected metres
  detail::TransformPtr inverse;
};

namespace {

const geod_geodesic& wgs84_geodesic() {
  static const geod_geodesic geodesic = [] {
    geod_geodesic g;
    geod_init(&g, 6378137.0, 1 / 298.257223563);
    return g;
  }();
  return geodesic;
}

}  // namespace

double geodesic_km(LonLat a, LonLat b) {
  double metres = 0;
  geod_inverse(&wgs84_geodesic(), a.lat, a.lon, b.lat, b.lon, &metres, nullptr, nullptr);
  return metres / 1000.0;
}

LonLat centroid_of(const std::vector<LonLat>& positions) {
  // Longitudes are averaged as directions, so that a map across the 180th meridian (Fiji) has
  // its centre there, not on the other side of the Earth; latitudes are averaged plainly.
  double east = 0, north = 0, lat = 0;
  for (const LonLat& p : positions) {
    east += std::cos(p.lon * std::numbers::pi / 180.0);
    north += std::sin(p.lon * std::numbers::pi / 180.0);
    lat += p.lat;
  }
  if (positions.empty()) return {};
  return {std::atan2(north, east) * 180.0 / std::numbers::pi,
          lat / static_cast<double>(positions.size())};
}

LocalFrame::LocalFrame(int epsg, LonLat centroid)
    : transforms_(std::make_unique<Transforms>()), epsg_(epsg) {
  detail::ensure_gdal();
  const detail::ErrorCapture capture;  // PROJ's "crs not found" becomes the GeoError below
  OGRSpatialReference projected;
  if (projected.importFromEPSG(epsg) != OGRERR_NONE)
    throw GeoError(ErrorCode::invalid_argument, {}, "EPSG:" + std::to_string(epsg) + " is unknown");
  if (!projected.IsProjected() || std::abs(projected.GetLinearUnits() - 1.0) > 1e-12)
    throw GeoError(ErrorCode::invalid_argument, {},
                   "EPSG:" + std::to_string(epsg) + " is not a projected CRS in metres");
  crs_name_ = projected.GetName() ? projected.GetName() : "";
  transforms_->forward = detail::make_transform(detail::wgs84(), projected);
  transforms_->inverse = detail::make_transform(projected, detail::wgs84());
  // The point scale at the centroid, measured: a 1 km geodesic east and north of it against
  // its projected length.
  auto ratio = [&](double azimuth) {
    double lat = 0, lon = 0;
    geod_direct(&wgs84_geodesic(), centroid.lat, centroid.lon, azimuth, 1000.0, &lat, &lon,
                nullptr);
    const XyKm a = to_local(centroid), b = to_local({lon, lat});
    return std::hypot(b.x_km - a.x_km, b.y_km - a.y_km) / 1.0;  // scale_ is still 1 here
  };
  scale_ = 2.0 / (ratio(90.0) + ratio(0.0));
}

LocalFrame::LocalFrame(LocalFrame&&) noexcept = default;
LocalFrame& LocalFrame::operator=(LocalFrame&&) noexcept = default;
LocalFrame::~LocalFrame() = default;

LocalFrame LocalFrame::utm_for(LonLat centroid) {
  const int zone =
      std::clamp(static_cast<int>(std::floor((centroid.lon + 180.0) / 6.0)) + 1, 1, 60);
  return LocalFrame((centroid.lat >= 0 ? 32600 : 32700) + zone, centroid);
}

LocalFrame LocalFrame::from_epsg(int epsg, LonLat centroid) {
  return LocalFrame(epsg, centroid);
}

namespace {

LonLat map_centre(const GeoMap& map) {
  std::vector<LonLat> positions;
  for (const Store& store : map.stores)
    positions.push_back(store.position);
  for (const LandingPlace& place : map.places)
    positions.push_back(place.position);
  return centroid_of(positions);
}

}  // namespace

LocalFrame LocalFrame::for_map(const GeoMap& map, int epsg) {
  const LonLat centre = map_centre(map);
  return epsg > 0 ? from_epsg(epsg, centre) : utm_for(centre);
}

const LocalFrame& LocalFrame::cached_for_map(const GeoMap& map, int epsg) {
  struct Entry {
    int epsg;
    double lon, lat;
    LocalFrame frame;
  };
  thread_local std::vector<Entry> cache;  // a handful of maps per thread
  const LonLat centre = map_centre(map);
  for (const Entry& entry : cache)
    if (entry.epsg == epsg && entry.lon == centre.lon && entry.lat == centre.lat)
      return entry.frame;
  if (cache.size() >= 8) cache.erase(cache.begin());
  cache.push_back(
      {epsg, centre.lon, centre.lat, epsg > 0 ? from_epsg(epsg, centre) : utm_for(centre)});
  return cache.back().frame;
}

XyKm LocalFrame::to_local(LonLat position) const {
  double x = position.lon, y = position.lat;
  if (!transforms_->forward->Transform(1, &x, &y))
    throw GeoError(ErrorCode::invalid_data, {},
                   "position (" + std::to_string(position.lon) + ", " +
                       std::to_string(position.lat) + ") cannot be projected to " + crs_name_);
  return {x / 1000.0 * scale_, y / 1000.0 * scale_};
}

LonLat LocalFrame::to_lon_lat(XyKm position) const {
  double x = position.x_km / scale_ * 1000.0, y = position.y_km / scale_ * 1000.0;
  if (!transforms_->inverse->Transform(1, &x, &y))
    throw GeoError(ErrorCode::invalid_data, {}, "a local position cannot be unprojected");
  return {x, y};
}

}  // namespace sunroute::geo
