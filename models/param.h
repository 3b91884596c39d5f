#pragma once
// what every parameter struct shares: a range a value must lie in, and unit conversions at the
// edges. A params struct lists its fields once, in `template <class A> void Serialize(A& a)`;
// the strict YAML reader, the JSON writer and the scene hash all walk that one list.

#include <cmath>
#include <string>

#include "base/angles.h"

namespace tacksim {

/// Closed or open interval a scalar parameter must lie in; values are also always finite.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  /// "must be > 0", "must be in [0, 1]", ... for error lines.
  std::string Describe() const;
};

inline constexpr Range kAnyValue{};
inline constexpr Range kPositive{0.0, kInf, true, false};
inline constexpr Range kNonNegative{0.0, kInf, false, false};
inline constexpr Range kFraction{0.0, 1.0, false, false};
inline constexpr Range Between(double lo, double hi) { return Range{lo, hi, false, false}; }

}  // namespace tacksim
