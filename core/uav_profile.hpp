#pragma once
// Drone profiles: a named UAV model that operators plan with (issue 16, docs/ALGORITHMS.md,
// "Drone profiles and payload"). The routing core flies a Uav (core/model.hpp); a profile is
// what a Uav is made from, for one parcel's mass.
//
// Payload: the range falls linearly with the parcel's mass, from max_range_km empty to
// range_at_max_payload_km at max_payload_kg, and the cruise speed does not change
// (max_range_km / max_flight_min). A delivery carries its parcel on every leg from the store to
// the customer, so one trip has one payload: its energy per km is 1 / range(payload), for the
// whole trip. At 0 kg the Uav is exactly the profile's (the paper's model for paper-2022).
#include <optional>
#include <string>

#include "core/model.hpp"
#include "core/units.hpp"

namespace sunroute {

struct UavProfile {
  std::string id;                    // [a-z0-9._-], 1 to 64 characters
  std::string name;                  // for people; any UTF-8, at most 200 bytes
  Km max_range_km = 1.5;             // nonstop on a full battery, without a parcel
  Minutes max_flight_min = 25.0;     // flight time on a full battery, without a parcel
  Minutes full_charge_min = 234.99;  // from empty to full at rho = 1
  Energy reserve = 0.0;              // the default reserve of a plan with this drone
  bool night_flight = false;         // whether it may fly when the sun is down
  Kg max_payload_kg = 0.0;           // the heaviest parcel it carries (0: none is modelled)
  Km range_at_max_payload_km = 1.5;  // nonstop on a full battery with max_payload_kg

  // Km per minute, the same with any payload.
  double cruise_km_per_min() const { return max_range_km / max_flight_min; }
  // The nonstop range with a parcel of `payload_kg` (0 <= payload_kg <= max_payload_kg).
  Km range_km(Kg payload_kg) const;
  // The Uav the core flies with a parcel of `payload_kg`, with `reserve` (the profile's unless
  // given). Its flight_min is km / cruise speed and its flight_energy km / range_km(payload).
  Uav uav(Kg payload_kg = 0, std::optional<Energy> reserve = std::nullopt) const;
};

// The built-in profile "paper-2022": Section 7's UAV (1.5 km, 25 min, 234.99 min for a full
// charge at rho = 1, no payload modelled). Read-only, the default everywhere.
inline constexpr const char* kPaperProfileId = "paper-2022";
const UavProfile& paper_2022_profile();

// What is wrong with a profile's values: the field and why, for the readers' pointers.
struct ProfileProblem {
  std::string field;
  std::string message;
};
// Ranges: max_range_km and range_at_max_payload_km in (0, 1000] with range_at_max_payload_km
// <= max_range_km; max_flight_min in (0, 10000]; full_charge_min in (0, 1e6]; reserve in
// [0, 1); max_payload_kg in [0, 1000]; every number finite; the id as above; the name within
// its bound. The bounds keep every search within the limits of docs/ALGORITHMS.md.
std::optional<ProfileProblem> profile_problem(const UavProfile& profile);
// A parcel the profile cannot carry: negative, not finite, or over max_payload_kg.
std::optional<std::string> payload_problem(const UavProfile& profile, Kg payload_kg);
bool valid_profile_id(const std::string& id);

}  // namespace sunroute
