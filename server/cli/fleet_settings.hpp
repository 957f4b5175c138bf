#pragma once
// The routing settings of fleet dispatch as command-line options, shared by `sunroute simulate`
// (no prefix) and `sunroute serve` (prefix "fleet-": the defaults of every map's fleet).
#include <string>

#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "core/dispatch/fleet.hpp"
#include "core/dispatch/simulation.hpp"

namespace sunroute::cli {

struct FleetSettings {
  dispatch::RoutingSettings routing;
  dispatch::Lookahead lookahead = dispatch::Lookahead::day;
};

// --planner rank|prioritized, --charging static|dynamic, --charging-model, --algorithm (the
// rank protocol's), --emergency-algorithm heuristic|exact, --emergency-nop-max, --threads,
// --lookahead day|release, --time-step, --horizon, --reserve, --night-flight, --tau1,
// --max-delay-days; each name after `prefix`.
boost::program_options::options_description fleet_settings_options(const std::string& prefix = "");
// Throws Error(invalid_argument) naming the option for a value out of range.
FleetSettings read_fleet_settings(const boost::program_options::variables_map& values,
                                  const std::string& prefix = "");
// What the settings were, for totals.json.
nlohmann::ordered_json settings_summary(const FleetSettings& settings);

}  // namespace sunroute::cli
