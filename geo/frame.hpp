#pragma once
// The local metric frame of a map: the core computes in km on a plane, so positions are
// projected with PROJ into the UTM zone of the map's centroid (or a projected CRS the user
// names by EPSG code). The projection's scale error at the map (up to 0.1% near a zone edge) is
// divided out with one factor measured against the geodesic at the centroid, so that core
// distances agree with geodesic distances to about 1e-5 across a city.
#include <memory>
#include <string>
#include <vector>

#include "geo/geo_map.hpp"

namespace sunroute::geo {

struct XyKm {
  Km x_km = 0;  // east
  Km y_km = 0;  // north
};

class LocalFrame {
 public:
  // The UTM zone (WGS84) that holds `centroid`, e.g. EPSG:32612 for Phoenix.
  static LocalFrame utm_for(LonLat centroid);
  // A projected CRS by EPSG code; throws GeoError(invalid_argument) for a code that is unknown or
  // not projected in metres.
  static LocalFrame from_epsg(int epsg, LonLat centroid);
  // utm_for the centroid of every place and store of `map`, or from_epsg when epsg > 0.
  static LocalFrame for_map(const GeoMap& map, int epsg = 0);
  // The same frame, kept for reuse by this thread: building one costs PROJ database look-ups
  // (most of a static route's time in the server), and a frame may not be shared between
  // threads (PROJ's transformation objects are not thread-safe). Valid until this thread asks
  // for more than a few other frames.
  static const LocalFrame& cached_for_map(const GeoMap& map, int epsg = 0);

  LocalFrame(LocalFrame&&) noexcept;
  LocalFrame& operator=(LocalFrame&&) noexcept;
  ~LocalFrame();

  // Not thread-safe: one frame per thread (see cached_for_map).
  XyKm to_local(LonLat position) const;
  LonLat to_lon_lat(XyKm position) const;
  int epsg() const { return epsg_; }
  const std::string& crs_name() const { return crs_name_; }
  // Core km per projected km: 1 / (the projection's point scale at the centroid).
  double scale() const { return scale_; }

 private:
  struct Transforms;
  LocalFrame(int epsg, LonLat centroid);
  std::unique_ptr<Transforms> transforms_;
  int epsg_ = 0;
  std::string crs_name_;
  double scale_ = 1;
};

// Geodesic distance on the WGS84 ellipsoid (PROJ's geodesic routines, Karney's algorithm).
Km geodesic_km(LonLat a, LonLat b);

// The centroid of a set of positions (the mean longitude and latitude: fine for a city).
LonLat centroid_of(const std::vector<LonLat>& positions);

}  // namespace sunroute::geo
