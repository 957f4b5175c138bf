// Reading instances: every kind of bad input gets its own error code and a JSON pointer to the
// bad value; good input becomes the instance the core expects.
#include <catch2/catch.hpp>

#include "core/algorithms/registry.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/solve.hpp"

namespace sunroute::test {
namespace {

using nlohmann::json;

json valid_instance() {
  return json::parse(R"({
    "uav": {"max_range_km": 1.5, "max_flight_min": 25, "full_charge_min": 234.99, "reserve": 0},
    "charging": "static", "start_min": 0, "monotone": false, "algorithm": "exact",
    "source": "S", "target": "D",
    "nodes": [{"id": "S", "x_km": 0, "y_km": 3.5, "rho": 0.8},
              {"id": "L1", "x_km": 1.2, "y_km": 3.9, "rho": 0.4},
              {"id": "D", "x_km": 2.0, "y_km": 3.5, "rho": 0.5}]})");
}

// The error that reading `document` raises, as {code, pointer}.
std::pair<std::string, std::string> error_of(const json& document) {
  try {
    io::read_solve_request(document);
  } catch (const Error& error) {
    return {std::string(error.info().name), error.pointer()};
  }
  return {"no error", ""};
}

std::pair<std::string, std::string> error_of_text(const std::string& text) {
  try {
    io::read_solve_request(io::parse_json(text));
  } catch (const Error& error) {
    return {std::string(error.info().name), error.pointer()};
  }
  return {"no error", ""};
}

using Failure = std::pair<std::string, std::string>;

}  // namespace

TEST_CASE("a valid instance is read into the core's model", "[json]") {
  const io::SolveRequest request = io::read_solve_request(valid_instance());
  const Instance& instance = request.instance;
  REQUIRE(request.algorithm == "exact");
  REQUIRE(instance.places.size() == 3);
  CHECK(instance.places[instance.source].id == "S");
  CHECK(instance.places[instance.target].id == "D");
  CHECK(instance.places[1].rho == Approx(0.4));
  CHECK(instance.uav.full_charge_min == Approx(234.99));
  CHECK_FALSE(instance.monotone);
  CHECK_FALSE(instance.path.has_value());
}

TEST_CASE("optional fields take the paper's documented defaults", "[json]") {
  json document = valid_instance();
  document.erase("uav");
  document.erase("charging");
  document.erase("start_min");
  document.erase("monotone");
  document.erase("algorithm");
  const io::SolveRequest request = io::read_solve_request(document);
  CHECK(request.algorithm == "exact");
  CHECK(request.instance.uav.max_range_km == 1.5);
  CHECK(request.instance.uav.max_flight_min == 25);
  CHECK(request.instance.uav.full_charge_min == 234.99);
  CHECK(request.instance.uav.reserve == 0);
  CHECK(request.instance.start_min == 0);
}

TEST_CASE("a path and params are read and checked", "[json]") {
  json document = valid_instance();
  document["path"] = {"S", "L1", "D"};
  document["params"] = {{"max_expansions", 1000}, {"time_limit_ms", 50}};
  const Instance instance = io::read_solve_request(document).instance;
  REQUIRE(instance.path.has_value());
  CHECK(*instance.path == std::vector<PlaceIndex>{0, 1, 2});
  CHECK(instance.budget.max_expansions == 1000);
  CHECK(instance.budget.time_limit_ms == 50);
  CHECK(instance.budget.certify);  // the default
  document["params"]["certify"] = false;
  CHECK_FALSE(io::read_solve_request(document).instance.budget.certify);
  document["params"]["certify"] = 1;
  CHECK(error_of(document) == Failure{"wrong_type", "/params/certify"});
  document["params"].erase("certify");

  document["path"] = {"L1", "D"};
  CHECK(error_of(document) == Failure{"invalid_value", "/path/0"});
  document["path"] = {"S", "X", "D"};
  CHECK(error_of(document) == Failure{"unknown_place", "/path/1"});
  document["path"] = {"S", "L1"};
  CHECK(error_of(document) == Failure{"invalid_value", "/path/1"});
  document["path"] = {"S", "L1", "D"};
  document["params"]["max_expansions"] = 0;
  CHECK(error_of(document) == Failure{"invalid_value", "/params/max_expansions"});
  document["params"]["max_expansions"] = 2.5;
  CHECK(error_of(document) == Failure{"invalid_value", "/params/max_expansions"});
}

