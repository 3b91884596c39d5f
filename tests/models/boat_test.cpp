#include "models/boat.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tacksim {
namespace {

TEST(BoatTest, MassPropertiesAddUpAndTheBallastKeepsTheCentreOfGravityLow) {
  const BoatParams b;
  const MassProperties m = ComputeMassProperties(b);
  EXPECT_NEAR(m.mass_kg, b.hull_mass_kg + b.fin_mass_kg + b.bulb_mass_kg, 1e-15);
  const double z = (b.hull_mass_kg * b.hull_cog_z_m - b.fin_mass_kg * 0.5 * b.fin_depth_m -
                    b.bulb_mass_kg * b.fin_depth_m) / m.mass_kg;
  EXPECT_NEAR(m.cog_hull.z(), z, 1e-15);
  EXPECT_LT(m.cog_hull.z(), 0.0);  // below the keel line
  // symmetric about the centreline: no products of inertia with y.
  EXPECT_EQ(m.inertia_cog(0, 1), 0.0);
  EXPECT_EQ(m.inertia_cog(1, 2), 0.0);
  // triangle inequality of a physical inertia tensor.
  const Eigen::Vector3d d = m.inertia_cog.diagonal();
  EXPECT_LE(d.x(), d.y() + d.z());
  EXPECT_LE(d.y(), d.x() + d.z());
  EXPECT_LE(d.z(), d.x() + d.y());
}

TEST(BoatTest, InertiaScaleScalesInertiaButNotMass) {
  BoatParams b;
  const MassProperties m1 = ComputeMassProperties(b);
  b.inertia_scale = 2.5;
  const MassProperties m2 = ComputeMassProperties(b);
  EXPECT_EQ(m1.mass_kg, m2.mass_kg);
  EXPECT_NEAR((m2.inertia_cog - 2.5 * m1.inertia_cog).norm(), 0.0, 1e-15);
}

TEST(BoatTest, ApparentWindAngleIsWhereTheWindComesFrom) {
  // air moving aft along the boat: head to wind.
  EXPECT_NEAR(ApparentWindAngle(Eigen::Vector3d(-1, 0, 0)), 0.0, 1e-15);
  // air moving to starboard: the wind comes from port, +90°.
  EXPECT_NEAR(ApparentWindAngle(Eigen::Vector3d(0, -1, 0)), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(ApparentWindAngle(Eigen::Vector3d(0, 1, 0)), -0.5 * kPi, 1e-15);
}

TEST(BoatTest, TrimLawAndFreeBoomGoToLeeward) {
  const SailTrimParams t;
  EXPECT_NEAR(TrimSheet(t, 90.0 * kDegToRad), 90.0 * kDegToRad - t.target_aoa_rad, 1e-15);
  EXPECT_NEAR(TrimSheet(t, -90.0 * kDegToRad), 90.0 * kDegToRad - t.target_aoa_rad, 1e-15);
  EXPECT_EQ(TrimSheet(t, 0.0), t.sheet_min_rad);
  EXPECT_EQ(TrimSheet(t, kPi), t.sheet_max_rad);
  // wind from port: the boom swings to starboard (positive), stopped by the sheet.
  EXPECT_NEAR(BoomAngle(0.5, 1.2), 0.5, 1e-15);
  EXPECT_NEAR(BoomAngle(0.5, -1.2), -0.5, 1e-15);
  // a slack sheet lets the boom line up with the wind: it luffs.
  EXPECT_NEAR(BoomAngle(1.0, 0.3), 0.3, 1e-15);
}

}  // namespace
}  // namespace tacksim
