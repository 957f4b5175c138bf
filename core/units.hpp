#pragma once
// Named unit types of the routing core. Plain doubles, named so that every signature says
// what it carries: distances in km, times in minutes, battery energy as a fraction of a full
// battery (0 = empty, 1 = full), payloads in kg.
#include <cstddef>
#include <cstdint>

namespace sunroute {

using Km = double;
using Minutes = double;
using Energy = double;             // battery fraction, 0..1
using Efficiency = double;         // charging efficiency rho, 0 < rho <= 1
using Kg = double;                 // a parcel's mass
using PlaceIndex = std::uint32_t;  // index into Instance::places

// Numerical slack for comparisons of energies and distances that went through arithmetic.
inline constexpr double kEpsilon = 1e-9;

}  // namespace sunroute
