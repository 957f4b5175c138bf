#pragma once
// The attributes an import reads (internal to geo/): the field mapping, the layer reader and the
// import's CSV options share them.
#include <map>
#include <string>
#include <vector>

namespace sunroute::geo::detail {

// The attributes sunroute knows, with the names tried when the mapping does not say.
const std::map<std::string, std::vector<std::string>>& default_names();

}  // namespace sunroute::geo::detail
