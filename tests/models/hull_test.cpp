#include "models/hull.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tacksim {
namespace {

constexpr double kRho = 1000.0, kNu = 1.0e-6, kG = 9.81;

TEST(HullTest, IttcLineMatchesItsFormula) {
  EXPECT_NEAR(IttcFrictionCoefficient(1e6), 0.075 / 16.0, 1e-15);
  EXPECT_NEAR(IttcFrictionCoefficient(1e7), 0.075 / 25.0, 1e-15);
  // below 1e5 the line is held at its 1e5 value.
  EXPECT_EQ(IttcFrictionCoefficient(10.0), IttcFrictionCoefficient(1e5));
}

TEST(HullTest, HullSpeedOfTheTestbedBoatIsAbout085) {
  const HullParams p;
  const double u_hull = HullSpeedFroude() * std::sqrt(kG * p.length_m);
  EXPECT_NEAR(u_hull, std::sqrt(kG * p.length_m / (2.0 * kPi)), 1e-12);
  EXPECT_NEAR(u_hull, 0.85, 0.01);  // DESIGN.md §5
}

TEST(HullTest, WaveMakingClimbsSteeplyPastHullSpeed) {
  const HullParams p;
  const double u_hull = HullSpeedFroude() * std::sqrt(kG * p.length_m);
  // C_T rises with speed past hull speed even though C_F falls.
  double prev = HullResistanceCoefficient(p, 0.5 * u_hull, kNu, kG);
  for (double f = 0.6; f <= 2.0; f += 0.1) {
    const double ct = HullResistanceCoefficient(p, f * u_hull, kNu, kG);
    if (f > 0.9) {
      EXPECT_GT(ct, prev) << f;
    }
    prev = ct;
  }
  // the wave part scales as (Fn/Fn_hull)^n: 1.2 against 0.8 of hull speed is 1.5^n.
  HullParams waves_only = p;
  waves_only.form_factor = -1.0;  // removes (1 + k)·C_F
  const double ratio = HullResistanceCoefficient(waves_only, 1.2 * u_hull, kNu, kG) /
                       HullResistanceCoefficient(waves_only, 0.8 * u_hull, kNu, kG);
  EXPECT_NEAR(ratio, std::pow(1.5, p.wave_exponent), 1e-9);
}

TEST(HullTest, ResistanceAndDampingOpposeMotion) {
  const HullParams p;
  const Eigen::Vector3d up(0, 0, 1), r0 = Eigen::Vector3d::Zero();
  for (double u : {-0.5, 0.3, 1.2}) {
    const Wrench w = HullWrench(p, kRho, kNu, kG, Eigen::Vector3d(u, 0, 0), Eigen::Vector3d::Zero(), r0, up);
    EXPECT_LT(w.force.x() * u, 0.0) << u;
    EXPECT_NEAR(-w.force.x() * std::abs(u) / u,
                0.5 * kRho * p.wetted_area_m2 * u * u * HullResistanceCoefficient(p, u, kNu, kG), 1e-12);
  }
  const Wrench sway = HullWrench(p, kRho, kNu, kG, Eigen::Vector3d(0, 0.2, 0), Eigen::Vector3d::Zero(), r0, up);
  EXPECT_LT(sway.force.y(), 0.0);
  EXPECT_NEAR(sway.torque.z(), 0.0, 1e-15);  // symmetric strips: no yaw from pure sway
  const Eigen::Vector3d w_body(0.3, -0.2, 0.5);
  const Wrench turn = HullWrench(p, kRho, kNu, kG, Eigen::Vector3d::Zero(), w_body, r0, up);
  for (int i = 0; i < 3; ++i) EXPECT_LT(turn.torque[i] * w_body[i], 0.0) << i;
}

TEST(HullTest, HeaveDampingActsOnVerticalVelocityOnly) {
  const HullParams p;
  const double heel = 25.0 * kDegToRad;
  const Eigen::Vector3d up_body(0, std::sin(heel), std::cos(heel));  // world up seen heeled
  // a velocity along the water surface (perpendicular to up) is not damped in heave.
  const Eigen::Vector3d horizontal = Eigen::Vector3d(0, std::cos(heel), -std::sin(heel)) * 0.1;
  HullParams no_sway = p;
  no_sway.crossflow_cd = 0.0;
  const Wrench w = HullWrench(no_sway, kRho, kNu, kG, horizontal, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), up_body);
  EXPECT_NEAR(w.force.norm(), 0.0, 1e-15);
  const Wrench v = HullWrench(no_sway, kRho, kNu, kG, 0.1 * up_body, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), up_body);
  EXPECT_NEAR(v.force.dot(up_body), -p.heave_damping_nspm * 0.1, 1e-12);
}

}  // namespace
}  // namespace tacksim
