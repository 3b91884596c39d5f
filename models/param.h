#pragma once
// what every parameter struct shares: a range a value must lie in, and unit conversions at the
// edges. A params struct lists its fields once, in `template <class A> void Serialize(A& a)`;
// the strict YAML reader, the JSON writer and the scene hash all walk that one list.

#include <cmath>
#include <string>

#include "base/angles.h"

namespace tacksim {

/// Closed or open interval a scalar parameter must lie in; values are also always finite.
/// `why` says what makes the bounds physical (the key reference prints it).
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  const char* why = nullptr;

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
inline constexpr Range Between(double lo, double hi, const char* why = nullptr) {
  return Range{lo, hi, false, false, why};
}
/// (lo, hi]: above lo (usually 0), at most hi.
inline constexpr Range AboveUpTo(double lo, double hi, const char* why = nullptr) {
  return Range{lo, hi, true, false, why};
}
/// The same bounds with a reason.
inline constexpr Range Because(Range r, const char* why) {
  r.why = why;
  return r;
}

// reasons shared by many keys
inline constexpr const char* kWhyTurn = "an angle: one turn either way";
inline constexpr const char* kWhyInPool = "a place in (or, without walls, near) the largest pool; checked against the pool";
inline constexpr const char* kWhyOnBoat = "a point on a boat of at most 5 m";
inline constexpr const char* kWhyBoatMass = "an RC model to a small dinghy (the hull's model is for these)";
inline constexpr const char* kWhyRate = "a rate the fixed physics step can serve; must divide physics.rate_hz";
inline constexpr const char* kWhyTime = "a time constant from a hundredth of a second to an hour";

}  // namespace tacksim
