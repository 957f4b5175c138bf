#include "geo/regions.hpp"

#include <algorithm>
#include <limits>
#include <map>

#include <geos_c.h>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/graph.hpp"
#include "geo/gdal_support.hpp"
#include "geo/map_instance.hpp"

namespace sunroute::geo {
namespace {

// A GEOS context for one call, and RAII for its geometries.
class Geos {
 public:
  Geos() : context_(GEOS_init_r()) {}
  ~Geos() { GEOS_finish_r(context_); }
  Geos(const Geos&) = delete;
  Geos& operator=(const Geos&) = delete;
  GEOSContextHandle_t get() const { return context_; }

  struct Deleter {
    GEOSContextHandle_t context;
    void operator()(GEOSGeometry* geometry) const { GEOSGeom_destroy_r(context, geometry); }
  };
  using Ptr = std::unique_ptr<GEOSGeometry, Deleter>;
  Ptr own(GEOSGeometry* geometry) const {
    if (!geometry) throw GeoError(ErrorCode::invalid_data, {}, "a GEOS geometry operation failed");
    return Ptr(geometry, Deleter{context_});
  }

 private:
  GEOSContextHandle_t context_;
};

Geos::Ptr point(const Geos& geos, XyKm p) {
  return geos.own(GEOSGeom_createPointFromXY_r(geos.get(), p.x_km, p.y_km));
}

Geos::Ptr box(const Geos& geos, double x0, double y0, double x1, double y1) {
  GEOSCoordSequence* ring = GEOSCoordSeq_create_r(geos.get(), 5, 2);
  const double xs[] = {x0, x1, x1, x0, x0}, ys[] = {y0, y0, y1, y1, y0};
  for (unsigned i = 0; i < 5; ++i)
    GEOSCoordSeq_setXY_r(geos.get(), ring, i, xs[i], ys[i]);
  GEOSGeometry* shell = GEOSGeom_createLinearRing_r(geos.get(), ring);
  return geos.own(GEOSGeom_createPolygon_r(geos.get(), shell, nullptr, 0));
}

// A GEOS polygon's rings, unprojected to WGS84.
Polygon unproject(const Geos& geos, const GEOSGeometry* polygon, const LocalFrame& frame) {
  Polygon out;
  auto add = [&](const GEOSGeometry* ring) {
    const GEOSCoordSequence* sequence = GEOSGeom_getCoordSeq_r(geos.get(), ring);
    unsigned size = 0;
    GEOSCoordSeq_getSize_r(geos.get(), sequence, &size);
    Ring positions;
    for (unsigned i = 0; i < size; ++i) {
      double x = 0, y = 0;
      GEOSCoordSeq_getXY_r(geos.get(), sequence, i, &x, &y);
      positions.push_back(frame.to_lon_lat({x, y}));
    }
    out.rings.push_back(std::move(positions));
  };
  add(GEOSGetExteriorRing_r(geos.get(), polygon));
  for (int i = 0; i < GEOSGetNumInteriorRings_r(geos.get(), polygon); ++i)
    add(GEOSGetInteriorRingN_r(geos.get(), polygon, i));
  return out;
}

std::vector<Polygon> unproject_all(const Geos& geos, const GEOSGeometry* geometry,
                                   const LocalFrame& frame) {
  std::vector<Polygon> out;
  const int type = GEOSGeomTypeId_r(geos.get(), geometry);
  if (type == GEOS_POLYGON) {
    if (!GEOSisEmpty_r(geos.get(), geometry)) out.push_back(unproject(geos, geometry, frame));
  } else if (type == GEOS_MULTIPOLYGON || type == GEOS_GEOMETRYCOLLECTION) {
    for (int i = 0; i < GEOSGetNumGeometries_r(geos.get(), geometry); ++i)
      for (Polygon& p : unproject_all(geos, GEOSGetGeometryN_r(geos.get(), geometry, i), frame))
        out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

std::vector<Region> voronoi_regions(const GeoMap& map, const LocalFrame& frame, double margin_km) {
  std::vector<Region> regions;
  if (map.stores.empty()) return regions;
  const Geos geos;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto extend = [&](LonLat position) {
    const XyKm p = frame.to_local(position);
    x0 = std::min(x0, p.x_km), y0 = std::min(y0, p.y_km);
    x1 = std::max(x1, p.x_km), y1 = std::max(y1, p.y_km);
  };
  for (const Store& store : map.stores)
    extend(store.position);
  for (const LandingPlace& place : map.places)
    extend(place.position);
  const Geos::Ptr extent =
      box(geos, x0 - margin_km, y0 - margin_km, x1 + margin_km, y1 + margin_km);

  std::vector<GEOSGeometry*> sites;
  for (const Store& store : map.stores)
    sites.push_back(point(geos, frame.to_local(store.position)).release());
  const Geos::Ptr multipoint = geos.own(GEOSGeom_createCollection_r(
      geos.get(), GEOS_MULTIPOINT, sites.data(), static_cast<unsigned>(sites.size())));
  const Geos::Ptr cells =
      geos.own(GEOSVoronoiDiagram_r(geos.get(), multipoint.get(), extent.get(), 0.0, 0));
  // GEOS does not keep the input order: each cell is matched to the store inside it.
  for (const Store& store : map.stores) {
    const Geos::Ptr site = point(geos, frame.to_local(store.position));
    Region region{store.id, {}, true};
    for (int i = 0; i < GEOSGetNumGeometries_r(geos.get(), cells.get()); ++i) {
      const GEOSGeometry* cell = GEOSGetGeometryN_r(geos.get(), cells.get(), i);
      if (GEOSIntersects_r(geos.get(), cell, site.get()) != 1) continue;
      const Geos::Ptr clipped = geos.own(GEOSIntersection_r(geos.get(), cell, extent.get()));
      region.polygons = unproject_all(geos, clipped.get(), frame);
      break;
    }
    if (map.stores.size() == 1) region.polygons = unproject_all(geos, extent.get(), frame);
    regions.push_back(std::move(region));
  }
  return regions;
}

std::string_view to_string(AssignedBy how) {
  switch (how) {
    case AssignedBy::data:
      return "data";
    case AssignedBy::region:
      return "region";
    case AssignedBy::mission_time:
      return "mission_time";
    case AssignedBy::unreachable:
      return "unreachable";
  }
  return "unreachable";
}

Partition partition(GeoMap& map, const LocalFrame& frame, const Uav& uav) {
  detail::ensure_gdal();
  if (map.regions.empty()) map.regions = voronoi_regions(map, frame);
  Partition result;
  std::vector<std::pair<std::string, std::unique_ptr<OGRMultiPolygon>>> shapes;
  for (const Region& region : map.regions)
    shapes.emplace_back(region.store_id, detail::to_ogr(region.polygons));
  std::map<std::string, LonLat> store_at;
  for (const Store& store : map.stores)
    store_at[store.id] = store.position;

  std::vector<std::size_t> outside;
  for (std::size_t i = 0; i < map.places.size(); ++i) {
    LandingPlace& place = map.places[i];
    Assignment assignment{place.id, place.store_id, AssignedBy::data, 0};
    if (place.store_id.empty()) {
      const OGRPoint at(place.position.lon, place.position.lat);
      std::vector<std::string> containing;
      for (const auto& [store, shape] : shapes)
        if (shape->Contains(&at)) containing.push_back(store);
      if (containing.size() > 1) {
        result.warnings.push_back("place " + place.id + " lies in " +
                                  std::to_string(containing.size()) +
                                  " regions; the nearest of their stores serves it");
        std::sort(containing.begin(), containing.end(), [&](const auto& a, const auto& b) {
          return geodesic_km(store_at[a], place.position) <
                 geodesic_km(store_at[b], place.position);
        });
      }
      if (!containing.empty()) {
        assignment = {place.id, containing.front(), AssignedBy::region, 0};
      } else {
        outside.push_back(i);
      }
    }
    result.assignments.push_back(assignment);
  }

  // Places outside every region: the store with the shortest static mission time.
  if (!outside.empty()) {
    MapInstance problem = build_instance(map, frame, uav);
    problem.instance.charging_model = "static";
    for (std::size_t i : outside) {
      LandingPlace& place = map.places[i];
      Assignment& assignment = result.assignments[i];
      double best = std::numeric_limits<double>::infinity();
      for (const Store& store : map.stores) {
        problem.instance.source = *problem.index_of(store.id);
        problem.instance.target = *problem.index_of(place.id);
        const Plan plan = solve(problem.instance, "exact");
        if (plan.status == Status::ok && plan.total_min < best) {
          best = plan.total_min;
          assignment = {place.id, store.id, AssignedBy::mission_time, plan.total_min};
        }
      }
      if (assignment.how != AssignedBy::mission_time) {
        assignment = {place.id, "", AssignedBy::unreachable, 0};
        result.unreachable.push_back(place.id);
      }
    }
  }
  for (std::size_t i = 0; i < map.places.size(); ++i)
    map.places[i].store_id = result.assignments[i].store_id;
  return result;
}

}  // namespace sunroute::geo
