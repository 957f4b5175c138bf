#pragma once
// An independent replay of a plan: it recomputes every leg from the coordinates and every charge
// by numerically integrating the charging model's rate (never its closed forms), and lists each
// place where the plan disagrees with the physics. Shared by all tests; every algorithm's results
// must pass it.
//
// The fleet-dispatch constraints too, with code of its own (not core/constraints.cpp):
// the battery at the source is instance.start_energy; no stop is on the ground during a block of
// its place (its span [arrive_min, depart_min]); no leg whose flight [depart, arrive] meets a
// zone's window crosses or touches its polygon (closest distance of segments, winding number);
// and charges follow the rate under the charge factors, so `charging` must be the instance's
// model as make_charging_model builds it (the factors applied). Spans may touch a window within
// 1e-6 min and legs pass a zone within half a micrometre: rounding, not violations.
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
