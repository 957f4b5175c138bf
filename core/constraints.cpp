#include "core/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sunroute {
namespace {

struct Point {
  double x, y;
};

double cross(Point o, Point a, Point b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Distance from p to the segment a-b.
double point_segment_distance(Point p, Point a, Point b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length2 = dx * dx + dy * dy;
  double u = length2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / length2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy));
}

// True when the segments a-b and c-d cross properly (each one's ends strictly on both sides of
// the other's line).
bool cross_properly(Point a, Point b, Point c, Point d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b);
  const double d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// The distance between two segments: 0 when they cross, else the least end-to-segment distance.
double segment_distance(Point a, Point b, Point c, Point d) {
  if (cross_properly(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

// Crossing number: true when p is strictly inside the ring (points on the boundary may go
// either way; the callers test the boundary by distance).
bool inside(Point p, std::span<const std::pair<Km, Km>> ring) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Point a{ring[i].first, ring[i].second}, b{ring[j].first, ring[j].second};
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::optional<ConstraintProblem> window_problem(const TimeWindow& window, const std::string& at) {
  if (!std::isfinite(window.from_min))
    return ConstraintProblem{at + "/from_min", "from_min must be a finite number"};
  if (!std::isfinite(window.to_min))
    return ConstraintProblem{at + "/to_min", "to_min must be a finite number"};
  if (!(window.to_min > window.from_min))
    return ConstraintProblem{at + "/to_min", "to_min (" + number(window.to_min) +
                                                 ") must be greater than from_min (" +
                                                 number(window.from_min) + ")"};
  return std::nullopt;
}

std::optional<ConstraintProblem> place_problem(const Instance& instance, PlaceIndex place,
                                               const std::string& at) {
  if (place >= instance.places.size())
    return ConstraintProblem{at + "/place", "no place has the index " + std::to_string(place)};
  return std::nullopt;
}

std::optional<ConstraintProblem> ring_problem(std::span<const std::pair<Km, Km>> ring,
                                              const std::string& at) {
  if (ring.size() < 3) return ConstraintProblem{at + "/ring", "a ring needs at least 3 vertices"};
  if (ring.size() > kMaxRingVertices)
    return ConstraintProblem{
        at + "/ring", "a ring may have at most " + std::to_string(kMaxRingVertices) + " vertices"};
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (!std::isfinite(ring[i].first) || !std::isfinite(ring[i].second))
      return ConstraintProblem{at + "/ring/" + std::to_string(i), "vertices must be finite"};
  const std::size_t n = ring.size();
  auto vertex = [&](std::size_t i) { return Point{ring[i % n].first, ring[i % n].second}; };
  double area2 = 0;
  for (std::size_t i = 0; i < n; ++i)
    area2 += ring[i].first * ring[(i + 1) % n].second - ring[(i + 1) % n].first * ring[i].second;
  if (!(std::abs(area2) > 1e-12)) return ConstraintProblem{at + "/ring", "the ring has no area"};
  for (std::size_t i = 0; i < n; ++i) {
    const Point a = vertex(i), b = vertex(i + 1);
    if (a.x == b.x && a.y == b.y)
      return ConstraintProblem{
          at + "/ring/" + std::to_string((i + 1) % n),
          "the ring repeats a vertex (it is not closed by repeating the first)"};
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Point a = vertex(i), b = vertex(i + 1);
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point c = vertex(j), d = vertex(j + 1);
      const bool next = j == i + 1, previous = i == 0 && j == n - 1;
      bool meet = false;
      if (next)  // edges (a, b) and (b, d): d must not lie on a-b, nor a on b-d
        meet = point_segment_distance(d, a, b) == 0 || point_segment_distance(a, c, d) == 0;
      else if (previous)  // edges (a, b) and (c, a)
        meet = point_segment_distance(c, a, b) == 0 || point_segment_distance(b, c, d) == 0;
      else
        meet = segment_distance(a, b, c, d) == 0;
      if (meet)
        return ConstraintProblem{at + "/ring", "the ring is not simple: edges " +
                                                   std::to_string(i) + " and " + std::to_string(j) +
                                                   " meet"};
    }
  }
  return std::nullopt;
}

}  // namespace

bool segment_meets_ring(Km ax, Km ay, Km bx, Km by, std::span<const std::pair<Km, Km>> ring) {
  if (ring.empty()) return false;
  // Bounding boxes first: most legs are nowhere near most zones.
  double lo_x = ring[0].first, hi_x = lo_x, lo_y = ring[0].second, hi_y = lo_y;
  for (const auto& [x, y] : ring) {
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  if (std::max(ax, bx) < lo_x - kZoneTouchKm || std::min(ax, bx) > hi_x + kZoneTouchKm ||
      std::max(ay, by) < lo_y - kZoneTouchKm || std::min(ay, by) > hi_y + kZoneTouchKm)
    return false;
  const Point a{ax, ay}, b{bx, by};
  if (inside(a, ring)) return true;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Point c{ring[j].first, ring[j].second}, d{ring[i].first, ring[i].second};
    if (segment_distance(a, b, c, d) <= kZoneTouchKm) return true;
  }
  return false;
}

bool leg_meets_zone(const Instance& instance, PlaceIndex from, PlaceIndex to,
                    const NoFlyZone& zone) {
  const Place& a = instance.places[from];
  const Place& b = instance.places[to];
  return segment_meets_ring(a.x_km, a.y_km, b.x_km, b.y_km, zone.ring);
}

std::vector<std::size_t> zones_on_leg(const Instance& instance, PlaceIndex from, PlaceIndex to) {
  std::vector<std::size_t> zones;
  for (std::size_t z = 0; z < instance.no_fly.size(); ++z)
    if (leg_meets_zone(instance, from, to, instance.no_fly[z])) zones.push_back(z);
  return zones;
}

const PlaceBlock* block_meeting(const Instance& instance, PlaceIndex place, Minutes a, Minutes b) {
  for (const PlaceBlock& block : instance.blocks)
    if (block.place == place && block.window.meets(a, b)) return &block;
  return nullptr;
}

std::optional<ConstraintProblem> constraint_problem(const Instance& instance) {
  if (!std::isfinite(instance.start_energy) || !(instance.start_energy >= instance.uav.reserve) ||
      !(instance.start_energy <= 1))
    return ConstraintProblem{"/start_energy", "start_energy must be in [reserve, 1] = [" +
                                                  number(instance.uav.reserve) + ", 1], not " +
                                                  number(instance.start_energy)};
  if (instance.blocks.size() > kMaxBlocks)
    return ConstraintProblem{"/blocks", "at most " + std::to_string(kMaxBlocks) + " blocks"};
  if (instance.no_fly.size() > kMaxZones)
    return ConstraintProblem{"/no_fly", "at most " + std::to_string(kMaxZones) + " zones"};
  if (instance.charge_factors.size() > kMaxChargeFactors)
    return ConstraintProblem{"/charge_factors",
                             "at most " + std::to_string(kMaxChargeFactors) + " charge factors"};
  std::size_t vertices = 0;
  for (const NoFlyZone& zone : instance.no_fly)
    vertices += zone.ring.size();
  if (vertices > kMaxZoneVertices)
    return ConstraintProblem{
        "/no_fly", "at most " + std::to_string(kMaxZoneVertices) + " ring vertices over all zones"};
  for (std::size_t i = 0; i < instance.blocks.size(); ++i) {
    const std::string at = "/blocks/" + std::to_string(i);
    if (auto problem = place_problem(instance, instance.blocks[i].place, at)) return problem;
    if (auto problem = window_problem(instance.blocks[i].window, at)) return problem;
  }
  for (std::size_t i = 0; i < instance.no_fly.size(); ++i) {
    const std::string at = "/no_fly/" + std::to_string(i);
    if (auto problem = ring_problem(instance.no_fly[i].ring, at)) return problem;
    if (auto problem = window_problem(instance.no_fly[i].window, at)) return problem;
  }
  for (std::size_t i = 0; i < instance.charge_factors.size(); ++i) {
    const std::string at = "/charge_factors/" + std::to_string(i);
    const ChargeFactor& factor = instance.charge_factors[i];
    if (auto problem = place_problem(instance, factor.place, at)) return problem;
    if (auto problem = window_problem(factor.window, at)) return problem;
    if (!std::isfinite(factor.factor) || !(factor.factor >= 0) || !(factor.factor <= 1))
      return ConstraintProblem{at + "/factor",
                               "factor must be in [0, 1], not " + number(factor.factor)};
  }
  return std::nullopt;
}

std::vector<TimeWindow> merged_windows(std::vector<TimeWindow> windows) {
  std::erase_if(windows, [](const TimeWindow& w) { return !(w.to_min > w.from_min); });
  std::sort(windows.begin(), windows.end(),
            [](const TimeWindow& a, const TimeWindow& b) { return a.from_min < b.from_min; });
  std::vector<TimeWindow> merged;
  for (const TimeWindow& window : windows) {
    if (!merged.empty() && window.from_min <= merged.back().to_min)
      merged.back().to_min = std::max(merged.back().to_min, window.to_min);
    else
      merged.push_back(window);
  }
  return merged;
}

}  // namespace sunroute