TEST_CASE("an instance's payload scales the drone's range and keeps its speed", "[json]") {
  json document = json::parse(R"({"source": "S", "target": "D",
    "uav": {"max_range_km": 3, "max_flight_min": 50, "max_payload_kg": 2,
            "range_at_max_payload_km": 2},
    "payload_kg": 1,
    "nodes": [{"id": "S", "x_km": 0, "y_km": 0, "rho": 1},
              {"id": "D", "x_km": 2.4, "y_km": 0, "rho": 1}]})");
  const Uav uav = io::read_solve_request(document).instance.uav;
  CHECK(uav.max_range_km == Approx(2.5));
  CHECK(uav.max_flight_min == Approx(2.5 / 0.06));
  // Without payload fields the uav is read as it is, bit for bit.
  document["uav"].erase("max_payload_kg");
  document["uav"].erase("range_at_max_payload_km");
  document.erase("payload_kg");
  CHECK(io::read_solve_request(document).instance.uav.max_range_km == 3.0);
  document["payload_kg"] = 0.5;
  CHECK(error_of(document) == Failure{"invalid_value", "/payload_kg"});  // no payload modelled
  document["uav"]["max_payload_kg"] = 2;
  document["uav"]["range_at_max_payload_km"] = 4;
  CHECK(error_of(document) == Failure{"invalid_value", "/uav/range_at_max_payload_km"});
  document["uav"]["range_at_max_payload_km"] = 2;
  document["payload_kg"] = -1;
  CHECK(error_of(document) == Failure{"invalid_value", "/payload_kg"});
  document["payload_kg"] = "one";
  CHECK(error_of(document) == Failure{"wrong_type", "/payload_kg"});
}

TEST_CASE("text that is not JSON is rejected as invalid_json", "[json][errors]") {
  CHECK(error_of_text("{\"source\": ") == Failure{"invalid_json", ""});
  CHECK(error_of_text("not json") == Failure{"invalid_json", ""});
  CHECK(error_of_text("") == Failure{"invalid_json", ""});
  // JSON has no NaN or infinity; literals and overflowing numbers are syntax errors.
  CHECK(error_of_text(R"({"start_min": NaN})") == Failure{"invalid_json", ""});
  CHECK(error_of_text(R"({"start_min": Infinity})") == Failure{"invalid_json", ""});
  std::string overflow = valid_instance().dump();
  overflow.replace(overflow.find("234.99"), 6, "1e400");
  CHECK(error_of_text(overflow) == Failure{"invalid_json", ""});
}

TEST_CASE("a duplicate key is refused with its pointer, at any depth", "[json][errors]") {
  // The last one silently winning would plan from another place than the client meant.
  CHECK(error_of_text(R"({"source": "S", "target": "D", "source": "L1"})") ==
        Failure{"invalid_json", "/source"});
  std::string nested = valid_instance().dump();
  nested.replace(nested.find("\"rho\":0.5"), 9, "\"rho\":0.5,\"rho\":0.9");
  CHECK(error_of_text(nested) == Failure{"invalid_json", "/nodes/2/rho"});
  CHECK(error_of_text(R"({"a/b~": {"x": [1, {"k": 1, "k": 2}]}})") ==
        Failure{"invalid_json", "/a~1b~0/x/1/k"});
  // The same key in sibling objects is no duplicate, and valid input still reads.
  CHECK(error_of_text(R"([{"k": 1}, {"k": 2}])").first != "invalid_json");
  CHECK(error_of_text(valid_instance().dump()) == Failure{"no error", ""});
}

