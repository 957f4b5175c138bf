#include "server/io/instance_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/constraints.hpp"
#include "core/solar_position.hpp"
#include "core/uav_profile.hpp"
#include "server/io/object_reader.hpp"

namespace sunroute::io {
namespace {

// A number as a person reads it: 1e-308, not 0.000000.
std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

using nlohmann::json;

const json& array_at(ObjectReader& reader, std::string_view key) {
  const json& value = reader.get(key);
  if (!value.is_array())
    fail(ErrorCode::wrong_type,
         "\"" + std::string(key) + "\" must be an array, not " + type_name(value),
         reader.pointer(key));
  return value;
}

// What step 1 produces: the instance with references still as ids.
struct Syntax {
  SolveRequest request;
  std::string source, target;
  std::optional<std::vector<std::string>> path;
  std::optional<double> max_expansions, nop_max, max_paths;
  std::string charging;                       // "static" or "dynamic"
  std::optional<std::string> charging_model;  // a model by name
  // The place ids of instance.blocks and instance.charge_factors, resolved in step 2.
  std::vector<std::string> block_places, factor_places;
  // The drone's payload model (core/uav_profile.hpp): instance.uav is for payload_kg once
  // step 2 has checked it.
  std::optional<double> max_payload_kg, range_at_max_payload_km;
  double payload_kg = 0;
};

// {"from_min": a, "to_min": b} fields of a block, zone or factor object.
TimeWindow read_window(ObjectReader& object) {
  TimeWindow window;
  window.from_min = object.number("from_min");
  window.to_min = object.number("to_min");
  return window;
}

// Fleet dispatch: blocks, no-fly zones and charge factors, each an array of objects.
void read_constraints(ObjectReader& top, Syntax& syntax) {
  Instance& instance = syntax.request.instance;
  if (top.has("blocks")) {
    const json& blocks = array_at(top, "blocks");
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      ObjectReader block(blocks[i], "/blocks/" + std::to_string(i), "a block");
      syntax.block_places.push_back(block.string("place"));
      instance.blocks.push_back({0, read_window(block)});
      block.finish();
    }
  }
  if (top.has("no_fly")) {
    const json& zones = array_at(top, "no_fly");
    for (std::size_t i = 0; i < zones.size(); ++i) {
      const std::string at = "/no_fly/" + std::to_string(i);
      ObjectReader zone(zones[i], at, "a no-fly zone");
      NoFlyZone value;
      const json& ring = array_at(zone, "ring");
      for (std::size_t j = 0; j < ring.size(); ++j) {
        const std::string vertex = at + "/ring/" + std::to_string(j);
        if (!ring[j].is_array() || ring[j].size() != 2)
          fail(ErrorCode::wrong_type,
               "a ring vertex must be an array [x_km, y_km], not " + type_name(ring[j]), vertex);
        value.ring.emplace_back(ObjectReader::as_number(ring[j][0], vertex + "/0"),
                                ObjectReader::as_number(ring[j][1], vertex + "/1"));
        for (int axis = 0; axis < 2; ++axis) {
          const Km km = axis == 0 ? value.ring.back().first : value.ring.back().second;
          if (!coordinate_in_range(km))
            fail(ErrorCode::invalid_value,
                 "coordinates are km of the local frame, within +-40000, not " + number_text(km),
                 vertex + "/" + std::to_string(axis));
        }
      }
      value.window = read_window(zone);
      zone.finish();
      instance.no_fly.push_back(std::move(value));
    }
  }
  if (top.has("charge_factors")) {
    const json& factors = array_at(top, "charge_factors");
    for (std::size_t i = 0; i < factors.size(); ++i) {
      ObjectReader factor(factors[i], "/charge_factors/" + std::to_string(i), "a charge factor");
      syntax.factor_places.push_back(factor.string("place"));
      ChargeFactor value;
      value.window = read_window(factor);
      value.factor = factor.number("factor");
      factor.finish();
      instance.charge_factors.push_back(value);
    }
  }
}

Syntax read_syntax(const json& document) {
  Syntax syntax;
  Instance& instance = syntax.request.instance;
  ObjectReader top(document, "", "the instance");

  if (top.has("uav")) {
    ObjectReader uav(top.get("uav"), "/uav", "\"uav\"");
    instance.uav.max_range_km = uav.number("max_range_km", instance.uav.max_range_km);
    instance.uav.max_flight_min = uav.number("max_flight_min", instance.uav.max_flight_min);
    instance.uav.full_charge_min = uav.number("full_charge_min", instance.uav.full_charge_min);
    instance.uav.reserve = uav.number("reserve", instance.uav.reserve);
    if (uav.has("max_payload_kg")) syntax.max_payload_kg = uav.number("max_payload_kg");
    if (uav.has("range_at_max_payload_km"))
      syntax.range_at_max_payload_km = uav.number("range_at_max_payload_km");
    uav.finish();
  }
  syntax.payload_kg = top.number("payload_kg", 0.0);
  syntax.charging = top.string("charging", "static");
  if (top.has("charging_model")) syntax.charging_model = top.string("charging_model");
  instance.night_flight = top.boolean("night_flight", instance.night_flight);
  instance.time_step_min = top.number("time_step_min", instance.time_step_min);
  instance.start_min = top.number("start_min", instance.start_min);
  instance.start_energy = top.number("start_energy", instance.start_energy);
  instance.monotone = top.boolean("monotone", instance.monotone);
  syntax.request.algorithm = top.string("algorithm", syntax.request.algorithm);
  syntax.source = top.string("source");
  syntax.target = top.string("target");

  const json& nodes = array_at(top, "nodes");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    ObjectReader node(nodes[i], "/nodes/" + std::to_string(i), "a node");
    Place place;
    place.id = node.string("id");
    place.x_km = node.number("x_km");
    place.y_km = node.number("y_km");
    place.rho = node.number("rho");
    if (node.has("name")) node.string("name");  // accepted for readability, not used
    node.finish();
    instance.places.push_back(std::move(place));
  }
  if (top.has("path")) {
    const json& path = array_at(top, "path");
    syntax.path.emplace();
    for (std::size_t i = 0; i < path.size(); ++i)
      syntax.path->push_back(ObjectReader::as_string(path[i], "/path/" + std::to_string(i)));
  }
  if (top.has("site")) {
    ObjectReader site(top.get("site"), "/site", "\"site\"");
    SolarSite value;
    value.latitude_deg = site.number("latitude_deg");
    value.longitude_deg = site.number("longitude_deg");
    value.origin_utc_min = site.number("origin_utc_min");
    value.utc_offset_min = site.number("utc_offset_min");
    site.finish();
    instance.site = value;
  }
  if (top.has("params")) {
    ObjectReader params(top.get("params"), "/params", "\"params\"");
    if (params.has("max_expansions")) syntax.max_expansions = params.number("max_expansions");
    if (params.has("nop_max")) syntax.nop_max = params.number("nop_max");
    if (params.has("max_paths")) syntax.max_paths = params.number("max_paths");
    instance.heuristic.gamma1 = params.number("gamma1", instance.heuristic.gamma1);
    instance.budget.time_limit_ms = params.number("time_limit_ms", instance.budget.time_limit_ms);
    instance.budget.certify = params.boolean("certify", instance.budget.certify);
    params.finish();
  }
  read_constraints(top, syntax);
  top.finish();
  return syntax;
}

