#include "server/io/fleet_snapshot.hpp"

namespace sunroute::io {

using nlohmann::json;
using nlohmann::ordered_json;

ordered_json settings_json(const dispatch::RoutingSettings& s) {
  ordered_json out{
      {"uav",
       {{"max_range_km", s.uav.max_range_km},
        {"max_flight_min", s.uav.max_flight_min},
        {"full_charge_min", s.uav.full_charge_min},
        {"reserve", s.uav.reserve}}},
      {"charging_model", s.charging_model},
      {"night_flight", s.night_flight},
      {"time_step_min", s.time_step_min},
      {"budget",
       {{"max_expansions", s.budget.max_expansions}, {"time_limit_ms", s.budget.time_limit_ms}}},
      {"heuristic",
       {{"gamma1", s.heuristic.gamma1},
        {"nop_max", s.heuristic.nop_max},
        {"max_paths", s.heuristic.max_paths}}},
      {"planner", dispatch::to_string(s.planner)},
      {"algorithm", s.algorithm},
      {"emergency_algorithm", s.emergency_algorithm},
      {"emergency_nop_max", s.emergency_nop_max},
      {"tau1", s.tau1},
      {"max_repair_rounds", s.max_repair_rounds},
      {"max_delay_days", s.max_delay_days},
      {"horizon_km", s.horizon_km},
      {"threads", s.threads},
      {"slot_margin_min", s.slot_margin_min}};
  if (s.site)
    out["site"] = {{"latitude_deg", s.site->latitude_deg},
                   {"longitude_deg", s.site->longitude_deg},
                   {"origin_utc_min", s.site->origin_utc_min},
                   {"utc_offset_min", s.site->utc_offset_min}};
  return out;
}

dispatch::RoutingSettings read_settings_json(const json& j) {
  dispatch::RoutingSettings s;
  const json& uav = j.at("uav");
  s.uav.max_range_km = uav.at("max_range_km");
  s.uav.max_flight_min = uav.at("max_flight_min");
  s.uav.full_charge_min = uav.at("full_charge_min");
  s.uav.reserve = uav.at("reserve");
  s.charging_model = j.at("charging_model");
  s.night_flight = j.at("night_flight");
  s.time_step_min = j.at("time_step_min");
  s.budget.max_expansions = j.at("budget").at("max_expansions");
  s.budget.time_limit_ms = j.at("budget").at("time_limit_ms");
  s.heuristic.gamma1 = j.at("heuristic").at("gamma1");
  s.heuristic.nop_max = j.at("heuristic").at("nop_max");
  s.heuristic.max_paths = j.at("heuristic").at("max_paths");
  s.planner = dispatch::planner_from_string(j.at("planner").get<std::string>())
                  .value_or(dispatch::Planner::prioritized);
  s.algorithm = j.at("algorithm");
  s.emergency_algorithm = j.at("emergency_algorithm");
  s.emergency_nop_max = j.at("emergency_nop_max");
  s.tau1 = j.at("tau1");
  s.max_repair_rounds = j.at("max_repair_rounds");
  s.max_delay_days = j.at("max_delay_days");
  s.horizon_km = j.at("horizon_km");
  s.threads = j.at("threads");
  s.slot_margin_min = j.at("slot_margin_min");
  if (j.contains("site")) {
    const json& site = j["site"];
    s.site = SolarSite{site.at("latitude_deg"), site.at("longitude_deg"), site.at("origin_utc_min"),
                       site.at("utc_offset_min")};
  }
  return s;
}

ordered_json core_place_json(const dispatch::FleetPlace& place) {
  ordered_json closed = ordered_json::array();
  for (const TimeWindow& w : place.closed)
    closed.push_back({w.from_min, w.to_min});
  return {{"id", place.id},
          {"x_km", place.x_km},
          {"y_km", place.y_km},
          {"rho", place.rho},
          {"capacity", place.capacity},
          {"closed", closed},
          {"destination_only", place.destination_only}};
}

dispatch::FleetPlace read_core_place_json(const json& p) {
  dispatch::FleetPlace place;
  place.id = p.at("id");
  place.x_km = p.at("x_km");
  place.y_km = p.at("y_km");
  place.rho = p.at("rho");
  place.capacity = p.at("capacity");
  for (const json& w : p.at("closed"))
    place.closed.push_back({w.at(0).get<double>(), w.at(1).get<double>()});
  // Fleets stored before delivery points were kept to their own missions: open to every route.
  place.destination_only = p.value("destination_only", false);
  return place;
}

ordered_json fleet_map_json(const geo::FleetGeoMap& map) {
  ordered_json places = ordered_json::array();
  for (std::size_t p = 0; p < map.fleet.places.size(); ++p) {
    ordered_json place = core_place_json(map.fleet.places[p]);
    place["lon"] = map.positions[p].lon;
    place["lat"] = map.positions[p].lat;
    place["store"] = static_cast<bool>(map.is_store[p]);
    place["point"] = static_cast<bool>(map.is_point[p]);
    place["region"] = map.fleet.region[p];
    places.push_back(std::move(place));
  }
  ordered_json stores = ordered_json::array();
  for (std::size_t s = 0; s < map.fleet.stores.size(); ++s)
    stores.push_back({{"id", map.store_ids[s]},
                      {"place", map.fleet.stores[s].place},
                      {"uavs", map.fleet.stores[s].uavs}});
  return {{"places", places},
          {"stores", stores},
          {"map_places", map.map_places},
          {"clock",
           {{"origin", map.clock.origin},
            {"utc_offset_min", map.clock.utc_offset_min},
            {"start_min", map.clock.start_min}}},
          {"time_zone", map.time_zone},
          {"epsg", map.epsg},
          {"frame_centre", {map.frame_centre.lon, map.frame_centre.lat}},
          {"warnings", map.warnings}};
}

geo::FleetGeoMap read_fleet_map_json(const json& j) {
  geo::FleetGeoMap map;
  for (const json& p : j.at("places")) {
    dispatch::FleetPlace place = read_core_place_json(p);
    map.index.emplace(place.id, static_cast<PlaceIndex>(map.fleet.places.size()));
    map.fleet.places.push_back(std::move(place));
    map.positions.push_back({p.at("lon"), p.at("lat")});
    map.is_store.push_back(p.at("store").get<bool>());
    map.is_point.push_back(p.at("point").get<bool>());
    map.fleet.region.push_back(p.at("region"));
  }
  for (const json& s : j.at("stores")) {
    map.store_ids.push_back(s.at("id"));
    map.fleet.stores.push_back({s.at("place"), s.at("uavs")});
  }
  map.map_places = j.at("map_places");
  map.clock.origin = j.at("clock").at("origin");
  map.clock.utc_offset_min = j.at("clock").at("utc_offset_min");
  map.clock.start_min = j.at("clock").at("start_min");
  map.time_zone = j.at("time_zone");
  map.epsg = j.at("epsg");
  map.frame_centre = {j.at("frame_centre").at(0), j.at("frame_centre").at(1)};
  map.warnings = j.at("warnings").get<std::vector<std::string>>();
  return map;
}

ordered_json core_mission_json(const dispatch::Mission& m) {
  ordered_json out{{"id", m.id},
                   {"destination", m.destination},
                   {"release_min", m.release_min},
                   {"weight", m.weight}};
  if (m.store) out["store"] = *m.store;
  return out;
}

dispatch::Mission read_core_mission_json(const json& j) {
  dispatch::Mission m;
  m.id = j.at("id");
  m.destination = j.at("destination");
  m.release_min = j.at("release_min");
  m.weight = j.at("weight");
  if (j.contains("store")) m.store = j["store"].get<dispatch::StoreIndex>();
  return m;
}

ordered_json core_weather_json(const dispatch::WeatherReport& r) {
  ordered_json ring = ordered_json::array();
  for (const auto& [x, y] : r.ring)
    ring.push_back({x, y});
  return {{"id", r.id},         {"kind", dispatch::to_string(r.kind)},
          {"ring", ring},       {"window", {r.window.from_min, r.window.to_min}},
          {"factor", r.factor}, {"arrival_min", r.arrival_min}};
}

dispatch::WeatherReport read_core_weather_json(const json& j) {
  dispatch::WeatherReport r;
  r.id = j.at("id");
  r.kind = dispatch::weather_kind_from_string(j.at("kind").get<std::string>())
               .value_or(dispatch::WeatherKind::rain);
  for (const json& p : j.at("ring"))
    r.ring.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  r.window = {j.at("window").at(0).get<double>(), j.at("window").at(1).get<double>()};
  r.factor = j.at("factor");
  r.arrival_min = j.at("arrival_min");
  return r;
}

ordered_json core_closure_json(const dispatch::ClosureReport& r) {
  return {{"id", r.id},
          {"place", r.place},
          {"window", {r.window.from_min, r.window.to_min}},
          {"arrival_min", r.arrival_min}};
}

dispatch::ClosureReport read_core_closure_json(const json& j) {
  dispatch::ClosureReport r;
  r.id = j.at("id");
  r.place = j.at("place");
  r.window = {j.at("window").at(0).get<double>(), j.at("window").at(1).get<double>()};
  r.arrival_min = j.at("arrival_min");
  return r;
}

}  // namespace sunroute::io
