// Rng: the one seeded random number generator of the generators (and of per-granule moisture), so
// that a seed gives the same granule, bed and moistures on every machine: mt19937_64 (its output
// sequence is fixed by the C++ standard) turned into doubles by our own code (the standard's
// distributions are not reproducible across library versions).
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace gp {

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double uniform() { return double(g() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1), 53 bits
  double open_uniform() {                                                        // (0, 1)
    for (;;) {
      const double u = uniform();
      if (u > 0) return u;
    }
  }
  double normal() {  // Box-Muller, standard normal
    constexpr double kTwoPi = 6.283185307179586476925;
    const double u1 = open_uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(kTwoPi * uniform());
  }
};

}  // namespace gp