void require(bool ok, const std::string& pointer, const std::string& message) {
  if (!ok) fail(ErrorCode::invalid_value, message, pointer);
}

// Step 2: the meaning. Ranges, uniqueness and references.
SolveRequest check_meaning(Syntax syntax) {
  Instance& instance = syntax.request.instance;
  const Uav& uav = instance.uav;
  require(uav.max_range_km > 0, "/uav/max_range_km", "max_range_km must be > 0");
  require(uav.max_flight_min > 0, "/uav/max_flight_min", "max_flight_min must be > 0");
  require(uav.full_charge_min > 0, "/uav/full_charge_min", "full_charge_min must be > 0");
  require(uav.reserve >= 0 && uav.reserve < 1, "/uav/reserve", "reserve must be in [0, 1)");
  if (syntax.max_payload_kg || syntax.range_at_max_payload_km || syntax.payload_kg != 0) {
    // The payload model of a drone profile; the uav's numbers are its empty ones.
    UavProfile profile;
    profile.id = "instance";
    profile.max_range_km = uav.max_range_km;
    profile.max_flight_min = uav.max_flight_min;
    profile.full_charge_min = uav.full_charge_min;
    profile.reserve = uav.reserve;
    profile.max_payload_kg = syntax.max_payload_kg.value_or(0.0);
    profile.range_at_max_payload_km = syntax.range_at_max_payload_km.value_or(uav.max_range_km);
    if (const auto problem = profile_problem(profile))
      fail(ErrorCode::invalid_value, problem->message, "/uav/" + problem->field);
    if (const auto problem = payload_problem(profile, syntax.payload_kg))
      fail(ErrorCode::invalid_value, *problem, "/payload_kg");
    instance.uav = profile.uav(syntax.payload_kg);
  }
  // Beyond about 19 years the clock's doubles are too coarse for a 0.1-minute step.
  require(instance.start_min >= 0 && instance.start_min <= 1e7, "/start_min",
          "start_min must be in [0, 10,000,000] minutes");
  require(syntax.charging == "static" || syntax.charging == "dynamic", "/charging",
          "charging must be \"static\" or \"dynamic\", not \"" + syntax.charging + "\"");
  const bool dynamic = syntax.charging == "dynamic";
  instance.charging_model = syntax.charging_model.value_or(dynamic ? "kaplanis" : "static");
  const auto& models = charging_model_names();
  require(std::find(models.begin(), models.end(), instance.charging_model) != models.end(),
          "/charging_model", "unknown charging model \"" + instance.charging_model + "\"");
  require(dynamic == (instance.charging_model != "static"), "/charging_model",
          "charging model \"" + instance.charging_model + "\" does not fit charging \"" +
              syntax.charging + "\"");
  // A site is checked whenever it is given (only solar-position uses it), and that model needs
  // one. The ranges are the core's (solar_site_problem), so the reader and the model agree.
  const auto site_problem = instance.site ? solar_site_problem(*instance.site) : std::nullopt;
  if (site_problem)
    fail(ErrorCode::invalid_value, site_problem->message, "/site/" + site_problem->field);
  if (instance.charging_model == "solar-position" && !instance.site)
    fail(ErrorCode::missing_field,
         "charging model \"solar-position\" needs \"site\": {\"latitude_deg\", "
         "\"longitude_deg\", \"origin_utc_min\", \"utc_offset_min\"}",
         "/site");
  // The smallest step the solver honours (core/model.hpp says why).
  require(instance.time_step_min >= kMinTimeStepMin && instance.time_step_min <= kMaxTimeStepMin,
          "/time_step_min", "time_step_min must be in [0.001, 10] minutes");
  const AlgorithmInfo* algorithm = find_algorithm(syntax.request.algorithm);
  if (!algorithm) {
    std::string known;
    for (const AlgorithmInfo& info : algorithms())
      known += (known.empty() ? "" : ", ") + std::string(info.name);
    fail(ErrorCode::unknown_algorithm,
         "unknown algorithm \"" + syntax.request.algorithm + "\"; known: " + known, "/algorithm");
  }
  // Charge factors make a static rate depend on time: the algorithms of Section 4 (goa) cannot
  // use it, those of Section 5 can (make_charging_model wraps the same factors).
  const bool factored = std::any_of(
      instance.charge_factors.begin(), instance.charge_factors.end(),
      [](const ChargeFactor& f) { return f.factor != 1 && f.window.to_min > f.window.from_min; });
  require(dynamic || factored ? algorithm->dynamic_charging : algorithm->static_charging,
          "/algorithm",
          std::string(algorithm->name) + " does not work with " +
              (dynamic || !factored ? syntax.charging + " charging"
                                    : "static charging under charge_factors (the rate then "
                                      "depends on time)"));
  auto whole = [](std::optional<double> value, const std::string& pointer, double fallback) {
    if (!value) return fallback;
    require(*value >= 1 && std::floor(*value) == *value && *value <= 1e15, pointer,
            "must be a whole number >= 1");
    return *value;
  };
  instance.budget.max_expansions =
      static_cast<std::uint64_t>(whole(syntax.max_expansions, "/params/max_expansions",
                                       static_cast<double>(instance.budget.max_expansions)));
  instance.heuristic.nop_max = static_cast<std::uint32_t>(
      whole(syntax.nop_max, "/params/nop_max", instance.heuristic.nop_max));
  instance.heuristic.max_paths = static_cast<std::uint64_t>(whole(
      syntax.max_paths, "/params/max_paths", static_cast<double>(instance.heuristic.max_paths)));
  require(instance.heuristic.nop_max <= 100000, "/params/nop_max", "nop_max must be <= 100000");
  require(instance.heuristic.gamma1 >= 0 && instance.heuristic.gamma1 <= 1, "/params/gamma1",
          "gamma1 must be in [0, 1] (gamma2 = 1 - gamma1)");
  require(instance.budget.time_limit_ms > 0, "/params/time_limit_ms", "time_limit_ms must be > 0");

  require(!instance.places.empty(), "/nodes", "nodes must not be empty");
  require(instance.places.size() < std::numeric_limits<PlaceIndex>::max(), "/nodes",
          "too many nodes");
  std::unordered_map<std::string, PlaceIndex> index;
  for (std::size_t i = 0; i < instance.places.size(); ++i) {
    const Place& place = instance.places[i];
    const std::string at = "/nodes/" + std::to_string(i);
    require(!place.id.empty(), at + "/id", "id must not be empty");
    // The smallest rho the solvers honour (core/model.hpp says why).
    for (const auto& [field, km] : {std::pair{"/x_km", place.x_km}, std::pair{"/y_km", place.y_km}})
      require(coordinate_in_range(km), at + field,
              "coordinates are km of the local frame, within +-40000, not " + number_text(km));
    require(rho_in_range(place.rho), at + "/rho",
            "rho of " + place.id + " must be in " + kRhoRange + ", not " + number_text(place.rho));
    if (!index.emplace(place.id, static_cast<PlaceIndex>(i)).second)
      fail(ErrorCode::duplicate_id,
           "duplicate id \"" + place.id + "\" (also /nodes/" + std::to_string(index.at(place.id)) +
               ")",
           at + "/id");
  }
  auto lookup = [&](const std::string& id, const std::string& pointer) {
    const auto found = index.find(id);
    if (found == index.end())
      fail(ErrorCode::unknown_place, "no node has the id \"" + id + "\"", pointer);
    return found->second;
  };
  instance.source = lookup(syntax.source, "/source");
  instance.target = lookup(syntax.target, "/target");
  require(instance.source != instance.target, "/target", "source and target are the same place");
  if (syntax.path) {
    const auto& ids = *syntax.path;
    require(ids.size() >= 2, "/path", "a path needs at least the source and the target");
    std::vector<PlaceIndex> path;
    for (std::size_t i = 0; i < ids.size(); ++i)
      path.push_back(lookup(ids[i], "/path/" + std::to_string(i)));
    require(path.front() == instance.source, "/path/0", "the path must start at the source");
    require(path.back() == instance.target, "/path/" + std::to_string(ids.size() - 1),
            "the path must end at the target");
    instance.path = std::move(path);
  }
  for (std::size_t i = 0; i < syntax.block_places.size(); ++i)
    instance.blocks[i].place =
        lookup(syntax.block_places[i], "/blocks/" + std::to_string(i) + "/place");
  for (std::size_t i = 0; i < syntax.factor_places.size(); ++i)
    instance.charge_factors[i].place =
        lookup(syntax.factor_places[i], "/charge_factors/" + std::to_string(i) + "/place");
  // Ranges of the start battery and the constraints: the core's own check, so that reader and
  // solvers agree; its field is a JSON pointer into this format.
  if (const auto problem = constraint_problem(instance))
    fail(ErrorCode::invalid_value, problem->message, problem->field);
  return std::move(syntax.request);
}

}  // namespace

