#pragma once
// the boat as data: hull, keel fin and bulb, rudder, rig, and their masses; and what follows
// from them (centre of gravity, inertia). Positions are in the hull frame (see hull.h).

#include <string>

#include <Eigen/Core>

#include "models/foil.h"
#include "models/hull.h"
#include "models/param.h"

namespace tacksim {

struct BoatParams {
  std::string name = "testbed";
  HullParams hull;
  double hull_mass_kg = 0.32;      ///< hull, deck, rig, servos, battery, > 0
  double hull_cog_z_m = 0.05;      ///< height of that mass's centre above the keel line, m

  // keel fin and bulb: the ballast that keeps the centre of gravity low.
  FoilParams keel{0.02, 2.0, 14.0 * kDegToRad, 3.0 * kDegToRad, 0.02, 1.2, 0.9};
  double keel_x_m = 0.0;           ///< station of the fin's centre of pressure, m
  double fin_depth_m = 0.20;       ///< keel line to bulb centre, m, > 0
  double fin_mass_kg = 0.04;       ///< >= 0
  double bulb_mass_kg = 0.55;      ///< > 0
  double bulb_length_m = 0.10;     ///< > 0
  double bulb_radius_m = 0.013;    ///< > 0
  double appendage_volume_m3 = 6.0e-5;  ///< fin + bulb displacement, m³, >= 0

  FoilParams rudder{0.015, 2.0, 15.0 * kDegToRad, 3.0 * kDegToRad, 0.02, 1.2, 0.9};
  Eigen::Vector3d rudder_cp_m{-0.21, 0.0, -0.04};  ///< rudder centre of pressure, m

  FoilParams sail{0.2, 2.2, 28.0 * kDegToRad, 6.0 * kDegToRad, 0.25, 1.3, 0.6};
  Eigen::Vector3d mast_m{0.06, 0.0, 0.07};  ///< mast step on deck, m
  double sail_ce_height_m = 0.30;  ///< centre of effort above the mast step, m, > 0
  double sail_ce_aft_m = 0.13;     ///< centre of effort aft of the mast along the boom, m, >= 0

  double windage_cda_m2 = 0.03;    ///< drag area of mast, rigging and topsides, m², >= 0
  Eigen::Vector3d windage_center_m{-0.03, 0.0, 0.2};  ///< where windage acts, m

  double inertia_scale = 1.0;      ///< multiplies the inertia tensor (not the mass), > 0
  /// The water the hull and fins carry with them when they accelerate (added mass, Newman 1977,
  /// Marine Hydrodynamics §4.13), as fractions of the boat's mass (surge, sway) and of its yaw
  /// inertia (yaw): the hydrodynamic inertia the rigid body lacks. 0: none.
  double added_mass_surge = 0.0, added_mass_sway = 0.0, added_inertia_yaw = 0.0;

  /// Centre of pressure of the keel fin (40% of its span down), hull frame, m.
  Eigen::Vector3d KeelCp() const { return {keel_x_m, 0.0, -0.4 * fin_depth_m}; }
  /// Centre of the bulb, hull frame, m.
  Eigen::Vector3d BulbCentre() const { return {keel_x_m, 0.0, -fin_depth_m}; }
  /// Hull's centre of lateral resistance: midship, half way down to a typical draft.
  Eigen::Vector3d HullCentre() const { return {0.0, 0.0, 0.01}; }

