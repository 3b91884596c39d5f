#pragma once
// the low-level loop on the boat: a heading PID on the rudder, and delay lines and servos between
// the shore computer and the boat's actuators.

#include <deque>

#include "sim/scene.h"

namespace tacksim {

/// Heading PID: error wrapped to ±π, derivative on the measurement (no kick when the set
/// heading jumps at a tack), integral clamped and frozen while the output saturates in the
/// error's direction (anti-windup), output limited.
class HeadingPid {
 public:
  HeadingPid(const PidParams& p, double output_limit) : p_(p), limit_(output_limit) {}

  /// Rudder command (rad; positive turns the bow to port) after `dt_s` since the last call.
  double Update(double set_rad, double measured_rad, double dt_s);
  void Reset() { *this = HeadingPid(p_, limit_); }
  double integral() const { return integral_; }

 private:
  PidParams p_;
  double limit_;
  double integral_ = 0.0;
  double prev_measured_ = 0.0;
  bool first_ = true;
};

/// A value that becomes visible `delay_s` after it was sent (radio link, processing).
template <class T>
class DelayLine {
 public:
  explicit DelayLine(double delay_s) : delay_s_(delay_s) {}
  void Push(double t_s, const T& v) { queue_.push_back({t_s + delay_s_, v}); }
  /// Moves every value due by `t_s` to the output; returns true when the output changed.
  bool Pop(double t_s, T* out) {
    bool changed = false;
    while (!queue_.empty() && queue_.front().due_s <= t_s + 1e-9) {
      *out = queue_.front().value;
      queue_.pop_front();
      changed = true;
    }
    return changed;
  }

 private:
  struct Item {
    double due_s;
    T value;
  };
  double delay_s_;
  std::deque<Item> queue_;
};

/// A servo: slews toward its target at its rate limit, saturates at ±max.
class Servo {
 public:
  explicit Servo(const ServoParams& p, double initial_rad = 0.0) : p_(p), angle_(initial_rad) {}
  void SetTarget(double target_rad) { target_ = target_rad; }
  /// Advances by `dt_s`; returns the angle.
  double Step(double dt_s);
  double angle() const { return angle_; }
  double target() const { return target_; }

 private:
  ServoParams p_;
  double angle_;
  double target_ = 0.0;
};

}  // namespace tacksim