namespace {

// A JSON pointer token (RFC 6901): '~' and '/' escaped.
std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// Where the parser is, for the pointer of a duplicate key: one frame per open object or array.
class KeyChecker {
 public:
  bool operator()(int, json::parse_event_t event, json& parsed) {
    using Event = json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        frames_.push_back({event == Event::array_start, 0, child_token(), "", {}});
        break;
      case Event::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        // RFC 8259 leaves duplicate names to the reader; taking the last silently would plan
        // from another place than the one a client thinks it sent.
        if (!frame.keys.insert(frame.key).second)
          fail(ErrorCode::invalid_json, "duplicate key \"" + frame.key + "\"",
               path() + "/" + pointer_token(frame.key));
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        next_element();
        break;
      case Event::value:
        next_element();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    std::size_t index;  // of the next element, in an array
    std::string token;  // how the parent reaches this one
    std::string key;    // the last key, in an object
    std::set<std::string> keys;
  };
  std::string child_token() const {
    if (frames_.empty()) return "";
    const Frame& parent = frames_.back();
    return parent.array ? std::to_string(parent.index) : pointer_token(parent.key);
  }
  void next_element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string path() const {
    std::string out;
    for (std::size_t i = 1; i < frames_.size(); ++i)
      out += "/" + frames_[i].token;
    return out;
  }
  std::vector<Frame> frames_;
};

}  // namespace

