#include "server/api/api.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "geo/clock.hpp"
#include "geo/export.hpp"
#include "geo/geo_error.hpp"
#include "geo/import.hpp"
#include "geo/layers.hpp"
#include "geo/route.hpp"
#include "server/api/fleet_api.hpp"
#include "server/api/json_body.hpp"
#include "server/api/ogcapi.hpp"
#include "server/api/openapi.hpp"
#include "server/api/static_files.hpp"
#include "server/api/uav_profiles.hpp"
#include "server/db/db_error.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/map_json.hpp"
#include "server/io/route_export.hpp"
#include "server/io/route_request.hpp"
#include "server/io/solve.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::string_view kGeoJson = "application/geo+json";

// An upload's format, from ?format= or its Content-Type: the file name extension GDAL needs.
std::string upload_extension(const Call& call) {
  static const std::map<std::string, std::string> by_format{
      {"geojson", ".geojson"}, {"shp", ".zip"}, {"zip", ".zip"},
      {"gpkg", ".gpkg"},       {"csv", ".csv"}, {"kml", ".kml"}};
  static const std::map<std::string, std::string> by_type{
      {"application/geo+json", ".geojson"},
      {"application/json", ".geojson"},
      {"application/zip", ".zip"},
      {"application/x-zip-compressed", ".zip"},
      {"application/geopackage+sqlite3", ".gpkg"},
      {"text/csv", ".csv"},
      {"application/vnd.google-earth.kml+xml", ".kml"}};
  if (const std::string format = call.param("format"); !format.empty()) {
    const auto found = by_format.find(format);
    if (found == by_format.end())
      fail(ErrorCode::unsupported_media_type,
           "unknown format \"" + format + "\" (geojson, shp, gpkg, csv or kml)");
    return found->second;
  }
  std::string type(call.request[http::field::content_type]);
  type = type.substr(0, type.find(';'));
  const auto found = by_type.find(type);
  if (found == by_type.end())
    fail(ErrorCode::unsupported_media_type,
         "say the upload's format with ?format=geojson|shp|gpkg|csv|kml or its Content-Type "
         "(got \"" +
             type + "\")");
  return found->second;
}

// A private directory for one upload, removed when done.
class UploadDirectory {
 public:
  UploadDirectory() {
    std::random_device random;
    path_ = std::filesystem::temp_directory_path() /
            ("sunroute-upload-" + std::to_string(random()) + std::to_string(random()));
    std::filesystem::create_directories(path_);
  }
  ~UploadDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  UploadDirectory(const UploadDirectory&) = delete;
  UploadDirectory& operator=(const UploadDirectory&) = delete;
  std::string write(const std::string& name, const std::string& bytes) const {
    const auto file = path_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) fail(ErrorCode::unavailable, "cannot store the upload for reading");
    return file.string();
  }

 private:
  std::filesystem::path path_;
};

// A name fit for a file: letters, digits, '-', '_' and '.', at most 64 characters.
std::string safe_name(const std::string& name) {
  std::string out;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') out += c;
  return out.empty() ? "upload" : out.substr(0, 64);
}

ordered_json map_json(const db::MapInfo& info) {
  const std::string self = "/api/v1/maps/" + std::to_string(info.id);
  return {{"id", info.id},
          {"name", info.name},
          {"time_zone", info.time_zone},
          {"created", geo::format_iso8601_utc(static_cast<double>(info.created_utc_s))},
          {"version", info.version},
          {"places", info.places},
          {"stores", info.stores},
          {"regions", info.regions},
          {"links",
           {{"self", self},
            {"landing_places", self + "/landing-places"},
            {"stores", self + "/stores"},
            {"regions", self + "/regions"},
            {"routes", self + "/routes"}}}};
}

}  // namespace

