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

enum class MotionKind { kNone, kPath, kCircle };
enum class PathRepeat { kLoop, kOnce, kBackAndForth };

/// How an obstacle agent moves: along a path from its centre through waypoints at a speed
/// (looped back to the start, once and then still, or back and forth along it), or round a
/// circle about its centre. It translates only (a box keeps its yaw). None: it stands still.
struct ObstacleMotion {
  MotionKind kind = MotionKind::kNone;
  double speed_mps = 0.3;
  std::vector<double> waypoints_m;  ///< path: x0, y0, x1, y1, … (pool frame), after the centre
  PathRepeat repeat = PathRepeat::kLoop;
  double radius_m = 1.0;            ///< circle: about center_m
  double phase_rad = 0.0;           ///< circle: where on it at t = 0 (CCW from +x)
  bool clockwise = false;           ///< circle: the way round

  template <class A>
  void Serialize(A& a) {
    a.Enum("kind", kind, {{MotionKind::kNone, "none"}, {MotionKind::kPath, "path"}, {MotionKind::kCircle, "circle"}});
    a.Scalar("speed_mps", speed_mps, Between(0.0, 5.0, "still to a running person's pace; the boat sails up to 1.5 m/s"));
    a.Numbers("waypoints_m", waypoints_m, Between(-1000.0, 1000.0, kWhyInPool));
    a.Enum("repeat", repeat,
           {{PathRepeat::kLoop, "loop"}, {PathRepeat::kOnce, "once"}, {PathRepeat::kBackAndForth, "back_and_forth"}});
    a.Scalar("radius_m", radius_m, Between(0.05, 100.0, "a turn the obstacle can make that fits in the pool (checked)"));
    a.Angle("phase_deg", phase_rad, Between(-360.0, 360.0, kWhyTurn));
    a.Bool("clockwise", clockwise);
  }
};

/// An obstacle standing in the water or moving through it: a box or an upright cylinder.
struct ObstacleParams {
  ObstacleShape shape = ObstacleShape::kBox;
  Eigen::Vector2d center_m{4.0, 5.0};       ///< pool frame
  Eigen::Vector2d size_m{0.4, 0.4};         ///< box sides along its own x and y, m
  double radius_m = 0.2;                    ///< cylinder radius, m
  double yaw_rad = 0.0;                     ///< box rotation about z
  ObstacleMotion motion;

  bool cylinder() const { return shape == ObstacleShape::kCylinder; }
  bool moving() const { return motion.kind != MotionKind::kNone; }

  template <class A>
  void Serialize(A& a) {
    a.Enum("shape", shape, {{ObstacleShape::kBox, "box"}, {ObstacleShape::kCylinder, "cylinder"}});
    a.Vector("center_m", center_m, Between(-1000.0, 1000.0, kWhyInPool));
    a.Vector("size_m", size_m, Between(0.0, 1000.0, "a box at least 1 cm a side that fits in the pool (checked)"));
    a.Scalar("radius_m", radius_m, Between(0.01, 100.0, "a cylinder at least 1 cm across that fits in the pool (checked)"));
    a.Angle("yaw_deg", yaw_rad, Between(-360.0, 360.0, kWhyTurn));
    a.Struct("motion", motion);
  }
};

/// Where an obstacle is and how fast it goes (pool frame, m and m/s).
struct ObstaclePose {
  Eigen::Vector2d center, velocity;
};

/// Obstacle `o`'s centre and velocity at time `t_s` of its motion (its centre and 0 standing).
ObstaclePose ObstacleAt(const ObstacleParams& o, double t_s);
/// How long `o`'s motion takes before it repeats (a loop, back and forth, a circle) or ends (once);
/// 0 for one that stands still.
double MotionSpan(const ObstacleParams& o);
/// `o` placed where it is at `t_s` (for footprints and the maze built at the start).
ObstacleParams PlacedAt(const ObstacleParams& o, double t_s);
/// The points a path's obstacle passes through in order: its centre, then the waypoints.
std::vector<Eigen::Vector2d> PathPoints(const ObstacleParams& o);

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
