#include "core/graph.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sunroute {

Graph::Graph(const Instance& instance)
    : instance_(instance),
      range_km_(instance.uav.usable_range_km()),
      // Cells a little wider than the range test (range + kEpsilon), so that any pair within
      // range lies in adjacent cells; never narrower than a metre, so a zero range cannot divide
      // by zero.
      cell_km_(std::max(range_km_ + 2 * kEpsilon, 1e-3)),
      edges_(instance.places.size()),
      edges_ready_(instance.places.size(), false) {
  const Place& s = instance.places[instance.source];
  const Place& t = instance.places[instance.target];
  const double dx = t.x_km - s.x_km, dy = t.y_km - s.y_km, len = std::hypot(dx, dy);
  if (len > 0) axis_x_ = dx / len, axis_y_ = dy / len;

  // Each place's cell once (a floor and a division), then one sort of (cell, place) pairs.
  std::vector<std::pair<Cell, PlaceIndex>> order(size());
  for (PlaceIndex p = 0; p < size(); ++p)
    order[p] = {cell_of(p), p};
  std::sort(order.begin(), order.end());
  by_cell_.reserve(size());
  cells_.reserve(size());
  for (const auto& [cell, p] : order) {
    const Place& place = instance.places[p];
    by_cell_.push_back({place.x_km, place.y_km, axis_position(p), p});
    cells_.push_back(cell);
  }
  index_bytes_ = size() * (sizeof(Point) + sizeof(Cell) + sizeof(std::vector<Edge>) + 1);
}

std::uint64_t Graph::edges_upper_bound() const {
  std::uint64_t bound = 0;
  for (std::size_t i = 0; i < cells_.size();) {
    // A run of places in one cell: each may reach every place of the 3x3 cells around it.
    std::size_t end = i;
    while (end < cells_.size() && cells_[end] == cells_[i])
      ++end;
    std::uint64_t around = 0;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      const auto lo =
          std::lower_bound(cells_.begin(), cells_.end(), Cell{cells_[i].cx + dx, cells_[i].cy - 1});
      const auto hi = std::upper_bound(lo, cells_.end(), Cell{cells_[i].cx + dx, cells_[i].cy + 1});
      around += static_cast<std::uint64_t>(hi - lo);
    }
    bound += (end - i) * (around - 1);
    i = end;
  }
  return bound;
}

Graph::Cell Graph::cell_of(PlaceIndex p) const {
  const Place& place = instance_.places[p];
  // Clamped so that no coordinate can overflow the index (the readers refuse coordinates
  // beyond kMaxCoordinateKm; a library caller may not have).
  auto index = [this](Km km) {
    return static_cast<std::int64_t>(std::clamp(std::floor(km / cell_km_), -4e18, 4e18));
  };
  return {index(place.x_km), index(place.y_km)};
}

Km Graph::axis_position(PlaceIndex p) const {
  const Place& place = instance_.places[p];
  const Place& s = instance_.places[instance_.source];
  return (place.x_km - s.x_km) * axis_x_ + (place.y_km - s.y_km) * axis_y_;
}

Km Graph::distance(PlaceIndex a, PlaceIndex b) const {
  const Place& pa = instance_.places[a];
  const Place& pb = instance_.places[b];
  const double dx = pa.x_km - pb.x_km, dy = pa.y_km - pb.y_km;
  return std::sqrt(dx * dx + dy * dy);  // not hypot: km-scale values cannot overflow
}

bool Graph::is_edge(PlaceIndex a, PlaceIndex b) const {
  const Place& pa = instance_.places[a];
  const Place& pb = instance_.places[b];
  if (a == b || !within_range(pb.x_km - pa.x_km, pb.y_km - pa.y_km)) return false;
  // Side by side across the axis counts as forward both ways (X_j >= X_i), up to rounding.
  return !instance_.monotone || axis_position(b) >= axis_position(a) - kEpsilon;
}

template <typename Visit>
void Graph::for_each_neighbour(PlaceIndex from, Visit&& visit) const {
  const Place& origin = instance_.places[from];
  const double origin_axis = axis_position(from);
  const Cell centre = cell_of(from);
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    // The three cells of a column are adjacent in the sorted order: one range to scan.
    const auto lo =
        std::lower_bound(cells_.begin(), cells_.end(), Cell{centre.cx + dx, centre.cy - 1});
    const auto hi = std::upper_bound(lo, cells_.end(), Cell{centre.cx + dx, centre.cy + 1});
    for (auto it = lo; it != hi; ++it) {
      const Point& point = by_cell_[static_cast<std::size_t>(it - cells_.begin())];
      const double ex = point.x - origin.x_km, ey = point.y - origin.y_km;
      if (point.place == from || !within_range(ex, ey)) continue;
      if (instance_.monotone && point.axis < origin_axis - kEpsilon) continue;
      visit(point.place, ex, ey);
    }
  }
}

std::size_t Graph::count_out_edges(PlaceIndex from) const {
  if (edges_ready_[from]) return edges_[from].size();
  std::size_t count = 0;
  for_each_neighbour(from, [&](PlaceIndex, double, double) { ++count; });
  return count;
}

std::span<const Edge> Graph::out_edges(PlaceIndex from) const {
  if (edges_ready_[from]) return edges_[from];
  std::vector<Edge>& out = edges_[from];
  for_each_neighbour(from, [&](PlaceIndex to, double ex, double ey) {
    out.push_back({to, std::sqrt(ex * ex + ey * ey)});
  });
  std::sort(out.begin(), out.end(),
            [](const Edge& a, const Edge& b) { return a.km != b.km ? a.km < b.km : a.to < b.to; });
  edges_ready_[from] = true;
  cached_edges_ += out.capacity();
  return out;
}

}  // namespace sunroute