Api::Api(db::Database& database, ApiConfig config)
    : database_(database), config_(std::move(config)) {
  metrics_.add_counter("sunroute_http_requests_total",
                       "HTTP requests answered, by route and status");
  metrics_.add_histogram("sunroute_http_request_duration_seconds",
                         "time from a request's first byte to its answer, by route");
  metrics_.add_histogram("sunroute_routing_seconds",
                         "routing work per planned route, by algorithm");
  using http::verb;
  add(verb::get, "/health", [this](const Call& c) { return health(c); });
  add(verb::get, "/metrics", [this](const Call& c) { return metrics(c); });
  add(verb::get, "/openapi.json", openapi_response);
  add(verb::get, "/api/v1/info", [this](const Call& c) { return info(c); });
  add(verb::post, "/api/v1/solve", [this](const Call& c) { return solve(c); });
  add(verb::post, "/api/v1/maps", [this](const Call& c) { return upload_map(c); });
  add(verb::get, "/api/v1/maps", [this](const Call& c) { return list_maps(c); });
  add(verb::get, "/api/v1/maps/{map}", [this](const Call& c) { return get_map(c); });
  add(verb::delete_, "/api/v1/maps/{map}", [this](const Call& c) { return delete_map(c); });
  add(verb::get, "/api/v1/maps/{map}/landing-places",
      [this](const Call& c) { return layer(c, "landing_places"); });
  add(verb::get, "/api/v1/maps/{map}/stores", [this](const Call& c) { return layer(c, "stores"); });
  add(verb::get, "/api/v1/maps/{map}/regions",
      [this](const Call& c) { return layer(c, "regions"); });
  add(verb::patch, "/api/v1/maps/{map}/landing-places/{place}",
      [this](const Call& c) { return patch_place(c); });
  add(verb::post, "/api/v1/maps/{map}/routes", [this](const Call& c) { return plan_route(c); });
  add(verb::get, "/api/v1/maps/{map}/routes", [this](const Call& c) { return list_routes(c); });
  add(verb::post, "/api/v1/maps/{map}/routes/compare",
      [this](const Call& c) { return compare_routes(c); });
  add(verb::get, "/api/v1/routes/{route}", [this](const Call& c) { return get_route(c); });
  add_uav_profile_routes([this](http::verb method, const std::string& pattern,
                                RouteHandler handler) { add(method, pattern, std::move(handler)); },
                         database_);
  fleet_ = std::make_unique<FleetApi>(
      database_, [this](std::int64_t id) { return routing_map(id); }, config_.fleet);
  fleet_->add_routes([this](http::verb method, const std::string& pattern, RouteHandler handler) {
    add(method, pattern, std::move(handler));
  });
  add_ogcapi_routes(router_, database_);
  if (!config_.static_dir.empty())
    static_files_ = std::make_shared<const StaticFiles>(
        StaticFiles::page(config_.static_dir, config_.leaflet_dir));
  router_.internal_errors = [](const std::string& message) {
    std::cerr << ordered_json{{"level", "error"}, {"message", message}}.dump() << "\n";
  };
}

Api::~Api() = default;

void Api::add(http::verb method, const std::string& pattern, RouteHandler handler) {
  router_.add(method, pattern, [handler = std::move(handler)](const Call& call) {
    try {
      return handler(call);
    } catch (const db::DbError& error) {
      // The database's own words for it name files and SQL: those go to no client.
      if (error.code() == ErrorCode::unavailable)
        fail(ErrorCode::unavailable, "the database is unavailable; nothing was changed");
      throw;
    }
  });
}

Response Api::operator()(const Request& request) const {
  // The page's files are no API resources: outside the router (and so outside OpenAPI).
  if (static_files_ && static_files_->serves(to_std(request.target())))
    return (*static_files_)(request);
  return router_(request);
}

std::uint64_t Api::body_limit(const http::request_header<>& header) const {
  const auto [path, query] = split_target(to_std(header.target()));
  return header.method() == http::verb::post && path == "/api/v1/maps" ? config_.upload_body_limit
                                                                       : config_.json_body_limit;
}

::sunroute::http::Lane Api::lane(const http::request_header<>& header) const {
  switch (header.method()) {
    case http::verb::get:
    case http::verb::head:
    case http::verb::options:
      return ::sunroute::http::Lane::quick;
    default:
      return ::sunroute::http::Lane::work;
  }
}

Response Api::transport_error(ErrorCode code, std::string_view detail, unsigned version,
                              bool keep_alive) const {
  Response response = problem_response(Error(code, std::string(detail)), version, keep_alive);
  response.set(http::field::access_control_allow_origin, "*");
  response.set(http::field::access_control_expose_headers, "Location, Content-Disposition");
  return response;
}

