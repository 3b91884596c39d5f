#include "models/hydrostatics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "models/boat.h"

namespace tacksim {
namespace {

constexpr double kRho = 1000.0, kG = 9.81;

Eigen::Matrix3d Heel(double roll_rad) { return Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

// height of the reference point at which the hull at orientation R displaces `mass_kg`.
double FloatHeight(const HullColumns& c, const Eigen::Matrix3d& R, double mass_kg) {
  double lo = -1.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (kRho * Hydrostatics(c, kRho, kG, mid, R).volume_m3 > mass_kg ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(HydrostaticsTest, ColumnsCoverTheParabolicWaterplane) {
  const HullParams p;
  const HullColumns c = BuildHullColumns(p, Eigen::Vector3d::Zero(), 0.0, Eigen::Vector3d::Zero());
  double area = 0.0;
  for (double a : c.area_m2) area += a;
  // each strip holds the exact integral of the planform over it.
  EXPECT_NEAR(area / p.WaterplaneArea(), 1.0, 1e-12);
}

TEST(HydrostaticsTest, UprightVolumeIsWaterplaneTimesDraftPlusAppendages) {
  const HullParams p;
  const double v_app = 6e-5;
  const HullColumns c = BuildHullColumns(p, Eigen::Vector3d::Zero(), v_app, Eigen::Vector3d(0, 0, -0.2));
  double area = 0.0;
  for (double a : c.area_m2) area += a;
  for (double draft : {0.005, 0.02, 0.05}) {
    const HydrostaticResult r = Hydrostatics(c, kRho, kG, -draft, Eigen::Matrix3d::Identity());
    EXPECT_NEAR(r.volume_m3, area * draft + v_app, 1e-15) << draft;
    // Archimedes: ρ·g·V straight up, on the centreline.
    EXPECT_NEAR(r.wrench.force.z(), kRho * kG * r.volume_m3, 1e-12);
    EXPECT_NEAR(r.wrench.force.head<2>().norm(), 0.0, 1e-15);
    EXPECT_NEAR(r.centroid_body.y(), 0.0, 1e-15);
  }
  // out of the water: nothing; deck under: the whole hull.
  EXPECT_EQ(Hydrostatics(c, kRho, kG, 1.0, Eigen::Matrix3d::Identity()).volume_m3, 0.0);
  EXPECT_NEAR(Hydrostatics(c, kRho, kG, -1.0, Eigen::Matrix3d::Identity()).volume_m3,
              area * p.depth_m + v_app, 1e-15);
}

TEST(HydrostaticsTest, RightingMomentIsPositiveAndRisesFrom0To30DegreesOfHeel) {
  const BoatParams b;
  const MassProperties m = ComputeMassProperties(b);
  const HullColumns c = BuildHullColumns(b.hull, m.cog_hull, b.appendage_volume_m3, b.BulbCentre());
  double prev = 0.0;
  for (double deg = 0.0; deg <= 30.0 + 1e-9; deg += 2.5) {
    const Eigen::Matrix3d R = Heel(deg * kDegToRad);
    const double z = FloatHeight(c, R, m.mass_kg);
    const HydrostaticResult h = Hydrostatics(c, kRho, kG, z, R);
    // gravity acts at the CoG, so the righting moment is the buoyancy's moment about it, opposing
    // the heel (about −x for a heel about +x).
    const double righting = -h.wrench.torque.x();
    if (deg == 0.0) {
      EXPECT_NEAR(righting, 0.0, 1e-12);
    } else {
      EXPECT_GT(righting, prev) << deg;
    }
    prev = righting;
  }
}

TEST(HydrostaticsTest, PitchAndHeaveRestoreByThemselves) {
  const BoatParams b;
  const MassProperties m = ComputeMassProperties(b);
  const HullColumns c = BuildHullColumns(b.hull, m.cog_hull, b.appendage_volume_m3, b.BulbCentre());
  const double z0 = FloatHeight(c, Eigen::Matrix3d::Identity(), m.mass_kg);
  // deeper: more buoyancy than weight; higher: less.
  EXPECT_GT(Hydrostatics(c, kRho, kG, z0 - 0.005, Eigen::Matrix3d::Identity()).wrench.force.z(), m.mass_kg * kG);
  EXPECT_LT(Hydrostatics(c, kRho, kG, z0 + 0.005, Eigen::Matrix3d::Identity()).wrench.force.z(), m.mass_kg * kG);
  // bow down (positive pitch about +y): the moment lifts the bow back (negative about y).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(5.0 * kDegToRad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT(Hydrostatics(c, kRho, kG, FloatHeight(c, R, m.mass_kg), R).wrench.torque.y(), 0.0);
}

// the volume and its centroid as a plain sum over the columns, each wet from its base to the
// surface (clipped to the column), for any attitude.
HydrostaticResult ColumnSum(const HullColumns& c, double z_ref, const Eigen::Matrix3d& R) {
  HydrostaticResult out;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  constexpr int kSlices = 2000;  // along each column: no closed form of ours enters
  for (size_t i = 0; i < c.area_m2.size(); ++i) {
    for (int k = 0; k < kSlices; ++k) {
      const Eigen::Vector3d r(c.x_m[i], c.y_m[i], c.base_z_m + (k + 0.5) * c.height_m / kSlices);
      if (z_ref + R.row(2).dot(r) >= 0.0) continue;
      const double v = c.area_m2[i] * c.height_m / kSlices;
      out.volume_m3 += v;
      moment += v * r;
    }
  }
  out.centroid_body = moment / out.volume_m3;
  return out;
}

TEST(HydrostaticsTest, VolumeAndCentreOfBuoyancyMatchAColumnSumAtAnyAttitude) {
  const BoatParams b;
  const MassProperties m = ComputeMassProperties(b);
  const HullColumns c = BuildHullColumns(b.hull, m.cog_hull, 0.0, b.BulbCentre());
  const double z_float = FloatHeight(c, Eigen::Matrix3d::Identity(), m.mass_kg);
  // small attitudes, where every column crosses the surface (the moments' fast path), and large
  // ones, where the bilge lifts out or the deck goes under (the per-column loop); both must agree
  // with the sum to its slicing error.
  int checked = 0;
  for (double roll_deg : {0.0, 2.0, -3.0, 8.0, 25.0, 60.0, 120.0}) {
    for (double pitch_deg : {0.0, 1.5, -4.0, 15.0}) {
      for (double dz : {0.0, 0.004, -0.006, 0.03}) {
        const Eigen::Matrix3d R = (Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()))
                                      .toRotationMatrix();
        const HydrostaticResult want = ColumnSum(c, z_float + dz, R);
        if (want.volume_m3 <= 0.0) continue;
        const HydrostaticResult got = Hydrostatics(c, kRho, kG, z_float + dz, R);
        const double tol_v = 2e-3 * want.volume_m3, tol_r = 2e-3 * b.hull.length_m;
        EXPECT_NEAR(got.volume_m3, want.volume_m3, tol_v) << roll_deg << " " << pitch_deg << " " << dz;
        EXPECT_LT((got.centroid_body - want.centroid_body).norm(), tol_r) << roll_deg << " " << pitch_deg << " " << dz;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 80);
}

}  // namespace
}  // namespace tacksim
