#include "server/api/ogcapi.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/clock.hpp"
#include "geo/export.hpp"
#include "geo/geo_error.hpp"
#include "geo/layers.hpp"
#include "server/io/map_json.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;

constexpr const char* kRoot = "/ogcapi";
constexpr const char* kCrs84 = "http://www.opengis.net/def/crs/OGC/1.3/CRS84";
constexpr std::size_t kDefaultLimit = 100, kMaxLimit = 10'000;

// A collection id names a map and a layer: "map-3-landing-places", "map-3-route-legs".
struct CollectionId {
  std::int64_t map = 0;
  std::string layer;  // landing-places, stores, regions, route-legs, route-stops
};
const std::vector<std::pair<std::string, std::string>> kLayers{
    {"landing-places", "landing places"},
    {"stores", "stores"},
    {"regions", "service regions"},
    {"route-legs", "planned routes: flight legs"},
    {"route-stops", "planned routes: ground stops"}};

std::string collection_name(std::int64_t map, const std::string& layer) {
  return "map-" + std::to_string(map) + "-" + layer;
}

CollectionId parse_collection(const std::string& text) {
  CollectionId id;
  const auto fail_unknown = [&text] {
    fail(ErrorCode::not_found, "no collection \"" + text + "\"");
  };
  if (text.rfind("map-", 0) != 0) fail_unknown();
  const char* begin = text.data() + 4;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(begin, end, id.map);
  if (error != std::errc() || stop == end || *stop != '-') fail_unknown();
  id.layer = std::string(stop + 1, end);
  bool known = false;
  for (const auto& [layer, title] : kLayers)
    known = known || layer == id.layer;
  if (!known) fail_unknown();
  return id;
}

// Links are absolute (clients such as GDAL's OAPIF driver do not resolve "/..." themselves):
// the scheme and host the client used, from its Host header.
std::string base_of(const Call& call) {
  const std::string host(call.request[http::field::host]);
  return "http://" + (host.empty() ? std::string("127.0.0.1") : host) + kRoot;
}

Response geojson_response(const Call& call, const json& body) {
  return json_response(call.request, body.dump(), http::status::ok, "application/geo+json");
}

json link(const std::string& href, const std::string& rel, const std::string& type,
          const std::string& title = "") {
  json out = {{"href", href}, {"rel", rel}, {"type", type}};
  if (!title.empty()) out["title"] = title;
  return out;
}

// Every query parameter a request may have; others are errors (OGC API Features
// /req/core/query-param-unknown).
void check_parameters(const Call& call, const std::set<std::string>& allowed) {
  for (const auto& [name, value] : call.query)
    if (!allowed.count(name))
      fail(ErrorCode::bad_request, "unknown query parameter \"" + name + "\"", name);
  if (const std::string f = call.param("f", "json"); f != "json" && f != "geojson")
    fail(ErrorCode::bad_request, "f is json (GeoJSON) only", "f");
}

// "12-3": route 12's feature with seq 3, exactly as features' ids are written (no "012-3").
std::optional<std::pair<std::int64_t, std::int64_t>> route_feature_key(const std::string& text) {
  const std::size_t dash = text.find('-', 1);
  if (dash == std::string::npos) return std::nullopt;
  std::int64_t route = 0, seq = 0;
  const char* end = text.data() + text.size();
  const auto [route_end, route_error] = std::from_chars(text.data(), text.data() + dash, route);
  const auto [seq_end, seq_error] = std::from_chars(text.data() + dash + 1, end, seq);
  if (route_error != std::errc() || seq_error != std::errc() || route_end != text.data() + dash ||
      seq_end != end || std::to_string(route) + "-" + std::to_string(seq) != text)
    return std::nullopt;
  return std::pair{route, seq};
}

bool is_route_layer(const CollectionId& id) {
  return id.layer == "route-legs" || id.layer == "route-stops";
}

std::string route_kind(const CollectionId& id) {
  return id.layer == "route-legs" ? "leg" : "stop";
}

