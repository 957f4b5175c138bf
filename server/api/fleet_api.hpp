#pragma once
// The fleet endpoints of the REST API v1 (docs/API.md "Fleet dispatch"): missions,
// their plans and history, UAVs, reservations, weather reports and day simulations. Handlers
// are pure functions of the request like the rest of the API; the state lives in FleetService
// (persisted in the store) and the simulations in SimulationRunner's background worker.
#include <functional>
#include <memory>
#include <string>

#include "server/api/fleet_service.hpp"
#include "server/api/router.hpp"
#include "server/api/simulations.hpp"
#include "server/db/database.hpp"

namespace sunroute::api {

class FleetApi {
 public:
  FleetApi(db::Database& database, MapLoader maps, FleetConfig config);

  // Registers every fleet route through `add` (the Api's, which turns store and GIS errors into
  // problems).
  using Add = std::function<void(http::verb, const std::string&, RouteHandler)>;
  void add_routes(const Add& add);

  FleetService& service() { return service_; }
  SimulationRunner& simulations() { return simulations_; }

 private:
  Response post_missions(const Call& call);
  Response list_missions(const Call& call) const;
  Response get_mission(const Call& call) const;
  Response get_uavs(const Call& call) const;
  Response get_reservations(const Call& call) const;
  Response post_weather(const Call& call);
  Response list_weather(const Call& call) const;
  Response post_closures(const Call& call);
  Response list_closures(const Call& call);
  Response post_simulation(const Call& call);
  Response get_simulation(const Call& call) const;

  db::Database& database_;
  MapLoader maps_;
  FleetService service_;
  SimulationRunner simulations_;
};

}  // namespace sunroute::api
