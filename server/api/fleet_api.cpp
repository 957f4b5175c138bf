#include "server/api/fleet_api.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "geo/clock.hpp"
#include "geo/geo_error.hpp"
#include "server/api/json_body.hpp"
#include "server/io/fleet_json.hpp"

namespace sunroute::api {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::string_view kGeoJson = "application/geo+json";
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string iso(double utc) {
  return geo::format_iso8601_utc(utc);
}

// A time parameter of the query (ISO 8601; local time of the map without an offset).
std::optional<double> time_param(const Call& call, const std::string& name,
                                 const std::string& zone) {
  const std::string text = call.param(name);
  if (text.empty()) return std::nullopt;
  try {
    return geo::parse_iso8601(text, zone);
  } catch (const geo::GeoError& error) {
    fail(ErrorCode::invalid_argument,
         std::string(error.what()) + " (in a query, write + as %2B or use Z)", name);
  }
}

// Where a mission is in its life at `clock` (UTC), from its stored times.
std::string state_at(const db::MissionRecord& m, std::optional<double> clock) {
  if (m.status != "planned" || !m.departure_utc_s) return m.status;
  if (!clock || *clock < *m.departure_utc_s) return "planned";
  if (*clock < *m.delivery_utc_s) return "outbound";
  if (*clock < *m.return_utc_s) return "returning";
  return "completed";
}

ordered_json destination_json(const db::MissionRecord& m) {
  if (m.dest_point) return ordered_json::array({m.dest_point->lon, m.dest_point->lat});
  return m.dest_place_id;
}

ordered_json mission_summary(const db::MissionRecord& m, std::optional<double> clock) {
  ordered_json out{{"id", m.id},
                   {"ref", m.client_ref},
                   {"status", m.status},
                   {"state", state_at(m, clock)},
                   {"to", destination_json(m)},
                   {"release", iso(m.release_utc_s)},
                   {"weight", m.weight}};
  if (!m.fixed_store_id.empty()) out["fixed_store"] = m.fixed_store_id;
  if (m.status == "planned") {
    out["store"] = m.store_id;
    out["uav"] = m.uav_name;
    out["departure"] = iso(*m.departure_utc_s);
    out["delivery"] = iso(*m.delivery_utc_s);
    out["return"] = iso(*m.return_utc_s);
  }
  const json plan = json::parse(m.plan_json);
  if (plan.contains("delay_days")) out["delay_days"] = plan["delay_days"];
  out["reroutes"] = plan.contains("reroutes") ? plan["reroutes"].size() : 0;
  if (plan.contains("reason")) out["reason"] = plan["reason"];
  out["links"] = {{"self", "/api/v1/missions/" + std::to_string(m.id)}};
  return out;
}

// The missions a write touched, read back from the store (what a GET will answer).
ordered_json summaries(db::Database& database, const std::vector<std::int64_t>& ids,
                       std::optional<double> clock) {
  ordered_json out = ordered_json::array();
  for (const std::int64_t id : ids)
    if (const auto stored = database.load_mission(id)) {
      ordered_json summary = mission_summary(stored->mission, clock);
      if (!stored->history.empty()) {
        const db::MissionEvent& last = stored->history.back();
        summary["last_event"] = {{"at", iso(last.at_utc_s)},
                                 {"kind", last.kind},
                                 {"reason", last.reason},
                                 {"detail", last.detail}};
      }
      out.push_back(std::move(summary));
    }
  return out;
}

// A stop list of a stored plan as ground spans in UTC, the destination's two halves joined.
struct Span {
  std::string place;
  double lon = 0, lat = 0;
  double arrive = 0, depart = 0;
  double charge_min = 0;
  double energy_in = 1, energy_out = 1;
};
std::vector<Span> spans_of(const json& plan) {
  std::vector<Span> spans;
  auto add = [&](const json& stop) {
    Span span;
    span.place = stop.at("place");
    span.lon = stop.at("position").at(0);
    span.lat = stop.at("position").at(1);
    span.arrive = geo::parse_iso8601(stop.at("arrive").get<std::string>(), "UTC");
    span.depart = geo::parse_iso8601(stop.at("depart").get<std::string>(), "UTC");
    span.charge_min = stop.at("charge_min");
    span.energy_in = stop.at("energy_in");
    span.energy_out = stop.at("energy_out");
    spans.push_back(span);
  };
  for (const json& stop : plan.at("outbound"))
    add(stop);
  const json& inbound = plan.at("inbound");
  for (std::size_t k = 0; k < inbound.size(); ++k) {
    if (k == 0 && !spans.empty()) {  // the destination: from the delivery to the take-off home
      const double arrive = spans.back().arrive;
      const double energy_in = spans.back().energy_in;
      spans.pop_back();
      add(inbound[k]);
      spans.back().arrive = arrive;
      spans.back().energy_in = energy_in;
      continue;
    }
    add(inbound[k]);
  }
  return spans;
}

// One closure of a request: {"place", "from", "to"[, "arrival"][, "id"]}, times in ISO 8601
// (the map's local time without an offset). Syntax and times; the place is checked by the
// service against the fleet's map.
ClosureSpec read_closure(const json& value, const std::string& where, const std::string& zone) {
  if (!value.is_object())
    fail(ErrorCode::wrong_type,
         "a closure is {\"place\", \"from\", \"to\"[, \"arrival\"][, \"id\"]}", where);
  for (const auto& [key, field] : value.items()) {
    if (key != "place" && key != "from" && key != "to" && key != "arrival" && key != "id")
      fail(ErrorCode::unknown_field, "unknown field \"" + key + "\" (place, from, to, arrival, id)",
           where + "/" + key);
    if (!field.is_string())
      fail(ErrorCode::wrong_type, "\"" + key + "\" is a string", where + "/" + key);
  }
  for (const char* required : {"place", "from", "to"})
    if (!value.contains(required))
      fail(ErrorCode::missing_field, std::string("a closure needs \"") + required + "\"",
           where + "/" + required);
  auto time = [&](const char* key) {
    try {
      return geo::parse_iso8601(value[key].get<std::string>(), zone);
    } catch (const geo::GeoError& error) {
      fail(ErrorCode::invalid_value, error.what(), where + "/" + key);
    }
  };
  ClosureSpec c;
  c.where = where;
  c.id = value.value("id", "");
  c.place = value["place"].get<std::string>();
  c.from_utc_s = time("from");
  c.to_utc_s = time("to");
  if (!(c.to_utc_s > c.from_utc_s))
    fail(ErrorCode::invalid_value, "a closure must end after it starts", where + "/to");
  if (value.contains("arrival")) c.arrival_utc_s = time("arrival");
  return c;
}

ordered_json closure_json(const ClosureSpec& c) {
  return {{"id", c.id},
          {"place", c.place},
          {"from", iso(c.from_utc_s)},
          {"to", iso(c.to_utc_s)},
          {"arrival", iso(c.arrival_utc_s.value_or(c.from_utc_s))}};
}

}  // namespace

