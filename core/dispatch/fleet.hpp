#pragma once
// Fleet dispatch (Sections 3.4 and 6 of the paper): the problem a dispatcher solves and
// what it answers, in core terms. Places are in km in the local frame, times are minutes of the
// instance clock (minute 0 = 06:00 local time of day 0, 1440 minutes a day), indices point into
// the vectors of FleetMap and of the mission list. Pure C++20, standard library only: the server
// and the CLI convert GIS maps, JSON and SQLite rows to and from these structures.
//
// The functions that use them: core/dispatch/dispatcher.hpp (the stateful dispatcher the server
// drives), core/dispatch/simulation.hpp (a day or several as a discrete-event simulation),
// core/dispatch/occupancy.hpp (the independent capacity validator), core/dispatch/synthetic.hpp
// (seeded synthetic days and the benchmark hook). docs/FLEET.md explains the protocols.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/model.hpp"
#include "core/plan.hpp"
#include "core/units.hpp"

namespace sunroute::dispatch {

using StoreIndex = std::uint32_t;    // index into FleetMap::stores
using UavIndex = std::uint32_t;      // index into the fleet: stores in order, then 0..uavs-1
using MissionIndex = std::uint32_t;  // index into the mission list given to the dispatcher

inline constexpr Minutes kDayMin = 1440;  // minutes per day of the instance clock

// ---------------------------------------------------------------------------------------------
// The map
// ---------------------------------------------------------------------------------------------

// A landing place (or a store's pad: stores are places too).
struct FleetPlace {
  std::string id;
  Km x_km = 0;
  Km y_km = 0;
  Efficiency rho = 1;          // peak charging efficiency, (0, 1]
  std::uint32_t capacity = 1;  // C of Section 6.1: UAVs on the ground here at once (>= 1)
  // Known closures (Section 6.2 "not open at certain times"): no UAV is on the ground here then.
  // Closures reported later arrive as ClosureReport.
  std::vector<TimeWindow> closed;
  // A delivery point (a customer's [lon, lat], not an offered landing place): only the missions
  // to it land here, and no other route uses it. So adding one later changes no other plan.
  bool destination_only = false;
};

// A store: where packages wait and UAVs start and end their missions. At the store a UAV's
// battery is full whenever it leaves (Assumption 3.2.2: the company's own pad charges or swaps
// batteries; a landing place only has the sun). A store's capacity is its fleet (at least its
// place's capacity), so its own UAVs always fit; idle UAVs parked at home are not in any plan
// and take no capacity.
struct FleetStore {
  PlaceIndex place = 0;    // the store's pad in FleetMap::places
  std::uint32_t uavs = 0;  // its fleet
};

struct FleetMap {
  std::vector<FleetPlace> places;
  std::vector<FleetStore> stores;
  // The service regions (the paper's local city maps): region[p] is the store serving place p.
  // A store's own place is in its own region. Size places.size().
  std::vector<StoreIndex> region;
};

// The store nearest to (x_km, y_km) in a straight line (ties: the first store); 0 without
// stores. The default region of a place.
StoreIndex nearest_store(const FleetMap& map, Km x_km, Km y_km);

// ---------------------------------------------------------------------------------------------
// Demand
// ---------------------------------------------------------------------------------------------

// One delivery: a package from a store to a landing place. A destination that is a point and
// not a place is added to the map as a place first (by the caller; capacity 1 unless known).
struct Mission {
  std::string id;
  PlaceIndex destination = 0;
  Minutes release_min = 0;  // the package is ready: no departure before this
  // The paper's "mission weight" of Section 6.1, as a factor on the Equation 27 rank (> 0):
  // a mission of weight 2 wins a crowded place against one of weight 1 and the same times.
  // (Package mass is not modelled: energy per km is constant, Section 3.2.)
  double weight = 1;
  std::optional<StoreIndex> store;  // served from this store only; otherwise dispatch chooses
};

// ---------------------------------------------------------------------------------------------
// Settings
// ---------------------------------------------------------------------------------------------

enum class Planner {
  rank,         // Section 6.1: plan all, then repair over-capacity places by Equation 27 rank
  prioritized,  // one mission at a time in rank order, honouring the reservations made so far
};
std::string_view to_string(Planner planner);
std::optional<Planner> planner_from_string(std::string_view name);

struct RoutingSettings {
  // The single-route problem (core/model.hpp), the same for every mission.
  Uav uav;
  std::string charging_model = "kaplanis";  // "static", "kaplanis" or "solar-position"
  std::optional<SolarSite> site;            // for "solar-position"
  bool night_flight = false;
  // Resolution of the exact time-dependent solver: time_step_min, or for a long trip (one that
  // waits overnight, say) a coarser step, trip / steps_per_trip as W-Dij estimates it, up to
  // max_time_step_min. The search's work grows with the trip's length over the step.
  Minutes time_step_min = 0.5;
  Minutes max_time_step_min = 2.0;
  double steps_per_trip = 600;
  // No optimality certificate: dispatch reads only the plan, and the exact solver's lower-bound
  // searches were 85% of a fleet day's time (docs/PERFORMANCE.md).
  SearchBudget budget = {.certify = false};
  HeuristicParams heuristic;  // for "heuristic" (Algorithm 4)

