#pragma once
// The problem model of Sections 3.2 and 4 of the paper (Tian, Haas, Shinde, Drones 2022).
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/units.hpp"

namespace sunroute {

// A quadcopter with fold-out solar panels. Defaults are the paper's Section 7 values.
struct Uav {
  Km max_range_km = 1.5;             // d_max: nonstop distance on a full battery
  Minutes max_flight_min = 25.0;     // T_flight(max): flight time on a full battery
  Minutes full_charge_min = 234.99;  // T_charge(max) from empty to full at rho = 1
  Energy reserve = 0.0;              // the battery never goes below this at any landing

  // Flying `km` takes this long (constant speed).
  Minutes flight_min(Km km) const { return max_flight_min * km / max_range_km; }
  // Flying `km` uses this fraction of a full battery.
  Energy flight_energy(Km km) const { return km / max_range_km; }
  // The longest leg that keeps `reserve` at landing when leaving full.
  Km usable_range_km() const { return (1.0 - reserve) * max_range_km; }
};

// The smallest values the solvers honour; every entry checks them (the JSON readers, the GIS
// import and its default rho, PATCH of a place), and a stored map from before that holds less
// is routed at the floor (geo::build_instance). docs/ALGORITHMS.md, "Limits of one search".
//
// rho: a full charge takes full_charge_min / rho minutes of full sun: at 0.01, 23,499 minutes
// (16 days) static and about 51 days of the Kaplanis sun (458 full-rate minutes a day at rho 1).
// The time-dependent solver keeps one label per time step a place waits, so that charge is
// 51 * 7,200 = 367,000 labels (9 MB) for one place at the default 0.1-minute step: a search on
// a city stays within its memory bound. At 1e-12 one charge is 10^9 years of sun and 10^15
// labels (the 3.4 GB before the bound stopped nothing), and at 1e-308 the charging time
// is no longer a double (234.99 / 1e-308 overflows to infinity). 0.01 is ten times below the
// paper's lowest efficiency (MCE 0.1).
inline constexpr Efficiency kMinRho = 0.01;
inline constexpr const char* kRhoRange = "[0.01, 1]";  // kMinRho to 1, for messages
inline constexpr bool rho_in_range(double rho) {
  return rho >= kMinRho && rho <= 1;
}
// time_step_min: the searches' grid times must stay far apart compared with the tolerance with
// which spans, blocks and zones are compared (1e-6 minutes in the validator, 1e-7 for the
// take-offs just before a deadline), and the clock's doubles (start_min up to 1e7 minutes)
// resolve 2e-9 minutes: 1e-3 minutes (0.06 s) keeps three orders of magnitude to the first. A
// day at one place is then at most 1.44 million labels (35 MB), which the memory bound counts;
// at 1e-9 a single one-minute flight spans a billion steps.
inline constexpr Minutes kMinTimeStepMin = 1e-3;
// Coordinates of the local frame (km from its origin): no city, nor the Earth (40,000 km round),
// is wider. The graph's grid cells are whole numbers of ranges, so a coordinate must stay far
// inside what an int64 cell index holds (a 1e98 km place was undefined behaviour there).
inline constexpr Km kMaxCoordinateKm = 40'000;
inline constexpr bool coordinate_in_range(Km km) {
  return km >= -kMaxCoordinateKm && km <= kMaxCoordinateKm;
}
inline constexpr Minutes kMaxTimeStepMin = 10;

struct Place {
  std::string id;
  Km x_km = 0;
  Km y_km = 0;
  Efficiency rho =
      1;  // static charging efficiency (peak efficiency for dynamic models), [kMinRho, 1]
};

// The memory bound of one search unless a caller sets another (`--search-memory` of `sunroute
// serve`, `solve` and `route`): 1 GiB.
inline constexpr std::uint64_t kDefaultSearchBytes = std::uint64_t{1} << 30;

// Work limits for the searches: max_expansions for goa, goa-unpruned and heuristic's path DFS;
// time_limit_ms and max_bytes for every algorithm (core/search_meter.hpp). All are finite.
struct SearchBudget {
  std::uint64_t max_expansions = 5'000'000;  // path extensions considered by the DFS
  double time_limit_ms = 60'000;             // wall clock for one search
  // When time_limit_ms began: a caller that runs several searches for one request (replanning
  // rounds, nested algorithms) sets it once so that they share one limit. Unset: when the
  // algorithm starts.
  std::optional<std::chrono::steady_clock::time_point> started = std::nullopt;
  // Memory one search may hold (labels, nodes, queues, the graph's cached edges), in bytes. Over
  // it the search stops: budget_exceeded with stats.memory_exceeded (the edges answer
  // search_too_big). docs/ALGORITHMS.md, "Limits of one search".
  std::uint64_t max_bytes = kDefaultSearchBytes;
  // Whether the exact time-dependent solver also proves how far its plan can be from the optimum
  // (stats.lower_bound_min, up to three relaxed searches). The plan is the same either way; a
  // caller that never reads the bound (the fleet dispatcher) saves most of the search time.
  bool certify = true;
};

// Algorithm 4 (Section 5.4): candidate paths ranked by Equation 26.
struct HeuristicParams {
  double gamma1 = 0.5;                // weight of the flight time; gamma2 = 1 - gamma1
  std::uint32_t nop_max = 20;         // candidate paths scheduled with DG-CTA
  std::uint64_t max_paths = 200'000;  // paths the DFS may generate to rank (a work budget)
};

// Where and when on Earth an instance is, for the solar-position charging model. One sun for the
// whole map: a single latitude and longitude (e.g. the map's centroid) stands for every place.
struct SolarSite {
  double latitude_deg = 0;   // degrees north of the equator, in [-90, 90]
  double longitude_deg = 0;  // degrees east of Greenwich, in [-180, 180] (Phoenix: -112.074)
  // The UTC instant of the instance clock's minute 0, in minutes since 1970-01-01T00:00Z. Clock
  // minute 0 is 06:00 local time of day 0 (core/charging.hpp), so origin_utc_min +
  // utc_offset_min falls at 06:00 of a day (checked by solar_site_problem).
  Minutes origin_utc_min = 0;
  // Local time minus UTC in minutes (MST -420, BST +60), within +-18 h: it says where the local
  // calendar days begin, whose highest sun defines each place's peak efficiency rho.
  Minutes utc_offset_min = 0;
};

// A span of the instance clock, [from_min, to_min).
struct TimeWindow {
  Minutes from_min = 0;
  Minutes to_min = 0;
  // True when the closed span [a, b] (a <= b; a = b is an instant) meets the window.
  bool meets(Minutes a, Minutes b) const { return a < to_min && b >= from_min; }
};

// Time-dependent availability (Section 6.1-6.2): during `window` the UAV may not be on the ground
// at `place`, because the place is closed or every slot of its capacity is reserved by other
// UAVs. A stop's ground span is [arrive_min, depart_min]; the source's is [start_min, depart_min]
// and the target's is the instant of arrival. A dispatcher leaves a UAV's own reservations out.
struct PlaceBlock {
  PlaceIndex place = 0;
  TimeWindow window;
};

// A time-windowed no-fly area (Section 6.3: rain, wind) as a simple polygon in the local frame
// (km; the ring is not repeated at its end). While the window is active no flight leg may cross
// or touch it (a leg that flies during [take-off, landing] meets the window), so a UAV on the
// ground inside it stays there. "Touch" is within kZoneTouchKm, a micrometre
// (core/constraints.hpp, which also has the input checks of all these types).
struct NoFlyZone {
  std::vector<std::pair<Km, Km>> ring;  // (x_km, y_km), at least 3 vertices
  TimeWindow window;
};

// A time-windowed factor on a place's charging rate (Section 6.3: cloud cover), in [0, 1]: the
// rate of the charging model times `factor` during `window`. Overlapping factors multiply.
struct ChargeFactor {
  PlaceIndex place = 0;
  TimeWindow window;
  double factor = 1;
};

struct Instance {
  Uav uav;
  std::vector<Place> places;
  PlaceIndex source = 0;
  PlaceIndex target = 0;
  Minutes start_min = 0;    // departure time on the instance's clock
  Energy start_energy = 1;  // battery at start_min, [reserve, 1]: below full after a delivery
  // Fleet dispatch. Every algorithm's plan must pass the validator with these; the exact
  // time-dependent solver is optimal under them (to its certified gap). Blocks, zones or factors
  // make `exact` use the time-dependent solver even for static charging.
  std::vector<PlaceBlock> blocks;
  std::vector<NoFlyZone> no_fly;
  std::vector<ChargeFactor> charge_factors;
  bool monotone = false;  // Assumption 3.2.1: no leg flies back along the source->target axis
  // The charging model by name: "static" (Equation 3) or a time-dependent one ("kaplanis",
  // Section 3.3, or "solar-position", the sun of a real place and date: needs `site`). The JSON
  // field "charging": "dynamic" selects kaplanis.
  std::string charging_model = "static";
  // By default the UAV flies only in daylight (Section 3.1) and waits overnight on the ground.
  bool night_flight = false;
  Minutes time_step_min = 0.1;  // resolution of the exact time-dependent solver
  HeuristicParams heuristic;
  std::optional<std::vector<PlaceIndex>> path;  // a fixed path for cta (source first, target last)
  SearchBudget budget;
  // The place and date on Earth. Required by the "solar-position" charging model, ignored by the
  // others.
  std::optional<SolarSite> site;
};

}  // namespace sunroute
