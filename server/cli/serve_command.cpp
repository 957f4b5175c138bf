// `sunroute serve`: the HTTP service (docs/API.md). Opens (or creates) the database, seeds a new
// one with the sample city, and serves the API until SIGINT or SIGTERM, then drains and closes.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "geo/import.hpp"
#include "server/api/api.hpp"
#include "server/api/memory.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/fleet_settings.hpp"
#include "server/cli/options.hpp"
#include "server/db/database.hpp"
#include "server/http/server.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/map_json.hpp"
#include "server/io/route_export.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;

// $XDG_DATA_HOME/sunroute/sunroute.db, else ~/.local/share/sunroute/sunroute.db, else ./.
std::string default_database() {
  std::filesystem::path dir;
  if (const char* data = std::getenv("XDG_DATA_HOME"); data && *data)
    dir = std::filesystem::path(data) / "sunroute";
  else if (const char* home = std::getenv("HOME"); home && *home)
    dir = std::filesystem::path(home) / ".local" / "share" / "sunroute";
  else
    dir = ".";
  return (dir / "sunroute.db").string();
}

// A new database gets the sample city, so that the first run has a map to show.
void seed(db::Database& database, const std::string& file, std::ostream& err) {
  if (!database.list_maps().empty() || file.empty()) return;
  // Named by its file name only: the server's paths are nobody's business.
  geo::ImportResult imported =
      geo::import_map({file}, {}, {std::filesystem::path(file).filename().string()});
  imported.map.name = "phoenix";
  const auto summary = io::import_and_partition(imported);
  const auto id = database.insert_map(imported.map, summary.dump());
  err << "seeded map " << id << " (" << imported.map.places.size() << " landing places, "
      << imported.map.stores.size() << " stores) from " << file << "\n";
}

// The page's files: the installed layout's (bin/../share/sunroute/web) when there is one beside
// the executable, else the source tree's web/static, as a build tree uses.
std::string default_web_root() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  const auto installed = exe.parent_path().parent_path() / "share" / "sunroute" / "web";
  if (!error && std::filesystem::exists(installed / "index.html", error)) return installed.string();
  return SUNROUTE_WEB_DIR;
}

}  // namespace

