#pragma once
// A planned route (and a map) in the files users open: GeoJSON with the route's totals and
// request on the collection, the GDAL formats of geo/export.hpp, and QGroundControl's .plan.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "geo/export.hpp"
#include "geo/geo_error.hpp"
#include "geo/geo_map.hpp"
#include "geo/route.hpp"

namespace sunroute::io {

// The formats `sunroute route --format` and the API take: the GDAL ones and "plan".
struct RouteFormat {
  std::string name;                       // geojson, gpkg, kml, gpx, shp, plan
  std::optional<geo::ExportFormat> gdal;  // empty for plan
};
// Throws Error(invalid_argument) naming `option` for an unknown name.
RouteFormat route_format(std::string_view name, const std::string& option);
std::string_view media_type(const RouteFormat& format);
std::string_view file_extension(const RouteFormat& format);

// The route request and totals as JSON (also the collection members of the GeoJSON).
nlohmann::ordered_json route_request_json(const geo::RouteRequest& request, const geo::GeoMap& map);
nlohmann::ordered_json route_totals_json(const geo::PlannedRoute& route,
                                         const geo::RouteRequest& request);

// A planned route as the server stores it: its totals (route_totals_json) and one RFC 7946
// FeatureCollection (legs and stops, written by GDAL) with "request" and "totals" members added
// on the collection (foreign members, RFC 7946 section 6.1). The totals are computed once.
struct RouteDocument {
  nlohmann::ordered_json totals;
  std::string geojson;
  std::vector<geo::IndexedFeature> features;  // the store's index of geojson's features
};
RouteDocument route_document(const geo::PlannedRoute& route, const geo::RouteRequest& request,
                             const geo::GeoMap& map);

// What a route's GIS file says about itself (geo::DatasetInfo): its name, a description of the
// request (departure, charging, the drone, its payload, range and speed) and the request's
// members as metadata, from the GeoJSON's `request`.
geo::DatasetInfo route_dataset_info(const nlohmann::json& request);

// The store's index of a written route layer (what migration 4's SQL view route_feature_rows
// derives from the stored text, without parsing it again): the fields kind, seq, start_time and
// end_time, and what write_geojson reported of each feature.
std::vector<geo::IndexedFeature> index_features(const geo::FeatureLayer& layer,
                                                std::string_view geojson,
                                                const std::vector<geo::WrittenFeature>& written);

// A QGroundControl plan file (fileType Plan, mission version 2) for the route in `collection`
// (a RouteDocument's geojson): a takeoff at the source, and for each charging stop a waypoint above
// it, a landing, a delay for the ground time and a takeoff; a waypoint above the target and a
// landing there. Coordinates [lat, lon, alt] with altitudes relative to home
// (MAV_FRAME_GLOBAL_RELATIVE_ALT), cruise at `altitude_m`, at the schedule's speed (a speed
// change after every takeoff: the request's max_range_km per max_flight_min).
nlohmann::ordered_json qgc_plan(const nlohmann::json& collection, double altitude_m = 60.0);

// The route in `format`, from its GeoJSON (a RouteDocument's, as the server stores it): the
// one source of every export, so that all formats say the same.
std::string export_route(const std::string& geojson, const RouteFormat& format, double altitude_m);

// route_document, then export_route.
std::string export_route(const geo::PlannedRoute& route, const geo::RouteRequest& request,
                         const geo::GeoMap& map, const RouteFormat& format, double altitude_m);

}  // namespace sunroute::io
