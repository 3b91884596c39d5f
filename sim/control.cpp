#include "sim/control.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

double HeadingPid::Update(double set_rad, double measured_rad, double dt_s) {
  const double e = WrapAngle(set_rad - measured_rad);
  const double rate = first_ ? 0.0 : WrapAngle(measured_rad - prev_measured_) / dt_s;
  first_ = false;
  prev_measured_ = measured_rad;
  const double unclamped = p_.kp * e + p_.ki * (integral_ + e * dt_s) - p_.kd * rate;
  // conditional integration: stop integrating while saturated and the error pushes further out.
  const bool saturated = std::abs(unclamped) > limit_;
  if (!saturated || (unclamped > 0.0) != (e > 0.0)) {
    integral_ = std::clamp(integral_ + e * dt_s, -p_.integral_limit, p_.integral_limit);
  }
  const double u = p_.kp * e + p_.ki * integral_ - p_.kd * rate;
  return std::clamp(u, -limit_, limit_);
}

double Servo::Step(double dt_s) {
  const double goal = std::clamp(target_, -p_.max_rad, p_.max_rad);
  const double max_move = p_.rate_rad_s * dt_s;
  angle_ += std::clamp(goal - angle_, -max_move, max_move);
  return angle_;
}

}  // namespace tacksim
