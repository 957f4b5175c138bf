#include "core/validator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sunroute {
namespace {

class Checker {
 public:
  explicit Checker(std::vector<std::string>& out) : out_(out) {}

  // Records a violation when `actual` and `expected` differ by more than a relative 1e-6.
  void near(double actual, double expected, const std::string& what) {
    if (std::abs(actual - expected) <= 1e-6 * std::max(1.0, std::abs(expected))) return;
    std::ostringstream line;
    line.precision(10);
    line << what << ": " << actual << ", expected " << expected;
    out_.push_back(line.str());
  }
  void check(bool ok, const std::string& what) {
    if (!ok) out_.push_back(what);
  }

 private:
  std::vector<std::string>& out_;
};

// Adaptive Simpson on [a, b], for the rate's integral. Pieces of at most an hour, so that the
// kinks at sunrise and sunset are found.
template <typename F>
double simpson(const F& f, double a, double b, double fa, double fm, double fb, double whole,
               int depth) {
  const double m = (a + b) / 2, lm = (a + m) / 2, rm = (m + b) / 2;
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) < 1e-13) return left + right;
  return simpson(f, a, m, fa, flm, fm, left, depth - 1) +
         simpson(f, m, b, fm, frm, fb, right, depth - 1);
}

template <typename F>
double integrate(const F& f, double a, double b) {
  double total = 0;
  for (double lo = a; lo < b;) {
    const double hi = std::min(b, lo + 60.0);
    const double fa = f(lo), fm = f((lo + hi) / 2), fb = f(hi);
    total += simpson(f, lo, hi, fa, fm, fb, (hi - lo) / 6 * (fa + 4 * fm + fb), 40);
    lo = hi;
  }
  return total;
}

// The same, cut at `cuts` (the ends of charge factor windows, where the rate jumps): each piece
// is smooth but for sunrise and sunset.
template <typename F>
double integrate(const F& f, double a, double b, std::vector<double> cuts) {
  std::sort(cuts.begin(), cuts.end());
  double total = 0, lo = a;
  for (const double cut : cuts)
    if (cut > lo && cut < b) {
      // Each piece ends a hair before its cut, so its last sample is its own factor's (windows
      // are half-open: the rate at the cut is the next piece's).
      total += integrate(f, lo, std::nextafter(cut, lo));
      lo = cut;
    }
  return total + integrate(f, lo, b);
}

// Time spans are compared with this much slack: touching a window within it is not a violation.
constexpr double kSpanSlackMin = 1e-6;

bool overlaps(double a, double b, const TimeWindow& window) {
  return a < window.to_min - kSpanSlackMin && b >= window.from_min + kSpanSlackMin;
}

// The validator's own geometry, written apart from the solvers' (core/constraints.cpp): the
// closest points of two segments by the clamped parametric solution (Ericson, Real-Time
// Collision Detection, 5.1.9), and the winding number for an end inside.
double closest_distance(double p1x, double p1y, double q1x, double q1y, double p2x, double p2y,
                        double q2x, double q2y) {
  const double d1x = q1x - p1x, d1y = q1y - p1y, d2x = q2x - p2x, d2y = q2y - p2y;
  const double rx = p1x - p2x, ry = p1y - p2y;
  const double a = d1x * d1x + d1y * d1y, e = d2x * d2x + d2y * d2y, f = d2x * rx + d2y * ry;
  double s = 0, t = 0;
  if (a <= 1e-30 && e <= 1e-30) {
    s = t = 0;
  } else if (a <= 1e-30) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1x * rx + d1y * ry;
    if (e <= 1e-30) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1x * d2x + d1y * d2y, denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const double cx = p1x + d1x * s - (p2x + d2x * t), cy = p1y + d1y * s - (p2y + d2y * t);
  return std::sqrt(cx * cx + cy * cy);
}

int winding_number(double px, double py, const std::vector<std::pair<Km, Km>>& ring) {
  int winding = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto [ax, ay] = ring[i];
    const auto [bx, by] = ring[(i + 1) % ring.size()];
    const double side = (bx - ax) * (py - ay) - (px - ax) * (by - ay);
    if (ay <= py) {
      if (by > py && side > 0) ++winding;
    } else if (by <= py && side < 0) {
      --winding;
    }
  }
  return winding;
}

bool leg_enters(const Place& a, const Place& b, const NoFlyZone& zone) {
  if (winding_number(a.x_km, a.y_km, zone.ring) != 0) return true;
  for (std::size_t i = 0; i < zone.ring.size(); ++i) {
    const auto [cx, cy] = zone.ring[i];
    const auto [dx, dy] = zone.ring[(i + 1) % zone.ring.size()];
    if (closest_distance(a.x_km, a.y_km, b.x_km, b.y_km, cx, cy, dx, dy) <= kEpsilon / 2)
      return true;
  }
  return false;
}

}  // namespace

