#include "core/uav_profile.hpp"

#include <cmath>
#include <sstream>

namespace sunroute {

namespace {

std::string number(double value) {
  std::ostringstream text;
  text.precision(15);
  text << value;
  return text.str();
}

std::optional<ProfileProblem> out_of(const char* field, double value, double low, bool low_open,
                                     double high) {
  const bool above_low = low_open ? value > low : value >= low;
  if (std::isfinite(value) && above_low && value <= high) return std::nullopt;
  return ProfileProblem{field, std::string(field) + " must be in " + (low_open ? "(" : "[") +
                                   number(low) + ", " + number(high) + "], not " + number(value)};
}

}  // namespace

Km UavProfile::range_km(Kg payload_kg) const {
  if (!(max_payload_kg > 0) || !(payload_kg > 0)) return max_range_km;
  const double share = std::min(payload_kg / max_payload_kg, 1.0);
  return max_range_km - (max_range_km - range_at_max_payload_km) * share;
}

Uav UavProfile::uav(Kg payload_kg, std::optional<Energy> plan_reserve) const {
  Uav result;
  result.max_range_km = range_km(payload_kg);
  // The same speed: the flight time of the (shorter) range at the profile's cruise speed. At
  // 0 kg both are the profile's own numbers, bit for bit.
  result.max_flight_min = result.max_range_km == max_range_km
                              ? max_flight_min
                              : result.max_range_km / cruise_km_per_min();
  result.full_charge_min = full_charge_min;
  result.reserve = plan_reserve.value_or(reserve);
  return result;
}

const UavProfile& paper_2022_profile() {
  static const UavProfile profile = [] {
    UavProfile p;
    p.id = kPaperProfileId;
    p.name = "Tian, Haas, Shinde (Drones 2022), Section 7";
    const Uav paper;  // core/model.hpp's defaults are the paper's
    p.max_range_km = paper.max_range_km;
    p.max_flight_min = paper.max_flight_min;
    p.full_charge_min = paper.full_charge_min;
    p.reserve = paper.reserve;
    p.max_payload_kg = 0;
    p.range_at_max_payload_km = paper.max_range_km;
    return p;
  }();
  return profile;
}

bool valid_profile_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (const char c : id)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-'))
      return false;
  return true;
}

std::optional<ProfileProblem> profile_problem(const UavProfile& profile) {
  if (!valid_profile_id(profile.id))
    return ProfileProblem{
        "id",
        "id must be 1 to 64 characters of a-z, 0-9, '.', '_' and '-', not \"" + profile.id + "\""};
  if (profile.name.size() > 200) return ProfileProblem{"name", "name must be at most 200 bytes"};
  if (auto p = out_of("max_range_km", profile.max_range_km, 0, true, 1000)) return p;
  if (auto p = out_of("max_flight_min", profile.max_flight_min, 0, true, 10000)) return p;
  if (auto p = out_of("full_charge_min", profile.full_charge_min, 0, true, 1e6)) return p;
  if (!(std::isfinite(profile.reserve) && profile.reserve >= 0 && profile.reserve < 1))
    return ProfileProblem{"reserve", "reserve must be in [0, 1), not " + number(profile.reserve)};
  if (auto p = out_of("max_payload_kg", profile.max_payload_kg, 0, false, 1000)) return p;
  if (auto p = out_of("range_at_max_payload_km", profile.range_at_max_payload_km, 0, true, 1000))
    return p;
  if (profile.range_at_max_payload_km > profile.max_range_km)
    return ProfileProblem{"range_at_max_payload_km", "range_at_max_payload_km (" +
                                                         number(profile.range_at_max_payload_km) +
                                                         ") must not be above max_range_km (" +
                                                         number(profile.max_range_km) + ")"};
  return std::nullopt;
}

std::optional<std::string> payload_problem(const UavProfile& profile, Kg payload_kg) {
  if (!std::isfinite(payload_kg) || payload_kg < 0)
    return "payload_kg must be a finite number of at least 0, not " + number(payload_kg);
  if (payload_kg > profile.max_payload_kg)
    return "payload_kg " + number(payload_kg) + " is over the drone's max_payload_kg " +
           number(profile.max_payload_kg) + " (profile \"" + profile.id + "\")";
  return std::nullopt;
}

}  // namespace sunroute
