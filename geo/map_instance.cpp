#include "geo/map_instance.hpp"

#include <iomanip>
#include <iostream>
#include <sstream>

namespace sunroute::geo {

std::optional<PlaceIndex> MapInstance::index_of(std::string_view id) const {
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return static_cast<PlaceIndex>(i);
  return std::nullopt;
}

namespace {

// A JSON string's contents: quotes, backslashes and control characters escaped.
std::string json_escaped(const std::string& text) {
  std::ostringstream out;
  for (const char c : text) {
    if (c == '"' || c == '\\')
      out << '\\' << c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else
      out << c;
  }
  return out.str();
}

// A rho below the solvers' floor can only come from a map stored before the floor existed
// (every entry checks it now: import, default_rho, PATCH). Refusing the place would make every
// later route on the map fail; it is routed at the floor instead, the stored value is kept (GET
// shows it, a PATCH fixes it), and each projection of the map says so on standard error.
double routable_rho(const GeoMap& map, const std::string& id, double rho) {
  if (rho >= kMinRho) return rho;
  std::ostringstream message;
  message << "map " << map.name << ": " << id << " has the stored rho " << rho
          << ", below the solvers' floor " << kMinRho << ": routed at " << kMinRho
          << " (PATCH the place to change it)";
  std::cerr << "{\"level\":\"warning\",\"message\":\"" + json_escaped(message.str()) + "\"}\n";
  return kMinRho;
}

}  // namespace

MapInstance build_instance(const GeoMap& map, const LocalFrame& frame, const Uav& uav) {
  MapInstance out;
  out.instance.uav = uav;
  auto add = [&out, &frame, &map](const std::string& id, LonLat position, double rho, bool store,
                                  int capacity) {
    const XyKm local = frame.to_local(position);
    out.instance.places.push_back(Place{id, local.x_km, local.y_km, routable_rho(map, id, rho)});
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
