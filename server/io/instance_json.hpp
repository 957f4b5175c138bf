#pragma once
// The `sunroute solve` contract in JSON: instances in, plans out (docs/CLI.md has the schema).
// Reading validates in two steps, as OSRM does: syntax (JSON, fields, types) then meaning
// (ranges, ids, references). Either step throws Error with a JSON pointer to the bad value.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/model.hpp"
#include "core/plan.hpp"

namespace sunroute::io {

struct SolveRequest {
  Instance instance;
  std::string algorithm = "exact";
};

// Parses JSON text; a syntax error becomes Error(invalid_json) with the byte offset.
nlohmann::json parse_json(std::string_view text);

// Reads and checks a solve request (both steps). The returned instance is valid for the core.
SolveRequest read_solve_request(const nlohmann::json& document);

// A solve request as JSON that read_solve_request reads back to the same request: every field
// written out, defaults included; blocks, no_fly and charge_factors when there are any.
nlohmann::ordered_json write_instance(const SolveRequest& request);

// The result object of `sunroute solve`.
nlohmann::ordered_json write_plan(const Instance& instance, const Plan& plan,
                                  std::string_view algorithm, double runtime_ms);

// {"code": ..., "message": ..., "pointer": ...}
nlohmann::ordered_json write_error(const Error& error);

}  // namespace sunroute::io
