#include "server/io/route_export.hpp"
#include "server/io/json_text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "geo/clock.hpp"
#include "geo/layers.hpp"

namespace sunroute::io {

using nlohmann::ordered_json;

RouteFormat route_format(std::string_view name, const std::string& option) {
  if (name == "plan") return {"plan", std::nullopt};
  if (auto gdal = geo::export_format(name)) return {std::string(name), gdal};
  fail(ErrorCode::invalid_argument,
       "unknown format \"" + std::string(name) + "\" (geojson, gpkg, kml, gpx, shp or plan)",
       option);
}

std::string_view media_type(const RouteFormat& format) {
  return format.gdal ? geo::media_type(*format.gdal) : "application/json";
}

std::string_view file_extension(const RouteFormat& format) {
  return format.gdal ? geo::file_extension(*format.gdal) : ".plan";
}

ordered_json route_request_json(const geo::RouteRequest& request, const geo::GeoMap& map) {
  return {{"map", map.name},
          {"from", request.from},
          {"to", request.to},
          {"depart", geo::format_iso8601_utc(request.depart)},
          {"time_zone", map.time_zone},
          {"charging_model", request.charging_model},
          {"algorithm", request.algorithm},
          {"night_flight", request.night_flight},
          {"reserve", request.uav.reserve},
          {"uav", request.uav_profile},
          {"uav_name", request.uav_name},
          {"payload_kg", request.payload_kg},
          // The drone as flown with this payload: range and its flight time at the cruise speed.
          {"max_range_km", request.uav.max_range_km},
          {"max_flight_min", request.uav.max_flight_min},
          {"full_charge_min", request.uav.full_charge_min}};
}

ordered_json route_totals_json(const geo::PlannedRoute& route, const geo::RouteRequest& request) {
  const Plan& plan = route.plan;
  ordered_json totals = {{"status", to_string(plan.status)}, {"total_min", plan.total_min},
                         {"flight_min", plan.flight_min},    {"charge_min", plan.charge_min},
                         {"wait_min", plan.wait_min},        {"distance_km", plan.distance_km},
                         {"stops", plan.stops.size()},       {"runtime_ms", route.runtime_ms}};
  if (!plan.reason.empty()) totals["reason"] = plan.reason;
  if (plan.status == Status::ok && !plan.stops.empty()) {
    totals["depart"] = geo::format_iso8601_utc(route.clock.to_utc(plan.stops.front().depart_min));
    totals["arrive"] = geo::format_iso8601_utc(route.clock.to_utc(plan.stops.back().arrive_min));
  }
  if (plan.stats.lower_bound_min && plan.status == Status::ok)
    totals["optimality_gap_min"] = std::max(0.0, plan.total_min - *plan.stats.lower_bound_min);
  totals["left_out_closed"] = route.left_out;
  totals["warnings"] = route.warnings;
  totals["algorithm"] = request.algorithm;
  return totals;
}

RouteDocument route_document(const geo::PlannedRoute& route, const geo::RouteRequest& request,
                             const geo::GeoMap& map) {
  RouteDocument document;
  document.totals = route_totals_json(route, request);
  const std::string members = "\"request\":" + json_text(route_request_json(request, map)) +
                              ",\"totals\":" + json_text(document.totals);
  const geo::FeatureLayer layer = geo::merge_layers(geo::route_layers(route), "route");
  std::vector<geo::WrittenFeature> written;
  document.geojson = geo::write_geojson(layer, members, &written);
  document.features = index_features(layer, document.geojson, written);
  return document;
}

std::vector<geo::IndexedFeature> index_features(const geo::FeatureLayer& layer,
                                                std::string_view geojson,
                                                const std::vector<geo::WrittenFeature>& written) {
  auto field = [&layer](std::string_view name) {
    for (std::size_t i = 0; i < layer.fields.size(); ++i)
      if (layer.fields[i].name == name) return i;
    return layer.fields.size();
  };
  const std::size_t kind = field("kind"), seq = field("seq"), start = field("start_time"),
                    end = field("end_time");
  auto value = [](const geo::Feature& feature, std::size_t i) -> const geo::FieldValue* {
    return i < feature.values.size() ? &feature.values[i] : nullptr;
  };
  std::vector<geo::IndexedFeature> features;
  features.reserve(written.size());
  for (std::size_t f = 0; f < written.size(); ++f) {
    const geo::Feature& feature = layer.features[f];
    geo::IndexedFeature& row = features.emplace_back();
    row.position = f;
    if (const auto* text = value(feature, kind)) {
      if (const auto* name = std::get_if<std::string>(text)) row.kind = *name;
    }
    if (const auto* number = value(feature, seq)) {
      if (const auto* integer = std::get_if<long long>(number)) row.seq = *integer;
    }
    const auto* from = value(feature, start);
    const auto* to = value(feature, end);
    const auto* from_time = from ? std::get_if<geo::UtcTime>(from) : nullptr;
    const auto* to_time = to ? std::get_if<geo::UtcTime>(to) : nullptr;
    // As written: the GeoJSON's times are whole seconds (format_iso8601_utc rounds).
    if (from_time && to_time)
      row.span = std::pair{static_cast<geo::UtcSeconds>(std::llround(from_time->seconds)),
                           static_cast<geo::UtcSeconds>(std::llround(to_time->seconds))};
    row.box = written[f].box;
    row.json = std::string(geojson.substr(written[f].begin, written[f].end - written[f].begin));
  }
  return features;
}

namespace {

// MAVLink commands and frames used by the plan (common.xml).
constexpr int kWaypoint = 16, kLand = 21, kTakeoff = 22, kDelay = 93, kChangeSpeed = 178;
constexpr int kFrameMission = 2, kFrameRelativeAlt = 3;

}  // namespace

ordered_json qgc_plan(const nlohmann::json& collection, double altitude_m) {
  // The schedule's speed: the UAV flies max_range_km in max_flight_min (the paper's 1.5 km in
  // 25 min is 1 m/s). The vehicle must fly it, or it lands before the sun has charged it.
  const auto& request = collection.at("request");
  const double cruise_speed_ms = request.at("max_range_km").get<double>() * 1000.0 /
                                 (request.at("max_flight_min").get<double>() * 60.0);
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  ordered_json items = ordered_json::array();
  auto item = [&items](int command, int frame, std::array<double, 7> params) {
    ordered_json values = ordered_json::array();
    for (double value : params) {
      if (std::isnan(value))
        values.push_back(nullptr);  // QGC writes NaN ("unchanged") as null
      else
        values.push_back(value);
    }
    ordered_json entry = {{"autoContinue", true},         {"command", command},
                          {"doJumpId", items.size() + 1}, {"frame", frame},
                          {"params", std::move(values)},  {"type", "SimpleItem"}};
    if (frame == kFrameRelativeAlt) {
      entry["AMSLAltAboveTerrain"] = nullptr;
      entry["Altitude"] = params[6];
      entry["AltitudeMode"] = 1;  // relative to home
    }
    items.push_back(std::move(entry));
  };
  // The stops in flight order: (lat, lon, seconds on the ground).
  struct PlanStop {
    double lat, lon, ground_s;
  };
  std::vector<std::pair<long long, PlanStop>> stops;
  for (const auto& feature : collection.at("features")) {
    const auto& properties = feature.at("properties");
    if (properties.value("kind", "") != "stop") continue;
    const auto& at = feature.at("geometry").at("coordinates");
    const double ground_s =
        geo::parse_iso8601(properties.at("departure").get<std::string>(), "UTC") -
        geo::parse_iso8601(properties.at("arrival").get<std::string>(), "UTC");
    stops.push_back({properties.at("seq").get<long long>(),
                     {at.at(1).get<double>(), at.at(0).get<double>(), ground_s}});
  }
  std::sort(stops.begin(), stops.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  ordered_json home = ordered_json::array({0.0, 0.0, 0.0});
  if (!stops.empty()) {
    const PlanStop& source = stops.front().second;
    home = ordered_json::array({source.lat, source.lon, 0.0});
    item(kTakeoff, kFrameRelativeAlt, {0, 0, 0, nan, source.lat, source.lon, altitude_m});
    item(kChangeSpeed, kFrameMission, {1, cruise_speed_ms, -1, 0, 0, 0, 0});  // ground speed
  }
  for (std::size_t i = 1; i < stops.size(); ++i) {
    const PlanStop& at = stops[i].second;
    item(kWaypoint, kFrameRelativeAlt, {0, 0, 0, nan, at.lat, at.lon, altitude_m});
    item(kLand, kFrameRelativeAlt, {0, 0, 0, nan, at.lat, at.lon, 0});
    if (i + 1 == stops.size()) break;
    item(kDelay, kFrameMission, {std::round(at.ground_s), -1, -1, -1, 0, 0, 0});
    item(kTakeoff, kFrameRelativeAlt, {0, 0, 0, nan, at.lat, at.lon, altitude_m});
    item(kChangeSpeed, kFrameMission, {1, cruise_speed_ms, -1, 0, 0, 0, 0});
  }
  return {
      {"fileType", "Plan"},
      {"geoFence",
       {{"circles", ordered_json::array()}, {"polygons", ordered_json::array()}, {"version", 2}}},
      {"groundStation", "QGroundControl"},
      {"mission",
       {{"cruiseSpeed", cruise_speed_ms},
        {"firmwareType", 12},  // PX4
        {"hoverSpeed", 5},
        {"items", std::move(items)},
        {"plannedHomePosition", std::move(home)},
        {"vehicleType", 2},  // quadrotor
        {"version", 2}}},
      {"rallyPoints", {{"points", ordered_json::array()}, {"version", 2}}},
      {"version", 1}};
}

std::string export_route(const std::string& geojson, const RouteFormat& format, double altitude_m) {
  if (!format.gdal) return qgc_plan(nlohmann::json::parse(geojson), altitude_m).dump(2) + "\n";
  if (*format.gdal == geo::ExportFormat::geojson) return geojson;
  std::vector<geo::FeatureLayer> layers = geo::split_layer(
      geo::read_geojson(geojson, "route"), "kind", {{"leg", "legs"}, {"stop", "stops"}});
  // What GPX and KML show as a feature's name and time.
  layers[0].label_field = layers[1].label_field = "name";
  layers[0].time_field = "start_time";
  layers[1].time_field = "arrival";
  return geo::write_layers(layers, *format.gdal,
                           route_dataset_info(nlohmann::json::parse(geojson).at("request")));
}

geo::DatasetInfo route_dataset_info(const nlohmann::json& request) {
  // Strings as they are, numbers as people write them (4.889, not 4.888888888888888).
  auto text = [&request](const char* key) {
    const auto found = request.find(key);
    if (found == request.end() || found->is_null()) return std::string();
    if (found->is_string()) return found->get<std::string>();
    if (!found->is_number()) return found->dump();
    std::ostringstream number;
    number << std::setprecision(4) << found->get<double>();
    return number.str();
  };
  geo::DatasetInfo info;
  info.name = "sunroute route " + text("from") + " to " + text("to");
  const std::string drone = text("uav").empty() ? std::string(kPaperProfileId) : text("uav");
  std::ostringstream description;
  description << "Departs " << text("depart") << " (" << text("time_zone") << "), charging "
              << text("charging_model") << ", algorithm " << text("algorithm") << ". Drone "
              << drone;
  if (!text("uav_name").empty()) description << " (" << text("uav_name") << ")";
  description << ", payload " << (text("payload_kg").empty() ? "0" : text("payload_kg"))
              << " kg: range " << text("max_range_km") << " km in " << text("max_flight_min")
              << " min, reserve " << text("reserve") << ".";
  info.description = description.str();
  // Every member of the request, as the GeoJSON's (GPKG keeps them as metadata items).
  for (const auto& [key, value] : request.items())
    info.metadata.emplace_back("sunroute_" + key,
                               value.is_string() ? value.get<std::string>() : value.dump());
  return info;
}

std::string export_route(const geo::PlannedRoute& route, const geo::RouteRequest& request,
                         const geo::GeoMap& map, const RouteFormat& format, double altitude_m) {
  return export_route(route_document(route, request, map).geojson, format, altitude_m);
}

}  // namespace sunroute::io