void Api::observe(const Request& request, const Response& response,
                  std::chrono::microseconds duration) const {
  std::string route = router_.route_of(to_std(request.target()));
  if (route.empty() && static_files_) route = static_files_->route_of(to_std(request.target()));
  if (route.empty()) route = "unmatched";
  const std::string status = std::to_string(response.result_int());
  metrics_.count("sunroute_http_requests_total", {{"route", route}, {"status", status}});
  const double seconds = static_cast<double>(duration.count()) / 1e6;
  metrics_.observe("sunroute_http_request_duration_seconds", {{"route", route}}, seconds);
  // One line per request (JSON Lines on standard output): method, path, status, duration.
  const std::string_view target = to_std(request.target());
  const std::string path(target.substr(0, target.find('?')));
  std::cout << ordered_json{{"method", std::string(request.method_string())},
                            {"path", path},
                            {"status", response.result_int()},
                            {"ms", seconds * 1000.0}}
                   .dump()
            << std::endl;  // a line at a time, also when standard output is a file
}

std::shared_ptr<const geo::GeoMap> Api::map(std::int64_t id) const {
  auto routing = routing_map(id);
  return {routing, &routing->map};  // shares ownership of the cache entry
}

io::ProfileLookup Api::profiles() const {
  return [this](const std::string& id) { return find_uav_profile(database_, id); };
}

std::shared_ptr<const geo::RoutingMap> Api::routing_map(std::int64_t id) const {
  const auto version = database_.map_version(id);
  if (!version) fail(ErrorCode::not_found, "no map " + std::to_string(id));
  {
    std::lock_guard lock(cache_mutex_);
    const auto cached = cache_.find(id);
    if (cached != cache_.end() && cached->second.version == *version) return cached->second.map;
  }
  auto stored = database_.load_map(id);
  if (!stored) fail(ErrorCode::not_found, "no map " + std::to_string(id));
  auto loaded =
      std::make_shared<const geo::RoutingMap>(geo::prepare_routing_map(std::move(stored->map)));
  std::lock_guard lock(cache_mutex_);
  cache_[id] = {stored->info.version, loaded};
  return loaded;
}

Response Api::health(const Call& call) const {
  if (!database_.healthy()) fail(ErrorCode::unavailable, "the database does not answer");
  return json_response(call.request, ordered_json{{"status", "ok"}, {"database", "ok"}}.dump());
}

Response Api::metrics(const Call& call) const {
  return json_response(call.request, metrics_.render(), http::status::ok,
                       ::sunroute::http::Metrics::kContentType);
}

Response Api::info(const Call& call) const {
  ordered_json algorithms = ordered_json::array();
  for (const AlgorithmInfo& algorithm : sunroute::algorithms())
    algorithms.push_back({{"name", algorithm.name},
                          {"summary", algorithm.summary},
                          {"static", algorithm.static_charging},
                          {"dynamic", algorithm.dynamic_charging}});
  ordered_json models = ordered_json::array();
  for (std::string_view name : charging_model_names())
    models.push_back(name);
  ordered_json maps = ordered_json::array();
  for (const auto& info : database_.list_maps())
    maps.push_back({{"id", info.id}, {"name", info.name}});
  const ordered_json body = {{"name", "sunroute"},
                             {"version", SUNROUTE_VERSION},
                             {"maps", maps},
                             {"algorithms", algorithms},
                             {"charging_models", models},
                             {"route_formats", {"geojson", "gpkg", "kml", "gpx", "shp", "plan"}},
                             {"upload_formats", {"geojson", "shp", "gpkg", "csv", "kml"}},
                             {"limits",
                              {{"json_body_bytes", config_.json_body_limit},
                               {"upload_body_bytes", config_.upload_body_limit},
                               {"max_places", config_.max_places},
                               {"max_time_limit_ms", config_.max_time_limit_ms},
                               {"time_step_min", {{"min", 0.05}, {"max", 10}}}}}};
  return json_response(call.request, body.dump());
}

