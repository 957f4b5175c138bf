#pragma once
// An independent replay of a plan: it recomputes every leg from the coordinates and every charge
// by numerically integrating the charging model's rate (never its closed forms), and lists each
// place where the plan disagrees with the physics. Shared by all tests; every algorithm's results
// must pass it.
#include <string>
#include <vector>

#include "core/charging.hpp"
#include "core/model.hpp"
#include "core/plan.hpp"

namespace sunroute {

// Violations of `plan` against `instance`, in words; empty when the plan is consistent. Plans
// without a route (status no_route) are consistent when they have no stops and give a reason.
std::vector<std::string> validate_plan(const Instance& instance, const ChargingModel& charging,
                                       const Plan& plan);

}  // namespace sunroute
