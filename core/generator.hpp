#pragma once
// Random maps in the style of the paper's experiments (Section 8): an H x H km square, landing
// places uniform in it, the source at (0, H/2) and the target at (H, H/2), efficiencies uniform
// in [MCE, 1]. Reproducible from the seed on every platform (mt19937_64 and our own uniform
// mapping, not the implementation-defined std distributions).
#include <cstdint>

#include "core/model.hpp"

namespace sunroute {

struct PaperMapSpec {
  Km side_km = 7.0;                   // H
  std::uint32_t landing_places = 40;  // besides the source and the target
  Efficiency min_efficiency = 0.1;    // MCE
  std::uint64_t seed = 1;
  bool monotone = true;  // Assumption 3.2.1, as in the paper's experiments
};

// Places: "S" (index 0), "D" (index 1), then "L1".."Ln". S and D get efficiencies too, since a
// route may come back through the source when it is not monotone.
Instance paper_map(const PaperMapSpec& spec);

}  // namespace sunroute
