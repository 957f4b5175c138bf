// Service regions: which stores are neighbours, and the region update of Section 6.2.
#include "core/dispatch/dispatcher_state.hpp"

#include <algorithm>
#include <cmath>

#include "core/graph.hpp"

namespace sunroute::dispatch {

namespace {

// Neighbouring regions share a border: some place of one has a place of the other among its
// kBorder nearest places (within the usable range).
constexpr std::size_t kBorder = 4;

}  // namespace

void Dispatcher::State::compute_neighbours() {
  neighbours.assign(map.stores.size(), {});
  // On the offered places only: delivery points (added at any time) must not change it.
  Instance instance;
  instance.uav = settings.uav;
  std::vector<PlaceIndex> fleet_index;
  for (PlaceIndex p = 0; p < map.places.size(); ++p) {
    if (map.places[p].destination_only) continue;
    fleet_index.push_back(p);
    const FleetPlace& place = map.places[p];
    instance.places.push_back({place.id, place.x_km, place.y_km, place.rho});
  }
  if (instance.places.empty()) return;
  const Graph graph(instance);
  std::vector<std::vector<bool>> adjacent(map.stores.size(),
                                          std::vector<bool>(map.stores.size(), false));
  for (PlaceIndex a = 0; a < fleet_index.size(); ++a) {
    const auto edges = graph.out_edges(a);  // nearest first
    for (std::size_t i = 0; i < std::min(kBorder, edges.size()); ++i)
      adjacent[map.region[fleet_index[a]]][map.region[fleet_index[edges[i].to]]] = true;
  }
  for (StoreIndex s = 0; s < map.stores.size(); ++s)
    for (StoreIndex t = 0; t < map.stores.size(); ++t)
      if (s != t && adjacent[s][t]) neighbours[s].push_back(t);
}

std::vector<RegionChange> Dispatcher::State::update_regions(Minutes at) {
  const std::size_t n = map.places.size();
  std::vector<bool> is_store(n, false);
  for (const FleetStore& s : map.stores)
    is_store[s.place] = true;
  std::vector<StoreIndex> best(n);
  std::vector<Minutes> best_min(n, kInf);
  // Candidates and their bounds first (the bound cache is filled serially), then the searches.
  std::vector<std::vector<std::pair<Minutes, StoreIndex>>> candidates(n);
  for (PlaceIndex p = 0; p < n; ++p) {
    best[p] = map.region[p];
    // A delivery point keeps the region it came with (it may come after this call).
    if (is_store[p] || map.places[p].destination_only) continue;
    candidates[p].push_back({bound(map.region[p], p), map.region[p]});
    for (StoreIndex s : neighbours[map.region[p]])
      candidates[p].push_back({bound(s, p), s});
    // The current store first, then the others by bound.
    std::stable_sort(candidates[p].begin() + 1, candidates[p].end());
  }
  parallel_for(n, settings.threads, [&](std::size_t i) {
    const PlaceIndex p = static_cast<PlaceIndex>(i);
    for (const auto& [reach, s] : candidates[p]) {
      if (!std::isfinite(reach) || legs.after_working_minutes(at, reach) - at >= best_min[p])
        continue;
      LegRequest request;
      request.source = map.stores[s].place;
      request.target = p;
      request.start_min = at;
      request.algorithm = settings.algorithm;
      const Plan plan = legs.route(request, world);
      if (plan.status != Status::ok) continue;
      const Minutes minutes = plan.stops.back().arrive_min - at;
      if (minutes < best_min[p] - 1e-9) best_min[p] = minutes, best[p] = s;
    }
  });
  std::vector<RegionChange> changes;
  for (PlaceIndex p = 0; p < n; ++p)
    if (best[p] != map.region[p]) {
      changes.push_back({p, map.region[p], best[p], best_min[p]});
      map.region[p] = best[p];
    }
  if (!changes.empty()) compute_neighbours();
  return changes;
}

}  // namespace sunroute::dispatch
