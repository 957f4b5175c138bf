#include "core/dispatch/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace sunroute::dispatch {
namespace {

constexpr double kTol = 1e-12;

double cross(double ox, double oy, double ax, double ay, double bx, double by) {
  return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox);
}

bool on_segment(double px, double py, double ax, double ay, double bx, double by) {
  return std::min(ax, bx) - kTol <= px && px <= std::max(ax, bx) + kTol &&
         std::min(ay, by) - kTol <= py && py <= std::max(ay, by) + kTol;
}

int sign(double v) {
  return v > kTol ? 1 : (v < -kTol ? -1 : 0);
}

bool segments_meet(double ax, double ay, double bx, double by, double cx, double cy, double dx,
                   double dy) {
  const int d1 = sign(cross(cx, cy, dx, dy, ax, ay)), d2 = sign(cross(cx, cy, dx, dy, bx, by));
  const int d3 = sign(cross(ax, ay, bx, by, cx, cy)), d4 = sign(cross(ax, ay, bx, by, dx, dy));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && on_segment(ax, ay, cx, cy, dx, dy)) ||
         (d2 == 0 && on_segment(bx, by, cx, cy, dx, dy)) ||
         (d3 == 0 && on_segment(cx, cy, ax, ay, bx, by)) ||
         (d4 == 0 && on_segment(dx, dy, ax, ay, bx, by));
}

}  // namespace

bool inside_or_on(const Ring& ring, Km x, Km y) {
  const std::size_t n = ring.size();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const auto [xi, yi] = ring[i];
    const auto [xj, yj] = ring[j];
    if (sign(cross(xj, yj, xi, yi, x, y)) == 0 && on_segment(x, y, xj, yj, xi, yi)) return true;
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

bool segment_meets(const Ring& ring, Km ax, Km ay, Km bx, Km by) {
  if (ring.size() < 3) return false;
  if (inside_or_on(ring, ax, ay) || inside_or_on(ring, bx, by)) return true;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    if (segments_meet(ax, ay, bx, by, ring[j].first, ring[j].second, ring[i].first, ring[i].second))
      return true;
  return false;
}

}  // namespace sunroute::dispatch
