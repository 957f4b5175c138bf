#include "geo/gdal_support.hpp"

#include <mutex>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_http.h>
#include <ogr_srs_api.h>

namespace sunroute::geo::detail {
namespace {

// What GDAL said while an ErrorCapture was alive: one frame per live capture on this thread, so
// that a capture sees its own messages only (the innermost one gets them).
struct Messages {
  std::string last_error;
  std::vector<std::string> warnings;
};
thread_local std::vector<Messages> frames;

void CPL_STDCALL collect(CPLErr level, CPLErrorNum, const char* text) {
  if (frames.empty()) return;
  Messages& messages = frames.back();
  if (level >= CE_Failure)
    messages.last_error = text ? text : "";
  else if (level == CE_Warning && messages.warnings.size() < 1000)
    messages.warnings.emplace_back(text ? text : "");
}

// Every HTTP fetch GDAL would make (a GeoJSON "crs" link, a remote style, /vsicurl/) is answered
// with an error here, before any socket is opened: nothing in a file reaches the network.
CPLHTTPResult* refuse_fetch(const char* url, CSLConstList, GDALProgressFunc, void*,
                            CPLHTTPFetchWriteFunc, void*, void*) {
  auto* result = static_cast<CPLHTTPResult*>(CPLCalloc(1, sizeof(CPLHTTPResult)));
  result->nStatus = 1;
  result->pszErrBuf =
      CPLStrdup((std::string("network access is off (") + (url ? url : "") + ")").c_str());
  CPLError(CE_Failure, CPLE_AppDefined, "network access is off: %s was not fetched",
           url ? url : "");
  return result;
}

}  // namespace

std::string utf8_name(const char* name) {
  if (!name) return "";
  if (CPLIsUTF8(name, -1)) return name;
  char* ascii = CPLForceToASCII(name, -1, '?');
  std::string out(ascii);
  CPLFree(ascii);
  return out;
}

void ensure_gdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Uploaded files must not reach the network through anything they contain: no /vsicurl/
    // (or the cloud file systems built on it) may open any URL, and PROJ may not download grids.
    // Paths that start with /vsi or name a URL are refused before GDAL sees them (import.cpp).
    CPLHTTPSetFetchCallback(refuse_fetch, nullptr);
    CPLSetConfigOption("CPL_VSIL_CURL_ALLOWED_FILENAME", "/sunroute/network/is/off");
    OSRSetPROJEnableNetwork(FALSE);
    GDALAllRegister();
  });
}

ErrorCapture::ErrorCapture() {
  frames.emplace_back();
  CPLPushErrorHandler(collect);
  CPLErrorReset();
}

ErrorCapture::~ErrorCapture() {
  CPLPopErrorHandler();
  frames.pop_back();
}

std::string ErrorCapture::last_error() const {
  return frames.back().last_error;
}
std::vector<std::string> ErrorCapture::warnings() const {
  return frames.back().warnings;
}

OGRSpatialReference wgs84() {
  OGRSpatialReference srs;
  srs.importFromEPSG(4326);
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

TransformPtr make_transform(const OGRSpatialReference& from, const OGRSpatialReference& to) {
  OGRSpatialReference source(from), target(to);
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  TransformPtr transform(OGRCreateCoordinateTransformation(&source, &target));
  if (!transform)
    throw GeoError(ErrorCode::invalid_data, {},
                   "no coordinate transformation from " +
                       std::string(source.GetName() ? source.GetName() : "?") + " to " +
                       std::string(target.GetName() ? target.GetName() : "?"));
  return transform;
}

namespace {

Polygon polygon_of(const OGRPolygon& ogr) {
  Polygon polygon;
  auto add_ring = [&polygon](const OGRLinearRing* ring) {
    if (!ring) return;
    Ring out;
    out.reserve(static_cast<std::size_t>(ring->getNumPoints()));
    for (int i = 0; i < ring->getNumPoints(); ++i)
      out.push_back({ring->getX(i), ring->getY(i)});
    polygon.rings.push_back(std::move(out));
  };
  add_ring(ogr.getExteriorRing());
  for (int i = 0; i < ogr.getNumInteriorRings(); ++i)
    add_ring(ogr.getInteriorRing(i));
  return polygon;
}

}  // namespace

std::vector<Polygon> polygons_of(const OGRGeometry& geometry) {
  std::vector<Polygon> out;
  const auto type = wkbFlatten(geometry.getGeometryType());
  if (type == wkbPolygon) {
    const auto& polygon = *geometry.toPolygon();
    if (!polygon.IsEmpty()) out.push_back(polygon_of(polygon));
  } else if (type == wkbMultiPolygon || type == wkbGeometryCollection) {
    for (const OGRGeometry* part : *geometry.toGeometryCollection())
      for (Polygon& polygon : polygons_of(*part))
        out.push_back(std::move(polygon));
  }
  return out;
}

std::unique_ptr<OGRMultiPolygon> to_ogr(const std::vector<Polygon>& polygons) {
  auto multi = std::make_unique<OGRMultiPolygon>();
  for (const Polygon& polygon : polygons) {
    OGRPolygon ogr;
    for (const Ring& ring : polygon.rings) {
      OGRLinearRing linear;
      for (const LonLat& position : ring)
        linear.addPoint(position.lon, position.lat);
      ogr.addRing(&linear);
    }
    multi->addGeometry(&ogr);
  }
  return multi;
}

}  // namespace sunroute::geo::detail
