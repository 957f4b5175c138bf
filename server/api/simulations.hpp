#pragma once
// Day simulations on the server (POST /api/v1/maps/{map}/simulations): a request is checked at
// once (syntax, then meaning against the map), stored as queued, and run by one worker thread in
// the background; GET /api/v1/simulations/{id} reports its progress, then its result. A
// simulation runs at most FleetConfig::simulation_time_limit_s and stops when the server stops;
// one left unfinished by a stop is run again at the next start (the same request gives the same
// result: generation and simulation are deterministic).
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/dispatch/simulation.hpp"
#include "geo/fleet.hpp"
#include "server/api/fleet_service.hpp"
#include "server/db/database.hpp"

namespace sunroute::api {

// A simulation request made ready: the day's map and the core's input.
struct PreparedSimulation {
  geo::FleetGeoMap map;
  dispatch::SimulationInput input;
  nlohmann::ordered_json settings;  // as understood, for the result
};

// Reads a request body (docs/API.md, "Simulations") against `routing`. Throws Error
// with JSON pointers, Error(too_big) over config's bounds.
PreparedSimulation prepare_simulation(const nlohmann::json& body, const geo::RoutingMap& routing,
                                      const FleetConfig& config);

class SimulationRunner {
 public:
  // Starts the worker; simulations the store has as queued or running are queued again.
  SimulationRunner(db::Database& database, MapLoader maps, FleetConfig config);
  ~SimulationRunner();  // stops the worker: a simulation running is interrupted, and resumed at
                        // the next start
  SimulationRunner(const SimulationRunner&) = delete;
  SimulationRunner& operator=(const SimulationRunner&) = delete;

  // Checks the request (throws as prepare_simulation), stores it as queued and queues it; 503
  // when too many wait.
  std::int64_t submit(std::int64_t map_id, const nlohmann::json& body);
  // Blocks until nothing is queued or running (tests).
  void wait_idle();

 private:
  void work();
  void execute(std::int64_t id);

  db::Database& database_;
  MapLoader maps_;
  FleetConfig config_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::int64_t> queue_;
  bool busy_ = false;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace sunroute::api