  Planner planner = Planner::prioritized;
  // The algorithm that plans a mission under the rank protocol (the paper uses Algorithm 4,
  // "heuristic"); the prioritized planner always uses "exact", which honours every reservation.
  std::string algorithm = "exact";
  // Emergency re-planning when a weather or closure report arrives (Section 6.3): "heuristic"
  // with nop_max = emergency_nop_max, or "exact". A heuristic that finds nothing falls back to
  // exact.
  std::string emergency_algorithm = "heuristic";
  std::uint32_t emergency_nop_max = 5;

  // Equation 27: rank = weight * (tau1 T_MP(initial) + tau2 T_MP(realtime)), tau2 = 1 - tau1
  // (docs/FLEET.md explains this reading of the printed formula).
  double tau1 = 0.5;
  // The rank protocol repairs in rounds (one pass over the places over capacity); after this
  // many the missions still in conflict are planned one at a time against the reservations.
  std::uint32_t max_repair_rounds = 50;
  // A mission that cannot leave within this many days of its release is reported undeliverable.
  std::uint32_t max_delay_days = 3;

  // Speed: each route is searched over the places p with d(s, p) + d(p, t) <= d(s, t) +
  // 2 * horizon_km (an ellipse around the leg; widened when nothing flies inside it); 0 = the
  // whole map.
  Km horizon_km = 0.75;
  // Worker threads for independent route searches (candidate stores of one mission, the region
  // update). Results do not depend on it.
  unsigned threads = 1;
  // Slack around another UAV's ground span when it fills a place, so that two UAVs never share
  // the last slot even at one instant (minutes).
  Minutes slot_margin_min = 0.01;
};

// ---------------------------------------------------------------------------------------------
// Reports arriving during the day
// ---------------------------------------------------------------------------------------------

enum class WeatherKind {
  cloud,  // charging rates inside the polygon times `factor` during the window
  rain,   // no flying in the polygon during the window; UAVs on the ground there stay there
  wind,   // the same as rain (a different reason in the reroute records)
};
std::string_view to_string(WeatherKind kind);
std::optional<WeatherKind> weather_kind_from_string(std::string_view name);

struct WeatherReport {
  std::string id;
  WeatherKind kind = WeatherKind::rain;
  std::vector<std::pair<Km, Km>> ring;  // simple polygon in the local frame, not closed
  TimeWindow window;
  double factor = 1;        // cloud only, in [0, 1]
  Minutes arrival_min = 0;  // when the report reaches the dispatcher (<= window.to_min)
};

// Section 6.2: an owner reports that a place takes no UAV during `window`.
struct ClosureReport {
  std::string id;
  PlaceIndex place = 0;
  TimeWindow window;
  Minutes arrival_min = 0;
};

// ---------------------------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------------------------

enum class RerouteReason {
  capacity,  // a place was over capacity (rank protocol repair)
  closure,   // a place the plan used was reported closed
  cloud,     // a cloud report slowed charging where the plan charges
  rain,      // a rain report forbids flying where the plan flies
  wind,      // a wind report, likewise
  uav_busy,  // the UAV's previous mission was re-planned and returns later
  delayed,   // nothing fitted on the mission's day: it moved to the next day
};
std::string_view to_string(RerouteReason reason);

struct Reroute {
  Minutes at_min = 0;  // when it was decided (the report's arrival; the planning time for repairs)
  RerouteReason reason = RerouteReason::capacity;
  std::string detail;  // in words: the place, the report id, the interval
  // Where and how the new plan starts: the place the UAV is on (or lands on next), when, and
  // with what battery.
  PlaceIndex from_place = 0;
  Minutes from_min = 0;
  Energy from_energy = 1;
  bool outbound = true;  // the outbound plan changed (and the return with it); else only the return
};

enum class MissionStatus {
  planned,        // has a plan (in a simulation: every plan was flown)
  undeliverable,  // no store reaches the destination, or nothing fits within max_delay_days
};
std::string_view to_string(MissionStatus status);

// One row per mission. Stops use FleetMap place indices; the outbound plan goes store ->
// destination, the return destination -> store (both core Stops: arrive, depart, charge, wait,
// battery in and out). After a reroute mid-way, the stops before it are the ones flown and the
// rest is the new plan, so the rows always describe one continuous flight.
struct MissionResult {
  MissionIndex mission = 0;
  std::string id;
  MissionStatus status = MissionStatus::planned;
  std::string reason;  // why undeliverable
  StoreIndex store = 0;
  UavIndex uav = 0;
  Minutes release_min = 0;
  Minutes departure_min = 0;     // take-off from the store
  Minutes delivery_min = 0;      // landing at the destination
  Minutes return_min = 0;        // landing back at the store: the UAV is free again
  Minutes waiting_min = 0;       // release -> departure (a UAV to be free, a slot, daylight)
  Minutes mission_min = 0;       // delivery - departure: T_total_i of Equation 7
  Minutes charge_min = 0;        // charging on the way out and back
  std::uint32_t delay_days = 0;  // days from the release's day to the departure's day
  double rank = 0;               // the last Equation 27 rank
  std::vector<Reroute> reroutes;
  std::vector<Stop> outbound;
  std::vector<Stop> inbound;

