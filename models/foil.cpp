#include "models/foil.h"

#include <cmath>
#include <limits>

namespace tacksim {

namespace {

// the coefficients at angle of attack `a` (wrapped) with s = sin a and c = cos a given.
FoilCoefficients Coeffs(const FoilParams& p, double a, double s, double c) {
  // distance from the nearest attached-flow direction (leading edge first at 0, trailing edge
  // first at ±180°): thin symmetric foils work both ways round.
  const double d = std::min(std::abs(a), kPi - std::abs(a));
  // logistic blend from attached to separated flow (Beard & McLain 2012, eq. 4.10, one-sided).
  const double sigma = 1.0 / (1.0 + std::exp(-(d - p.stall_rad) / p.stall_width_rad));
  // attached: lifting-line slope; sin·cos keeps it odd, a·α for small α and zero at 90°. A soft
  // sail below its luffing angle cannot hold its shape: the attached lift fades out (smoothstep).
  double luff = 1.0;
  if (p.luff_rad > 0.0 && d < p.luff_rad) {
    const double x = d / p.luff_rad;
    luff = x * x * (3.0 - 2.0 * x);
  }
  // a cambered sail meets the flow at its zero-lift angle α₀ = −2·camber (thin-aerofoil theory,
  // parabolic camber line: Abbott & von Doenhoff 1959, §4.3); a soft sail's camber blows to
  // leeward on either tack, so the shift adds to the distance from the chord's direction. The
  // lift then grows from α₀ with the lifting-line slope: sin·cos of the effective incidence.
  double se = s, ce = c;  // sin and cos of the effective incidence
  if (p.camber > 0.0) {
    const double a0 = 2.0 * p.camber, sa = std::abs(s);
    // sin α₀ and cos α₀ of the last camber asked for (the one sail's, step after step).
    thread_local double last_a0 = std::numeric_limits<double>::quiet_NaN(), cos_a0 = 1.0, sin_a0 = 0.0;
    if (a0 != last_a0) {
      last_a0 = a0;
      cos_a0 = std::cos(a0);
      sin_a0 = std::sin(a0);
    }
    // |α| + α₀ measured from the nearer attached direction (0° or 180°), sign of α kept.
    const double sd = sa * cos_a0 + std::abs(c) * sin_a0;
    const double cd = std::abs(c) * cos_a0 - sa * sin_a0;
    se = std::copysign(sd, s);
    ce = std::copysign(cd, c);
  }
  const double cl_att = luff * p.LiftSlope() * se * ce;
  // separated: flat plate, normal force cd90·sin α split into lift and drag (Hoerner 1965).
  const double cl_fp = p.cd90 * s * c;
  const double cd_induced = cl_att * cl_att / (kPi * p.efficiency * p.aspect_ratio);
  FoilCoefficients out;
  out.cl = (1.0 - sigma) * cl_att + sigma * cl_fp;
  // profile and induced drag belong to attached flow; a separated plate's drag is all in cd90.
  out.cd = (1.0 - sigma) * (p.cd0 + cd_induced) + sigma * p.cd90 * s * s;
  // a luffing soft sail flogs: the drag of a flag (Hoerner 1965, Fluid-Dynamic Drag, §3-25:
  // 0.05-0.2 of its area), in full where the attached lift has faded out.
  if (p.luff_cd > 0.0) out.cd += (1.0 - sigma) * (1.0 - luff) * p.luff_cd;
  out.stalled = sigma;
  return out;
}

}  // namespace

FoilCoefficients FoilCoeffs(const FoilParams& p, double alpha_rad) {
  const double a = WrapAngle(alpha_rad);
  return Coeffs(p, a, std::sin(a), std::cos(a));
}

double AngleOfAttack(const Eigen::Vector2d& chord, const Eigen::Vector2d& u) {
  const double cross = chord.x() * u.y() - chord.y() * u.x();
  return std::atan2(cross, chord.dot(u));
}

Eigen::Vector3d FoilForce(const FoilParams& p, double rho_kgm3, const Eigen::Vector2d& chord,
                          const Eigen::Vector3d& v_flow_body, double* alpha_out) {
  const Eigen::Vector2d u = v_flow_body.head<2>();
  const double speed2 = u.squaredNorm();
  if (speed2 < 1e-18) {
    if (alpha_out) *alpha_out = 0.0;
    return Eigen::Vector3d::Zero();
  }
  const double speed = std::sqrt(speed2);
  const Eigen::Vector2d u_hat = u / speed;
  // with a unit chord, the cross and dot products with the unit flow are sin α and cos α.
  const double sin_a = chord.x() * u_hat.y() - chord.y() * u_hat.x(), cos_a = chord.dot(u_hat);
  const double alpha = std::atan2(sin_a, cos_a);
  if (alpha_out) *alpha_out = alpha;
  const FoilCoefficients k = Coeffs(p, alpha, sin_a, cos_a);
  // drag along the flow, lift 90° counter-clockwise from it: F = q·A·(CD·û + CL·ẑ×û).
  const Eigen::Vector2d lift_dir(-u_hat.y(), u_hat.x());
  const double qa = 0.5 * rho_kgm3 * speed2 * p.area_m2;
  const Eigen::Vector2d f = qa * (k.cd * u_hat + k.cl * lift_dir);
  return Eigen::Vector3d(f.x(), f.y(), 0.0);
}

Eigen::Vector3d BluffDrag(double cda_m2, double rho_kgm3, const Eigen::Vector3d& v_flow_body) {
  return 0.5 * rho_kgm3 * cda_m2 * v_flow_body.norm() * v_flow_body;
}

}  // namespace tacksim
