#pragma once
// What the core tests share: small maps drawn as text, a plan check that prints what is wrong,
// solving with that check, the brute forces the solvers are checked against, and a few small
// numeric helpers. (The dispatch tests draw their maps with it too.)
#include <chrono>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "core/charging.hpp"
#include "core/model.hpp"
#include "core/plan.hpp"
#include "core/solar_position.hpp"

namespace sunroute::test {

// The paper's Section 7 UAV, for hand arithmetic in comments and expectations.
inline constexpr double kFull = 234.99;       // minutes to charge a full battery at rho = 1
inline constexpr double kPerKm = 25.0 / 1.5;  // flight minutes per km

// Turns a drawing into an instance. Every letter is a place whose id is that letter, at
// x = column * km_per_cell and y = (rows.size() - 1 - row) * km_per_cell (the top row is north);
// '.' and ' ' are empty. Every letter needs an efficiency in `rho`; `source` and `target` name
// two of the letters. Throws std::invalid_argument on anything else (an unknown character, a
// letter drawn twice, a letter without an efficiency, a missing source or target).
Instance ascii_map(const std::vector<std::string>& rows, Km km_per_cell,
                   const std::map<char, Efficiency>& rho, char source, char target);

// The showcase map shared by the graph and algorithm tests, 0.08 km cells, not monotone:
//
//                  M             rho: S 0.1, P 0.1, M 0.5, Q 1, D 0.1
//                /   \  (M-P, M-Q 0.8 km; S-M, M-D 1.36 km)
//   S ------ P ------ Q ------ D       S-P 0.72, P-Q 0.96, Q-D 0.72; S-Q, P-D 1.68, S-D 2.4
Instance showcase_map();

// Issue 15's building: S at (0, 0) with rho 0.6, D at (2.4, 0) with rho 0.5 (the target), and
// one landing place R0, R1, ... at (1.2, 0) for each rho in `roofs`, all at that one point;
// Kaplanis charging.
Instance building_map(const std::vector<Efficiency>& roofs);

// The index of the place with this id (one letter on drawn maps); throws when there is none.
PlaceIndex index_of(const Instance& instance, const std::string& id);

// The path through the drawn places named by `letters`, in order ("SABD").
std::vector<PlaceIndex> path_through(const Instance& instance, std::string_view letters);

// The ids of a plan's stops, in order ("S", "A", "D").
std::vector<std::string> stop_ids(const Instance& instance, const Plan& plan);

// The places of a plan's stops, in order.
std::vector<PlaceIndex> places_of(const Plan& plan);

// Checks `plan` with validate_plan under the instance's charging model; on failure the Catch2
// message lists every violation.
void require_valid(const Instance& instance, const Plan& plan);

// solve(instance, algorithm), checked with require_valid; a failure names the algorithm.
Plan run(const Instance& instance, std::string_view algorithm);

// True when some line of `found` (a validator's violations) mentions `words`.
bool reports(const std::vector<std::string>& found, const std::string& words);

// a is no worse (no longer) than b, up to a relative 1e-6.
bool not_worse(double a, double b);

// Uniform in [lo, hi) from raw bits, as the generator does.
double uniform(std::mt19937_64& bits, double lo, double hi);

// The energy a charging model gives `place` from t0 to t1 by the trapezoid rule on a
// 0.001-minute grid: slow, simple, and independent of the models' closed forms (on whole-minute
// ends its points include the solar-position model's nodes, where the rate has its kinks).
double integrate_rate(const ChargingModel& model, PlaceIndex place, Minutes t0, Minutes t1);

// A place and date for the solar-position model: the site of clock minute 0 = 06:00 local time
// of `date`.
struct Scene {
  const char* name;
  double latitude_deg, longitude_deg;
  std::chrono::year_month_day date;
  Minutes utc_offset_min;

  SolarSite site() const {
    return {latitude_deg, longitude_deg, utc_minutes(date, 360 - utc_offset_min), utc_offset_min};
  }
  // Minutes after local midnight of `date` of a UTC instant.
  Minutes local(Minutes utc_min) const { return utc_min + utc_offset_min - utc_minutes(date); }
  // The instance clock of a UTC instant (clock 0 = 06:00 local).
  Minutes clock(Minutes utc_min) const { return local(utc_min) - 360; }
};

// Phoenix, AZ keeps MST (UTC-7) all year; London is on GMT in December and BST (UTC+1) in June.
inline const Scene kPhoenixJune{"Phoenix, 2026-06-21", 33.4484, -112.0740,
                                std::chrono::year{2026} / 6 / 21, -420};
inline const Scene kPhoenixDecember{"Phoenix, 2026-12-21", 33.4484, -112.0740,
                                    std::chrono::year{2026} / 12 / 21, -420};
inline const Scene kLondonDecember{"London, 2026-12-21", 51.5074, -0.1278,
                                   std::chrono::year{2026} / 12 / 21, 0};
inline const Scene kLondonJune{"London, 2026-06-21", 51.5074, -0.1278,
                               std::chrono::year{2026} / 6 / 21, 60};
inline const Scene kScenes[] = {kPhoenixJune, kPhoenixDecember, kLondonDecember, kLondonJune};

// For time-dependent models: solves `instance` with exact, replays it, and checks that its
// certified gap is within [0, 0.5] min and that no other dynamic algorithm's plan (each
// replayed too) is below its lower bound, nor faster than it (with blocks, zones, factors or a
// start battery below full: by more than the gap). Returns the gap, or nothing when exact finds
// no route.
std::optional<Minutes> check_exact_dynamic(const Instance& instance);

// The fastest plan over every path of a monotone map with two landing places (S-D, S-A-D,
// S-B-D, S-A-B-D, S-B-A-D, with the source at 0, the target at 1), by brute force: on a two-stop
// path the second stop leaves with just enough for the last leg, so one scan over the first
// stop's level (1/4000 of a battery) covers every plan. +inf if no path is flyable.
Minutes brute_force_two_stops(const Instance& instance);

// The fastest plan whose take-offs all fall on the grid start_min + k * step, within
// `horizon_min` minutes of the start, by dynamic programming over (place, grid time) -> the most
// battery on the ground there: exhaustive over such plans (more battery at the same place and
// time is never worse, blocks or not), with every rule checked on real spans (start battery,
// range, reserve, daylight, blocks on landing, waiting and arrival, zones during each flight)
// and none of the exact solver's shortcuts: no dominance across times, no jumps, no bounds. A
// landing at exact time l waits, charging, until the next grid time. +inf if none.
Minutes brute_force_grid(const Instance& instance, Minutes step, Minutes horizon_min);

// Place ids, for paths written out in tests.
using Ids = std::vector<std::string>;

// An axis-aligned rectangle as a no-fly ring, (x_km, y_km) corners counter-clockwise.
inline std::vector<std::pair<Km, Km>> box(Km x0, Km y0, Km x1, Km y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// S(0,0) -- A(1.2,0) -- D(2.4,0): S-D is out of range, so the UAV must charge at A.
// Issue 14's corridor: S at (0, 0.5), D at (length, 0.5), `places` landing places uniform in
// length x 1 km with rho uniform in [0.1, 1] (scripts/corridor.py writes the same shape as JSON).
// Dense: every place has about 3 * places / length neighbours.
Instance corridor(std::uint32_t places, Km length_km, std::uint64_t seed = 1);

inline Instance two_legs(Efficiency rho_s = 1.0) {
  return ascii_map({"S.....A.....D"}, 0.2, {{'S', rho_s}, {'A', 1.0}, {'D', 1.0}}, 'S', 'D');
}

}  // namespace sunroute::test