// The features of a map layer (landing places, stores, regions) as GeoJSON Feature objects,
// each with an "id". (The route layers are paged in SQL: Database::route_features.)
json features_of(const db::Database& database, const CollectionId& id) {
  json features = json::array();
  const auto stored = database.load_map(id.map);
  if (!stored) fail(ErrorCode::not_found, "no map " + std::to_string(id.map));
  const std::string name = id.layer == "landing-places" ? "landing_places" : id.layer;
  for (const geo::FeatureLayer& layer : geo::map_layers(stored->map)) {
    if (layer.name != name) continue;
    std::size_t index = 0;
    const json collection = json::parse(geo::write_layers({layer}, geo::ExportFormat::geojson));
    for (json feature : collection.at("features")) {
      const json& properties = feature["properties"];
      feature["id"] = properties.contains("id")
                          ? properties["id"]
                          : json(properties.value("store_id", "") + "-" + std::to_string(index));
      ++index;
      features.push_back(std::move(feature));
    }
  }
  return features;
}

// The bounding box of a feature's coordinates, [west, south, east, north].
void extend(const json& coordinates, double box[4]) {
  if (coordinates.is_array() && coordinates.size() >= 2 && coordinates[0].is_number()) {
    const double lon = coordinates[0].get<double>(), lat = coordinates[1].get<double>();
    box[0] = std::min(box[0], lon), box[1] = std::min(box[1], lat);
    box[2] = std::max(box[2], lon), box[3] = std::max(box[3], lat);
    return;
  }
  if (coordinates.is_array())
    for (const json& part : coordinates)
      extend(part, box);
}

// A bbox whose west is greater than its east crosses the antimeridian (OGC API - Features Part
// 1, 7.15.3): it is [west, 180] and [-180, east], and a feature meets it when it meets either.
bool intersects(const json& feature, const std::array<double, 4>& bbox) {
  double box[4] = {180, 90, -180, -90};
  extend(feature["geometry"]["coordinates"], box);
  if (!(box[1] <= bbox[3] && box[3] >= bbox[1])) return false;
  if (bbox[0] <= bbox[2]) return box[0] <= bbox[2] && box[2] >= bbox[0];
  return box[2] >= bbox[0] || box[0] <= bbox[2];
}

// bbox: west,south,east,north, or with heights west,south,min height,east,north,max height
// (Part 1 allows both; the heights are not filtered on). Latitudes in [-90, 90] with south <=
// north, longitudes in [-180, 180]; west > east crosses the antimeridian.
std::array<double, 4> parse_bbox(const std::string& text) {
  constexpr const char* kForm =
      "bbox is west,south,east,north (or west,south,min height,east,north,max height) in degrees";
  std::vector<double> numbers;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, comma - start);
    char* end = nullptr;
    const double value = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(value) || numbers.size() == 6)
      fail(ErrorCode::bad_request, kForm, "bbox");
    numbers.push_back(value);
    if (comma == text.size()) break;
    start = comma + 1;
  }
  if (numbers.size() != 4 && numbers.size() != 6) fail(ErrorCode::bad_request, kForm, "bbox");
  const bool heights = numbers.size() == 6;
  const std::array<double, 4> out{numbers[0], numbers[1], numbers[heights ? 3 : 2],
                                  numbers[heights ? 4 : 3]};
  for (const double lon : {out[0], out[2]})
    if (!(lon >= -180 && lon <= 180))
      fail(ErrorCode::bad_request, "bbox longitudes are within [-180, 180]", "bbox");
  for (const double lat : {out[1], out[3]})
    if (!(lat >= -90 && lat <= 90))
      fail(ErrorCode::bad_request, "bbox latitudes are within [-90, 90]", "bbox");
  if (out[1] > out[3]) fail(ErrorCode::bad_request, "bbox's south is above its north", "bbox");
  return out;
}

// datetime: an instant or an interval "a/b" with ".." for open ends (RFC 3339).
std::pair<double, double> parse_datetime(const std::string& text) {
  constexpr double kOpen = 1e18;
  auto instant = [&](const std::string& part, double open) {
    if (part.empty() || part == "..") return open;
    try {
      return geo::parse_iso8601(part, "UTC");
    } catch (const geo::GeoError&) {
      fail(ErrorCode::bad_request, "datetime is RFC 3339, or an interval a/b", "datetime");
    }
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) {
    const double at = instant(text, 0);
    return {at, at};
  }
  return {instant(text.substr(0, slash), -kOpen), instant(text.substr(slash + 1), kOpen)};
}

