#pragma once
// Named unit types of the GIS layer, beside the core's (core/units.hpp: Km, Minutes, Energy,
// Efficiency). Plain doubles, named so that every signature says what it carries.
#include "core/units.hpp"

namespace sunroute::geo {

using UtcSeconds = double;  // seconds since 1970-01-01T00:00:00Z
using Degrees = double;     // WGS84 longitude or latitude

}  // namespace sunroute::geo
