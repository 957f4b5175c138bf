#include "core/validator.hpp"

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
  checker.near(stops.front().energy_in, 1.0, "battery at the source");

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
    // The sun charges whenever it shines and the battery is not full.
    auto rate = [&](double t) { return charging.rate(stop.place, t); };
    const Energy gained = integrate(rate, stop.arrive_min, stop.depart_min);
    checker.near(stop.energy_out, std::min(1.0, stop.energy_in + gained),
                 at + ": battery after charging");
    auto daylight = [&](double t) { return rate(t) > 0 ? 1.0 : 0.0; };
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
        dark = dark || rate(stop.depart_min + uav.flight_min(km) * k / 16.0) <= 0;
      checker.check(!dark, leg + " flies at night");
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