int serve_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options("sunroute serve: the HTTP API (docs/API.md)");
  options.add_options()("help,h", "show this help")(
      "db", po::value<std::string>()->default_value(default_database()),
      "SQLite database file (created and seeded with the sample city on first run)")(
      "host", po::value<std::string>()->default_value("127.0.0.1"), "address to listen on")(
      "port", po::value<std::uint16_t>()->default_value(8080), "TCP port (0: any free one)")(
      "threads", po::value<std::size_t>()->default_value(0),
      "worker threads for searches, uploads and writes (0: four per core); reads, health, "
      "metrics and the page's files have their own and never wait behind these")(
      "queue-timeout", po::value<double>()->default_value(2),
      "seconds a search, upload or write may wait for a worker (then: 503 Busy, Retry-After)")(
      "queue-limit", po::value<std::size_t>()->default_value(1024),
      "searches, uploads and writes waiting for a worker at most (over it: 503 Busy)")(
      "seed-map",
      po::value<std::string>()->default_value(SUNROUTE_DATA_DIR "/phoenix/phoenix.gpkg"),
      "map loaded into a new database (\"\": none)")(
      "max-connections", po::value<std::size_t>()->default_value(1024), "open connections at most")(
      "request-timeout", po::value<double>()->default_value(30), "seconds to read a whole request")(
      "keep-alive-timeout", po::value<double>()->default_value(60),
      "seconds a connection may idle")("header-limit",
                                       po::value<std::uint32_t>()->default_value(8 * 1024),
                                       "bytes of request line and headers (over it: 431)")(
      "json-body-limit", po::value<std::uint64_t>()->default_value(1024 * 1024),
      "bytes of a JSON request body (over it: 413)")(
      "upload-limit", po::value<std::uint64_t>()->default_value(64 * 1024 * 1024),
      "bytes of a map upload (over it: 413)")("max-places",
                                              po::value<std::size_t>()->default_value(20'000),
                                              "largest map or instance routed (over it: 413)")(
      "time-limit", po::value<double>()->default_value(20),
      "seconds of search per routing request (a compare shares them)")(
      "search-memory", po::value<double>()->default_value(double(kDefaultSearchBytes >> 20)),
      "MiB one search may hold (over it: 422 TooBig)")(
      "drain-timeout", po::value<double>()->default_value(10),
      "seconds requests in flight get after SIGINT/SIGTERM (then imports are interrupted, and "
      "the server exits at most 1 s later)")("import-timeout",
                                             po::value<double>()->default_value(60),
                                             "seconds an upload's import may take (over it: 413)")(
      "web-root", po::value<std::string>()->default_value(default_web_root()),
      "the map page's files, served at / (\"\": no page)")(
      "leaflet-dir", po::value<std::string>()->default_value("/usr/share/javascript/leaflet"),
      "Leaflet's files (Debian's libjs-leaflet), served at /web/vendor/leaflet/");
  po::options_description fleet(
      "fleet dispatch (docs/FLEET.md): the settings of a map's fleet, "
      "fixed when its first mission arrives");
  fleet.add_options()("fleet-uavs-per-store", po::value<std::uint32_t>(),
                      "UAVs at every store (default: each store's fleet_size)")(
      "fleet-time-limit", po::value<double>()->default_value(60),
      "seconds of planning per mission or weather request (over it: 413, nothing changed)")(
      "max-request-missions", po::value<std::size_t>()->default_value(500),
      "missions in one POST (over it: 413)")("max-fleet-missions",
                                             po::value<std::size_t>()->default_value(20'000),
                                             "missions one map's fleet holds (over it: 413)")(
      "fleet-days-ahead", po::value<double>()->default_value(3),
      "days after the fleet's clock a release, a batch's now or a report's arrival may be "
      "(further: 422)")("max-simulation-missions", po::value<std::size_t>()->default_value(5'000),
                        "missions of one simulation (over it: 413)")(
      "simulation-time-limit", po::value<double>()->default_value(600),
      "seconds a simulation may run (then it fails)")(
      "fleet-checkpoint-ms", po::value<double>()->default_value(200),
      "a write stores the fleet's state once the planning since the last time took this many ms "
      "(0: every write), so that a restart replays only the writes after it");
  fleet.add(fleet_settings_options("fleet-"));
  options.add(fleet);
  return run_command(args, options, out, err, [&](const po::variables_map& values) -> int {
    try {
      api::limit_arenas();  // before the database's and the server's threads start
      const std::string path = values["db"].as<std::string>();
      std::filesystem::create_directories(std::filesystem::absolute(path).parent_path());
      db::Database database(path);
      seed(database, values["seed-map"].as<std::string>(), err);

      api::ApiConfig api_config;
      api_config.max_places = values["max-places"].as<std::size_t>();
      api_config.json_body_limit = values["json-body-limit"].as<std::uint64_t>();
      api_config.upload_body_limit = values["upload-limit"].as<std::uint64_t>();
      api_config.max_time_limit_ms = values["time-limit"].as<double>() * 1000.0;
      api_config.max_search_bytes = read_search_memory(values);
      api_config.static_dir = values["web-root"].as<std::string>();
      api_config.leaflet_dir = values["leaflet-dir"].as<std::string>();
      for (const auto& [dir, file] : {std::pair{api_config.static_dir, "index.html"},
                                      std::pair{api_config.leaflet_dir, "leaflet.js"}})
        if (!dir.empty() && !std::filesystem::exists(std::filesystem::path(dir) / file))
          err << "warning: no " << file << " in " << dir << ": the map page will not work\n";
      if (!(api_config.max_time_limit_ms > 0))
        fail(ErrorCode::invalid_argument, "--time-limit must be positive", "--time-limit");
      const double import_timeout = values["import-timeout"].as<double>();
      if (!(import_timeout >= 0.001 && import_timeout <= 86400))
        fail(ErrorCode::invalid_argument, "--import-timeout is 0.001..86400 seconds",
             "--import-timeout");
      api_config.import_timeout =
          std::chrono::milliseconds(static_cast<std::int64_t>(import_timeout * 1000));
      api::FleetConfig& fleet_config = api_config.fleet;
      const FleetSettings fleet_settings = read_fleet_settings(values, "fleet-");
      fleet_config.settings = fleet_settings.routing;
      if (values.count("fleet-uavs-per-store")) {
        fleet_config.uavs_per_store = values["fleet-uavs-per-store"].as<std::uint32_t>();
        if (*fleet_config.uavs_per_store < 1 || *fleet_config.uavs_per_store > 1000)
          fail(ErrorCode::invalid_argument, "--fleet-uavs-per-store is 1..1000",
               "--fleet-uavs-per-store");
      }
      fleet_config.write_time_limit_ms = values["fleet-time-limit"].as<double>() * 1000.0;
      fleet_config.simulation_time_limit_s = values["simulation-time-limit"].as<double>();
      if (!(fleet_config.write_time_limit_ms > 0) || !(fleet_config.simulation_time_limit_s > 0))
        fail(ErrorCode::invalid_argument, "time limits must be positive", "--fleet-time-limit");
      fleet_config.days_ahead = values["fleet-days-ahead"].as<double>();
      if (!(fleet_config.days_ahead > 0 && fleet_config.days_ahead <= 366))
        fail(ErrorCode::invalid_argument, "--fleet-days-ahead is more than 0 and at most 366 days",
             "--fleet-days-ahead");
      fleet_config.checkpoint_after_ms = values["fleet-checkpoint-ms"].as<double>();
      if (!(fleet_config.checkpoint_after_ms >= 0))
        fail(ErrorCode::invalid_argument, "--fleet-checkpoint-ms is 0 or more",
             "--fleet-checkpoint-ms");
      fleet_config.max_missions_per_request = values["max-request-missions"].as<std::size_t>();
      fleet_config.max_fleet_missions = values["max-fleet-missions"].as<std::size_t>();
      fleet_config.max_simulation_missions = values["max-simulation-missions"].as<std::size_t>();
      const api::Api api(database, api_config);
      http::Config config;
      config.address = values["host"].as<std::string>();
      config.port = values["port"].as<std::uint16_t>();
      config.worker_threads = values["threads"].as<std::size_t>();
      config.max_connections = values["max-connections"].as<std::size_t>();
      auto seconds = [](double s) {
        return std::chrono::milliseconds(static_cast<std::int64_t>(s * 1000));
      };
      config.request_timeout = seconds(values["request-timeout"].as<double>());
      config.keep_alive_timeout = seconds(values["keep-alive-timeout"].as<double>());
      config.drain_timeout = seconds(values["drain-timeout"].as<double>());
      if (!(values["queue-timeout"].as<double>() > 0))
        fail(ErrorCode::invalid_argument, "--queue-timeout must be positive", "--queue-timeout");
      config.queue_timeout = seconds(values["queue-timeout"].as<double>());
      config.queue_limit = values["queue-limit"].as<std::size_t>();
      config.header_limit = values["header-limit"].as<std::uint32_t>();
      config.handle_signals = true;
      http::Hooks hooks;
      hooks.body_limit = [&api](const auto& header) { return api.body_limit(header); };
      hooks.lane = [&api](const auto& header) { return api.lane(header); };
      hooks.error_responder = [&api](ErrorCode code, std::string_view detail, unsigned version,
                                     bool keep_alive) {
        return api.transport_error(code, detail, version, keep_alive);
      };
      hooks.observer = [&api](const auto& request, const auto& response, auto duration) {
        api.observe(request, response, duration);
      };
      hooks.error_log = [&err](std::string_view message) { err << message << "\n"; };
      hooks.cancel = [&api] { api.cancel(); };
      http::Server server(
          config, [&api](const http::Request& request) { return api(request); }, hooks);
      const std::string url = "http://" + config.address + ":" + std::to_string(server.port());
      err << "sunroute serving " << url << "/ (API " << url << "/api/v1/info, OGC API " << url
          << "/ogcapi; database " << path << ")\n"
          << std::flush;
      server.run();
      if (const std::size_t left = server.abandoned(); left > 0) {
        // Their handlers still use the API and the database: nothing may be destroyed under
        // them, so the process ends here (SQLite rolls back what they had not committed).
        err << "sunroute stopped without waiting for " << left << " request"
            << (left == 1 ? "" : "s") << " still running\n"
            << std::flush;
        std::cout.flush();
        std::_Exit(1);
      }
      err << "sunroute stopped\n";
      return 0;
    } catch (const db::DbError& error) {
      err << "cannot use the database: " << error.what() << "\n";
      return 1;
    }
  });
}

}  // namespace sunroute::cli
