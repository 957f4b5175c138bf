#include "tests/ascii_map.hpp"

#include <catch2/catch.hpp>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include "core/charging.hpp"
#include "core/validator.hpp"

namespace sunroute::testing {

Instance ascii_map(const std::vector<std::string>& rows, Km km_per_cell,
                   const std::map<char, Efficiency>& rho, char source, char target) {
  Instance instance;
  std::map<char, PlaceIndex> seen;
  for (std::size_t row = 0; row < rows.size(); ++row) {
    for (std::size_t col = 0; col < rows[row].size(); ++col) {
      const char c = rows[row][col];
      if (c == '.' || c == ' ') continue;
      if (!std::isalpha(static_cast<unsigned char>(c)))
        throw std::invalid_argument(std::string("unexpected character '") + c + "' in the map");
      if (seen.count(c)) throw std::invalid_argument(std::string("place ") + c + " drawn twice");
      const auto efficiency = rho.find(c);
      if (efficiency == rho.end())
        throw std::invalid_argument(std::string("place ") + c + " has no efficiency");
      seen[c] = static_cast<PlaceIndex>(instance.places.size());
      instance.places.push_back({std::string(1, c), static_cast<double>(col) * km_per_cell,
                                 static_cast<double>(rows.size() - 1 - row) * km_per_cell,
                                 efficiency->second});
    }
  }
  if (!seen.count(source) || !seen.count(target))
    throw std::invalid_argument("the source or the target is not drawn");
  instance.source = seen[source];
  instance.target = seen[target];
  return instance;
}

PlaceIndex index_of(const Instance& instance, const std::string& id) {
  for (PlaceIndex i = 0; i < instance.places.size(); ++i)
    if (instance.places[i].id == id) return i;
  throw std::invalid_argument("no place " + id);
}

std::vector<std::string> stop_ids(const Instance& instance, const Plan& plan) {
  std::vector<std::string> ids;
  for (const Stop& stop : plan.stops)
    ids.push_back(instance.places[stop.place].id);
  return ids;
}

void require_valid(const Instance& instance, const Plan& plan) {
  const auto charging = make_charging_model(instance);
  REQUIRE(charging != nullptr);
  const std::vector<std::string> violations = validate_plan(instance, *charging, plan);
  std::ostringstream listing;
  for (const std::string& violation : violations)
    listing << "\n  " << violation;
  INFO("plan status " << to_string(plan.status) << ", " << plan.stops.size() << " stops, "
                      << violations.size() << " violations:" << listing.str());
  REQUIRE(violations.empty());
}

Instance showcase_map() {
  return ascii_map(
      {
          "...............M...............",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "...............................",
          "S........P...........Q........D",
      },
      0.08, {{'S', 0.1}, {'P', 0.1}, {'M', 0.5}, {'Q', 1.0}, {'D', 0.1}}, 'S', 'D');
}

}  // namespace sunroute::testing
