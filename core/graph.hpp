#pragma once
// The reachability graph G = (V_local, E_reachable) of Section 3.2: an edge i->j exists when
// the straight distance is at most the usable range (max_range_km less the reserve), and, when
// the instance is monotone, j is not behind i along the source->target axis.
//
// Out-edges are found on demand with a uniform grid whose cells are one range wide, so a query
// looks at the 3x3 cells around a place: expected O(1 + k) for k neighbours on maps of bounded
// density, never a scan of the whole map. A place's edges are computed once and cached, sorted by
// distance (the exact solver's energy ladder needs that order).
#include <span>
#include <vector>

#include "core/model.hpp"

namespace sunroute {

struct Edge {
  PlaceIndex to;
  Km km;
};

class Graph {
 public:
  // The graph refers to the instance, which must outlive it: a temporary would dangle.
  explicit Graph(const Instance& instance);
  explicit Graph(const Instance&&) = delete;

  const Instance& instance() const { return instance_; }
  std::size_t size() const { return instance_.places.size(); }
  Km distance(PlaceIndex a, PlaceIndex b) const;
  // Out-edges of `from`, sorted by distance, ties by index. Not thread-safe (lazy cache).
  std::span<const Edge> out_edges(PlaceIndex from) const;
  // True when a leg a->b is allowed: within usable range and, if monotone, not backwards.
  bool is_edge(PlaceIndex a, PlaceIndex b) const;

  // Bytes the graph holds: its index and the out-edges cached so far (SearchMeter counts them).
  std::uint64_t memory_bytes() const { return index_bytes_ + cached_edges_ * sizeof(Edge); }
  // An upper bound on the number of edges, without computing any: for each place the places in
  // the 3x3 cells its neighbours are found in. O(n log n); what a search can know of its size
  // before it allocates.
  std::uint64_t edges_upper_bound() const;
  // The number of out-edges of `from`, without caching them (the cached count if they are).
  std::size_t count_out_edges(PlaceIndex from) const;

 private:
  struct Cell {
    std::int64_t cx, cy;
    auto operator<=>(const Cell&) const = default;
  };
  Cell cell_of(PlaceIndex p) const;
  // Calls visit(to, dx, dy) for every out-neighbour of `from`, in the grid's order.
  template <typename Visit>
  void for_each_neighbour(PlaceIndex from, Visit&& visit) const;
  Km axis_position(PlaceIndex p) const;
  // The one range test, on squared km so that neighbour scans need no square root.
  bool within_range(Km dx, Km dy) const {
    return dx * dx + dy * dy <= (range_km_ + kEpsilon) * (range_km_ + kEpsilon);
  }

  const Instance& instance_;
  Km range_km_;
  Km cell_km_;
  double axis_x_ = 0, axis_y_ = 0;  // unit vector source->target (zero if they coincide)
  struct Point {
    Km x, y;
    Km axis;  // position along the source->target axis
    PlaceIndex place;
  };
  std::vector<Point> by_cell_;  // every place, sorted by cell, for contiguous scans
  std::vector<Cell> cells_;     // cells_[i] is the cell of by_cell_[i]
  mutable std::vector<std::vector<Edge>> edges_;
  mutable std::vector<bool> edges_ready_;
  std::uint64_t index_bytes_ = 0;
  mutable std::uint64_t cached_edges_ = 0;
};

}  // namespace sunroute