FleetApi::FleetApi(db::Database& database, MapLoader maps, FleetConfig config)
    : database_(database),
      maps_(maps),
      service_(database, maps, config),
      simulations_(database, maps, config) {}

void FleetApi::add_routes(const Add& add) {
  using http::verb;
  add(verb::post, "/api/v1/maps/{map}/missions",
      [this](const Call& c) { return post_missions(c); });
  add(verb::get, "/api/v1/maps/{map}/missions", [this](const Call& c) { return list_missions(c); });
  add(verb::get, "/api/v1/missions/{mission}", [this](const Call& c) { return get_mission(c); });
  add(verb::get, "/api/v1/maps/{map}/uavs", [this](const Call& c) { return get_uavs(c); });
  add(verb::get, "/api/v1/maps/{map}/reservations",
      [this](const Call& c) { return get_reservations(c); });
  add(verb::post, "/api/v1/maps/{map}/weather", [this](const Call& c) { return post_weather(c); });
  add(verb::get, "/api/v1/maps/{map}/weather", [this](const Call& c) { return list_weather(c); });
  add(verb::post, "/api/v1/maps/{map}/closures",
      [this](const Call& c) { return post_closures(c); });
  add(verb::get, "/api/v1/maps/{map}/closures", [this](const Call& c) { return list_closures(c); });
  add(verb::post, "/api/v1/maps/{map}/simulations",
      [this](const Call& c) { return post_simulation(c); });
  add(verb::get, "/api/v1/simulations/{simulation}",
      [this](const Call& c) { return get_simulation(c); });
}

Response FleetApi::post_missions(const Call& call) {
  const std::int64_t map_id = call.id("map");
  const auto routing = maps_(map_id);  // 404 first
  const json body = json_body(call);
  // Syntax, then meaning (io::read_missions_body); ids against the map are the fleet's.
  const MissionsRequest request = io::read_missions_body(body, routing->map.time_zone);
  const FleetOutcome outcome = service_.add_missions(map_id, request);
  const ordered_json answer{
      {"clock", iso(outcome.clock_utc_s)},
      {"missions", summaries(database_, outcome.added, outcome.clock_utc_s)},
      {"changed", summaries(database_, outcome.changed, outcome.clock_utc_s)}};
  Response response = json_response(call.request, answer.dump(), http::status::created);
  if (!outcome.added.empty())
    response.set(http::field::location, "/api/v1/missions/" + std::to_string(outcome.added[0]));
  return response;
}

