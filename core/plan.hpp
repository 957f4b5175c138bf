#pragma once
// What every algorithm returns: a schedule of ground stops with charging times.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/units.hpp"

namespace sunroute {

enum class Status { ok, no_route, budget_exceeded };
std::string_view to_string(Status status);

// One place where the UAV is on the ground. The source is the first stop, the target the last.
struct Stop {
  PlaceIndex place = 0;
  Minutes arrive_min = 0;
  Minutes depart_min = 0;
  Minutes charge_min = 0;  // daylight minutes charging here, until energy_out was reached
  Minutes wait_min = 0;    // the rest of the time on the ground: night, or waiting to fly
  Energy energy_in = 0;    // battery on landing
  Energy energy_out = 0;   // battery on take-off
};

// A route before timing: the places in flight order and the battery level to leave each with.
// depart_energy.back() is ignored (nothing leaves the target).
struct Route {
  std::vector<PlaceIndex> places;
  std::vector<Energy> depart_energy;
};

struct SearchStats {
  std::uint64_t expansions = 0;  // labels settled (exact), path extensions (goa), nodes (dijkstra)
  // Time-dependent exact solver only: a certified lower bound on the optimal total, and the
  // resolution it searched at. gap = total_min - lower_bound_min.
  std::optional<Minutes> lower_bound_min;
  std::optional<Minutes> time_step_min;
  // The most memory the search held (core/search_meter.hpp), and whether it stopped because it
  // needed more than SearchBudget::max_bytes (then the status is budget_exceeded).
  std::uint64_t peak_bytes = 0;
  bool memory_exceeded = false;
};

struct Plan {
  Status status = Status::no_route;
  std::string reason;  // why there is no route, or which budget ran out
  std::vector<Stop> stops;
  Minutes total_min = 0;   // arrival at the target minus start_min
  Minutes flight_min = 0;  // sum of leg flight times
  Minutes charge_min = 0;  // sum of charging times
  Minutes wait_min = 0;    // sum of waiting times; total = flight + charge + wait
  Km distance_km = 0;      // sum of leg lengths
  SearchStats stats;
};

}  // namespace sunroute
