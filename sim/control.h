#pragma once
// the low-level loop on the boat: a heading PID on the rudder, and delay lines and servos between
// the shore computer and the boat's actuators.

#include <algorithm>
#include <deque>

#include <Eigen/Core>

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
  void ClearIntegral() { integral_ = 0.0; }
  double integral() const { return integral_; }

 private:
  PidParams p_;
  double limit_;
  double integral_ = 0.0;
  double prev_measured_ = 0.0;
  bool first_ = true;
};

/// Surge speed (m/s, + ahead) from motion-capture fixes: the displacement from the newest fix
/// back to the newest one at least `window_s` older, divided by their time apart and taken along
/// the newest heading. Invalid until the fixes span the window.
class SurgeEstimator {
 public:
  explicit SurgeEstimator(double window_s) : window_s_(window_s) {}
  void Add(double stamp_s, const Eigen::Vector2d& p_world, double yaw_rad);
  bool valid() const { return valid_; }
  double surge_mps() const { return surge_; }

 private:
  struct Fix {
    double stamp_s;
    Eigen::Vector2d p;
  };
  double window_s_;
  std::deque<Fix> fixes_;
  bool valid_ = false;
  double surge_ = 0.0;
};

/// Between guidance and the PID, as a helmsman tacks a small keelboat. After the set heading
/// crosses the wind, or while the boat lies inside the no-go zone without way on (in irons), the
/// heading given to the PID is the set heading turned `bear_away` farther from the wind, until
/// the boat is out of the no-go zone with `fill_speed` of surge or `max_s` has passed: a boat
/// brought exactly onto close-hauled from a standstill stays stalled. A boat stopped head to wind
/// falls back: in sternway (entered below −sternway, left at zero surge) the water meets the rudder
/// from behind and turns the boat the other way, so the rudder is reversed, and while the bow is
/// still within the no-go zone plus the overshoot the sheet is let go so that the sail weathervanes
/// and the wind pushes the boat astern instead of holding it in irons ("backing down").
class Helm {
 public:
  Helm(const TackParams& p, double upwind_rad, double no_go_rad);

  struct Order {
    double heading_rad = 0.0;    ///< for the PID
    double rudder_sign = 1.0;    ///< +1, or −1 in sternway
    bool bearing_away = false;   ///< the overshoot is on
    bool ease_sheet = false;     ///< let the sheet go: backing down out of irons
    bool Manoeuvring() const { return bearing_away || ease_sheet || rudder_sign < 0.0; }
  };
  /// One control tick: `set_rad` from guidance, `yaw_rad` and `surge` as sensed; guidance may
  /// allow less overshoot than the parameters (`bear_away_max_rad`, near obstacles).
  Order Update(double set_rad, double yaw_rad, const SurgeEstimator& surge, double t_s,
               double bear_away_max_rad = kInf);

 private:
  /// +1 port of the wind's axis, −1 starboard, 0 more than 90° from upwind.
  int Side(double heading_rad) const;

  TackParams p_;
  double upwind_rad_, no_go_rad_;
  int last_set_side_ = 0;
  bool bearing_away_ = false;
  double started_s_ = 0.0;
  bool sternway_ = false;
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
  /// Starts at rest at the angle a command of `initial_rad` drives.
  explicit Servo(const ServoParams& p, double initial_rad = 0.0)
      : p_(p), angle_(std::clamp(p.Linkage(initial_rad), -p.max_rad, p.max_rad)), target_(initial_rad) {}
  /// The command; the servo drives toward the angle its linkage makes of it.
  void SetTarget(double target_rad) { target_ = target_rad; }
  /// Advances by `dt_s`; returns the angle.
  double Step(double dt_s);
  double angle() const { return angle_; }
  double target() const { return target_; }

 private:
  ServoParams p_;
  double angle_;
  double target_;
};

}  // namespace tacksim