Response FleetApi::list_missions(const Call& call) const {
  const std::int64_t map_id = call.id("map");
  maps_(map_id);
  const std::int64_t limit = call.count("limit", 1000, 10'000);
  const std::int64_t offset = call.count("offset", 0, std::numeric_limits<std::int32_t>::max());
  const auto clock = service_.clock(map_id);
  ordered_json missions = ordered_json::array();
  for (const db::MissionRecord& m : database_.list_missions(map_id, limit, offset))
    missions.push_back(mission_summary(m, clock));
  ordered_json answer{{"clock", clock ? json(iso(*clock)) : json(nullptr)},
                      {"total", database_.count_missions(map_id)},
                      {"offset", offset},
                      {"missions", missions}};
  return json_response(call.request, answer.dump());
}

Response FleetApi::get_mission(const Call& call) const {
  const std::int64_t id = call.id("mission");
  const auto stored = database_.load_mission(id);
  if (!stored) fail(ErrorCode::not_found, "no mission " + std::to_string(id));
  const auto clock = service_.clock(stored->map_id);
  ordered_json answer = mission_summary(stored->mission, clock);
  answer["map"] = stored->map_id;
  answer["clock"] = clock ? json(iso(*clock)) : json(nullptr);
  answer["plan"] = ordered_json::parse(stored->mission.plan_json);
  ordered_json history = ordered_json::array();
  for (const db::MissionEvent& e : stored->history)
    history.push_back({{"seq", e.seq},
                       {"at", iso(e.at_utc_s)},
                       {"kind", e.kind},
                       {"reason", e.reason},
                       {"detail", e.detail}});
  answer["history"] = history;
  answer["links"]["map"] = "/api/v1/maps/" + std::to_string(stored->map_id);
  return json_response(call.request, answer.dump());
}

Response FleetApi::get_uavs(const Call& call) const {
  const std::int64_t map_id = call.id("map");
  const auto routing = maps_(map_id);
  const auto clock = service_.clock(map_id);
  const auto at_param = time_param(call, "at", routing->map.time_zone);
  ordered_json uavs = ordered_json::array();
  const std::optional<double> at = at_param ? at_param : clock;
  std::map<std::string, geo::LonLat> stores;
  for (const geo::Store& store : routing->map.stores)
    stores[store.id] = store.position;
  if (clock && at) {
    // Each UAV: on a mission at `at` (where its plan has it), else idle at home.
    std::map<std::int64_t, db::MissionRecord> busy;
    for (db::MissionRecord& m : database_.active_missions(map_id, *at, *at))
      if (m.uav_index && !busy.count(*m.uav_index)) busy.emplace(*m.uav_index, std::move(m));
    for (const db::UavRecord& uav : database_.fleet_uavs(map_id)) {
      const geo::LonLat home = stores.count(uav.store_id) ? stores[uav.store_id] : geo::LonLat{};
      ordered_json entry{{"id", uav.name}, {"store", uav.store_id}};
      const auto mission = busy.find(uav.uav_index);
      if (mission == busy.end()) {
        entry["state"] = "idle";
        entry["position"] = {home.lon, home.lat};
        entry["place"] = uav.store_id;
        entry["energy"] = 1.0;
        uavs.push_back(std::move(entry));
        continue;
      }
      const json plan = json::parse(mission->second.plan_json);
      const std::vector<Span> spans = spans_of(plan);
      entry["mission"] = mission->second.id;
      entry["mission_ref"] = mission->second.client_ref;
      bool placed = false;
      for (std::size_t k = 0; k < spans.size() && !placed; ++k) {
        const Span& s = spans[k];
        if (s.arrive <= *at && *at < s.depart) {
          const double charging_until = s.arrive + s.charge_min * 60;
          entry["state"] = *at < charging_until ? "charging" : "waiting";
          entry["position"] = {s.lon, s.lat};
          entry["place"] = s.place;
          const double f =
              s.charge_min > 0 ? std::min(1.0, (*at - s.arrive) / (s.charge_min * 60)) : 1.0;
          entry["energy"] = s.energy_in + (s.energy_out - s.energy_in) * f;
          placed = true;
        } else if (k + 1 < spans.size() && s.depart <= *at && *at < spans[k + 1].arrive) {
          const Span& n = spans[k + 1];
          const double f = (*at - s.depart) / std::max(1e-9, n.arrive - s.depart);
          entry["state"] = "flying";
          entry["position"] = {s.lon + (n.lon - s.lon) * f, s.lat + (n.lat - s.lat) * f};
          entry["from"] = s.place;
          entry["to"] = n.place;
          entry["energy"] = s.energy_out + (n.energy_in - s.energy_out) * f;
          placed = true;
        }
      }
      if (!placed) {  // at the very end of its plan: home again
        entry["state"] = "idle";
        entry["position"] = {home.lon, home.lat};
        entry["place"] = uav.store_id;
        entry["energy"] = 1.0;
        entry.erase("mission");
        entry.erase("mission_ref");
      }
      uavs.push_back(std::move(entry));
    }
  }
  ordered_json answer{{"at", at && clock ? json(iso(*at)) : json(nullptr)},
                      {"clock", clock ? json(iso(*clock)) : json(nullptr)},
                      {"uavs", uavs}};
  return json_response(call.request, answer.dump());
}

Response FleetApi::get_reservations(const Call& call) const {
  const std::int64_t map_id = call.id("map");
  const auto routing = maps_(map_id);
  const std::string& zone = routing->map.time_zone;
  const double from = time_param(call, "from", zone).value_or(-kInf);
  const double to = time_param(call, "to", zone).value_or(kInf);
  if (to < from) fail(ErrorCode::invalid_argument, "\"to\" is before \"from\"", "to");
  const std::string place = call.param("place");
  ordered_json list = ordered_json::array();
  for (const db::ReservationRecord& r : database_.reservations(map_id, from, to)) {
    if (!place.empty() && r.place_id != place) continue;
    list.push_back({{"place", r.place_id},
                    {"from", iso(r.from_utc_s)},
                    {"to", iso(r.to_utc_s)},
                    {"mission", r.mission_id},
                    {"mission_ref", r.mission_ref},
                    {"uav", r.uav_name}});
  }
  ordered_json answer{{"from", std::isfinite(from) ? json(iso(from)) : json(nullptr)},
                      {"to", std::isfinite(to) ? json(iso(to)) : json(nullptr)},
                      {"reservations", list}};
  return json_response(call.request, answer.dump());
}

Response FleetApi::post_weather(const Call& call) {
  const std::int64_t map_id = call.id("map");
  const auto routing = maps_(map_id);
  const json body = json_body(call);
  std::vector<geo::WeatherArea> areas = io::read_weather(body, {"", ""}, routing->map.time_zone);
  const FleetOutcome outcome = service_.report_weather(map_id, std::move(areas));
  ordered_json reports = ordered_json::array();
  std::set<std::int64_t> wanted(outcome.reports.begin(), outcome.reports.end());
  for (const db::WeatherRecord& w : database_.weather_reports(map_id)) {
    if (!wanted.count(w.id)) continue;
    ordered_json report{{"id", w.id},
                        {"ref", w.client_ref},
                        {"kind", w.kind},
                        {"from", iso(w.from_utc_s)},
                        {"to", iso(w.to_utc_s)},
                        {"arrival", iso(w.arrival_utc_s)},
                        {"changed", json::parse(w.changed_json)}};
    if (w.factor) report["factor"] = *w.factor;
    reports.push_back(std::move(report));
  }
  const ordered_json answer{
      {"clock", iso(outcome.clock_utc_s)},
      {"reports", reports},
      {"changed", summaries(database_, outcome.changed, outcome.clock_utc_s)}};
  return json_response(call.request, answer.dump());
}

Response FleetApi::list_weather(const Call& call) const {
  const std::int64_t map_id = call.id("map");
  maps_(map_id);
  ordered_json features = ordered_json::array();
  for (const db::WeatherRecord& w : database_.weather_reports(map_id)) {
    geo::WeatherArea area;
    area.id = w.client_ref;
    area.kind = dispatch::weather_kind_from_string(w.kind).value_or(dispatch::WeatherKind::rain);
    area.polygons = w.area;
    area.from = w.from_utc_s;
    area.to = w.to_utc_s;
    area.arrival = w.arrival_utc_s;
    area.factor = w.factor.value_or(1);
    ordered_json feature = io::weather_json(area);
    feature["id"] = w.id;
    feature["properties"]["received"] = iso(static_cast<double>(w.received_utc_s));
    feature["properties"]["changed"] = json::parse(w.changed_json);
    features.push_back(std::move(feature));
  }
  const ordered_json answer{{"type", "FeatureCollection"}, {"features", features}};
  return json_response(call.request, answer.dump(), http::status::ok, kGeoJson);
}

Response FleetApi::post_closures(const Call& call) {
  const std::int64_t map_id = call.id("map");
  const auto routing = maps_(map_id);  // 404 first
  const json body = json_body(call);
  const std::string& zone = routing->map.time_zone;
  // One closure object, or {"closures": [...]}.
  std::vector<ClosureSpec> closures;
  if (body.is_object() && body.contains("closures")) {
    if (body.size() != 1)
      for (const auto& [key, value] : body.items())
        if (key != "closures")
          fail(ErrorCode::unknown_field, "unknown field \"" + key + "\" (closures)", "/" + key);
    if (!body["closures"].is_array())
      fail(ErrorCode::wrong_type, "\"closures\" is an array", "/closures");
    for (std::size_t i = 0; i < body["closures"].size(); ++i)
      closures.push_back(read_closure(body["closures"][i], "/closures/" + std::to_string(i), zone));
  } else {
    closures.push_back(read_closure(body, "", zone));
  }
  const FleetOutcome outcome = service_.report_closures(map_id, closures);  // fills ids, arrivals
  ordered_json list = ordered_json::array();
  for (std::size_t i = 0; i < closures.size(); ++i) {
    ordered_json item = closure_json(closures[i]);
    item["changed"] = outcome.changed_by.at(i);
    list.push_back(std::move(item));
  }
  const ordered_json answer{
      {"clock", iso(outcome.clock_utc_s)},
      {"closures", list},
      {"changed", summaries(database_, outcome.changed, outcome.clock_utc_s)}};
  return json_response(call.request, answer.dump());
}

Response FleetApi::list_closures(const Call& call) {
  const std::int64_t map_id = call.id("map");
  ordered_json list = ordered_json::array();
  for (const ClosureSpec& c : service_.closures(map_id))
    list.push_back(closure_json(c));
  return json_response(call.request, ordered_json{{"closures", list}}.dump());
}

Response FleetApi::post_simulation(const Call& call) {
  const std::int64_t map_id = call.id("map");
  maps_(map_id);
  const json body = json_body(call);
  const std::int64_t id = simulations_.submit(map_id, body);
  const std::string self = "/api/v1/simulations/" + std::to_string(id);
  Response response = json_response(
      call.request,
      ordered_json{{"id", id}, {"map", map_id}, {"state", "queued"}, {"links", {{"self", self}}}}
          .dump(),
      http::status::accepted);
  response.set(http::field::location, self);
  return response;
}

Response FleetApi::get_simulation(const Call& call) const {
  const std::int64_t id = call.id("simulation");
  const std::string format = call.param("f", "json");
  if (format != "json" && format != "geojson" && format != "csv")
    fail(ErrorCode::invalid_argument, "f is json, geojson or csv", "f");
  const auto record = database_.load_simulation(id, true);
  if (!record) fail(ErrorCode::not_found, "no simulation " + std::to_string(id));
  const std::string self = "/api/v1/simulations/" + std::to_string(id);
  if (format != "json") {
    if (record->state != "done")
      fail(ErrorCode::not_found, "simulation " + std::to_string(id) + " is " + record->state +
                                     ": no " + format + " yet (GET " + self +
                                     " says how far it is)");
    Response response =
        json_response(call.request, format == "geojson" ? record->geojson : record->csv,
                      http::status::ok, format == "geojson" ? kGeoJson : "text/csv");
    response.set(http::field::content_disposition,
                 "attachment; filename=\"simulation-" + std::to_string(id) +
                     (format == "geojson" ? ".geojson" : ".csv") + "\"");
    return response;
  }
  ordered_json answer{{"id", record->id},
                      {"map", record->map_id},
                      {"state", record->state},
                      {"created", iso(static_cast<double>(record->created_utc_s))}};
  if (record->started_utc_s) answer["started"] = iso(static_cast<double>(*record->started_utc_s));
  if (record->finished_utc_s)
    answer["finished"] = iso(static_cast<double>(*record->finished_utc_s));
  answer["progress"] =
      ordered_json::parse(record->progress_json.empty() ? "{}" : record->progress_json);
  if (!record->error.empty()) answer["error"] = record->error;
  if (record->state == "done") {
    const ordered_json result = ordered_json::parse(record->result_json);
    answer["settings"] = result["settings"];
    answer["clock"] = result["clock"];
    answer["totals"] = result["totals"];
    answer["missions"] = result["missions"];
  }
  answer["links"] = {{"self", self},
                     {"geojson", self + "?f=geojson"},
                     {"csv", self + "?f=csv"},
                     {"map", "/api/v1/maps/" + std::to_string(record->map_id)}};
  return json_response(call.request, answer.dump());
}

}  // namespace sunroute::api
