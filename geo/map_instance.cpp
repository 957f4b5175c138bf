#include "geo/map_instance.hpp"

namespace sunroute::geo {

std::optional<PlaceIndex> MapInstance::index_of(std::string_view id) const {
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return static_cast<PlaceIndex>(i);
  return std::nullopt;
}

MapInstance build_instance(const GeoMap& map, const LocalFrame& frame, const Uav& uav) {
  MapInstance out;
  out.instance.uav = uav;
  auto add = [&out, &frame](const std::string& id, LonLat position, double rho, bool store,
                            int capacity) {
    const XyKm local = frame.to_local(position);
    out.instance.places.push_back(Place{id, local.x_km, local.y_km, rho});
    out.ids.push_back(id);
    out.positions.push_back(position);
    out.is_store.push_back(store);
    out.capacity.push_back(capacity);
  };
  for (const Store& store : map.stores)
    add(store.id, store.position, store.rho, true, store.fleet_size);
  for (const LandingPlace& place : map.places)
    add(place.id, place.position, place.rho, false, place.capacity);
  return out;
}

}  // namespace sunroute::geo
