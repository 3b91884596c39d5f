#pragma once
// plane geometry of the pool, without Bullet: the hull's waterline outline, obstacle footprints,
// the clearance between them, and Euler angles of a rotation.

#include <vector>

#include <Eigen/Core>

#include "models/hull.h"
#include "models/param.h"

namespace tacksim {

/// Roll, pitch, yaw (Z-Y-X: R = Rz(yaw)·Ry(pitch)·Rx(roll)) of a rotation.
Eigen::Vector3d EulerZyx(const Eigen::Matrix3d& R);

/// Points on the hull's waterline outline, body frame (x–y, from the CoG), m.
std::vector<Eigen::Vector2d> HullOutline(const HullParams& h, const Eigen::Vector3d& cog_hull);

enum class ObstacleShape { kBox, kCylinder };
const char* ObstacleShapeName(ObstacleShape s);

/// A static obstacle standing in the water: a box or an upright cylinder.
struct ObstacleParams {
  ObstacleShape shape = ObstacleShape::kBox;
  Eigen::Vector2d center_m{4.0, 5.0};       ///< pool frame
  Eigen::Vector2d size_m{0.4, 0.4};         ///< box sides along its own x and y, m
  double radius_m = 0.2;                    ///< cylinder radius, m
  double yaw_rad = 0.0;                     ///< box rotation about z

  bool cylinder() const { return shape == ObstacleShape::kCylinder; }

  template <class A>
  void Serialize(A& a) {
    a.Enum("shape", shape, {{ObstacleShape::kBox, "box"}, {ObstacleShape::kCylinder, "cylinder"}});
    a.Vector("center_m", center_m, Between(-1000.0, 1000.0, kWhyInPool));
    a.Vector("size_m", size_m, Between(0.0, 1000.0, "a box at least 1 cm a side that fits in the pool (checked)"));
    a.Scalar("radius_m", radius_m, Between(0.01, 100.0, "a cylinder at least 1 cm across that fits in the pool (checked)"));
    a.Angle("yaw_deg", yaw_rad, Between(-360.0, 360.0, kWhyTurn));
  }
};

/// An obstacle's footprint on the water, prepared for distance queries.
struct Footprint {
  explicit Footprint(const ObstacleParams& o);
  /// Signed distance (m, negative inside) from `p_world` to the footprint.
  double Distance(const Eigen::Vector2d& p_world) const;

  bool cylinder;
  Eigen::Vector2d center, half_size;
  double radius, cos_yaw, sin_yaw;
};

/// Shortest distance (m, negative inside) from the outline, placed at `p_world` with heading
/// `yaw_rad`, to the nearest footprint; +inf without obstacles.
double Clearance(const std::vector<Footprint>& obstacles,
                 const std::vector<Eigen::Vector2d>& outline_body, const Eigen::Vector2d& p_world,
                 double yaw_rad);

}  // namespace tacksim
