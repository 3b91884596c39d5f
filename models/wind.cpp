#include "models/wind.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

namespace {

// one round jet from `origin` along `axis` (unit, horizontal).
Eigen::Vector3d Jet(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, double u0,
                    double x_core, double spread, const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d d = p_world - origin;
  const double x = d.dot(axis);
  if (x <= 0.0) return Eigen::Vector3d::Zero();
  const double r2 = (d - x * axis).squaredNorm();
  const double r_half = spread * std::max(x, x_core);
  constexpr double kLn2 = 0.69314718055994530942;
  const double a = kLn2 * r2 / (r_half * r_half);
  if (a > 50.0) return Eigen::Vector3d::Zero();  // beyond ~8.5 half-widths: below 2e-22 of the centreline
  const double uc = x <= x_core ? u0 : u0 * x_core / x;
  return uc * std::exp(-a) * axis;
}

Eigen::Vector3d Axis(double direction_rad) {
  return Eigen::Vector3d(std::cos(direction_rad), std::sin(direction_rad), 0.0);
}

// the gust's speed offset along the local wind (never reversing it), then its turn about z.
Eigen::Vector3d ApplyGust(const GustState& g, Eigen::Vector3d v) {
  const double speed = v.norm();
  if (speed < 1e-9) return v;
  v *= std::max(0.0, speed + g.speed_mps) / speed;
  const double c = std::cos(g.direction_rad), s = std::sin(g.direction_rad);
  return Eigen::Vector3d(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

}  // namespace

Eigen::Vector3d JetVelocity(const BlowerParams& b, double speed_scale,
                            const Eigen::Vector3d& p_world) {
  return Jet(b.p_world, Axis(b.direction_rad), speed_scale * b.speed_mps,
             b.core_diameters * b.diameter_m, b.spread_rate, p_world);
}

WindField::WindField(const WindFieldParams& p) : ambient_mps_(p.ambient_mps) {
  for (const BlowerParams& b : p.blowers) {
    jets_.push_back({b.p_world, Axis(b.direction_rad), b.speed_mps, b.core_diameters * b.diameter_m, b.spread_rate});
  }
}

Eigen::Vector3d WindField::Velocity(const GustState& g, const Eigen::Vector3d& p_world) const {
  Eigen::Vector3d v = ambient_mps_;
  for (size_t i = 0; i < jets_.size(); ++i) {
    const auto& j = jets_[i];
    const double scale = i < g.blower_scale.size() ? g.blower_scale[i] : 1.0;
    v += Jet(j.origin, j.axis, scale * j.speed_mps, j.x_core_m, j.spread_rate, p_world);
  }
  return ApplyGust(g, v);
}

OuStepper::OuStepper(const OuParams& p, double dt_s)
    : decay(std::exp(-dt_s / p.tau_s)), noise(p.sigma * std::sqrt(1.0 - decay * decay)) {}

double OuStep(const OuParams& p, double mean, double x, double dt_s, double z) {
  return OuStepper(p, dt_s).Step(mean, x, z);
}

Eigen::Vector3d WindVelocity(const WindFieldParams& w, const GustState& g,
                             const Eigen::Vector3d& p_world) {
  return WindField(w).Velocity(g, p_world);
}

Eigen::Vector3d CurrentVelocity(const CurrentParams& c, const Eigen::Vector3d& v_wind_world) {
  Eigen::Vector3d v = c.uniform_mps + c.wind_drift_factor * v_wind_world;
  v.z() = 0.0;
  return v;
}

double WakeDeficit(const SailWake& w, double decay, const Eigen::Vector2d& p_world) {
  const double speed = w.apparent_mps.norm();
  if (!(speed > 0.0) || !(w.thrust_coefficient > 0.0)) return 0.0;
  const Eigen::Vector2d axis = w.apparent_mps / speed, d = p_world - w.p_world;
  const double x = d.dot(axis);
  if (x <= 0.0) return 0.0;
  const double spread = w.radius_m + decay * x;
  if (std::abs(axis.x() * d.y() - axis.y() * d.x()) > spread) return 0.0;
  const double r = w.radius_m / spread;
  return (1.0 - std::sqrt(1.0 - std::min(w.thrust_coefficient, 1.0))) * r * r;
}

double WakeFactor(const std::vector<SailWake>& wakes, double decay, const Eigen::Vector2d& p_world) {
  double sum = 0.0;
  for (const SailWake& w : wakes) {
    const double d = WakeDeficit(w, decay, p_world);
    sum += d * d;
  }
  return std::max(0.0, 1.0 - std::sqrt(sum));
}

}  // namespace tacksim
