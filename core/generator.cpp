#include "core/generator.hpp"

#include <random>

namespace sunroute {

Instance paper_map(const PaperMapSpec& spec) {
  std::mt19937_64 bits(spec.seed);
  auto uniform = [&bits](double lo, double hi) {
    const double unit = static_cast<double>(bits() >> 11) * 0x1.0p-53;  // [0, 1)
    return lo + (hi - lo) * unit;
  };
  Instance instance;
  instance.monotone = spec.monotone;
  const double mid = spec.side_km / 2;
  instance.places.push_back({"S", 0.0, mid, uniform(spec.min_efficiency, 1.0)});
  instance.places.push_back({"D", spec.side_km, mid, uniform(spec.min_efficiency, 1.0)});
  for (std::uint32_t i = 1; i <= spec.landing_places; ++i) {
    const Km x = uniform(0, spec.side_km), y = uniform(0, spec.side_km);
    instance.places.push_back({"L" + std::to_string(i), x, y, uniform(spec.min_efficiency, 1.0)});
  }
  instance.source = 0;
  instance.target = 1;
  return instance;
}

}  // namespace sunroute
