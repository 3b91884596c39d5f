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

void SurgeEstimator::Add(double stamp_s, const Eigen::Vector2d& p_world, double yaw_rad) {
  fixes_.push_back({stamp_s, p_world});
  // keep the newest fix that is at least a window older than this one, and everything after it.
  while (fixes_.size() > 2 && fixes_[1].stamp_s <= stamp_s - window_s_ + 1e-9) fixes_.pop_front();
  const Fix& old = fixes_.front();
  const double dt = stamp_s - old.stamp_s;
  valid_ = dt >= window_s_ - 1e-9;
  if (!valid_) return;
  const Eigen::Vector2d v = (p_world - old.p) / dt;
  surge_ = v.x() * std::cos(yaw_rad) + v.y() * std::sin(yaw_rad);
}

Helm::Helm(const TackParams& p, double upwind_rad, double no_go_rad)
    : p_(p), upwind_rad_(upwind_rad), no_go_rad_(no_go_rad) {}

int Helm::Side(double heading_rad) const {
  const double off = WrapAngle(heading_rad - upwind_rad_);
  if (std::abs(off) >= 0.5 * kPi) return 0;
  return off >= 0.0 ? 1 : -1;
}

Helm::Order Helm::Update(double set_rad, double yaw_rad, const SurgeEstimator& surge, double t_s,
                         double bear_away_max_rad) {
  if (!p_.enabled) return {set_rad, 1.0, false, false};  // steer the set heading as it is
  const bool known = surge.valid();
  const double u = surge.surge_mps();
  const int set_side = Side(set_rad);
  const double off_wind = std::abs(WrapAngle(yaw_rad - upwind_rad_));
  const bool in_no_go = off_wind < no_go_rad_;
  const bool tack = set_side != 0 && last_set_side_ != 0 && set_side != last_set_side_;
  const bool irons = set_side != 0 && in_no_go && known && u < p_.fill_speed_mps;
  if (set_side != 0) last_set_side_ = set_side;
  if (!bearing_away_ && (tack || irons)) {
    bearing_away_ = true;
    started_s_ = t_s;
  }
  if (bearing_away_) {
    const bool filled = !in_no_go && Side(yaw_rad) == set_side && known && u >= p_.fill_speed_mps;
    if (set_side == 0 || filled || t_s - started_s_ >= p_.max_s) bearing_away_ = false;
  }
  if (known) {
    if (u < -p_.sternway_mps) sternway_ = true;
    if (u >= 0.0) sternway_ = false;
  }
  const double overshoot = std::min(p_.bear_away_rad, std::max(0.0, bear_away_max_rad));
  const double heading = bearing_away_ ? WrapAngle(set_rad + set_side * overshoot) : set_rad;
  const bool ease = sternway_ && in_no_go;
  return {heading, sternway_ ? -1.0 : 1.0, bearing_away_, ease};
}

double Servo::Step(double dt_s) {
  const double goal = std::clamp(p_.Linkage(target_), -p_.max_rad, p_.max_rad);
  const double max_move = p_.rate_rad_s * dt_s;
  angle_ += std::clamp(goal - angle_, -max_move, max_move);
  return angle_;
}

}  // namespace tacksim
