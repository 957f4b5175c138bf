#include "server/io/fleet_results.hpp"

#include "geo/clock.hpp"
#include "server/io/fleet_support.hpp"

namespace sunroute::io {

using detail::csv_field;
using detail::shortest;
using nlohmann::ordered_json;

ordered_json mission_row_json(const geo::FleetGeoMap& map, const dispatch::MissionResult& row,
                              const std::vector<std::string>& uav_ids) {
  auto time = [&map](Minutes t) { return geo::format_iso8601_utc(map.to_utc(t)); };
  ordered_json out{{"id", row.id}, {"status", dispatch::to_string(row.status)}};
  if (row.status != dispatch::MissionStatus::planned) {
    out["reason"] = row.reason;
    out["release"] = time(row.release_min);
    ordered_json reroutes = ordered_json::array();
    for (const dispatch::Reroute& r : row.reroutes)
      reroutes.push_back({{"at", time(r.at_min)},
                          {"reason", dispatch::to_string(r.reason)},
                          {"detail", r.detail}});
    out["reroutes"] = reroutes;
    return out;
  }
  const PlaceIndex destination = row.outbound.back().place;
  out["destination"] = map.id(destination);
  out["store"] = map.store_ids.at(row.store);
  out["uav"] = row.uav < uav_ids.size() ? uav_ids[row.uav] : std::to_string(row.uav);
  out["release"] = time(row.release_min);
  out["departure"] = time(row.departure_min);
  out["delivery"] = time(row.delivery_min);
  out["return"] = time(row.return_min);
  out["waiting_min"] = row.waiting_min;
  out["mission_min"] = row.mission_min;
  out["delivery_min"] = row.delivery_time_min();
  out["charge_min"] = row.charge_min;
  out["delay_days"] = row.delay_days;
  out["rank"] = row.rank;
  ordered_json reroutes = ordered_json::array();
  for (const dispatch::Reroute& r : row.reroutes)
    reroutes.push_back({{"at", time(r.at_min)},
                        {"reason", dispatch::to_string(r.reason)},
                        {"detail", r.detail},
                        {"from_place", map.id(r.from_place)},
                        {"from", time(r.from_min)},
                        {"from_energy", r.from_energy},
                        {"outbound", r.outbound}});
  out["reroutes"] = reroutes;
  auto stops = [&](const std::vector<Stop>& list) {
    ordered_json out_stops = ordered_json::array();
    for (const Stop& s : list) {
      const geo::LonLat at = map.positions[s.place];
      out_stops.push_back({{"place", map.id(s.place)},
                           {"position", {at.lon, at.lat}},
                           {"arrive", time(s.arrive_min)},
                           {"depart", time(s.depart_min)},
                           {"arrive_min", s.arrive_min},
                           {"depart_min", s.depart_min},
                           {"charge_min", s.charge_min},
                           {"wait_min", s.wait_min},
                           {"energy_in", s.energy_in},
                           {"energy_out", s.energy_out}});
    }
    return out_stops;
  };
  out["outbound"] = stops(row.outbound);
  out["inbound"] = stops(row.inbound);
  return out;
}

std::string mission_rows_csv(const geo::FleetGeoMap& map,
                             const std::vector<dispatch::MissionResult>& rows,
                             const std::vector<std::string>& uav_ids) {
  std::string out =
      "id,status,destination,store,uav,release,departure,delivery,return,waiting_min,"
      "mission_min,delivery_min,charge_min,delay_days,reroutes,reroute_reasons,stops,reason\n";
  auto time = [&map](Minutes t) { return geo::format_iso8601_utc(map.to_utc(t)); };
  for (const dispatch::MissionResult& row : rows) {
    std::string reasons;
    for (const dispatch::Reroute& r : row.reroutes)
      reasons += (reasons.empty() ? "" : ";") + std::string(dispatch::to_string(r.reason));
    const bool planned = row.status == dispatch::MissionStatus::planned;
    out += csv_field(row.id) + "," + std::string(dispatch::to_string(row.status)) + ",";
    if (planned) {
      out += csv_field(map.id(row.outbound.back().place)) + "," +
             csv_field(map.store_ids.at(row.store)) + "," +
             csv_field(row.uav < uav_ids.size() ? uav_ids[row.uav] : std::to_string(row.uav)) +
             "," + time(row.release_min) + "," + time(row.departure_min) + "," +
             time(row.delivery_min) + "," + time(row.return_min) + "," + shortest(row.waiting_min) +
             "," + shortest(row.mission_min) + "," + shortest(row.delivery_time_min()) + "," +
             shortest(row.charge_min) + "," + std::to_string(row.delay_days) + ",";
    } else {
      out += ",,," + time(row.release_min) + ",,,,,,,,,";
    }
    std::string path;
    if (planned) {
      for (const Stop& s : row.outbound)
        path += (path.empty() ? "" : " ") + map.id(s.place);
      for (std::size_t k = 1; k < row.inbound.size(); ++k)
        path += " " + map.id(row.inbound[k].place);
    }
    out += std::to_string(row.reroutes.size()) + "," + csv_field(reasons) + "," + csv_field(path) +
           "," + csv_field(row.reason) + "\n";
  }
  return out;
}

ordered_json totals_json(const geo::FleetGeoMap& map, const dispatch::Totals& totals) {
  ordered_json occupancy = ordered_json::object();
  for (std::size_t p = 0; p < totals.max_occupancy.size() && p < map.fleet.places.size(); ++p)
    if (totals.max_occupancy[p] > 0)
      occupancy[map.id(static_cast<PlaceIndex>(p))] = totals.max_occupancy[p];
  return {{"missions", totals.missions},
          {"planned", totals.planned},
          {"undeliverable", totals.undeliverable},
          {"delayed", totals.delayed},
          {"reroutes", totals.reroutes},
          {"repair_rounds", totals.repair_rounds},
          {"total_mission_min", totals.total_mission_min},
          {"mean_delivery_min", totals.mean_delivery_min},
          {"p95_delivery_min", totals.p95_delivery_min},
          {"total_charge_min", totals.total_charge_min},
          {"total_waiting_min", totals.total_waiting_min},
          {"uav_utilisation", totals.uav_utilisation},
          {"max_occupancy", occupancy}};
}

ordered_json settings_summary_json(const dispatch::RoutingSettings& s,
                                   dispatch::Lookahead lookahead) {
  return {{"planner", dispatch::to_string(s.planner)},
          {"charging_model", s.charging_model},
          {"algorithm", s.algorithm},
          {"emergency_algorithm", s.emergency_algorithm},
          {"emergency_nop_max", s.emergency_nop_max},
          {"lookahead", lookahead == dispatch::Lookahead::day ? "day" : "release"},
          {"time_step_min", s.time_step_min},
          {"horizon_km", s.horizon_km},
          {"reserve", s.uav.reserve},
          {"night_flight", s.night_flight},
          {"tau1", s.tau1},
          {"max_delay_days", s.max_delay_days},
          {"threads", s.threads}};
}

}  // namespace sunroute::io