Response Api::solve(const Call& call) const {
  io::SolveRequest request = io::read_solve_request(json_body(call));
  if (request.instance.places.size() > config_.max_places)
    fail(ErrorCode::too_big,
         "the instance has " + std::to_string(request.instance.places.size()) +
             " nodes; this server routes at most " + std::to_string(config_.max_places),
         "/nodes");
  request.instance.budget.time_limit_ms =
      std::min(request.instance.budget.time_limit_ms, config_.max_time_limit_ms);
  request.instance.budget.max_bytes = config_.max_search_bytes;
  if (request.instance.time_step_min < 0.05)  // the same bound on routing work as for routes
    fail(ErrorCode::invalid_value, "time_step_min must be at least 0.05 on this server",
         "/time_step_min");
  return json_response(call.request, io::run_solve(request).dump());
}

Response Api::upload_map(const Call& call) const {
  if (call.request.body().empty()) fail(ErrorCode::bad_request, "the upload is empty");
  const std::string extension = upload_extension(call);
  const std::string name = safe_name(call.param("name", "upload"));
  geo::ImportOptions options;
  if (const std::string mapping = call.param("mapping"); !mapping.empty())
    options.mapping = geo::parse_field_mapping(mapping);
  if (const std::string rho = call.param("default_rho"); !rho.empty()) {
    char* end = nullptr;
    const double value = std::strtod(rho.c_str(), &end);
    if (*end != '\0' || !rho_in_range(value))
      fail(ErrorCode::invalid_argument,
           std::string("default_rho must be a number in ") + kRhoRange + " (the solvers' range)",
           "default_rho");
    options.default_rho = value;
  }
  options.time_zone = call.param("time_zone");
  options.source_crs = call.param("source_crs");
  options.repair_polygons = call.param("invalid_polygons", "repair") != "reject";
  options.timeout = config_.import_timeout;
  options.cancel = cancelled_;
  const UploadDirectory directory;
  const std::string file = directory.write(name + extension, call.request.body());
  geo::ImportResult imported = geo::import_map({file}, options, {name + extension});
  imported.map.name = name;
  ordered_json summary = io::import_and_partition(imported);
  const std::int64_t id = database_.insert_map(imported.map, summary.dump());
  summary["id"] = id;
  Response response = json_response(call.request, summary.dump(), http::status::created);
  response.set(http::field::location, "/api/v1/maps/" + std::to_string(id));
  return response;
}

Response Api::list_maps(const Call& call) const {
  ordered_json maps = ordered_json::array();
  for (const auto& info : database_.list_maps())
    maps.push_back(map_json(info));
  return json_response(call.request, ordered_json{{"maps", maps}}.dump());
}

Response Api::get_map(const Call& call) const {
  const auto info = database_.map_info(call.id("map"));
  if (!info) fail(ErrorCode::not_found, "no map " + call.path.at("map"));
  ordered_json body = map_json(*info);
  body["summary"] = json::parse(info->summary_json);
  return json_response(call.request, body.dump());
}

Response Api::delete_map(const Call& call) const {
  if (!database_.delete_map(call.id("map")))
    fail(ErrorCode::not_found, "no map " + call.path.at("map"));
  fleet_->service().forget(call.id("map"));  // its dispatcher, held in memory
  return no_content(call.request);
}

Response Api::layer(const Call& call, const std::string& name) const {
  const auto loaded = map(call.id("map"));
  for (const geo::FeatureLayer& layer : geo::map_layers(*loaded))
    if (layer.name == name)
      return json_response(call.request, geo::write_layers({layer}, geo::ExportFormat::geojson),
                           http::status::ok, kGeoJson);
  // A map without regions (none in the data, none generated) has an empty regions layer.
  return json_response(call.request, R"({"type":"FeatureCollection","features":[]})",
                       http::status::ok, kGeoJson);
}

