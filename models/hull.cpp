#include "models/hull.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

double IttcFrictionCoefficient(double reynolds) {
  const double re = std::max(reynolds, 1e5);
  const double d = std::log10(re) - 2.0;
  return 0.075 / (d * d);
}

double HullSpeedFroude() { return 1.0 / std::sqrt(2.0 * kPi); }

double HullResistanceCoefficient(const HullParams& p, double u_mps, double nu_m2ps,
                                 double g_mps2) {
  const double u = std::abs(u_mps);
  const double cf = IttcFrictionCoefficient(u * p.length_m / nu_m2ps);
  // wave making: negligible at low Froude number, climbing steeply past hull speed.
  const double fn = u / std::sqrt(g_mps2 * p.length_m);
  const double ratio = fn / HullSpeedFroude();
  // the default exponent is 4: two squarings instead of std::pow, which is the costlier call here.
  const double cw = p.wave_coeff * (p.wave_exponent == 4.0 ? (ratio * ratio) * (ratio * ratio) : std::pow(ratio, p.wave_exponent));
  return (1.0 + p.form_factor) * cf + cw;
}

Wrench HullWrench(const HullParams& p, double rho_kgm3, double nu_m2ps, double g_mps2,
                  const Eigen::Vector3d& v_body, const Eigen::Vector3d& w_body,
                  const Eigen::Vector3d& r_center_body, const Eigen::Vector3d& up_body) {
  Wrench w;
  // surge resistance R = ½ρSu²·C_T at the centre of lateral resistance.
  const double u = v_body.x();
  const double ct = HullResistanceCoefficient(p, u, nu_m2ps, g_mps2);
  const Eigen::Vector3d f_surge(-0.5 * rho_kgm3 * p.wetted_area_m2 * ct * u * std::abs(u), 0, 0);
  w += ForceAt(f_surge, r_center_body);

  // sway and yaw: cross-flow drag on strips along the hull (Faltinsen 1990, §6), so that a
  // hull turning in place is damped as well as one sliding sideways.
  constexpr int kStrips = 8;
  const double strip_area = p.lateral_area_m2 / kStrips;
  const double dx = p.length_m / kStrips;
  for (int i = 0; i < kStrips; ++i) {
    const double x = -0.5 * p.length_m + (i + 0.5) * dx;
    const double v_local = v_body.y() + w_body.z() * x;
    const double fy = -0.5 * rho_kgm3 * p.crossflow_cd * strip_area * v_local * std::abs(v_local);
    w += ForceAt(Eigen::Vector3d(0, fy, 0), r_center_body + Eigen::Vector3d(x, 0, 0));
  }

  // heave, roll, pitch, yaw: linear damping standing in for wave radiation and viscous losses.
  w += ForceAt(-p.heave_damping_nspm * v_body.dot(up_body) * up_body, r_center_body);
  w.torque.x() -= p.roll_damping_nms * w_body.x();
  w.torque.y() -= p.pitch_damping_nms * w_body.y();
  w.torque.z() -= p.yaw_damping_nms * w_body.z();
  return w;
}

}  // namespace tacksim
