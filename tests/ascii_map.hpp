#pragma once
// Test helpers shared by the core tests: small maps drawn as text, and a plan check that prints
// what is wrong.
#include <map>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/plan.hpp"

namespace sunroute::testing {

// Turns a drawing into an instance. Every letter is a place whose id is that letter, at
// x = column * km_per_cell and y = (rows.size() - 1 - row) * km_per_cell (the top row is north);
// '.' and ' ' are empty. Every letter needs an efficiency in `rho`; `source` and `target` name
// two of the letters. Throws std::invalid_argument on anything else (an unknown character, a
// letter drawn twice, a letter without an efficiency, a missing source or target).
Instance ascii_map(const std::vector<std::string>& rows, Km km_per_cell,
                   const std::map<char, Efficiency>& rho, char source, char target);

// The index of the place with this id (one letter on drawn maps); throws when there is none.
PlaceIndex index_of(const Instance& instance, const std::string& id);

// The ids of a plan's stops, in order ("S", "A", "D").
std::vector<std::string> stop_ids(const Instance& instance, const Plan& plan);

// Checks `plan` with validate_plan under the instance's charging model; on failure the Catch2
// message lists every violation.
void require_valid(const Instance& instance, const Plan& plan);

}  // namespace sunroute::testing
