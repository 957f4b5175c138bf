#include "server/cli/fleet_settings.hpp"

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "core/error.hpp"
#include "server/io/fleet_results.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;

[[noreturn]] void bad(const std::string& option, const std::string& message) {
  fail(ErrorCode::invalid_argument, message, "--" + option);
}

}  // namespace

po::options_description fleet_settings_options(const std::string& prefix) {
  po::options_description options("fleet dispatch");
  auto name = [&prefix](const char* option) { return prefix + option; };
  options.add_options()(name("planner").c_str(),
                        po::value<std::string>()->default_value("prioritized"),
                        "rank (Section 6.1's protocol) or prioritized")(
      name("charging").c_str(), po::value<std::string>()->default_value("dynamic"),
      "static or dynamic")(name("charging-model").c_str(), po::value<std::string>(),
                           "static, kaplanis or solar-position (dynamic default: kaplanis)")(
      name("algorithm").c_str(), po::value<std::string>()->default_value("exact"),
      "what the rank protocol plans with (the paper: heuristic)")(
      name("emergency-algorithm").c_str(), po::value<std::string>()->default_value("heuristic"),
      "re-planning after a weather report: heuristic or exact")(
      name("emergency-nop-max").c_str(), po::value<std::uint32_t>()->default_value(5),
      "candidate paths of the emergency heuristic")(
      name("lookahead").c_str(), po::value<std::string>()->default_value("day"),
      "day (a day's missions planned together at 06:00) or release (each at its release)")(
      name("time-step").c_str(), po::value<double>()->default_value(0.5),
      "resolution of the exact time-dependent solver, min")(
      name("horizon").c_str(), po::value<double>()->default_value(1.5),
      "search places within this many km around each leg's ellipse (0 = all)")(
      name("reserve").c_str(), po::value<double>()->default_value(0.0),
      "battery kept at every landing, 0..1")(name("night-flight").c_str(), "allow flying at night")(
      name("tau1").c_str(), po::value<double>()->default_value(0.5),
      "Equation 27's weight of the initial mission time")(
      name("max-delay-days").c_str(), po::value<std::uint32_t>()->default_value(3),
      "a mission that cannot leave within this many days is undeliverable")(
      name("threads").c_str(), po::value<unsigned>()->default_value(1),
      "threads for independent route searches (results do not depend on it)");
  return options;
}

FleetSettings read_fleet_settings(const po::variables_map& values, const std::string& prefix) {
  auto value = [&](const char* option) -> const po::variable_value& {
    return values[prefix + option];
  };
  FleetSettings out;
  dispatch::RoutingSettings& s = out.routing;
  const auto planner = dispatch::planner_from_string(value("planner").as<std::string>());
  if (!planner) bad(prefix + "planner", "--" + prefix + "planner is rank or prioritized");
  s.planner = *planner;
  const std::string charging = value("charging").as<std::string>();
  if (charging != "static" && charging != "dynamic")
    bad(prefix + "charging", "--" + prefix + "charging is static or dynamic");
  const bool dynamic = charging == "dynamic";
  s.charging_model = values.count(prefix + "charging-model")
                         ? value("charging-model").as<std::string>()
                         : (dynamic ? "kaplanis" : "static");
  bool known = false;
  for (std::string_view model : charging_model_names())
    known = known || model == s.charging_model;
  if (!known || (s.charging_model == "static") == dynamic)
    bad(prefix + "charging-model",
        "charging model \"" + s.charging_model + "\" does not go with " + charging + " charging");
  s.algorithm = value("algorithm").as<std::string>();
  const AlgorithmInfo* algorithm = find_algorithm(s.algorithm);
  if (!algorithm) bad(prefix + "algorithm", "unknown algorithm \"" + s.algorithm + "\"");
  if (dynamic ? !algorithm->dynamic_charging : !algorithm->static_charging)
    bad(prefix + "algorithm",
        "algorithm \"" + s.algorithm + "\" does not work with " + charging + " charging");
  s.emergency_algorithm = value("emergency-algorithm").as<std::string>();
  if (s.emergency_algorithm != "heuristic" && s.emergency_algorithm != "exact")
    bad(prefix + "emergency-algorithm", "the emergency algorithm is heuristic or exact");
  if (s.emergency_algorithm == "heuristic" && !dynamic) s.emergency_algorithm = "exact";
  s.emergency_nop_max = value("emergency-nop-max").as<std::uint32_t>();
  if (s.emergency_nop_max < 1 || s.emergency_nop_max > 1000)
    bad(prefix + "emergency-nop-max", "--" + prefix + "emergency-nop-max is 1..1000");
  const std::string lookahead = value("lookahead").as<std::string>();
  if (lookahead == "day")
    out.lookahead = dispatch::Lookahead::day;
  else if (lookahead == "release")
    out.lookahead = dispatch::Lookahead::release;
  else
    bad(prefix + "lookahead", "--" + prefix + "lookahead is day or release");
  s.time_step_min = value("time-step").as<double>();
  if (!(s.time_step_min >= 0.05 && s.time_step_min <= 10))
    bad(prefix + "time-step", "--" + prefix + "time-step is 0.05 to 10 minutes");
  s.horizon_km = value("horizon").as<double>();
  if (!(s.horizon_km >= 0 && s.horizon_km <= 100))
    bad(prefix + "horizon", "--" + prefix + "horizon is 0 to 100 km");
  s.uav.reserve = value("reserve").as<double>();
  if (!(s.uav.reserve >= 0 && s.uav.reserve < 1))
    bad(prefix + "reserve", "--" + prefix + "reserve is in [0, 1)");
  s.night_flight = values.count(prefix + "night-flight") > 0;
  s.tau1 = value("tau1").as<double>();
  if (!(s.tau1 >= 0 && s.tau1 <= 1)) bad(prefix + "tau1", "--" + prefix + "tau1 is in [0, 1]");
  s.max_delay_days = value("max-delay-days").as<std::uint32_t>();
  if (s.max_delay_days > 30)
    bad(prefix + "max-delay-days", "--" + prefix + "max-delay-days is 0..30");
  s.threads = value("threads").as<unsigned>();
  if (s.threads < 1 || s.threads > 64) bad(prefix + "threads", "--" + prefix + "threads is 1..64");
  return out;
}

nlohmann::ordered_json settings_summary(const FleetSettings& settings) {
  return io::settings_summary_json(settings.routing, settings.lookahead);
}

}  // namespace sunroute::cli
