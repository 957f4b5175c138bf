#pragma once
// Every map's fleet on the server: a dispatch::Dispatcher per map, driven by the API's
// writes, with everything persisted so that a restart resumes with the same state.
//
// How it persists (docs/FLEET.md, "Restart"): the dispatcher is deterministic, so each write
// appends the call it made (missions, weather reports, in core terms: km and minutes) to the
// fleet's input log, in the same transaction as the rows that call changed (missions with
// their plans and history, reservations, reports). Reads answer from those rows. The first
// write after a start-up rebuilds the dispatcher from the fleet's snapshot (the map in km as
// it was when the fleet began, the clock, the settings) by replaying the log in order, and
// checks that the replay gives the stored plans. Now and then a write also stores the
// dispatcher's checkpoint (its whole state); a start-up then restores the latest and replays only
// the calls after it (FleetConfig::checkpoint_after_ms).
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/dispatch/dispatcher.hpp"
#include "geo/fleet.hpp"
#include "geo/route.hpp"
#include "server/db/database.hpp"
#include "server/io/fleet_json.hpp"

namespace sunroute::api {

struct FleetConfig {
  dispatch::RoutingSettings settings;           // a new fleet's (sunroute serve --fleet-...)
  std::optional<std::uint32_t> uavs_per_store;  // else each store's fleet_size
  std::size_t max_missions_per_request = 500;   // more: 413
  std::size_t max_fleet_missions = 20'000;      // missions one map's fleet holds: 413 beyond
  double write_time_limit_ms = 60'000;          // planning work of one write: 413 beyond
  std::size_t max_simulation_missions = 5'000;  // a simulation's missions: 413 beyond
  double simulation_time_limit_s = 600;         // a simulation running longer fails
  std::size_t max_queued_simulations = 16;      // more waiting: 503
  // How far after the fleet's clock a write may reach: a release, a batch's `now`, a report's or
  // closure's arrival (each of which moves the clock there for good). Beyond it: 422.
  double days_ahead = 3;
  // A write stores the dispatcher's checkpoint with its call once the planning of the calls since
  // the last one took this long (or four times what the last checkpoint took to write, for large
  // fleets): a restart restores it and replays only the calls after it. 0: with every write;
  // infinity: never (every restart replays the whole log).
  double checkpoint_after_ms = 200;
};

using MapLoader = std::function<std::shared_ptr<const geo::RoutingMap>(std::int64_t)>;

// What a write did: the missions it added and those whose plans it changed (store ids).
struct FleetOutcome {
  std::vector<std::int64_t> added;
  std::vector<std::int64_t> changed;
  std::vector<std::int64_t> reports;                  // weather reports stored
  std::vector<std::vector<std::int64_t>> changed_by;  // closures: per closure, what it changed
  double clock_utc_s = 0;
};

// A landing place reported closed to a running fleet (Section 6.2), in UTC seconds.
struct ClosureSpec {
  std::string id;     // the client's reference (unique in the fleet); "" gives "#n", n its place
                      // among the fleet's closures by arrival
  std::string place;  // a landing place of the map
  double from_utc_s = 0;
  double to_utc_s = 0;
  std::optional<double> arrival_utc_s;  // when the fleet learns of it; else the fleet's clock
  std::string where;                    // its JSON pointer in the request ("" or "/closures/i")
};

// Missions as a request gives them (io::read_missions_body), to be checked against the map (an
// error's pointer is the mission's position under pointer_prefix).
using MissionsRequest = io::MissionsBody;

class FleetService {
 public:
  FleetService(db::Database& database, MapLoader maps, FleetConfig config);
  ~FleetService();

  // Adds and plans missions. Throws Error (pointers into the request) for ids that name
  // nothing, repeated ids, releases before the fleet's first day or a `now` before the fleet's
  // clock; Error(too_big) over the bounds; database errors as they are. Nothing is changed
  // unless it returns.
  FleetOutcome add_missions(std::int64_t map_id, const MissionsRequest& request);
  // Reports weather; areas without an arrival arrive at the fleet's clock.
  FleetOutcome report_weather(std::int64_t map_id, std::vector<geo::WeatherArea> areas);
  // Reports closures of landing places to the map's fleet: each place is left out while it is
  // closed, and the missions planned through it then are re-planned from where they will be.
  // 409 when the map has no fleet (the map's own closures are the landing place's PATCH).
  // Fills in each closure's id and arrival; outcome.changed_by follows the same order.
  FleetOutcome report_closures(std::int64_t map_id, std::vector<ClosureSpec>& closures);
  // The closures reported to the map's fleet, in the order they were reported (ids filled in).
  std::vector<ClosureSpec> closures(std::int64_t map_id) const;