// A feature's time span (start_time..end_time, or closed_from..closed_to), if it has one.
std::optional<std::pair<double, double>> time_span(const json& feature) {
  const json& properties = feature["properties"];
  for (const auto& [from, to] : {std::pair{"start_time", "end_time"}}) {
    if (properties.contains(from) && properties[from].is_string() && properties.contains(to) &&
        properties[to].is_string())
      return std::pair{geo::parse_iso8601(properties[from].get<std::string>(), "UTC"),
                       geo::parse_iso8601(properties[to].get<std::string>(), "UTC")};
  }
  return std::nullopt;
}

std::size_t parse_count(const Call& call, const std::string& name, std::size_t fallback,
                        std::size_t highest) {
  const std::string text = call.param(name);
  if (text.empty()) return fallback;
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    fail(ErrorCode::bad_request, name + " is a whole number", name);
  return std::min(value, highest);
}

json collection_json(const std::string& root, const db::MapInfo& info, const std::string& layer,
                     const std::string& title, const json& bbox) {
  const std::string id = collection_name(info.id, layer);
  const std::string self = root + "/collections/" + id;
  return {{"id", id},
          {"title", info.name + ": " + title},
          {"description", title + " of map " + std::to_string(info.id) + " (" + info.name + ")"},
          {"itemType", "feature"},
          {"crs", {kCrs84}},
          {"extent", {{"spatial", {{"bbox", {bbox}}, {"crs", kCrs84}}}}},
          {"links",
           {link(self, "self", "application/json"),
            link(self + "/items", "items", "application/geo+json", "features")}}};
}

}  // namespace

