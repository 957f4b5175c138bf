#pragma once
// A city map as the GIS layer holds it: landing places, stores and service regions in WGS84
// (longitude, latitude in degrees, the traditional GIS axis order), with the attributes the
// routing needs. No GDAL types here, so the server can hold maps without including GDAL.
#include <optional>
#include <string>
#include <vector>

#include "geo/units.hpp"

namespace sunroute::geo {

struct LonLat {
  Degrees lon = 0;  // east, -180..180
  Degrees lat = 0;  // north, -90..90
};

// A span of time during which a place takes no UAV, as UTC seconds since 1970 [from, to).
struct ClosedInterval {
  UtcSeconds from_utc_s = 0;
  UtcSeconds to_utc_s = 0;
};

struct LandingPlace {
  std::string id;
  std::string name;
  LonLat position;
  Efficiency rho = 1;  // peak charging efficiency, (0, 1]
  int capacity = 1;    // UAVs that can be on the ground here at once (Section 6.1)
  std::vector<ClosedInterval> closed;
  std::string store_id;  // the store whose service region holds it ("" until partitioned)
};

struct Store {
  std::string id;
  std::string name;
  LonLat position;
  int fleet_size = 1;
  Efficiency rho = 1;  // charging efficiency of the store's own pad
};

// Polygons as rings of positions; the first ring of each polygon is its outer boundary, the
// others are holes. Rings are closed (first position repeated last).
using Ring = std::vector<LonLat>;
struct Polygon {
  std::vector<Ring> rings;
};

struct Region {
  std::string store_id;
  std::vector<Polygon> polygons;  // a multipolygon
  bool generated = false;         // a Voronoi cell, not read from the data
};

struct GeoMap {
  std::string name;
  std::vector<LandingPlace> places;
  std::vector<Store> stores;
  std::vector<Region> regions;
  std::string time_zone = "UTC";      // IANA name, e.g. America/Phoenix
  std::vector<std::string> warnings;  // repaired polygons and the like, for the import summary
};

}  // namespace sunroute::geo