Response Api::patch_place(const Call& call) const {
  const std::int64_t map_id = call.id("map");
  const auto loaded = map(map_id);
  const json body = json_body(call);
  if (!body.is_object()) fail(ErrorCode::wrong_type, "a patch is a JSON object");
  db::PlacePatch patch;
  for (const auto& [key, value] : body.items()) {
    const std::string pointer = "/" + key;
    if (key == "rho") {
      if (!value.is_number()) fail(ErrorCode::wrong_type, "rho is a number", pointer);
      patch.rho = value.get<double>();
      // The solvers' range (core/model.hpp): a stored value outside it would break every later
      // route through the place.
      if (!rho_in_range(*patch.rho))
        fail(ErrorCode::invalid_value,
             std::string("rho must be in ") + kRhoRange + ", the range the solvers honour",
             pointer);
    } else if (key == "capacity") {
      if (!value.is_number_integer())
        fail(ErrorCode::wrong_type, "capacity is a whole number", pointer);
      const auto capacity = value.get<std::int64_t>();
      if (capacity < 1 || capacity > 1000)
        fail(ErrorCode::invalid_value, "capacity is 1..1000", pointer);
      patch.capacity = static_cast<int>(capacity);
    } else if (key == "closed") {
      if (!value.is_array())
        fail(ErrorCode::wrong_type, "closed is a list of {\"from\": ISO8601, \"to\": ISO8601}",
             pointer);
      std::vector<geo::ClosedInterval> closed;
      for (std::size_t i = 0; i < value.size(); ++i) {
        const std::string at = pointer + "/" + std::to_string(i);
        const json& interval = value[i];
        if (!interval.is_object() || !interval.contains("from") || !interval.contains("to") ||
            !interval["from"].is_string() || !interval["to"].is_string() || interval.size() != 2)
          fail(ErrorCode::wrong_type, "a closure is {\"from\": ISO8601, \"to\": ISO8601}", at);
        geo::ClosedInterval span;
        try {
          span.from_utc_s =
              geo::parse_iso8601(interval["from"].get<std::string>(), loaded->time_zone);
          span.to_utc_s = geo::parse_iso8601(interval["to"].get<std::string>(), loaded->time_zone);
        } catch (const geo::GeoError& error) {
          fail(ErrorCode::invalid_value, error.what(), at);
        }
        if (!(span.to_utc_s > span.from_utc_s))
          fail(ErrorCode::invalid_value, "a closure must end after it starts", at + "/to");
        closed.push_back(span);
      }
      patch.closed = std::move(closed);
    } else {
      fail(ErrorCode::unknown_field, "a place patch has rho, capacity and closed only", pointer);
    }
  }
  const std::string& place = call.path.at("place");
  if (!database_.update_place(map_id, place, patch))
    fail(ErrorCode::not_found,
         "no landing place \"" + place + "\" on map " + std::to_string(map_id));
  const auto updated = map(map_id);
  for (const auto& candidate : updated->places) {
    if (candidate.id != place) continue;
    ordered_json closed = ordered_json::array();
    for (const auto& span : candidate.closed)
      closed.push_back({{"from", geo::format_iso8601_utc(span.from_utc_s)},
                        {"to", geo::format_iso8601_utc(span.to_utc_s)}});
    return json_response(call.request, ordered_json{{"id", candidate.id},
                                                    {"rho", candidate.rho},
                                                    {"capacity", candidate.capacity},
                                                    {"closed", closed}}
                                           .dump());
  }
  fail(ErrorCode::not_found, "no landing place \"" + place + "\"");
}

namespace {

// The map a route is planned on: the cached one itself, unless the request adds [lon, lat]
// points (then a copy, projected for this request alone, held in `extended`).
const geo::RoutingMap& routed_map(const geo::RoutingMap& loaded, const io::RouteBody& body,
                                  std::optional<geo::RoutingMap>& extended) {
  if (!body.from_point && !body.to_point) return loaded;
  extended = geo::prepare_routing_map(io::with_points(loaded.map, body));
  return *extended;
}

}  // namespace

Response Api::plan_route(const Call& call) const {
  const std::int64_t map_id = call.id("map");
  const auto loaded = routing_map(map_id);
  const json body = json_body(call);
  io::RouteBody route_body = io::read_route_body(body, loaded->map, {}, profiles());
  route_body.request.time_limit_ms = config_.max_time_limit_ms;  // the per-request bounds
  route_body.request.max_search_bytes = config_.max_search_bytes;
  std::optional<geo::RoutingMap> extended;
  const geo::RoutingMap& routed = routed_map(*loaded, route_body, extended);
  if (routed.map.places.size() + routed.map.stores.size() > config_.max_places)
    fail(ErrorCode::too_big, "the map is larger than this server routes");
  const geo::PlannedRoute route = geo::plan_route(routed, route_body.request);
  metrics_.observe("sunroute_routing_seconds", {{"algorithm", route_body.request.algorithm}},
                   route.runtime_ms / 1000.0);
  if (route.plan.status == Status::no_route)
    fail(ErrorCode::no_route, "no route: " + route.plan.reason);
  const io::RouteDocument document = io::route_document(route, route_body.request, routed.map);
  const std::int64_t id = database_.insert_route(map_id, body.dump(), document.geojson,
                                                 document.totals.dump(), document.features);
  Response response =
      json_response(call.request, document.geojson, http::status::created, kGeoJson);
  response.set(http::field::location, "/api/v1/routes/" + std::to_string(id));
  return response;
}

