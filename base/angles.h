#pragma once
// constants and angle helpers: radians inside, degrees only at the edges.

#include <cmath>
#include <limits>

namespace tacksim {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  // inside (-pi, pi] remainder's quotient rounds to 0 and it returns a itself: skip the call.
  if (a > -kPi && a <= kPi) return a;
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace tacksim
