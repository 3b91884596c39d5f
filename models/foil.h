#pragma once
// lifting surfaces (sail, keel, rudder): lift and drag coefficients over the full ±180° angle of
// attack, and the force of a foil whose span lies along the body z axis.

#include <Eigen/Core>

#include "models/param.h"
#include "models/wrench.h"

namespace tacksim {

/// Planform and section of one foil. Lift slope from lifting-line theory, induced drag with an
/// Oswald efficiency, and a logistic blend into flat-plate behaviour past stall.
struct FoilParams {
  double area_m2 = 0.02;          ///< planform area, m², > 0
  double aspect_ratio = 3.0;      ///< span² / area, > 0
  double stall_rad = 12.0 * kDegToRad;       ///< blend centre, (0, 90°)
  double stall_width_rad = 3.0 * kDegToRad;  ///< blend width, > 0
  double cd0 = 0.01;              ///< zero-lift profile drag, >= 0
  double cd90 = 1.2;              ///< flat-plate normal-force coefficient at 90°, > 0 (≈1.2 at AR 2)
  double efficiency = 0.9;        ///< Oswald span efficiency, (0, 1]
  double luff_rad = 0.0;          ///< soft sails: within this angle of either attached direction (0°,
                                  ///< 180°) the sail luffs and its
                                  ///< attached lift fades to zero (0: a rigid foil), [0, 45°)
  double luff_cd = 0.0;           ///< soft sails: the drag coefficient a luffing (flogging) sail adds,
                                  ///< in full where it luffs wholly, fading with the luff (0: none)
  double camber = 0.0;            ///< soft sails: depth / chord of the sail's curve, which the wind
                                  ///< blows to leeward on either tack; shifts the attached lift
                                  ///< by the zero-lift angle 2·camber (rad), [0, 0.2]

  /// Lift slope per radian, 2π·AR/(AR+2) (Prandtl lifting line with Helmbold's low-AR form).
  double LiftSlope() const { return 2.0 * kPi * aspect_ratio / (aspect_ratio + 2.0); }

  template <class A>
  void Serialize(A& a) {
    a.Scalar("area_m2", area_m2, AboveUpTo(0.0, 10.0, "a foil of a boat of at most 5 m"));
    a.Scalar("aspect_ratio", aspect_ratio, Between(0.1, 50.0, "a low fin to a glider's wing"));
    a.Angle("stall_deg", stall_rad, Because(Range{0.0, 90.0, true, true}, "an angle of attack short of square"));
    a.Angle("stall_width_deg", stall_width_rad, AboveUpTo(0.0, 90.0, "an angle of attack"));
    a.Scalar("cd0", cd0, Between(0.0, 1.0, "a foil's profile drag is about 0.01"));
    a.Scalar("cd90", cd90, AboveUpTo(0.0, 3.0, "a flat plate square to the flow has about 1.2-2"));
    a.Scalar("efficiency", efficiency, Because(Range{0.0, 1.0, true, false}, "Oswald's span efficiency"));
    a.Angle("luff_deg", luff_rad, Because(Range{0.0, 45.0, false, true}, "a soft sail luffs within the no-go zone"));
    a.Scalar("camber", camber, Between(0.0, 0.2, "a sail's draft is 5-15% of its chord"));
    a.Scalar("luff_cd", luff_cd, Between(0.0, 1.0, "a flag's flutter drag is 0.05-0.2 of its area (Hoerner 1965)"));
  }
};

struct FoilCoefficients {
  double cl = 0.0;     ///< lift coefficient (odd in alpha)
  double cd = 0.0;     ///< drag coefficient (even in alpha), > 0
  double stalled = 0;  ///< blend weight of the flat-plate model, [0, 1]
};

/// Lift and drag coefficients at angle of attack `alpha_rad` (any value; wrapped to ±180°).
FoilCoefficients FoilCoeffs(const FoilParams& p, double alpha_rad);

/// Signed angle of attack (rad, (-π, π]) of flow `u` (2-D, in the foil's plane) on a chord whose
/// leading-to-trailing-edge direction is `chord`. Positive when the flow comes from the chord's
/// starboard-to-port side, i.e. rotated counter-clockwise from the chord.
double AngleOfAttack(const Eigen::Vector2d& chord, const Eigen::Vector2d& u);

/// Force (body frame, N) on a foil with span along body z and chord direction `chord` (unit,
/// body x–y plane) in a fluid of density `rho_kgm3` flowing past it at `v_flow_body` (fluid
/// velocity minus the velocity of the foil's centre of pressure). Only the flow in the x–y plane
/// counts: flow along the span makes no lift (so a heeled sail loses drive by itself).
Eigen::Vector3d FoilForce(const FoilParams& p, double rho_kgm3, const Eigen::Vector2d& chord,
                          const Eigen::Vector3d& v_flow_body, double* alpha_out = nullptr);

/// Bluff-body drag (body frame, N) of drag area `cda_m2` (C_D·A) in flow `v_flow_body`:
/// ½ρ·CdA·|u|·u, along the flow. Stands for the mast, rigging and topsides (windage).
Eigen::Vector3d BluffDrag(double cda_m2, double rho_kgm3, const Eigen::Vector3d& v_flow_body);

/// Chord direction of a foil turned by `angle_rad` counter-clockwise about body z from a chord
/// pointing aft (−x): the trailing edge swings to starboard for positive angles.
inline Eigen::Vector2d ChordAft(double angle_rad) {
  return Eigen::Vector2d(-std::cos(angle_rad), -std::sin(angle_rad));
}

}  // namespace tacksim