  Minutes delivery_time_min() const { return delivery_min - release_min; }  // the customer's view
};

// A UAV on the ground at a place during [from_min, to_min] (closed: an arrival is an instant):
// one span per stop of every plan, a UAV's touching spans at one place merged.
struct Reservation {
  PlaceIndex place = 0;
  Minutes from_min = 0;
  Minutes to_min = 0;
  MissionIndex mission = 0;
  UavIndex uav = 0;
};

struct Totals {
  std::uint32_t missions = 0;
  std::uint32_t planned = 0;
  std::uint32_t undeliverable = 0;
  std::uint32_t delayed = 0;  // missions with delay_days > 0
  std::uint32_t reroutes = 0;
  std::uint32_t repair_rounds = 0;           // rank protocol rounds (0 for prioritized)
  Minutes total_mission_min = 0;             // Equation 7: sum of mission_min over planned missions
  Minutes mean_delivery_min = 0;             // mean of delivery_time_min() over planned missions
  Minutes p95_delivery_min = 0;              // its 95th percentile (nearest rank)
  Minutes total_charge_min = 0;              // sum of charge_min
  Minutes total_waiting_min = 0;             // sum of waiting_min
  std::vector<std::uint32_t> max_occupancy;  // per place: most UAVs on the ground at once
  // Busy minutes (departure to return, summed over missions) over fleet size times the span
  // from the first release to the last return.
  double uav_utilisation = 0;
};

// ---------------------------------------------------------------------------------------------
// The timeline (for a map export with timestamps)
// ---------------------------------------------------------------------------------------------

enum class UavState { idle, flying, charging, waiting };
std::string_view to_string(UavState state);

// From t_min until the next point the UAV is in `state`; while flying it moves in a straight
// line to the next point's position.
struct TrackPoint {
  Minutes t_min = 0;
  Km x_km = 0;
  Km y_km = 0;
  UavState state = UavState::idle;
  std::optional<MissionIndex> mission;
  std::optional<PlaceIndex> place;  // on the ground: where
};

struct UavTrack {
  UavIndex uav = 0;
  StoreIndex store = 0;
  std::string id;  // "<store place id>-<k>", k from 1
  std::vector<TrackPoint> points;
};

enum class EventKind {
  release,
  departure,
  landing,
  delivery,
  return_home,
  weather,
  closure,
  reroute
};
std::string_view to_string(EventKind kind);

struct SimEvent {
  Minutes t_min = 0;
  EventKind kind = EventKind::release;
  std::optional<MissionIndex> mission;
  std::optional<UavIndex> uav;
  std::optional<PlaceIndex> place;
  std::string detail;
};

// Progress reports, for a CLI that prints them to stderr. `done` of `total` work items of
// `phase` ("plan", "repair", "simulate"); clock_min is the simulation clock.
struct Progress {
  std::string_view phase;
  std::size_t done = 0;
  std::size_t total = 0;
  Minutes clock_min = 0;
};
using ProgressCallback = std::function<void(const Progress&)>;

}  // namespace sunroute::dispatch
