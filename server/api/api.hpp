#pragma once
// The REST API v1 (and /health, /metrics) as one pure function from request to response: no
// sockets here, so tests call it directly. It owns the router, the metrics and a cache of maps
// loaded from the store; every method is thread-safe (the server calls from a worker pool).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <boost/beast/http.hpp>

#include "geo/geo_map.hpp"
#include "geo/route.hpp"
#include "server/api/fleet_service.hpp"
#include "server/api/router.hpp"
#include "server/db/database.hpp"
#include "server/http/metrics.hpp"
#include "server/http/server.hpp"
#include "server/io/route_request.hpp"

namespace sunroute::api {

class StaticFiles;  // server/api/static_files.hpp

struct ApiConfig {
  std::uint64_t json_body_limit = 1024 * 1024;         // bytes: solve, routes, patches
  std::uint64_t upload_body_limit = 64 * 1024 * 1024;  // bytes: POST /api/v1/maps
  std::size_t max_places = 20'000;    // routing work: larger instances answer 413 TooBig
  double max_time_limit_ms = 20'000;  // caps a solve's params.time_limit_ms
  // Memory of one search (solve, route, each algorithm of a compare): over it 422 TooBig
  // (search_too_big). `sunroute serve --search-memory MIB`.
  std::uint64_t max_search_bytes = kDefaultSearchBytes;
  std::string static_dir;   // the web page (web/static); "" = none
  std::string leaflet_dir;  // Leaflet's files, served at /web/vendor/leaflet/
  // An upload's import (GDAL's reading) must finish within this; past it: 413, nothing stored.
  std::chrono::milliseconds import_timeout = std::chrono::seconds(60);
  FleetConfig fleet;  // fleet dispatch: settings of new fleets, bounds
};

class FleetApi;

class Api {
 public:
  Api(db::Database& database, ApiConfig config);
  Response operator()(const Request& request) const;

  // For the transport: the body limit and lane of a request (from its header), problem+json for the
  // transport's own errors, and the access log and metrics of every answer.
  std::uint64_t body_limit(const http::request_header<>& header) const;
  // Reads (GET, HEAD, OPTIONS: no read runs a search) on the quick lane; searches, uploads and
  // writes on the work lane.
  ::sunroute::http::Lane lane(const http::request_header<>& header) const;
  Response transport_error(ErrorCode code, std::string_view detail, unsigned version,
                           bool keep_alive) const;
  void observe(const Request& request, const Response& response,
               std::chrono::microseconds duration) const;
  const Router& router() const { return router_; }

  // Makes long work in flight give up soon (the server's drain time is over): every import
  // under way is interrupted and answers 503, and so does every import started after it.
  void cancel() const { cancelled_->store(true); }
  FleetApi& fleet() const { return *fleet_; }
  ~Api();

 private:
  void add(http::verb method, const std::string& pattern, RouteHandler handler);
  // The map's current version, projected for routing once per version; 404 if unknown.
  std::shared_ptr<const geo::RoutingMap> routing_map(std::int64_t id) const;
  io::ProfileLookup profiles() const;  // the drone profiles a route may name
  std::shared_ptr<const geo::GeoMap> map(std::int64_t id) const;  // its GeoMap

  Response health(const Call& call) const;
  Response info(const Call& call) const;
  Response solve(const Call& call) const;
  Response upload_map(const Call& call) const;
  Response list_maps(const Call& call) const;
  Response get_map(const Call& call) const;
  Response delete_map(const Call& call) const;
  Response layer(const Call& call, const std::string& name) const;
  Response patch_place(const Call& call) const;
  Response plan_route(const Call& call) const;
  Response compare_routes(const Call& call) const;
  Response list_routes(const Call& call) const;
  Response get_route(const Call& call) const;
  Response metrics(const Call& call) const;

  db::Database& database_;
  ApiConfig config_;
  std::shared_ptr<std::atomic<bool>> cancelled_ = std::make_shared<std::atomic<bool>>(false);
  Router router_;
  std::shared_ptr<const StaticFiles> static_files_;  // the web page at /, if static_dir is set
  mutable ::sunroute::http::Metrics metrics_;        // (api::http is Beast's namespace)
  struct CachedMap {
    std::int64_t version;
    std::shared_ptr<const geo::RoutingMap> map;
  };
  mutable std::mutex cache_mutex_;
  mutable std::map<std::int64_t, CachedMap> cache_;
  std::unique_ptr<FleetApi> fleet_;  // last: its simulation worker uses the cache
};

}  // namespace sunroute::api