  // The fleet's clock (UTC), or nothing when the map has no fleet yet.
  std::optional<double> clock(std::int64_t map_id) const;
  const FleetConfig& config() const { return config_; }

  // Problems the last replays found (stored plans the replay did not give), for tests and logs.
  std::size_t replay_mismatches() const { return replay_mismatches_; }
  // Logged inputs the replays left out (reports the core cannot plan with, stored by an older
  // build), for tests and logs.
  std::size_t replay_skips() const { return replay_skips_; }
  // Logged calls the loads have replayed so far (those after each fleet's checkpoint), and the
  // checkpoints they could not use (then the whole log was replayed), for tests and logs.
  std::size_t replayed_inputs() const { return replayed_inputs_; }
  std::size_t checkpoints_refused() const { return checkpoints_refused_; }
  // Forgets every in-memory fleet (the next write replays from the store): a restart in tests.
  void forget();
  // Forgets one map's fleet (its map was deleted; the store dropped its rows with it).
  void forget(std::int64_t map_id);
  std::size_t fleets_in_memory() const;  // for tests

 private:
  struct Fleet;
  struct Access;  // how a write meets the map's fleet: may it create one, how many missions it adds
  struct Draft;   // the fleet as a write sees it while it checks its request (a new one's, maybe)
  std::shared_ptr<Fleet> fleet_of(std::int64_t map_id);
  void load(Fleet& fleet);
  // Rebuilds the dispatcher: from the fleet's map and settings, or (`from` > 0) on from the
  // dispatcher the fleet has, replaying the log's calls from `from` on.
  void replay(Fleet& fleet, std::size_t from = 0) const;
  // The dispatcher of the fleet's stored checkpoint, if it has one this build can use, and the
  // log's calls it has made; else nothing (with a warning when there was one).
  std::size_t restore(Fleet& fleet);
  void skip_input(Fleet& fleet, const db::FleetInput& input, const std::string& id,
                  const std::string& why) const;
  // What every write does first: the map's fleet under the fleet's lock, loaded from the store
  // (and replayed) if it is not in memory, the bound on its missions checked, and its draft made,
  // a new fleet's if the map has none and `access` may create one (422 when the map cannot have
  // a fleet; 409 when the write may not create one). `write` then checks the request against the
  // draft, adopts it, runs the dispatcher and commits; nothing is changed unless it returns.
  FleetOutcome with_fleet(std::int64_t map_id, const Access& access,
                          const std::function<FleetOutcome(Fleet&, Draft&)>& write);
  // The request is checked: the draft becomes the fleet (a new one gets its dispatcher), which runs
  // ahead of the store until the commit, and is replayed from the store if anything fails before.
  void adopt(Fleet& fleet, Draft& draft) const;
  // Runs `work` (dispatcher calls) under the write time limit; past it, answers 413
  // "<doing> took longer than N s; nothing was changed<advice>".
  void within_time_limit(Fleet& fleet, const std::string& doing, const std::string& advice,
                         const std::function<void()>& work) const;
  // A new fleet's map (the map as it is now, on the clock of the day of `day_utc_s`) and settings
  // (the server's); 422 when the map cannot have a fleet.
  std::pair<geo::FleetGeoMap, dispatch::RoutingSettings> new_fleet(const geo::RoutingMap& routing,
                                                                   double day_utc_s) const;
  // The store's write of the call `kind` the fleet's dispatcher made at `at_min` (`payload_json`
  // for its input log): the rows it changed, the missions it added from `fresh`; a new fleet's
  // also records its snapshot, map version and UAVs.
  db::FleetWrite write_for(const Fleet& fleet, const Draft& draft, const std::string& kind,
                           Minutes at_min, const std::string& payload_json,
                           const std::vector<db::MissionRecord>& fresh) const;
  // Stores the write (and the dispatcher's checkpoint, when it is time); the fleet's clock is then
  // the call's.
  FleetOutcome commit(Fleet& fleet, db::FleetWrite& write);

  db::Database& database_;
  MapLoader maps_;
  FleetConfig config_;
  mutable std::mutex fleets_mutex_;
  std::map<std::int64_t, std::shared_ptr<Fleet>> fleets_;
  std::atomic<std::size_t> replay_mismatches_{0};
  mutable std::atomic<std::size_t> replay_skips_{0};
  mutable std::atomic<std::size_t> replayed_inputs_{0};
  std::atomic<std::size_t> checkpoints_refused_{0};
};

}  // namespace sunroute::api