TEST_CASE("each bad field gives its code and pointer", "[json][errors]") {
  json document = valid_instance();
  SECTION("missing fields") {
    document.erase("source");
    CHECK(error_of(document) == Failure{"missing_field", "/source"});
  }
  SECTION("missing node field") {
    document["nodes"][1].erase("rho");
    CHECK(error_of(document) == Failure{"missing_field", "/nodes/1/rho"});
  }
  SECTION("wrong types") {
    document["nodes"][2]["x_km"] = "2.0";
    CHECK(error_of(document) == Failure{"wrong_type", "/nodes/2/x_km"});
  }
  SECTION("coordinates beyond the local frame") {
    // Fuzz finding F5: x_km 2.5e98 overflowed the graph's int64 cell index (undefined
    // behaviour); coordinates are km of a local frame, no wider than the Earth.
    document["nodes"][2]["x_km"] = 2.5e98;
    CHECK(error_of(document) == Failure{"invalid_value", "/nodes/2/x_km"});
    document["nodes"][2]["x_km"] = 2.0;
    document["nodes"][1]["y_km"] = -40001;
    CHECK(error_of(document) == Failure{"invalid_value", "/nodes/1/y_km"});
    document["nodes"][1]["y_km"] = -40000;
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("the document is not an object") {
    CHECK(error_of(json::array()) == Failure{"wrong_type", ""});
  }
  SECTION("nodes is not an array") {
    document["nodes"] = json::object();
    CHECK(error_of(document) == Failure{"wrong_type", "/nodes"});
  }
  SECTION("monotone is not a boolean") {
    document["monotone"] = 1;
    CHECK(error_of(document) == Failure{"wrong_type", "/monotone"});
  }
  SECTION("unknown fields are caught, not ignored") {
    document["nodes"][0]["rh0"] = 0.5;
    CHECK(error_of(document) == Failure{"unknown_field", "/nodes/0/rh0"});
    document["nodes"][0].erase("rh0");
    document["uav"]["speed"] = 1;
    CHECK(error_of(document) == Failure{"unknown_field", "/uav/speed"});
  }
  SECTION("unknown source or target") {
    document["source"] = "nowhere";
    CHECK(error_of(document) == Failure{"unknown_place", "/source"});
    document["source"] = "S";
    document["target"] = "nowhere";
    CHECK(error_of(document) == Failure{"unknown_place", "/target"});
  }
  SECTION("source equals target") {
    document["target"] = "S";
    CHECK(error_of(document) == Failure{"invalid_value", "/target"});
  }
  SECTION("duplicate ids point at the second one") {
    document["nodes"][2]["id"] = "L1";
    CHECK(error_of(document) == Failure{"duplicate_id", "/nodes/2/id"});
  }
  SECTION("rho <= 0 or > 1") {
    document["nodes"][1]["rho"] = 0;
    CHECK(error_of(document) == Failure{"invalid_value", "/nodes/1/rho"});
    document["nodes"][1]["rho"] = -0.2;
    CHECK(error_of(document) == Failure{"invalid_value", "/nodes/1/rho"});
    document["nodes"][1]["rho"] = 1.01;
    CHECK(error_of(document) == Failure{"invalid_value", "/nodes/1/rho"});
    document["nodes"][1]["rho"] = 1.0;
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("rho below the floor the solvers honour (issue 14: 1e-308 was a 500, 1e-12 3.4 GB)") {
    for (const double rho : {1e-308, 1e-12, 0.009999}) {
      document["nodes"][1]["rho"] = rho;
      CHECK(error_of(document) == Failure{"invalid_value", "/nodes/1/rho"});
    }
    document["nodes"][1]["rho"] = kMinRho;
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("non-positive range, flight time or charge time") {
    document["uav"]["max_range_km"] = 0;
    CHECK(error_of(document) == Failure{"invalid_value", "/uav/max_range_km"});
    document["uav"]["max_range_km"] = -1.5;
    CHECK(error_of(document) == Failure{"invalid_value", "/uav/max_range_km"});
    document["uav"]["max_range_km"] = 1.5;
    document["uav"]["max_flight_min"] = 0;
    CHECK(error_of(document) == Failure{"invalid_value", "/uav/max_flight_min"});
    document["uav"]["max_flight_min"] = 25;
    document["uav"]["full_charge_min"] = -3;
    CHECK(error_of(document) == Failure{"invalid_value", "/uav/full_charge_min"});
  }
  SECTION("reserve outside [0, 1)") {
    document["uav"]["reserve"] = 1;
    CHECK(error_of(document) == Failure{"invalid_value", "/uav/reserve"});
    document["uav"]["reserve"] = -0.1;
    CHECK(error_of(document) == Failure{"invalid_value", "/uav/reserve"});
  }
  SECTION("unknown algorithm and charging mode") {
    document["algorithm"] = "astar";
    CHECK(error_of(document) == Failure{"unknown_algorithm", "/algorithm"});
    document["algorithm"] = "exact";
    document["charging"] = "nuclear";
    CHECK(error_of(document) == Failure{"invalid_value", "/charging"});
  }
  SECTION("empty nodes and empty ids") {
    document["nodes"][0]["id"] = "";
    CHECK(error_of(document) == Failure{"invalid_value", "/nodes/0/id"});
    document["nodes"] = json::array();
    CHECK(error_of(document) == Failure{"invalid_value", "/nodes"});
  }
}

TEST_CASE("the error object has code, message and pointer", "[json][errors]") {
  const Error error(ErrorCode::duplicate_id, "duplicate id \"L1\"", "/nodes/2/id");
  const auto object = io::write_error(error);
  CHECK(object.at("code") == "duplicate_id");
  CHECK(object.at("message") == "duplicate id \"L1\"");
  CHECK(object.at("pointer") == "/nodes/2/id");
}

TEST_CASE("dynamic charging fields are read and checked", "[json][dynamic]") {
  json document = valid_instance();
  document["charging"] = "dynamic";
  document["night_flight"] = true;
  document["time_step_min"] = 0.05;
  document["params"] = {{"gamma1", 0.3}, {"nop_max", 5}};
  const Instance instance = io::read_solve_request(document).instance;
  CHECK(instance.charging_model == "kaplanis");  // "dynamic" selects the paper's model
  CHECK(instance.night_flight);
  CHECK(instance.time_step_min == 0.05);
  CHECK(instance.heuristic.gamma1 == 0.3);
  CHECK(instance.heuristic.nop_max == 5);

  document["charging_model"] = "kaplanis";
  CHECK(error_of(document) == Failure{"no error", ""});
  document["charging_model"] = "sunny";
  CHECK(error_of(document) == Failure{"invalid_value", "/charging_model"});
  document["charging_model"] = "static";  // a static model under dynamic charging
  CHECK(error_of(document) == Failure{"invalid_value", "/charging_model"});
  document.erase("charging_model");
  document["charging"] = "solar";
  CHECK(error_of(document) == Failure{"invalid_value", "/charging"});
  document["charging"] = "dynamic";
  document["algorithm"] = "goa";  // a static-only algorithm
  CHECK(error_of(document) == Failure{"invalid_value", "/algorithm"});
  document["algorithm"] = "heuristic";
  CHECK(error_of(document) == Failure{"no error", ""});
  document["charging"] = "static";  // and a dynamic-only one under static charging
  CHECK(error_of(document) == Failure{"invalid_value", "/algorithm"});
  document["charging"] = "dynamic";
  document["time_step_min"] = 0;
  CHECK(error_of(document) == Failure{"invalid_value", "/time_step_min"});
  // Below the smallest step the solver honours (issue 14: 1e-9 ran for minutes at 7.7 GB).
  document["time_step_min"] = 1e-9;
  CHECK(error_of(document) == Failure{"invalid_value", "/time_step_min"});
  document["time_step_min"] = kMinTimeStepMin;
  CHECK(error_of(document) == Failure{"no error", ""});
  document["time_step_min"] = 0.1;
  document["params"]["gamma1"] = 1.5;
  CHECK(error_of(document) == Failure{"invalid_value", "/params/gamma1"});
  document["params"]["gamma1"] = 0.5;
  document["params"]["nop_max"] = 0;
  CHECK(error_of(document) == Failure{"invalid_value", "/params/nop_max"});
  document["params"]["nop_max"] = 3;
  document["night_flight"] = "yes";
  CHECK(error_of(document) == Failure{"wrong_type", "/night_flight"});
}

TEST_CASE("a dynamic exact result carries its lower bound and gap", "[json][dynamic]") {
  json document = json::parse(R"({"charging": "dynamic", "source": "1", "target": "4",
    "nodes": [{"id": "1", "x_km": 0, "y_km": 0, "rho": 1}, {"id": "2", "x_km": 1, "y_km": 0, "rho": 0.6},
              {"id": "3", "x_km": 1.6, "y_km": 0, "rho": 0.9}, {"id": "4", "x_km": 2.8, "y_km": 0, "rho": 1}]})");
  const io::SolveRequest request = io::read_solve_request(document);
  const Plan plan = solve(request.instance, "exact");
  const auto result = io::write_plan(request.instance, plan, "exact", 1.0);
  CHECK(result.at("status") == "ok");
  CHECK(result.at("lower_bound_min").get<double>() <= result.at("total_min").get<double>());
  CHECK(result.at("optimality_gap_min").get<double>() ==
        Approx(result.at("total_min").get<double>() - result.at("lower_bound_min").get<double>()));
  // The sun ladder answers the Kaplanis sun in continuous time: no step (0), no gap.
  CHECK(result.at("time_step_min") == 0);
  CHECK(result.at("optimality_gap_min") == 0);
  CHECK(result.at("stops")[1].contains("wait_min"));
  CHECK(result.contains("wait_min"));
}

TEST_CASE("a site is read and checked for the solar-position model", "[json][solar]") {
  // Phoenix, AZ (MST, UTC-7), clock minute 0 = 2026-06-21 06:00 MST = 13:00 UTC: 20,625 days
  // after 1970-01-01, so origin_utc_min = 20625 * 1440 + 780 = 29,700,780.
  json document = valid_instance();
  document["charging"] = "dynamic";
  document["charging_model"] = "solar-position";
  document["site"] = {{"latitude_deg", 33.4484},
                      {"longitude_deg", -112.074},
                      {"origin_utc_min", 29700780},
                      {"utc_offset_min", -420}};
  const Instance instance = io::read_solve_request(document).instance;
  CHECK(instance.charging_model == "solar-position");
  REQUIRE(instance.site.has_value());
  CHECK(instance.site->latitude_deg == 33.4484);
  CHECK(instance.site->longitude_deg == -112.074);
  CHECK(instance.site->origin_utc_min == 29700780);
  CHECK(instance.site->utc_offset_min == -420);

  SECTION("the model needs a site") {
    document.erase("site");
    CHECK(error_of(document) == Failure{"missing_field", "/site"});
  }
  SECTION("other models accept a site and ignore it") {
    document["charging_model"] = "kaplanis";
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("every field is required, a number, and known") {
    document["site"].erase("utc_offset_min");
    CHECK(error_of(document) == Failure{"missing_field", "/site/utc_offset_min"});
    document["site"]["utc_offset_min"] = "-07:00";
    CHECK(error_of(document) == Failure{"wrong_type", "/site/utc_offset_min"});
    document["site"]["utc_offset_min"] = -420;
    document["site"]["elevation_m"] = 331;
    CHECK(error_of(document) == Failure{"unknown_field", "/site/elevation_m"});
    document["site"] = json::array({33.4484, -112.074});
    CHECK(error_of(document) == Failure{"wrong_type", "/site"});
  }
  SECTION("latitude in [-90, 90] and longitude in [-180, 180], ends included") {
    document["site"]["latitude_deg"] = 90.01;
    CHECK(error_of(document) == Failure{"invalid_value", "/site/latitude_deg"});
    document["site"]["latitude_deg"] = -90.5;
    CHECK(error_of(document) == Failure{"invalid_value", "/site/latitude_deg"});
    document["site"]["latitude_deg"] = -90;
    CHECK(error_of(document) == Failure{"no error", ""});
    document["site"]["longitude_deg"] = 180.5;
    CHECK(error_of(document) == Failure{"invalid_value", "/site/longitude_deg"});
    document["site"]["longitude_deg"] = -181;
    CHECK(error_of(document) == Failure{"invalid_value", "/site/longitude_deg"});
    document["site"]["longitude_deg"] = 180;
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("the UTC offset within 18 hours") {
    document["site"]["utc_offset_min"] = 1081;
    document["site"]["origin_utc_min"] = 29700780 - 1081 - 420;  // still 06:00 local
    CHECK(error_of(document) == Failure{"invalid_value", "/site/utc_offset_min"});
    document["site"]["utc_offset_min"] = 1080;  // +18:00 (no zone uses it, but it is in range)
    document["site"]["origin_utc_min"] = 29700780 - 1080 - 420;
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("the origin is 06:00 local time, in 1900-2099") {
    document["site"]["origin_utc_min"] = 29700780 + 60;  // 07:00 MST
    CHECK(error_of(document) == Failure{"invalid_value", "/site/origin_utc_min"});
    document["site"]["origin_utc_min"] = 29700780 - 420;  // 06:00 UTC, with the MST offset
    CHECK(error_of(document) == Failure{"invalid_value", "/site/origin_utc_min"});
    document["site"]["origin_utc_min"] = 68374080 + 780;  // 2100-01-01 06:00 MST
    CHECK(error_of(document) == Failure{"invalid_value", "/site/origin_utc_min"});
    document["site"]["origin_utc_min"] = -36816480 + 780;  // 1900-01-01 06:00 MST
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("a bad site is rejected under any model") {
    document["charging"] = "static";
    document.erase("charging_model");
    document["site"]["latitude_deg"] = 123;
    CHECK(error_of(document) == Failure{"invalid_value", "/site/latitude_deg"});
  }
  SECTION("JSON's numbers are finite, so NaN cannot get in") {
    std::string text = document.dump();
    text.replace(text.find("33.4484"), 7, "NaN");
    CHECK(error_of_text(text) == Failure{"invalid_json", ""});
  }
}

TEST_CASE("a solar-position instance solves end to end", "[json][solar]") {
  // London, 2026-12-21 (GMT): clock minute 0 = 06:00 UTC, 20,808 days after 1970-01-01. The
  // model's day begins at the geometric sunrise, about 08:10 (the published 08:04 counts the
  // refracted upper limb), so the 2.0 km trip (two legs and a charge) waits for daylight.
  json document = json::parse(R"({"charging": "dynamic", "charging_model": "solar-position",
    "site": {"latitude_deg": 51.5074, "longitude_deg": -0.1278, "origin_utc_min": 29963880,
             "utc_offset_min": 0},
    "source": "S", "target": "D",
    "nodes": [{"id": "S", "x_km": 0, "y_km": 0, "rho": 1}, {"id": "M", "x_km": 1.0, "y_km": 0, "rho": 0.8},
              {"id": "D", "x_km": 2.0, "y_km": 0, "rho": 1}]})");
  const io::SolveRequest request = io::read_solve_request(document);
  const Plan plan = solve(request.instance, "exact");
  const auto result = io::write_plan(request.instance, plan, "exact", 1.0);
  REQUIRE(result.at("status") == "ok");
  CHECK(result.at("path") == json::array({"S", "M", "D"}));
  // Nothing flies before sunrise (08:10 GMT is clock minute 130).
  CHECK(result.at("stops")[0].at("depart_min").get<double>() > 129);
  CHECK(result.at("lower_bound_min").get<double>() <= result.at("total_min").get<double>());
}

TEST_CASE("fleet-dispatch fields are read: start battery, blocks, zones, charge factors",
          "[json][constraints]") {
  json document = valid_instance();
  document["start_energy"] = 0.7;
  document["blocks"] = json::parse(R"([{"place": "L1", "from_min": 30, "to_min": 90}])");
  document["no_fly"] = json::parse(
      R"([{"ring": [[0.5, 3], [0.7, 3], [0.7, 4], [0.5, 4]], "from_min": 0, "to_min": 60}])");
  document["charge_factors"] =
      json::parse(R"([{"place": "D", "from_min": 10, "to_min": 20, "factor": 0.25}])");
  document["algorithm"] = "cta";
  const io::SolveRequest request = io::read_solve_request(document);
  const Instance& instance = request.instance;
  CHECK(instance.start_energy == 0.7);
  REQUIRE(instance.blocks.size() == 1);
  CHECK(instance.places[instance.blocks[0].place].id == "L1");
  CHECK(instance.blocks[0].window.from_min == 30);
  CHECK(instance.blocks[0].window.to_min == 90);
  REQUIRE(instance.no_fly.size() == 1);
  CHECK(instance.no_fly[0].ring.size() == 4);
  CHECK(instance.no_fly[0].ring[2] == std::pair<double, double>{0.7, 4});
  CHECK(instance.no_fly[0].window.to_min == 60);
  REQUIRE(instance.charge_factors.size() == 1);
  CHECK(instance.places[instance.charge_factors[0].place].id == "D");
  CHECK(instance.charge_factors[0].factor == 0.25);
  // And they reach the plan: solved, written, and the UAV waits out the zone.
  const auto result = io::run_solve(request);
  CHECK(result.at("status") == "ok");
  CHECK(result.at("stops")[0].at("energy_in") == 0.7);
  CHECK(result.at("stops")[0].at("depart_min").get<double>() >= 60 - 1e-9);
}

TEST_CASE("each bad fleet-dispatch field gives its code and pointer",
          "[json][constraints][errors]") {
  json document = valid_instance();
  document["blocks"] = json::parse(R"([{"place": "L1", "from_min": 30, "to_min": 90}])");
  document["no_fly"] =
      json::parse(R"([{"ring": [[0, 0], [1, 0], [0, 1]], "from_min": 0, "to_min": 60}])");
  document["charge_factors"] =
      json::parse(R"([{"place": "D", "from_min": 10, "to_min": 20, "factor": 0.5}])");
  document["algorithm"] = "cta";
  REQUIRE(error_of(document) == Failure{"no error", ""});
  SECTION("start_energy in [reserve, 1]") {
    document["start_energy"] = -0.01;
    CHECK(error_of(document) == Failure{"invalid_value", "/start_energy"});
    document["start_energy"] = 1.2;
    CHECK(error_of(document) == Failure{"invalid_value", "/start_energy"});
    document["start_energy"] = "full";
    CHECK(error_of(document) == Failure{"wrong_type", "/start_energy"});
    document["start_energy"] = 0.09;
    document["uav"]["reserve"] = 0.1;  // must not be below the reserve
    CHECK(error_of(document) == Failure{"invalid_value", "/start_energy"});
    document["start_energy"] = 0.1;  // on the reserve: it charges at the source first
    CHECK(error_of(document) == Failure{"no error", ""});
  }
  SECTION("blocks") {
    document["blocks"][0]["place"] = "Nowhere";
    CHECK(error_of(document) == Failure{"unknown_place", "/blocks/0/place"});
    document["blocks"][0]["place"] = "L1";
    document["blocks"][0]["to_min"] = 30;
    CHECK(error_of(document) == Failure{"invalid_value", "/blocks/0/to_min"});
    document["blocks"][0].erase("from_min");
    CHECK(error_of(document) == Failure{"missing_field", "/blocks/0/from_min"});
    document["blocks"][0] = {{"place", "L1"}, {"from_min", 1}, {"to_min", 2}, {"capacity", 3}};
    CHECK(error_of(document) == Failure{"unknown_field", "/blocks/0/capacity"});
    document["blocks"] = json::object();
    CHECK(error_of(document) == Failure{"wrong_type", "/blocks"});
  }
  SECTION("no-fly zones") {
    document["no_fly"][0]["ring"][1] = json::array({1});
    CHECK(error_of(document) == Failure{"wrong_type", "/no_fly/0/ring/1"});
    document["no_fly"][0]["ring"][1] = json::array({1, "0"});
    CHECK(error_of(document) == Failure{"wrong_type", "/no_fly/0/ring/1/1"});
    document["no_fly"][0]["ring"][1] = json::array({1, 1e300});
    CHECK(error_of(document) == Failure{"invalid_value", "/no_fly/0/ring/1/1"});
    document["no_fly"][0]["ring"] = json::parse("[[0, 0], [1, 0]]");
    CHECK(error_of(document) == Failure{"invalid_value", "/no_fly/0/ring"});
    document["no_fly"][0]["ring"] = json::parse("[[0, 0], [1, 1], [1, 0], [0, 1]]");
    CHECK(error_of(document) == Failure{"invalid_value", "/no_fly/0/ring"});  // not simple
    document["no_fly"][0]["ring"] = json::parse("[[0, 0], [1, 0], [0, 1]]");
    document["no_fly"][0]["from_min"] = 100;
    CHECK(error_of(document) == Failure{"invalid_value", "/no_fly/0/to_min"});
    document["no_fly"][0] = 5;
    CHECK(error_of(document) == Failure{"wrong_type", "/no_fly/0"});
  }
  SECTION("charge factors") {
    document["charge_factors"][0]["factor"] = 1.5;
    CHECK(error_of(document) == Failure{"invalid_value", "/charge_factors/0/factor"});
    document["charge_factors"][0]["factor"] = -0.1;
    CHECK(error_of(document) == Failure{"invalid_value", "/charge_factors/0/factor"});
    document["charge_factors"][0]["factor"] = 0.5;
    document["charge_factors"][0]["place"] = "X";
    CHECK(error_of(document) == Failure{"unknown_place", "/charge_factors/0/place"});
  }
  SECTION("factors make static charging time-dependent: goa no, heuristic yes") {
    document["algorithm"] = "goa";
    CHECK(error_of(document) == Failure{"invalid_value", "/algorithm"});
    document["algorithm"] = "heuristic";
    CHECK(error_of(document) == Failure{"no error", ""});
    document["charge_factors"][0]["factor"] = 1;  // a factor that changes nothing
    CHECK(error_of(document) == Failure{"invalid_value", "/algorithm"});
    document["algorithm"] = "goa";
    CHECK(error_of(document) == Failure{"no error", ""});
  }
}

TEST_CASE("write_instance writes what read_solve_request reads back", "[json][constraints]") {
  json document = valid_instance();
  document["charging"] = "dynamic";
  document["start_energy"] = 0.8;
  document["night_flight"] = true;
  document["path"] = json::parse(R"(["S", "L1", "D"])");
  document["params"] = {{"gamma1", 0.25}, {"nop_max", 7}, {"time_limit_ms", 1234}};
  document["blocks"] = json::parse(R"([{"place": "L1", "from_min": 30, "to_min": 90},
                                        {"place": "S", "from_min": 300, "to_min": 400}])");
  document["no_fly"] =
      json::parse(R"([{"ring": [[0.5, 3], [0.7, 3], [0.6, 4]], "from_min": -5, "to_min": 60.5}])");
  document["charge_factors"] =
      json::parse(R"([{"place": "D", "from_min": 10, "to_min": 20, "factor": 0}])");
  document["algorithm"] = "dg-cta";
  const io::SolveRequest request = io::read_solve_request(document);
  const json written = json::parse(io::write_instance(request).dump());
  const io::SolveRequest again = io::read_solve_request(written);
  CHECK(json::parse(io::write_instance(again).dump()) == written);
  CHECK(again.algorithm == "dg-cta");
  CHECK(again.instance.start_energy == 0.8);
  CHECK(again.instance.blocks.size() == 2);
  CHECK(again.instance.blocks[1].place == 0);
  CHECK(again.instance.no_fly[0].window.from_min == -5);
  CHECK(again.instance.charge_factors[0].factor == 0);
  CHECK(again.instance.heuristic.nop_max == 7);
  CHECK(again.instance.path == request.instance.path);
  // The plans agree too.
  CHECK(io::run_solve(again).at("total_min") == io::run_solve(request).at("total_min"));
}

}  // namespace sunroute::test
