#include <algorithm>
#include <map>
#include <string>

#include "geo/field_names.hpp"
#include "geo/geo_error.hpp"
#include "geo/import.hpp"

// The --mapping option of an import (import.hpp) and the names it maps.
namespace sunroute::geo {

namespace detail {

const std::map<std::string, std::vector<std::string>>& default_names() {
  static const std::map<std::string, std::vector<std::string>> names{
      {"id", {"id"}},
      {"name", {"name"}},
      {"rho", {"rho", "peak_efficiency"}},
      {"capacity", {"capacity"}},
      {"store_id", {"store_id"}},
      {"fleet_size", {"fleet_size"}},
      {"closed_from", {"closed_from", "closed_fro"}},  // Shapefiles keep 10 characters
      {"closed_to", {"closed_to"}},
      {"time_zone", {"time_zone"}},
      {"lon", {"lon", "longitude", "lng", "x"}},
      {"lat", {"lat", "latitude", "y"}},
  };
  return names;
}

}  // namespace detail

std::string_view to_string(LayerRole role) {
  switch (role) {
    case LayerRole::places:
      return "places";
    case LayerRole::stores:
      return "stores";
    case LayerRole::regions:
      return "regions";
    case LayerRole::ignore:
      return "ignore";
  }
  return "ignore";
}

FieldMapping parse_field_mapping(std::string_view text) {
  FieldMapping mapping;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string pair(text.substr(start, comma - start));
    start = comma + 1;
    if (pair.empty()) continue;
    const auto equals = pair.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == pair.size())
      throw GeoError(ErrorCode::invalid_argument, {}, "mapping \"" + pair + "\" is not KEY=VALUE");
    const std::string key = pair.substr(0, equals), value = pair.substr(equals + 1);
    if (key.rfind("layer:", 0) == 0) {
      static const std::map<std::string, LayerRole> roles{{"places", LayerRole::places},
                                                          {"stores", LayerRole::stores},
                                                          {"regions", LayerRole::regions},
                                                          {"ignore", LayerRole::ignore}};
      const auto role = roles.find(value);
      if (role == roles.end())
        throw GeoError(ErrorCode::invalid_argument, {},
                       "mapping \"" + pair + "\": a layer holds places, stores, regions or ignore");
      mapping.layers[key.substr(6)] = role->second;
    } else if (detail::default_names().count(key)) {
      mapping.fields[key] = value;
    } else {
      std::string known;
      for (const auto& [name, unused] : detail::default_names())
        known += (known.empty() ? "" : ", ") + name;
      throw GeoError(ErrorCode::invalid_argument, {},
                     "mapping \"" + pair + "\": unknown key \"" + key + "\" (keys: " + known +
                         ", layer:NAME)");
    }
  }
  return mapping;
}

}  // namespace sunroute::geo
