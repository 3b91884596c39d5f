#pragma once
// the one source of randomness of an episode, seeded from (scene seed, run index); never a
// global, never std::random_device. Normal draws use our own Marsaglia polar method (Box–Muller
// without the trigonometry) so that the numbers do not depend on the standard library's
// distribution code.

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
    double x, y, s;
    do {  // a point uniform in the unit disc (accepted with probability π/4)
      x = 2.0 * Uniform() - 1.0;
      y = 2.0 * Uniform() - 1.0;
      s = x * x + y * y;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = y * f;
    has_spare_ = true;
    return x * f;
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
