#pragma once
// The fleet-dispatch constraints of an instance: the start battery, place blocks,
// no-fly zones and charge factors of core/model.hpp. Their input check, and the small queries
// the schedule builder and the solvers share: is a place blocked during a span, does a leg cross
// a zone. core/validator.cpp checks plans against the same rules with code of its own.
//
// Spans are closed, windows half-open: a ground span [a, b] or a flight span [take-off, landing]
// meets a window [from, to) when a < to and b >= from (TimeWindow::meets). So a UAV may land at
// a place exactly when its block ends, take off exactly when a zone's window ends, and must take
// off strictly before a block of its place begins.
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/model.hpp"

namespace sunroute {

// How close a leg may pass a zone without touching it: a micrometre (kEpsilon km). The
// validator uses half of it, so a plan the solvers consider clear is never flagged.
inline constexpr Km kZoneTouchKm = kEpsilon;

// Bounds on the constraint lists, so that checking and precomputing them stays cheap (the input
// check tests that each ring is simple, quadratic in its size; the solvers test every leg against
// every zone once, and build each place's factor pieces in time quadratic in its factors).
inline constexpr std::size_t kMaxRingVertices = 1000;   // per ring
inline constexpr std::size_t kMaxZoneVertices = 20000;  // over all rings
inline constexpr std::size_t kMaxZones = 1000;
inline constexpr std::size_t kMaxBlocks = 100000;
inline constexpr std::size_t kMaxChargeFactors = 10000;

// True when the segment (ax, ay)-(bx, by) and the closed polygon `ring` (the inside and the
// boundary) come within kZoneTouchKm of each other: an end inside, or the segment crossing or
// touching an edge. A degenerate segment (a point) works too.
bool segment_meets_ring(Km ax, Km ay, Km bx, Km by, std::span<const std::pair<Km, Km>> ring);

// True when the leg from -> to crosses or touches the zone's polygon (its window aside).
bool leg_meets_zone(const Instance& instance, PlaceIndex from, PlaceIndex to,
                    const NoFlyZone& zone);

// The zones a leg crosses or touches, as indices into instance.no_fly, in order.
std::vector<std::size_t> zones_on_leg(const Instance& instance, PlaceIndex from, PlaceIndex to);

// The first block (in instance order) of `place` whose window meets the closed span [a, b], or
// nullptr.
const PlaceBlock* block_meeting(const Instance& instance, PlaceIndex place, Minutes a, Minutes b);

// True when the instance has blocks or no-fly zones: the constraints that make a plan's timing
// matter beyond its charge (charge factors only change the charging model).
inline bool has_time_windows(const Instance& instance) {
  return !instance.blocks.empty() || !instance.no_fly.empty();
}

// What is wrong with an instance's start battery or constraint lists, for input checks (as
// solar_site_problem for the site). `field` is a JSON pointer relative to the instance, as the
// instance JSON spells it: "/start_energy", "/blocks/2/to_min", "/no_fly/0/ring/3", ...
struct ConstraintProblem {
  std::string field;
  std::string message;
};
// The first problem, or nothing: start_energy finite in [reserve, 1]; every window finite with
// from_min < to_min; places that exist; factors in [0, 1]; rings of 3 to kMaxRingVertices finite
// vertices that form a simple polygon (no two edges meet except neighbours at their shared
// vertex) of non-zero area; lists within the bounds above (the list itself is the field).
std::optional<ConstraintProblem> constraint_problem(const Instance& instance);

// Disjoint, sorted windows covering the union of `windows` (empty ones dropped). Meeting the
// union is the same as meeting one of them, for spans and for instants.
std::vector<TimeWindow> merged_windows(std::vector<TimeWindow> windows);

}  // namespace sunroute