  template <class A>
  void Serialize(A& a) {
    a.String("name", name);
    a.Struct("hull", hull);
    a.Scalar("hull_mass_kg", hull_mass_kg, Between(0.01, 500.0, kWhyBoatMass));
    a.Scalar("hull_cog_z_m", hull_cog_z_m, Between(-2.0, 2.0, kWhyOnBoat));
    a.Struct("keel", keel);
    a.Scalar("keel_x_m", keel_x_m, Between(-2.0, 2.0, kWhyOnBoat));
    a.Scalar("fin_depth_m", fin_depth_m, AboveUpTo(0.0, 3.0, kWhyOnBoat));
    a.Scalar("fin_mass_kg", fin_mass_kg, Between(0.0, 500.0, kWhyBoatMass));
    a.Scalar("bulb_mass_kg", bulb_mass_kg, AboveUpTo(0.0, 500.0, kWhyBoatMass));
    a.Scalar("bulb_length_m", bulb_length_m, AboveUpTo(0.0, 3.0, kWhyOnBoat));
    a.Scalar("bulb_radius_m", bulb_radius_m, AboveUpTo(0.0, 1.0, kWhyOnBoat));
    a.Scalar("appendage_volume_m3", appendage_volume_m3, Between(0.0, 1.0, kWhyBoatMass));
    a.Struct("rudder", rudder);
    a.Vector("rudder_cp_m", rudder_cp_m, Between(-5.0, 5.0, kWhyOnBoat));
    a.Struct("sail", sail);
    a.Vector("mast_m", mast_m, Between(-5.0, 5.0, kWhyOnBoat));
    a.Scalar("sail_ce_height_m", sail_ce_height_m, AboveUpTo(0.0, 10.0, kWhyOnBoat));
    a.Scalar("sail_ce_aft_m", sail_ce_aft_m, Between(0.0, 2.0, kWhyOnBoat));
    a.Scalar("windage_cda_m2", windage_cda_m2, Between(0.0, 10.0, kWhyBoatMass));
    a.Vector("windage_center_m", windage_center_m, Between(-5.0, 5.0, kWhyOnBoat));
    a.Scalar("inertia_scale", inertia_scale,
             Between(0.01, 100.0, "the inertia experiment's factor on mass and moments (the paper's 0.5-4)"));
    const char* why_added = "a slender hull carries 2-10% of its mass in surge; a keel boat about its mass in sway and yaw";
    a.Scalar("added_mass_surge", added_mass_surge, Between(0.0, 1.0, why_added));
    a.Scalar("added_mass_sway", added_mass_sway, Between(0.0, 3.0, why_added));
    a.Scalar("added_inertia_yaw", added_inertia_yaw, Between(0.0, 3.0, why_added));
  }
};

struct MassProperties {
  double mass_kg = 0.0;
  Eigen::Vector3d cog_hull = Eigen::Vector3d::Zero();        ///< centre of gravity, hull frame
  Eigen::Matrix3d inertia_cog = Eigen::Matrix3d::Identity();  ///< kg·m² about the CoG, hull axes
};

/// Mass, centre of gravity and inertia of the hull (a box of its length, beam and depth), the fin
/// (a thin slab) and the bulb (a cylinder along x), by the parallel-axis theorem; the inertia is
/// then multiplied by `inertia_scale`.
MassProperties ComputeMassProperties(const BoatParams& b);

/// Sail trim law: the sheet lets the boom out to the apparent wind angle minus the target angle of
/// attack, within the sheet's limits.
struct SailTrimParams {
  double target_aoa_rad = 15.0 * kDegToRad;  ///< (0, 90°)
  double sheet_min_rad = 5.0 * kDegToRad;    ///< [0, 90°]
  double sheet_max_rad = 85.0 * kDegToRad;   ///< [0, 90°], >= sheet_min

  template <class A>
  void Serialize(A& a) {
    a.Angle("target_aoa_deg", target_aoa_rad, Because(Range{0.0, 90.0, true, true}, "an angle of attack short of square"));
    a.Angle("sheet_min_deg", sheet_min_rad, Between(0.0, 90.0, "the boom's travel from the centreline"));
    a.Angle("sheet_max_deg", sheet_max_rad, Between(0.0, 90.0, "the boom's travel from the centreline"));
  }
};

/// Apparent wind angle (rad, (−π, π]): where the wind comes from, measured from the bow,
/// positive to port. `v_app_body` is the air's velocity relative to the boat.
double ApparentWindAngle(const Eigen::Vector3d& v_app_body);

/// Sheet angle (rad, >= 0) the trim law asks for at apparent wind angle `awa_rad`.
double TrimSheet(const SailTrimParams& p, double awa_rad);

/// Boom angle (rad, positive turns the boom's end to starboard) of a sail that swings freely to
/// leeward until the sheet of angle `sheet_rad` stops it.
double BoomAngle(double sheet_rad, double awa_rad);

}  // namespace tacksim