json parse_json(std::string_view text) {
  try {
    return json::parse(text, KeyChecker{});
  } catch (const json::exception& error) {
    // nlohmann's messages carry the byte offset ("at line 1, column 7").
    std::string message = error.what();
    if (const auto cut = message.find("] "); cut != std::string::npos) message.erase(0, cut + 2);
    fail(ErrorCode::invalid_json, "not valid JSON: " + message);
  }
}

SolveRequest read_solve_request(const json& document) {
  return check_meaning(read_syntax(document));
}

nlohmann::ordered_json write_instance(const SolveRequest& request) {
  using ordered = nlohmann::ordered_json;
  const Instance& instance = request.instance;
  auto id = [&](PlaceIndex place) { return instance.places[place].id; };
  ordered nodes = ordered::array();
  for (const Place& place : instance.places)
    nodes.push_back(
        {{"id", place.id}, {"x_km", place.x_km}, {"y_km", place.y_km}, {"rho", place.rho}});
  ordered result = {{"uav",
                     {{"max_range_km", instance.uav.max_range_km},
                      {"max_flight_min", instance.uav.max_flight_min},
                      {"full_charge_min", instance.uav.full_charge_min},
                      {"reserve", instance.uav.reserve}}},
                    {"charging", instance.charging_model == "static" ? "static" : "dynamic"},
                    {"charging_model", instance.charging_model},
                    {"start_min", instance.start_min},
                    {"start_energy", instance.start_energy},
                    {"night_flight", instance.night_flight},
                    {"time_step_min", instance.time_step_min},
                    {"monotone", instance.monotone},
                    {"algorithm", request.algorithm},
                    {"source", id(instance.source)},
                    {"target", id(instance.target)},
                    {"nodes", std::move(nodes)}};
  if (instance.site)
    result["site"] = {{"latitude_deg", instance.site->latitude_deg},
                      {"longitude_deg", instance.site->longitude_deg},
                      {"origin_utc_min", instance.site->origin_utc_min},
                      {"utc_offset_min", instance.site->utc_offset_min}};
  if (instance.path) {
    ordered path = ordered::array();
    for (const PlaceIndex place : *instance.path)
      path.push_back(id(place));
    result["path"] = std::move(path);
  }
  result["params"] = {{"max_expansions", instance.budget.max_expansions},
                      {"time_limit_ms", instance.budget.time_limit_ms},
                      {"certify", instance.budget.certify},
                      {"gamma1", instance.heuristic.gamma1},
                      {"nop_max", instance.heuristic.nop_max},
                      {"max_paths", instance.heuristic.max_paths}};
  if (!instance.blocks.empty()) {
    ordered blocks = ordered::array();
    for (const PlaceBlock& block : instance.blocks)
      blocks.push_back({{"place", id(block.place)},
                        {"from_min", block.window.from_min},
                        {"to_min", block.window.to_min}});
    result["blocks"] = std::move(blocks);
  }
  if (!instance.no_fly.empty()) {
    ordered zones = ordered::array();
    for (const NoFlyZone& zone : instance.no_fly) {
      ordered ring = ordered::array();
      for (const auto& [x, y] : zone.ring)
        ring.push_back({x, y});
      zones.push_back({{"ring", std::move(ring)},
                       {"from_min", zone.window.from_min},
                       {"to_min", zone.window.to_min}});
    }
    result["no_fly"] = std::move(zones);
  }
  if (!instance.charge_factors.empty()) {
    ordered factors = ordered::array();
    for (const ChargeFactor& factor : instance.charge_factors)
      factors.push_back({{"place", id(factor.place)},
                         {"from_min", factor.window.from_min},
                         {"to_min", factor.window.to_min},
                         {"factor", factor.factor}});
    result["charge_factors"] = std::move(factors);
  }
  return result;
}