void add_ogcapi_routes(Router& router, const db::Database& database) {
  const std::string path = kRoot;
  router.add(http::verb::get, path, [](const Call& call) {
    const std::string root = base_of(call);
    check_parameters(call, {"f"});
    const json body = {
        {"title", "sunroute"},
        {"description", "Landing places, stores, service regions and planned drone routes"},
        {"links",
         {link(root, "self", "application/json"),
          link(root.substr(0, root.size() - std::string(kRoot).size()) + "/openapi.json",
               "service-desc", "application/vnd.oai.openapi+json;version=3.0"),
          link(root + "/conformance", "conformance", "application/json"),
          link(root + "/collections", "data", "application/json")}}};
    return json_response(call.request, body.dump());
  });
  router.add(http::verb::get, path + "/conformance", [](const Call& call) {
    check_parameters(call, {"f"});
    const json body = {{"conformsTo",
                        {"http://www.opengis.net/spec/ogcapi-features-1/1.0/conf/core",
                         "http://www.opengis.net/spec/ogcapi-features-1/1.0/conf/geojson",
                         "http://www.opengis.net/spec/ogcapi-features-1/1.0/conf/oas30"}}};
    return json_response(call.request, body.dump());
  });
  router.add(http::verb::get, path + "/collections", [&database](const Call& call) {
    check_parameters(call, {"f"});
    const std::string root = base_of(call);
    json collections = json::array();
    for (const auto& info : database.list_maps()) {
      const auto stored = database.load_map(info.id);
      if (!stored) continue;
      const json bbox = io::bbox_json(stored->map);
      for (const auto& [layer, title] : kLayers)
        collections.push_back(collection_json(root, info, layer, title, bbox));
    }
    const json body = {{"links", {link(root + "/collections", "self", "application/json")}},
                       {"collections", collections}};
    return json_response(call.request, body.dump());
  });
  router.add(http::verb::get, path + "/collections/{collection}", [&database](const Call& call) {
    check_parameters(call, {"f"});
    const CollectionId id = parse_collection(call.path.at("collection"));
    const auto info = database.map_info(id.map);
    const auto stored = info ? database.load_map(id.map) : std::nullopt;
    if (!stored) fail(ErrorCode::not_found, "no collection \"" + call.path.at("collection") + "\"");
    for (const auto& [layer, title] : kLayers)
      if (layer == id.layer)
        return json_response(
            call.request,
            collection_json(base_of(call), *info, layer, title, io::bbox_json(stored->map)).dump());
    fail(ErrorCode::not_found, "no collection");
  });
  router.add(
      http::verb::get, path + "/collections/{collection}/items", [&database](const Call& call) {
        const std::string root = base_of(call);
        check_parameters(call, {"f", "limit", "offset", "bbox", "datetime"});
        const CollectionId id = parse_collection(call.path.at("collection"));
        if (!database.map_info(id.map)) fail(ErrorCode::not_found, "no collection");
        const std::size_t limit = parse_count(call, "limit", kDefaultLimit, kMaxLimit);
        if (limit == 0) fail(ErrorCode::bad_request, "limit is 1 to 10000", "limit");
        const std::size_t offset =
            parse_count(call, "offset", 0, std::numeric_limits<std::size_t>::max());
        const std::string bbox_text = call.param("bbox"), datetime_text = call.param("datetime");
        // (plain values and flags: GCC 12 misreads optionals here as maybe uninitialised)
        const bool by_box = !bbox_text.empty(), by_time = !datetime_text.empty();
        const std::array<double, 4> bbox = by_box ? parse_bbox(bbox_text) : std::array<double, 4>{};
        const std::pair<double, double> when =
            by_time ? parse_datetime(datetime_text) : std::pair<double, double>{0, 0};
        json page = json::array();
        std::size_t matched = 0;
        if (is_route_layer(id)) {
          // Routes pile up: filtered, counted and paged by the database.
          db::RouteFeatureFilter filter{id.map, route_kind(id), std::nullopt, std::nullopt};
          if (by_box) filter.bbox = bbox;
          if (by_time) filter.span = when;
          const db::FeaturePage stored = database.route_features(filter, limit, offset);
          matched = static_cast<std::size_t>(stored.matched);
          for (const std::string& feature : stored.features)
            page.push_back(json::parse(feature));
        } else {
          for (json& feature : features_of(database, id)) {
            if (by_box && !intersects(feature, bbox)) continue;
            if (by_time) {
              const auto span = time_span(feature);
              if (span && (span->second < when.first || span->first > when.second)) continue;
            }
            if (matched++ >= offset && page.size() < limit) page.push_back(std::move(feature));
          }
        }
        const std::string self = root + "/collections/" + call.path.at("collection") + "/items";
        auto query = [&](std::size_t at) {
          std::string q = "?limit=" + std::to_string(limit) + "&offset=" + std::to_string(at);
          if (!bbox_text.empty()) q += "&bbox=" + bbox_text;
          if (!datetime_text.empty()) q += "&datetime=" + datetime_text;
          return q;
        };
        json links = {link(self + query(offset), "self", "application/geo+json")};
        if (offset + page.size() < matched)
          links.push_back(link(self + query(offset + page.size()), "next", "application/geo+json"));
        const json body = {
            {"type", "FeatureCollection"},
            {"features", page},
            {"numberMatched", matched},
            {"numberReturned", page.size()},
            {"timeStamp", geo::format_iso8601_utc(static_cast<double>(std::time(nullptr)))},
            {"links", links}};
        return geojson_response(call, body);
      });
  router.add(http::verb::get, path + "/collections/{collection}/items/{feature}",
             [&database](const Call& call) {
               const std::string root = base_of(call);
               check_parameters(call, {"f"});
               const CollectionId id = parse_collection(call.path.at("collection"));
               if (!database.map_info(id.map)) fail(ErrorCode::not_found, "no collection");
               const std::string& wanted = call.path.at("feature");
               const std::string collection = root + "/collections/" + call.path.at("collection");
               auto answer = [&](json feature) {
                 feature["links"] = {
                     link(collection + "/items/" + wanted, "self", "application/geo+json"),
                     link(collection, "collection", "application/json")};
                 return geojson_response(call, feature);
               };
               if (is_route_layer(id)) {
                 if (const auto key = route_feature_key(wanted))
                   if (const auto stored =
                           database.route_feature(id.map, route_kind(id), key->first, key->second))
                     return answer(json::parse(*stored));
               } else {
                 for (json& feature : features_of(database, id))
                   if (feature["id"] == wanted) return answer(std::move(feature));
               }
               fail(ErrorCode::not_found, "no feature \"" + wanted + "\"");
             });
}

}  // namespace sunroute::api