std::vector<std::string> validate_plan(const Instance& instance, const ChargingModel& charging,
                                       const Plan& plan) {
  std::vector<std::string> violations;
  Checker checker(violations);
  if (plan.status == Status::no_route || plan.stops.empty()) {
    checker.check(plan.stops.empty(), "a plan without a route lists stops");
    checker.check(!plan.reason.empty(), "a plan without a route gives no reason");
    return violations;
  }
  const Uav& uav = instance.uav;
  const auto& stops = plan.stops;
  checker.check(stops.front().place == instance.source, "the first stop is not the source");
  checker.check(stops.back().place == instance.target, "the last stop is not the target");
  checker.near(stops.front().arrive_min, instance.start_min, "arrival at the source");
  checker.near(stops.front().energy_in, instance.start_energy, "battery at the source");
  // Night is the sun's: a cloud (a charge factor of 0) stops the charging, not the day.
  const ChargingModel& sun = sun_model(charging);
  auto span_text = [](double a, double b) {
    std::ostringstream text;
    text.precision(10);
    text << a << " to " << b << " min";
    return text.str();
  };

  Minutes flight = 0, charge = 0, wait = 0;
  Km distance = 0;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const Stop& stop = stops[i];
    const std::string at =
        "stop " + std::to_string(i) + " (" + instance.places[stop.place].id + ")";
    checker.check(stop.energy_in >= uav.reserve - kEpsilon, at + ": lands below the reserve");
    checker.check(stop.energy_out <= 1.0 + kEpsilon, at + ": leaves above a full battery");
    checker.check(stop.charge_min >= -kEpsilon, at + ": negative charging time");
    checker.check(stop.wait_min >= -kEpsilon, at + ": negative waiting time");
    checker.near(stop.depart_min - stop.arrive_min, stop.charge_min + stop.wait_min,
                 at + ": time on the ground = charge + wait");
    // On the ground the whole time from landing to take-off: no block of the place may meet it.
    for (const PlaceBlock& block : instance.blocks)
      if (block.place == stop.place && overlaps(stop.arrive_min, stop.depart_min, block.window))
        checker.check(false, at + ": on the ground " + span_text(stop.arrive_min, stop.depart_min) +
                                 " while the place is blocked " +
                                 span_text(block.window.from_min, block.window.to_min));
    // The sun charges whenever it shines and the battery is not full, times the place's charge
    // factors (the rate jumps at their windows' ends).
    auto rate = [&](double t) { return charging.rate(stop.place, t); };
    std::vector<double> cuts;
    for (const ChargeFactor& factor : instance.charge_factors)
      if (factor.place == stop.place)
        cuts.insert(cuts.end(), {factor.window.from_min, factor.window.to_min});
    const Energy gained = integrate(rate, stop.arrive_min, stop.depart_min, cuts);
    checker.near(stop.energy_out, std::min(1.0, stop.energy_in + gained),
                 at + ": battery after charging");
    auto daylight = [&](double t) { return sun.rate(stop.place, t) > 0 ? 1.0 : 0.0; };
    checker.check(stop.charge_min <= integrate(daylight, stop.arrive_min, stop.depart_min) + 1e-3,
                  at + ": charges longer than the sun shines");
    charge += stop.charge_min;
    wait += stop.wait_min;
    if (i + 1 == stops.size()) {
      checker.check(stop.charge_min <= kEpsilon, at + ": charges at the target");
      break;
    }
    const Stop& next = stops[i + 1];
    const Place& a = instance.places[stop.place];
    const Place& b = instance.places[next.place];
    const Km km = std::hypot(a.x_km - b.x_km, a.y_km - b.y_km);
    const std::string leg = "leg " + a.id + " -> " + b.id;
    checker.check(km <= uav.max_range_km + kEpsilon, leg + " is longer than the range");
    if (instance.monotone) {
      const Place& s = instance.places[instance.source];
      const Place& t = instance.places[instance.target];
      const double along =
          (b.x_km - a.x_km) * (t.x_km - s.x_km) + (b.y_km - a.y_km) * (t.y_km - s.y_km);
      checker.check(along >= -kEpsilon, leg + " flies back along the source->target axis");
    }
    checker.near(next.energy_in, stop.energy_out - km / uav.max_range_km,
                 leg + ": battery on landing");
    checker.near(next.arrive_min, stop.depart_min + uav.flight_min(km), leg + ": arrival time");
    if (!instance.night_flight) {
      bool dark = false;  // sampled strictly inside the leg: sunrise and sunset are allowed ends
      for (int k = 1; k < 16; ++k)
        dark = dark || sun.rate(stop.place, stop.depart_min + uav.flight_min(km) * k / 16.0) <= 0;
      checker.check(!dark, leg + " flies at night");
    }
    // No zone whose window meets the flight may touch the leg.
    for (std::size_t z = 0; z < instance.no_fly.size(); ++z) {
      const NoFlyZone& zone = instance.no_fly[z];
      if (overlaps(stop.depart_min, next.arrive_min, zone.window) && leg_enters(a, b, zone))
        checker.check(false, leg + " flies " + span_text(stop.depart_min, next.arrive_min) +
                                 " through no-fly zone " + std::to_string(z) + " (active " +
                                 span_text(zone.window.from_min, zone.window.to_min) + ")");
    }
    flight += uav.flight_min(km);
    distance += km;
  }
  checker.near(plan.total_min, stops.back().arrive_min - instance.start_min, "total_min");
  checker.near(plan.flight_min, flight, "flight_min");
  checker.near(plan.charge_min, charge, "charge_min");
  checker.near(plan.distance_km, distance, "distance_km");
  checker.near(plan.wait_min, wait, "wait_min");
  checker.near(plan.total_min, plan.flight_min + plan.charge_min + plan.wait_min,
               "total = flight + charge + wait");
  return violations;
}

}  // namespace sunroute
