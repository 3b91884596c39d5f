// plane geometry: footprint distances, the hull outline, clearance and Euler angles.

#include "models/geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace tacksim {
namespace {

constexpr double kTol = 1e-12;  // closed forms in double precision

TEST(FootprintTest, DistanceToABoxAndACylinderIsSignedAndExact) {
  ObstacleParams box;
  box.center_m = {4.0, 5.0};
  box.size_m = {0.4, 0.2};
  const Footprint b(box);
  EXPECT_NEAR(b.Distance({4.5, 5.0}), 0.3, kTol);                      // off the x face
  EXPECT_NEAR(b.Distance({4.0, 5.0}), -0.1, kTol);                     // centre: the nearer face
  EXPECT_NEAR(b.Distance({4.5, 5.4}), std::hypot(0.3, 0.3), kTol);     // off a corner
  ObstacleParams cyl;
  cyl.shape = ObstacleShape::kCylinder;
  cyl.center_m = {1.0, 1.0};
  cyl.radius_m = 0.25;
  const Footprint c(cyl);
  EXPECT_NEAR(c.Distance({1.0, 2.0}), 0.75, kTol);
  EXPECT_NEAR(c.Distance({1.0, 1.0}), -0.25, kTol);
}

TEST(FootprintTest, ARotatedBoxTurnsItsFacesWithIt) {
  ObstacleParams box;
  box.center_m = {0.0, 0.0};
  box.size_m = {1.0, 0.2};
  box.yaw_rad = 0.5 * kPi;  // its long side now along y
  const Footprint b(box);
  EXPECT_NEAR(b.Distance({0.0, 0.7}), 0.2, 1e-9);
  EXPECT_NEAR(b.Distance({0.3, 0.0}), 0.2, 1e-9);
}

TEST(HullOutlineTest, TheOutlineIsSymmetricAndSpansTheHull) {
  HullParams h;
  const std::vector<Eigen::Vector2d> pts = HullOutline(h, Eigen::Vector3d::Zero());
  double xmin = kInf, xmax = -kInf, ysum = 0.0;
  for (const Eigen::Vector2d& p : pts) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ysum += p.y();
    EXPECT_LE(std::abs(p.y()), 0.5 * h.beam_m + kTol);
  }
  EXPECT_NEAR(xmax - xmin, h.length_m, kTol);
  EXPECT_NEAR(ysum, 0.0, kTol);
}

TEST(ClearanceTest, ItIsTheNearestOutlinePointsDistanceAndInfiniteWithoutObstacles) {
  ObstacleParams cyl;
  cyl.shape = ObstacleShape::kCylinder;
  cyl.center_m = {0.0, 0.0};
  cyl.radius_m = 0.5;
  const std::vector<Footprint> f{Footprint(cyl)};
  const std::vector<Eigen::Vector2d> outline{{0.2, 0.0}, {-0.2, 0.0}};
  // the boat 2 m east heading west: its bow (0.2 m ahead) is 1.8 m from the centre.
  EXPECT_NEAR(Clearance(f, outline, {2.0, 0.0}, kPi), 1.3, kTol);
  EXPECT_EQ(Clearance({}, outline, {2.0, 0.0}, 0.0), kInf);
}

TEST(EulerZyxTest, AnglesComeBackFromTheirRotation) {
  constexpr double kAngleTol = 1e-12;  // atan2 and asin of products of sines and cosines
  const double roll = 0.3, pitch = -0.2, yaw = 2.5;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d rpy = EulerZyx(R);
  EXPECT_NEAR(rpy.x(), roll, kAngleTol);
  EXPECT_NEAR(rpy.y(), pitch, kAngleTol);
  EXPECT_NEAR(rpy.z(), yaw, kAngleTol);
}

}  // namespace
}  // namespace tacksim
