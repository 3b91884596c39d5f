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

// a path from (1, 1) through (3, 1) and (3, 2) at 1 m/s: legs of 2, 1 and (closing) √5 m.
ObstacleParams PathObstacle(PathRepeat repeat) {
  ObstacleParams o;
  o.shape = ObstacleShape::kCylinder;
  o.center_m = {1.0, 1.0};
  o.motion.kind = MotionKind::kPath;
  o.motion.speed_mps = 1.0;
  o.motion.waypoints_m = {3.0, 1.0, 3.0, 2.0};
  o.motion.repeat = repeat;
  return o;
}

void ExpectPose(const ObstaclePose& p, Eigen::Vector2d c, Eigen::Vector2d v, const char* what) {
  EXPECT_NEAR(p.center.x(), c.x(), 1e-12) << what;
  EXPECT_NEAR(p.center.y(), c.y(), 1e-12) << what;
  EXPECT_NEAR(p.velocity.x(), v.x(), 1e-12) << what;
  EXPECT_NEAR(p.velocity.y(), v.y(), 1e-12) << what;
}

TEST(ObstacleMotionTest, APathIsSailedLegByLegAtItsSpeed) {
  const ObstacleParams loop = PathObstacle(PathRepeat::kLoop);
  ExpectPose(ObstacleAt(loop, 0.0), {1, 1}, {1, 0}, "start");
  ExpectPose(ObstacleAt(loop, 1.0), {2, 1}, {1, 0}, "first leg");
  ExpectPose(ObstacleAt(loop, 2.5), {3, 1.5}, {0, 1}, "second leg");
  const double closing = std::sqrt(5.0);
  ExpectPose(ObstacleAt(loop, 3.0 + 0.5 * closing), {2, 1.5}, Eigen::Vector2d(-2, -1) / closing, "closing leg");
  ExpectPose(ObstacleAt(loop, 3.0 + closing + 1.0), {2, 1}, {1, 0}, "round again");
  const ObstacleParams once = PathObstacle(PathRepeat::kOnce);
  ExpectPose(ObstacleAt(once, 2.5), {3, 1.5}, {0, 1}, "once, under way");
  ExpectPose(ObstacleAt(once, 10.0), {3, 2}, {0, 0}, "once, stopped at the last point");
  const ObstacleParams shuttle = PathObstacle(PathRepeat::kBackAndForth);
  ExpectPose(ObstacleAt(shuttle, 3.5), {3, 1.5}, {0, -1}, "back along the second leg");
  ExpectPose(ObstacleAt(shuttle, 5.0), {2, 1}, {-1, 0}, "back along the first leg");
  ExpectPose(ObstacleAt(shuttle, 7.0), {2, 1}, {1, 0}, "out again");
  ObstacleParams still = loop;
  still.motion.kind = MotionKind::kNone;
  ExpectPose(ObstacleAt(still, 3.0), {1, 1}, {0, 0}, "no motion");
}

TEST(ObstacleMotionTest, ACircleIsSailedAboutTheCentreAtItsSpeedEitherWay) {
  ObstacleParams o;
  o.center_m = {4.0, 5.0};
  o.motion.kind = MotionKind::kCircle;
  o.motion.radius_m = 2.0;
  o.motion.speed_mps = 1.0;
  o.motion.phase_rad = 0.5 * kPi;
  ExpectPose(ObstacleAt(o, 0.0), {4, 7}, {-1, 0}, "counterclockwise, start");
  ExpectPose(ObstacleAt(o, kPi), {2, 5}, {0, -1}, "a quarter turn on");
  EXPECT_NEAR(PlacedAt(o, kPi).center_m.x(), 2.0, 1e-12);
  o.motion.clockwise = true;
  ExpectPose(ObstacleAt(o, kPi), {6, 5}, {0, -1}, "clockwise, a quarter turn on");
}

TEST(ObstacleMotionTest, EveryMotionMovesAtItsSpeedAndWithoutJumps) {
  ObstacleParams circle;
  circle.motion.kind = MotionKind::kCircle;
  circle.motion.speed_mps = 0.7;
  for (const ObstacleParams& o : {PathObstacle(PathRepeat::kLoop), PathObstacle(PathRepeat::kBackAndForth), circle}) {
    const double v = o.motion.speed_mps, dt = 1.0 / 240.0;
    for (int k = 0; k < 240 * 30; ++k) {
      const ObstaclePose a = ObstacleAt(o, k * dt), b = ObstacleAt(o, (k + 1) * dt);
      EXPECT_NEAR(a.velocity.norm(), v, 1e-9) << "t=" << k * dt;
      ASSERT_LE((b.center - a.center).norm(), v * dt + 1e-9) << "t=" << k * dt;
    }
  }
}

}  // namespace
}  // namespace tacksim
