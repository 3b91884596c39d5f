#include "models/wind.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

double JetCentrelineSpeed(const BlowerParams& b, double x_m) {
  if (x_m < 0.0) return 0.0;
  const double x_core = b.core_diameters * b.diameter_m;
  return x_m <= x_core ? b.speed_mps : b.speed_mps * x_core / x_m;
}

Eigen::Vector3d JetVelocity(const BlowerParams& b, double speed_scale,
                            const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d axis(std::cos(b.direction_rad), std::sin(b.direction_rad), 0.0);
  const Eigen::Vector3d d = p_world - b.p_world;
  const double x = d.dot(axis);
  if (x <= 0.0) return Eigen::Vector3d::Zero();
  const double r2 = (d - x * axis).squaredNorm();
  const double x_core = b.core_diameters * b.diameter_m;
  const double r_half = b.spread_rate * std::max(x, x_core);
  const double u = speed_scale * JetCentrelineSpeed(b, x) *
                   std::exp(-std::log(2.0) * r2 / (r_half * r_half));
  return u * axis;
}

double OuStep(const OuParams& p, double mean, double x, double dt_s, double z) {
  const double decay = std::exp(-dt_s / p.tau_s);
  return mean + (x - mean) * decay + p.sigma * std::sqrt(1.0 - decay * decay) * z;
}

Eigen::Vector3d WindVelocity(const WindFieldParams& w, const GustState& g,
                             const Eigen::Vector3d& p_world) {
  Eigen::Vector3d v = w.ambient_mps;
  for (size_t i = 0; i < w.blowers.size(); ++i) {
    const double scale = i < g.blower_scale.size() ? g.blower_scale[i] : 1.0;
    v += JetVelocity(w.blowers[i], scale, p_world);
  }
  const double speed = v.norm();
  if (speed < 1e-9) return v;
  // speed gust along the local wind, never reversing it; then the direction gust.
  const double gusted = std::max(0.0, speed + g.speed_mps);
  v *= gusted / speed;
  const double c = std::cos(g.direction_rad), s = std::sin(g.direction_rad);
  return Eigen::Vector3d(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

Eigen::Vector3d CurrentVelocity(const CurrentParams& c, const Eigen::Vector3d& v_wind_world) {
  Eigen::Vector3d v = c.uniform_mps + c.wind_drift_factor * v_wind_world;
  v.z() = 0.0;
  return v;
}

}  // namespace tacksim
