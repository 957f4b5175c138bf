#include "server/io/fleet_checkpoint.hpp"

#include <cmath>
#include <limits>

#include "server/io/fleet_snapshot.hpp"

namespace sunroute::io {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using namespace dispatch;

// A double as JSON that reads back to the same bits.
ordered_json num(double value) {
  if (std::isfinite(value)) return value;
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

double read_num(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string& text = j.get_ref<const std::string&>();
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw CheckpointError("\"" + text + "\" is not a number");
}

template <typename Enum>
Enum read_enum(const json& j, Enum last) {
  const auto value = j.get<int>();
  if (value < 0 || value > static_cast<int>(last))
    throw CheckpointError("enumerator " + std::to_string(value) + " out of range");
  return static_cast<Enum>(value);
}

ordered_json window_json(const TimeWindow& w) {
  return ordered_json::array({num(w.from_min), num(w.to_min)});
}
TimeWindow read_window(const json& j) {
  return {read_num(j.at(0)), read_num(j.at(1))};
}

ordered_json ring_json(const std::vector<std::pair<Km, Km>>& ring) {
  ordered_json out = ordered_json::array();
  for (const auto& [x, y] : ring)
    out.push_back({num(x), num(y)});
  return out;
}
std::vector<std::pair<Km, Km>> read_ring(const json& j) {
  std::vector<std::pair<Km, Km>> ring;
  for (const json& p : j)
    ring.emplace_back(read_num(p.at(0)), read_num(p.at(1)));
  return ring;
}

// [place, arrive, depart, charge, wait, energy in, energy out]
ordered_json stops_json(const std::vector<Stop>& stops) {
  ordered_json out = ordered_json::array();
  for (const Stop& s : stops)
    out.push_back({s.place, num(s.arrive_min), num(s.depart_min), num(s.charge_min),
                   num(s.wait_min), num(s.energy_in), num(s.energy_out)});
  return out;
}
std::vector<Stop> read_stops(const json& j) {
  std::vector<Stop> stops;
  for (const json& s : j)
    stops.push_back({s.at(0).get<PlaceIndex>(), read_num(s.at(1)), read_num(s.at(2)),
                     read_num(s.at(3)), read_num(s.at(4)), read_num(s.at(5)), read_num(s.at(6))});
  return stops;
}

ordered_json reroute_json(const Reroute& r) {
  return {{"at_min", num(r.at_min)},     {"reason", static_cast<int>(r.reason)},
          {"detail", r.detail},          {"from_place", r.from_place},
          {"from_min", num(r.from_min)}, {"from_energy", num(r.from_energy)},
          {"outbound", r.outbound}};
}
Reroute read_reroute(const json& j) {
  Reroute r;
  r.at_min = read_num(j.at("at_min"));
  r.reason = read_enum(j.at("reason"), RerouteReason::delayed);
  r.detail = j.at("detail");
  r.from_place = j.at("from_place");
  r.from_min = read_num(j.at("from_min"));
  r.from_energy = read_num(j.at("from_energy"));
  r.outbound = j.at("outbound");
  return r;
}

ordered_json row_json(const MissionResult& r) {
  ordered_json reroutes = ordered_json::array();
  for (const Reroute& reroute : r.reroutes)
    reroutes.push_back(reroute_json(reroute));
  return {{"mission", r.mission},
          {"id", r.id},
          {"status", static_cast<int>(r.status)},
          {"reason", r.reason},
          {"store", r.store},
          {"uav", r.uav},
          {"release_min", num(r.release_min)},
          {"departure_min", num(r.departure_min)},
          {"delivery_min", num(r.delivery_min)},
          {"return_min", num(r.return_min)},
          {"waiting_min", num(r.waiting_min)},
          {"mission_min", num(r.mission_min)},
          {"charge_min", num(r.charge_min)},
          {"delay_days", r.delay_days},
          {"rank", num(r.rank)},
          {"reroutes", std::move(reroutes)},
          {"outbound", stops_json(r.outbound)},
          {"inbound", stops_json(r.inbound)}};
}
MissionResult read_row(const json& j) {
  MissionResult r;
  r.mission = j.at("mission");
  r.id = j.at("id");
  r.status = read_enum(j.at("status"), MissionStatus::undeliverable);
  r.reason = j.at("reason");
  r.store = j.at("store");
  r.uav = j.at("uav");
  r.release_min = read_num(j.at("release_min"));
  r.departure_min = read_num(j.at("departure_min"));
  r.delivery_min = read_num(j.at("delivery_min"));
  r.return_min = read_num(j.at("return_min"));
  r.waiting_min = read_num(j.at("waiting_min"));
  r.mission_min = read_num(j.at("mission_min"));
  r.charge_min = read_num(j.at("charge_min"));
  r.delay_days = j.at("delay_days");
  r.rank = read_num(j.at("rank"));
  for (const json& reroute : j.at("reroutes"))
    r.reroutes.push_back(read_reroute(reroute));
  r.outbound = read_stops(j.at("outbound"));
  r.inbound = read_stops(j.at("inbound"));
  return r;
}

ordered_json slot_json(const Slot& s) {
  ordered_json blocks = ordered_json::array();
  for (const PlaceBlock& b : s.own_blocks)
    blocks.push_back({b.place, num(b.window.from_min), num(b.window.to_min)});
  return {{"mission", core_mission_json(s.mission)},
          {"row", row_json(s.row)},
          {"placed", s.placed},
          {"done", s.done},
          {"t_initial", num(s.t_initial)},
          {"earliest", num(s.earliest)},
          {"day", s.day},
          {"own_blocks", std::move(blocks)}};
}
Slot read_slot(const json& j) {
  Slot s;
  s.mission = read_core_mission_json(j.at("mission"));  // the caller's: finite numbers
  s.row = read_row(j.at("row"));
  s.placed = j.at("placed");
  s.done = j.at("done");
  s.t_initial = read_num(j.at("t_initial"));
  s.earliest = read_num(j.at("earliest"));
  s.day = j.at("day");
  for (const json& b : j.at("own_blocks"))
    s.own_blocks.push_back({b.at(0).get<PlaceIndex>(), {read_num(b.at(1)), read_num(b.at(2))}});
  return s;
}

ordered_json map_json(const FleetMap& map) {
  ordered_json places = ordered_json::array();
  for (const FleetPlace& place : map.places)
    places.push_back(core_place_json(place));
  ordered_json stores = ordered_json::array();
  for (const FleetStore& store : map.stores)
    stores.push_back({store.place, store.uavs});
  return {{"places", std::move(places)}, {"stores", std::move(stores)}, {"region", map.region}};
}
FleetMap read_map(const json& j) {
  FleetMap map;
  for (const json& place : j.at("places"))
    map.places.push_back(read_core_place_json(place));
  for (const json& store : j.at("stores"))
    map.stores.push_back({store.at(0).get<PlaceIndex>(), store.at(1).get<std::uint32_t>()});
  map.region = j.at("region").get<std::vector<StoreIndex>>();
  return map;
}

}  // namespace

std::string checkpoint_json(const DispatcherCheckpoint& c) {
  ordered_json closed = ordered_json::array();
  for (const auto& windows : c.closed) {
    ordered_json place = ordered_json::array();
    for (const TimeWindow& w : windows)
      place.push_back(window_json(w));
    closed.push_back(std::move(place));
  }
  ordered_json factors = ordered_json::array();
  for (const auto& place_factors : c.factors) {
    ordered_json place = ordered_json::array();
    for (const auto& [window, factor] : place_factors)
      place.push_back({num(window.from_min), num(window.to_min), num(factor)});
    factors.push_back(std::move(place));
  }
  ordered_json no_fly = ordered_json::array();
  for (const NoFlyZone& zone : c.no_fly)
    no_fly.push_back({{"ring", ring_json(zone.ring)}, {"window", window_json(zone.window)}});
  ordered_json clouds = ordered_json::array();
  for (const AppliedCloud& cloud : c.clouds)
    clouds.push_back({{"ring", ring_json(cloud.ring)},
                      {"window", window_json(cloud.window)},
                      {"factor", num(cloud.factor)}});
  ordered_json ledger = ordered_json::array();
  for (const Reservation& r : c.ledger)
    ledger.push_back({r.place, num(r.from_min), num(r.to_min), r.mission, r.uav});
  ordered_json slots = ordered_json::array();
  for (const Slot& slot : c.slots)
    slots.push_back(slot_json(slot));
  ordered_json busy = ordered_json::array();
  for (const auto& line : c.busy) {
    ordered_json uav = ordered_json::array();
    for (const Busy& b : line)
      uav.push_back({num(b.from_min), num(b.to_min), b.mission});
    busy.push_back(std::move(uav));
  }
  return ordered_json{{"format", kCheckpointFormat}, {"map", map_json(c.map)},
                      {"closed", std::move(closed)}, {"factors", std::move(factors)},
                      {"no_fly", std::move(no_fly)}, {"clouds", std::move(clouds)},
                      {"ledger", std::move(ledger)}, {"slots", std::move(slots)},
                      {"busy", std::move(busy)},     {"repair_rounds", c.repair_rounds}}
      .dump();
}

DispatcherCheckpoint read_checkpoint_json(const std::string& text,
                                          const RoutingSettings& settings) {
  try {
    const json j = json::parse(text);
    const int format = j.at("format");
    if (format != kCheckpointFormat)
      throw CheckpointError("a checkpoint of format " + std::to_string(format) +
                            " (this build reads " + std::to_string(kCheckpointFormat) + ")");
    DispatcherCheckpoint c;
    c.map = read_map(j.at("map"));
    c.settings = settings;
    for (const json& place : j.at("closed")) {
      c.closed.emplace_back();
      for (const json& w : place)
        c.closed.back().push_back(read_window(w));
    }
    for (const json& place : j.at("factors")) {
      c.factors.emplace_back();
      for (const json& f : place)
        c.factors.back().push_back({{read_num(f.at(0)), read_num(f.at(1))}, read_num(f.at(2))});
    }
    for (const json& zone : j.at("no_fly"))
      c.no_fly.push_back({read_ring(zone.at("ring")), read_window(zone.at("window"))});
    for (const json& cloud : j.at("clouds"))
      c.clouds.push_back({read_ring(cloud.at("ring")), read_window(cloud.at("window")),
                          read_num(cloud.at("factor"))});
    for (const json& r : j.at("ledger"))
      c.ledger.push_back({r.at(0).get<PlaceIndex>(), read_num(r.at(1)), read_num(r.at(2)),
                          r.at(3).get<MissionIndex>(), r.at(4).get<UavIndex>()});
    for (const json& slot : j.at("slots"))
      c.slots.push_back(read_slot(slot));
    for (const json& uav : j.at("busy")) {
      c.busy.emplace_back();
      for (const json& b : uav)
        c.busy.back().push_back(
            {read_num(b.at(0)), read_num(b.at(1)), b.at(2).get<MissionIndex>()});
    }
    c.repair_rounds = j.at("repair_rounds");
    return c;
  } catch (const json::exception& e) {
    throw CheckpointError(std::string("a malformed checkpoint: ") + e.what());
  }
}

}  // namespace sunroute::io