Response Api::compare_routes(const Call& call) const {
  const auto loaded = routing_map(call.id("map"));
  io::RouteBody route_body = io::read_route_body(json_body(call), loaded->map,
                                                 io::RouteLimits{.compare = true}, profiles());
  // One request's bound, shared by the algorithms it compares.
  route_body.request.time_limit_ms =
      config_.max_time_limit_ms / static_cast<double>(route_body.algorithms.size());
  route_body.request.max_search_bytes = config_.max_search_bytes;  // each, one after the other
  std::optional<geo::RoutingMap> extended;
  const geo::RoutingMap& routed = routed_map(*loaded, route_body, extended);
  ordered_json compare_request = io::route_request_json(route_body.request, routed.map);
  compare_request.erase("algorithm");
  compare_request["algorithms"] = route_body.algorithms;
  ordered_json results = ordered_json::array();
  for (const std::string& algorithm : route_body.algorithms) {
    geo::RouteRequest request = route_body.request;
    request.algorithm = algorithm;
    const geo::PlannedRoute route = geo::plan_route(routed, request);
    metrics_.observe("sunroute_routing_seconds", {{"algorithm", algorithm}},
                     route.runtime_ms / 1000.0);
    ordered_json totals = io::route_totals_json(route, request);
    ordered_json path = ordered_json::array();
    for (const Stop& stop : route.plan.stops)
      path.push_back(route.problem.ids[stop.place]);
    results.push_back({{"algorithm", algorithm}, {"totals", totals}, {"path", path}});
  }
  return json_response(call.request,
                       ordered_json{{"request", compare_request}, {"results", results}}.dump());
}

// A page of the map's routes: one request never reads them all (they pile up, and the whole list
// of a busy map was hundreds of MB of JSON per request).
Response Api::list_routes(const Call& call) const {
  const std::int64_t map_id = call.id("map");
  map(map_id);  // 404 for an unknown map
  const std::int64_t limit = call.count("limit", 1000, 10'000);
  const std::int64_t offset = call.count("offset", 0, std::numeric_limits<std::int32_t>::max());
  ordered_json routes = ordered_json::array();
  for (const auto& info : database_.list_routes(map_id, limit, offset))
    routes.push_back({{"id", info.id},
                      {"created", geo::format_iso8601_utc(static_cast<double>(info.created_utc_s))},
                      {"request", json::parse(info.request_json)},
                      {"totals", json::parse(info.totals_json)},
                      {"links", {{"self", "/api/v1/routes/" + std::to_string(info.id)}}}});
  return json_response(call.request, ordered_json{{"total", database_.count_routes(map_id)},
                                                  {"offset", offset},
                                                  {"routes", routes}}
                                         .dump());
}

Response Api::get_route(const Call& call) const {
  const std::int64_t id = call.id("route");
  const auto stored = database_.load_route(id);
  if (!stored) fail(ErrorCode::not_found, "no route " + std::to_string(id));
  const io::RouteFormat format = io::route_format(call.param("f", "geojson"), "f");
  double altitude = 60;
  if (const std::string text = call.param("altitude"); !text.empty()) {
    char* end = nullptr;
    altitude = std::strtod(text.c_str(), &end);
    if (*end != '\0' || !(altitude > 0 && altitude <= 500))
      fail(ErrorCode::invalid_argument, "altitude is 0..500 m", "altitude");
  }
  Response response =
      json_response(call.request, io::export_route(stored->geojson, format, altitude),
                    http::status::ok, format.name == "geojson" ? kGeoJson : io::media_type(format));
  response.set(http::field::content_disposition,
               "attachment; filename=\"route-" + std::to_string(id) +
                   std::string(io::file_extension(format)) + "\"");
  return response;
}

}  // namespace sunroute::api
