#pragma once
// GDAL/OGR plumbing shared by the geo/ sources (internal to geo/; includes GDAL). One-time
// set-up with the network off, RAII for handles, and capture of GDAL's error messages so that
// they become GeoErrors instead of lines on stderr.
#include <memory>
#include <string>
#include <vector>

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "geo/geo_error.hpp"
#include "geo/geo_map.hpp"

namespace sunroute::geo::detail {

// Registers the drivers once, turns remote file systems and PROJ's network access off. Every
// entry point of geo/ calls it first; it is cheap after the first call.
void ensure_gdal();

// While alive, GDAL's messages on this thread are collected instead of printed; a capture sees
// only what was said while it was the innermost one. Captures nest like scopes.
class ErrorCapture {
 public:
  ErrorCapture();
  ~ErrorCapture();
  ErrorCapture(const ErrorCapture&) = delete;
  ErrorCapture& operator=(const ErrorCapture&) = delete;
  // The last error (CE_Failure or worse) GDAL reported, or "" if none.
  std::string last_error() const;
  std::vector<std::string> warnings() const;
};

// A name GDAL read from a file (a layer's, a CRS's) as UTF-8: as it is when it is UTF-8, else
// with every byte outside ASCII replaced by '?'. Names only label things in summaries and
// messages, and they go into JSON, which is UTF-8 (a .prj in Latin-1 made an upload a 500).
std::string utf8_name(const char* name);

// WGS84 in (longitude, latitude) order: EPSG:4326 with the traditional GIS axis order.
OGRSpatialReference wgs84();

// A transformation between two CRSs, each in the traditional GIS axis order.
using TransformPtr = std::unique_ptr<OGRCoordinateTransformation>;
TransformPtr make_transform(const OGRSpatialReference& from, const OGRSpatialReference& to);

// Plain polygons from a (multi)polygon or a collection holding some; other parts are dropped.
std::vector<Polygon> polygons_of(const OGRGeometry& geometry);
// An OGRMultiPolygon with the same rings (lon/lat).
std::unique_ptr<OGRMultiPolygon> to_ogr(const std::vector<Polygon>& polygons);

}  // namespace sunroute::geo::detail
