#include "core/graph.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sunroute {

Graph::Graph(const Instance& instance)
    : instance_(instance),
      range_km_(instance.uav.usable_range_km()),
      // A cell never narrower than a metre, so that a zero range does not divide by zero.
      cell_km_(std::max(range_km_, 1e-3)),
      edges_(instance.places.size()),
      edges_ready_(instance.places.size(), false) {
  const Place& s = instance.places[instance.source];
  const Place& t = instance.places[instance.target];
  const double dx = t.x_km - s.x_km, dy = t.y_km - s.y_km, len = std::hypot(dx, dy);
  if (len > 0) axis_x_ = dx / len, axis_y_ = dy / len;

  by_cell_.resize(size());
  std::iota(by_cell_.begin(), by_cell_.end(), PlaceIndex{0});
  std::sort(by_cell_.begin(), by_cell_.end(), [this](PlaceIndex a, PlaceIndex b) {
    return std::pair(cell_of(a), a) < std::pair(cell_of(b), b);
  });
  cells_.reserve(size());
  for (PlaceIndex p : by_cell_) cells_.push_back(cell_of(p));
}

Graph::Cell Graph::cell_of(PlaceIndex p) const {
  const Place& place = instance_.places[p];
  return {static_cast<std::int64_t>(std::floor(place.x_km / cell_km_)),
          static_cast<std::int64_t>(std::floor(place.y_km / cell_km_))};
}

double Graph::axis_position(PlaceIndex p) const {
  const Place& place = instance_.places[p];
  const Place& s = instance_.places[instance_.source];
  return (place.x_km - s.x_km) * axis_x_ + (place.y_km - s.y_km) * axis_y_;
}

Km Graph::distance(PlaceIndex a, PlaceIndex b) const {
  const Place& pa = instance_.places[a];
  const Place& pb = instance_.places[b];
  return std::hypot(pa.x_km - pb.x_km, pa.y_km - pb.y_km);
}

bool Graph::is_edge(PlaceIndex a, PlaceIndex b) const {
  if (a == b || distance(a, b) > range_km_ + kEpsilon) return false;
  return !instance_.monotone || axis_position(b) >= axis_position(a);
}

std::span<const Edge> Graph::out_edges(PlaceIndex from) const {
  if (edges_ready_[from]) return edges_[from];
  std::vector<Edge>& out = edges_[from];
  const Cell centre = cell_of(from);
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const Cell cell{centre.cx + dx, centre.cy + dy};
      const auto [lo, hi] = std::equal_range(cells_.begin(), cells_.end(), cell);
      for (auto it = lo; it != hi; ++it) {
        const PlaceIndex to = by_cell_[static_cast<std::size_t>(it - cells_.begin())];
        if (is_edge(from, to)) out.push_back({to, distance(from, to)});
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Edge& a, const Edge& b) {
    return a.km != b.km ? a.km < b.km : a.to < b.to;
  });
  edges_ready_[from] = true;
  return out;
}

}  // namespace sunroute
