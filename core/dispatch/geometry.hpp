#pragma once
// Plane geometry for weather areas (internal to core/dispatch): simple polygons in km.
#include <utility>
#include <vector>

#include "core/units.hpp"

namespace sunroute::dispatch {

using Ring = std::vector<std::pair<Km, Km>>;

// True when (x, y) is inside the ring or on its boundary.
bool inside_or_on(const Ring& ring, Km x, Km y);
// True when the segment (ax, ay)-(bx, by) crosses or touches the ring's area: an end inside or
// on it, or the segment meeting an edge.
bool segment_meets(const Ring& ring, Km ax, Km ay, Km bx, Km by);

}  // namespace sunroute::dispatch
