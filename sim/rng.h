#pragma once
// the one source of randomness of an episode, seeded from (scene seed, run index); never a
// global, never std::random_device. Normal draws use our own Box–Muller so that the numbers do
// not depend on the standard library's distribution code.

#include <cmath>
#include <cstdint>
#include <random>

namespace tacksim {

class Rng {
 public:
  /// Streams for different runs of one scene are decorrelated by SplitMix64 mixing.
  explicit Rng(uint64_t seed, uint64_t run = 0) : engine_(Mix(seed * 0x9E3779B97F4A7C15ULL + Mix(run))) {}

  /// Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Standard normal.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  static uint64_t Mix(uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace tacksim
