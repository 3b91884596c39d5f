#pragma once
// the canoe body: its geometry (shared with hydrostatics), its resistance in surge and its
// damping in sway, heave, roll, pitch and yaw.

#include <Eigen/Core>

#include "models/param.h"
#include "models/wrench.h"

namespace tacksim {

/// Hull geometry and resistance. Hull frame: origin midship on the keel line (the bottom of the
/// canoe body), x forward, y to port, z up. The planform is parabolic,
/// half-breadth b(x) = B/2·(1 − (2x/L)²), with a flat bottom and vertical sides up to the deck.
struct HullParams {
  double length_m = 0.465;          ///< waterline length L, m, > 0
  double beam_m = 0.11;             ///< maximum beam B, m, > 0
  double depth_m = 0.07;            ///< keel line to deck, m, > 0
  double wetted_area_m2 = 0.045;    ///< wetted surface of the canoe body upright, m², > 0
  double form_factor = 0.2;         ///< k in (1 + k)·C_F, >= 0
  double wave_coeff = 0.007;        ///< C_W at hull speed (Fn = 1/√(2π)), >= 0
  double wave_exponent = 4.0;       ///< C_W ∝ (Fn / Fn_hull)^n, >= 0
  double lateral_area_m2 = 0.012;   ///< hull's underwater side area, m², >= 0
  double crossflow_cd = 1.0;        ///< cross-flow drag coefficient of the hull side, >= 0
  double heave_damping_nspm = 10.0; ///< linear heave damping, N·s/m, >= 0
  double roll_damping_nms = 0.06;   ///< linear roll damping, N·m·s/rad, >= 0
  double pitch_damping_nms = 0.3;   ///< linear pitch damping, N·m·s/rad, >= 0
  double yaw_damping_nms = 0.01;    ///< linear yaw damping, N·m·s/rad, >= 0
  int columns_long = 16;            ///< hydrostatic columns along the hull, >= 2
  int columns_lat = 4;              ///< hydrostatic columns across the hull, >= 2

  /// Half-breadth of the waterplane at station x (hull frame), m.
  double HalfBreadth(double x_m) const {
    const double s = 2.0 * x_m / length_m;
    return s >= 1.0 || s <= -1.0 ? 0.0 : 0.5 * beam_m * (1.0 - s * s);
  }
  /// Waterplane area of the continuous planform, (2/3)·L·B, m².
  double WaterplaneArea() const { return 2.0 / 3.0 * length_m * beam_m; }

  template <class A>
  void Serialize(A& a) {
    a.Scalar("length_m", length_m, Between(0.1, 5.0, kWhyBoatMass));
    a.Scalar("beam_m", beam_m, Between(0.02, 2.0, kWhyBoatMass));
    a.Scalar("depth_m", depth_m, Between(0.005, 1.0, kWhyBoatMass));
    a.Scalar("wetted_area_m2", wetted_area_m2, AboveUpTo(0.0, 20.0, kWhyBoatMass));
    a.Scalar("form_factor", form_factor, Between(0.0, 2.0, "1 + k: hulls have 1.1-1.5"));
    a.Scalar("wave_coeff", wave_coeff, Between(0.0, 100.0, "a fitted wave-resistance coefficient"));
    a.Scalar("wave_exponent", wave_exponent, Between(0.0, 10.0, "a fitted wave-resistance exponent"));
    a.Scalar("lateral_area_m2", lateral_area_m2, Between(0.0, 10.0, kWhyBoatMass));
    a.Scalar("crossflow_cd", crossflow_cd, Between(0.0, 5.0, "a bluff body's drag coefficient is about 1"));
    const char* damping = "hydrodynamic damping of a boat of at most 500 kg";
    a.Scalar("heave_damping_nspm", heave_damping_nspm, Between(0.0, 1e4, damping));
    a.Scalar("roll_damping_nms", roll_damping_nms, Between(0.0, 1e4, damping));
    a.Scalar("pitch_damping_nms", pitch_damping_nms, Between(0.0, 1e4, damping));
    a.Scalar("yaw_damping_nms", yaw_damping_nms, Between(0.0, 1e4, damping));
    a.Integer("columns_long", columns_long, Between(2, 400, "buoyancy columns: cost grows with their number"));
    a.Integer("columns_lat", columns_lat, Between(2, 100, "buoyancy columns: cost grows with their number"));
  }
};

/// ITTC-1957 model–ship correlation line, C_F = 0.075 / (log10 Re − 2)², with Re clamped to at
/// least 1e5 where the line is still meaningful.
double IttcFrictionCoefficient(double reynolds);

/// Froude number at hull speed, where the bow wave's length equals the hull: 1/√(2π).
double HullSpeedFroude();

/// Total resistance coefficient (1 + k)·C_F + C_W at surge speed `u_mps` (m/s, any sign).
double HullResistanceCoefficient(const HullParams& p, double u_mps, double nu_m2ps, double g_mps2);

/// Resistance and damping wrench (body frame, about the point from which `r_center_body`, the
/// hull's centre of lateral resistance, is measured) for a hull moving at `v_body` relative to
/// the water with angular velocity `w_body`; `up_body` is world +z seen in the body frame (heave
/// damping acts on the vertical velocity, not on body z, which tilts with heel).
Wrench HullWrench(const HullParams& p, double rho_kgm3, double nu_m2ps, double g_mps2,
                  const Eigen::Vector3d& v_body, const Eigen::Vector3d& w_body,
                  const Eigen::Vector3d& r_center_body, const Eigen::Vector3d& up_body);

}  // namespace tacksim