nlohmann::ordered_json write_plan(const Instance& instance, const Plan& plan,
                                  std::string_view algorithm, double runtime_ms) {
  using ordered = nlohmann::ordered_json;
  ordered result = {{"status", to_string(plan.status)},   {"algorithm", algorithm},
                    {"total_min", plan.total_min},        {"flight_min", plan.flight_min},
                    {"charge_min", plan.charge_min},      {"wait_min", plan.wait_min},
                    {"distance_km", plan.distance_km},    {"runtime_ms", runtime_ms},
                    {"expansions", plan.stats.expansions}};
  if (!plan.reason.empty()) result["reason"] = plan.reason;
  if (plan.stats.lower_bound_min && plan.status == Status::ok) {
    result["lower_bound_min"] = *plan.stats.lower_bound_min;
    result["optimality_gap_min"] = std::max(0.0, plan.total_min - *plan.stats.lower_bound_min);
    result["time_step_min"] = plan.stats.time_step_min.value_or(0.0);
  }
  ordered path = ordered::array(), stops = ordered::array();
  for (const Stop& stop : plan.stops) {
    const std::string& id = instance.places[stop.place].id;
    path.push_back(id);
    stops.push_back({{"id", id},
                     {"arrive_min", stop.arrive_min},
                     {"depart_min", stop.depart_min},
                     {"charge_min", stop.charge_min},
                     {"wait_min", stop.wait_min},
                     {"energy_in", stop.energy_in},
                     {"energy_out", stop.energy_out}});
  }
  result["path"] = std::move(path);
  result["stops"] = std::move(stops);
  return result;
}

nlohmann::ordered_json write_error(const Error& error) {
  return {{"code", error.info().name}, {"message", error.what()}, {"pointer", error.pointer()}};
}

}  // namespace sunroute::io
