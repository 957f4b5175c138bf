#include "server/io/route_request.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "geo/clock.hpp"
#include "geo/geo_error.hpp"
#include "server/io/uav_profile_json.hpp"

namespace sunroute::io {
namespace {

using nlohmann::json;

const std::set<std::string> kFields{
    "from",      "to",         "depart",  "charging",     "charging_model",
    "algorithm", "algorithms", "reserve", "night_flight", "time_step_min",
    "uav",       "payload_kg"};

// Step one: JSON types only.
void check_syntax(const json& body, bool compare) {
  if (!body.is_object()) fail(ErrorCode::wrong_type, "the route request must be a JSON object");
  for (const auto& [key, value] : body.items()) {
    if (!kFields.count(key) || (compare ? key == "algorithm" : key == "algorithms"))
      fail(ErrorCode::unknown_field, "unknown field \"" + key + "\"", "/" + key);
  }
  for (const char* required : {"from", "to", "depart"})
    if (!body.contains(required))
      fail(ErrorCode::missing_field, std::string("\"") + required + "\" is required",
           std::string("/") + required);
  if (compare && !body.contains("algorithms"))
    fail(ErrorCode::missing_field, "\"algorithms\" is required", "/algorithms");
  for (const char* end : {"from", "to"}) {
    const json& value = body.at(end);
    const bool point =
        value.is_array() && value.size() == 2 && value[0].is_number() && value[1].is_number();
    if (!value.is_string() && !point)
      fail(ErrorCode::wrong_type, std::string("\"") + end + "\" is an id or [lon, lat]",
           std::string("/") + end);
  }
  auto expect = [&body](const char* key, bool (json::*is)() const, const char* what) {
    if (body.contains(key) && !(body.at(key).*is)())
      fail(ErrorCode::wrong_type, std::string("\"") + key + "\" must be " + what,
           std::string("/") + key);
  };
  expect("depart", &json::is_string, "an ISO 8601 string");
  expect("charging", &json::is_string, "\"static\" or \"dynamic\"");
  expect("charging_model", &json::is_string, "a string");
  expect("algorithm", &json::is_string, "a string");
  expect("algorithms", &json::is_array, "an array of names");
  expect("reserve", &json::is_number, "a number");
  expect("night_flight", &json::is_boolean, "true or false");
  expect("time_step_min", &json::is_number, "a number");
  expect("payload_kg", &json::is_number, "a number");
  if (body.contains("uav") && !body.at("uav").is_string() && !body.at("uav").is_object())
    fail(ErrorCode::wrong_type, "\"uav\" must be a drone profile's id or a profile object", "/uav");
  if (body.contains("algorithms"))
    for (std::size_t i = 0; i < body.at("algorithms").size(); ++i)
      if (!body.at("algorithms")[i].is_string())
        fail(ErrorCode::wrong_type, "an algorithm name is a string",
             "/algorithms/" + std::to_string(i));
}

std::optional<geo::LonLat> point_of(const json& value, const std::string& pointer) {
  if (value.is_string()) return std::nullopt;
  const geo::LonLat at{value[0].get<double>(), value[1].get<double>()};
  if (!std::isfinite(at.lon) || !std::isfinite(at.lat) || std::abs(at.lon) > 180 ||
      std::abs(at.lat) > 90)
    fail(ErrorCode::invalid_value, "[lon, lat] must be a position on Earth", pointer);
  return at;
}

void check_algorithm(const std::string& name, bool dynamic, const std::string& pointer) {
  const AlgorithmInfo* algorithm = find_algorithm(name);
  if (!algorithm) fail(ErrorCode::unknown_algorithm, "unknown algorithm \"" + name + "\"", pointer);
  if (dynamic ? !algorithm->dynamic_charging : !algorithm->static_charging)
    fail(ErrorCode::invalid_value,
         "algorithm \"" + name + "\" does not work with " +
             (dynamic ? "time-dependent" : "static") + " charging",
         pointer);
}

// 0.05, 10, 0.01, 60: as people write them (six significant digits).
std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// The drone of a route: a stored or built-in profile by id, or one given inline.
UavProfile route_profile(const json& body, const ProfileLookup& profiles) {
  if (!body.contains("uav")) return paper_2022_profile();
  const json& value = body.at("uav");
  if (value.is_object()) return read_uav_profile(value, "/uav", std::string("inline"));
  const std::string id = value.get<std::string>();
  if (id == kPaperProfileId) return paper_2022_profile();
  if (profiles)
    if (auto found = profiles(id)) return *found;
  fail(ErrorCode::invalid_value,
       "no drone profile \"" + id + "\" (GET /api/v1/uav-profiles lists them)", "/uav");
}

}  // namespace

RouteBody read_route_body(const json& body, const geo::GeoMap& map, const RouteLimits& limits,
                          const ProfileLookup& profiles) {
  const bool compare = limits.compare;
  check_syntax(body, compare);
  RouteBody out;
  geo::RouteRequest& request = out.request;
  out.from_point = point_of(body.at("from"), "/from");
  out.to_point = point_of(body.at("to"), "/to");
  request.from = out.from_point ? "@from" : body.at("from").get<std::string>();
  request.to = out.to_point ? "@to" : body.at("to").get<std::string>();
  // A scan, not a set built per request: a few hundred short comparisons, no allocations.
  auto has_id = [&map](const std::string& id) {
    auto same = [&id](const auto& feature) { return feature.id == id; };
    return std::any_of(map.stores.begin(), map.stores.end(), same) ||
           std::any_of(map.places.begin(), map.places.end(), same);
  };
  if (!out.from_point && !has_id(request.from))
    fail(ErrorCode::unknown_place, "no store or place \"" + request.from + "\"", "/from");
  if (!out.to_point && !has_id(request.to))
    fail(ErrorCode::unknown_place, "no landing place \"" + request.to + "\"", "/to");
  if (request.from == request.to)
    fail(ErrorCode::invalid_value, "the route starts where it ends", "/to");
  try {
    request.depart = geo::parse_iso8601(body.at("depart").get<std::string>(), map.time_zone);
  } catch (const geo::GeoError& error) {
    fail(ErrorCode::invalid_value, error.what(), "/depart");
  }
  // 1970 to 2099: the sun model's formulas hold there, and every export can write the times.
  constexpr double kEarliest = 0, kLatest = 4102444800;  // 2100-01-01T00:00:00Z
  if (!(request.depart >= kEarliest && request.depart < kLatest))
    fail(ErrorCode::invalid_value, "depart must be from 1970 to 2099", "/depart");
  const std::string charging = body.value("charging", "static");
  if (charging != "static" && charging != "dynamic")
    fail(ErrorCode::invalid_value, "\"charging\" is static or dynamic", "/charging");
  const bool dynamic = charging == "dynamic";
  request.charging_model = body.value("charging_model", dynamic ? "kaplanis" : "static");
  bool known = false;
  for (std::string_view name : charging_model_names())
    known = known || name == request.charging_model;
  if (!known || (request.charging_model == "static") == dynamic)
    fail(ErrorCode::invalid_value,
         "charging model \"" + request.charging_model + "\" does not go with \"" + charging +
             "\" charging (static: static; dynamic: kaplanis, "
             "solar-position)",
         "/charging_model");
  if (compare) {
    const json& names = body.at("algorithms");
    if (names.empty() || names.size() > 8)
      fail(ErrorCode::invalid_value, "compare 1 to 8 algorithms", "/algorithms");
    for (std::size_t i = 0; i < names.size(); ++i) {
      out.algorithms.push_back(names[i].get<std::string>());
      check_algorithm(out.algorithms.back(), dynamic, "/algorithms/" + std::to_string(i));
    }
  } else {
    request.algorithm = body.value("algorithm", "exact");
    check_algorithm(request.algorithm, dynamic, "/algorithm");
  }
  const UavProfile profile = route_profile(body, profiles);
  const Kg payload = body.value("payload_kg", 0.0);
  if (const auto problem = payload_problem(profile, payload))
    fail(ErrorCode::invalid_value, *problem, "/payload_kg");
  const Energy reserve = body.value("reserve", profile.reserve);
  if (!(reserve >= 0 && reserve < 1))
    fail(ErrorCode::invalid_value, "\"reserve\" is in [0, 1)", "/reserve");
  request.uav = profile.uav(payload, reserve);
  request.uav_profile = profile.id;
  request.uav_name = profile.name;
  request.payload_kg = payload;
  request.night_flight = body.value("night_flight", profile.night_flight);
  request.time_step_min = body.value("time_step_min", 0.1);
  if (!(request.time_step_min >= limits.min_time_step &&
        request.time_step_min <= limits.max_time_step))
    fail(ErrorCode::invalid_value,
         "\"time_step_min\" is from " + number_text(limits.min_time_step) + " to " +
             number_text(limits.max_time_step) + " minutes",
         "/time_step_min");
  return out;
}

geo::GeoMap with_points(const geo::GeoMap& map, const RouteBody& body) {
  if (!body.from_point && !body.to_point) return map;
  geo::GeoMap out = map;
  if (body.from_point) {
    geo::Store start;
    start.id = "@from";
    start.name = "start point";
    start.position = *body.from_point;
    out.stores.push_back(start);
  }
  if (body.to_point) {
    geo::LandingPlace end;
    end.id = "@to";
    end.name = "destination point";
    end.position = *body.to_point;
    out.places.push_back(end);
  }
  return out;
}

}  // namespace sunroute::io
