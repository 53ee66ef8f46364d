// The attitude module's random numbers: SplitMix64, a fixed, portable generator (std distributions
// differ between standard libraries), for the Monte Carlo cases and the sensor noise.
#pragma once

#include "kanedyn/attitude/quaternion.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace kanedyn::attitude {

struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double gaussian() {  // Box–Muller
    const double u1 = 1 - uniform(), u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }
  Quaternion rotation() {  // uniform on SO(3): a normalized 4-D Gaussian
    Eigen::Vector4d g(gaussian(), gaussian(), gaussian(), gaussian());
    g.normalize();
    return {g[0], g.tail<3>()};
  }
};

// A generator for stream `index` of `seed`: streams of one seed are independent of each other.
inline Random random_stream(std::uint64_t seed, std::uint64_t index) {
  Random r{seed * 0x2545f4914f6cdd1dULL + index};
  r.next();
  return r;
}

}  // namespace kanedyn::attitude
