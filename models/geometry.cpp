#include "models/geometry.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

Eigen::Vector3d EulerZyx(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

std::vector<Eigen::Vector2d> HullOutline(const HullParams& h, const Eigen::Vector3d& cog_hull) {
  std::vector<Eigen::Vector2d> pts;
  constexpr int kStations = 9;
  for (int i = 0; i < kStations; ++i) {
    const double x = -0.5 * h.length_m + h.length_m * i / (kStations - 1);
    const double b = h.HalfBreadth(x);
    pts.emplace_back(x - cog_hull.x(), b);
    if (b > 0.0) pts.emplace_back(x - cog_hull.x(), -b);
  }
  return pts;
}

const char* ObstacleShapeName(ObstacleShape s) { return s == ObstacleShape::kCylinder ? "cylinder" : "box"; }

std::vector<Eigen::Vector2d> PathPoints(const ObstacleParams& o) {
  std::vector<Eigen::Vector2d> pts{o.center_m};
  const std::vector<double>& w = o.motion.waypoints_m;
  for (size_t i = 0; i + 1 < w.size(); i += 2) pts.emplace_back(w[i], w[i + 1]);
  return pts;
}

ObstaclePose ObstacleAt(const ObstacleParams& o, double t_s) {
  const ObstacleMotion& m = o.motion;
  const double v = m.speed_mps;
  if (m.kind == MotionKind::kCircle) {
    const double sign = m.clockwise ? -1.0 : 1.0;
    const double a = m.phase_rad + sign * v / m.radius_m * t_s;
    const Eigen::Vector2d radial(std::cos(a), std::sin(a));
    return {o.center_m + m.radius_m * radial, sign * v * Eigen::Vector2d(-radial.y(), radial.x())};
  }
  const std::vector<double>& w = m.waypoints_m;
  const size_t n = m.kind == MotionKind::kPath ? 1 + w.size() / 2 : 0;  // PathPoints' count
  if (n < 2 || !(v > 0.0)) return {o.center_m, Eigen::Vector2d::Zero()};
  // the points in the order sailed, without a copy (this runs every physics step): back to the
  // start for a loop, the path reversed after it for back and forth.
  size_t count = n;
  if (m.repeat == PathRepeat::kLoop) count = n + 1;
  if (m.repeat == PathRepeat::kBackAndForth) count = 2 * n - 1;
  const auto point = [&](size_t k) {
    if (k >= n) k = m.repeat == PathRepeat::kLoop ? 0 : 2 * n - 2 - k;
    return k == 0 ? o.center_m : Eigen::Vector2d(w[2 * k - 2], w[2 * k - 1]);
  };
  double total = 0.0;
  for (size_t i = 1; i < count; ++i) total += (point(i) - point(i - 1)).norm();
  if (!(total > 0.0)) return {o.center_m, Eigen::Vector2d::Zero()};
  double s = v * std::max(0.0, t_s);
  if (m.repeat == PathRepeat::kOnce) {
    if (s >= total) return {point(count - 1), Eigen::Vector2d::Zero()};
  } else {
    s = std::fmod(s, total);
  }
  for (size_t i = 1; i < count; ++i) {
    const Eigen::Vector2d leg = point(i) - point(i - 1);
    const double len = leg.norm();
    if (s <= len && len > 0.0) return {point(i - 1) + leg * (s / len), leg * (v / len)};
    s -= len;
  }
  return {point(count - 1), Eigen::Vector2d::Zero()};  // rounding past the last leg's end
}

double MotionSpan(const ObstacleParams& o) {
  const ObstacleMotion& m = o.motion;
  if (m.kind == MotionKind::kNone || !(m.speed_mps > 0.0)) return 0.0;
  if (m.kind == MotionKind::kCircle) return 2.0 * kPi * m.radius_m / m.speed_mps;
  const std::vector<Eigen::Vector2d> p = PathPoints(o);
  double length = 0.0;
  for (size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
  if (m.repeat == PathRepeat::kLoop && p.size() > 1) length += (p.front() - p.back()).norm();
  if (m.repeat == PathRepeat::kBackAndForth) length *= 2.0;
  return length / m.speed_mps;
}

ObstacleParams PlacedAt(const ObstacleParams& o, double t_s) {
  ObstacleParams p = o;
  p.center_m = ObstacleAt(o, t_s).center;
  return p;
}

Footprint::Footprint(const ObstacleParams& o)
    : cylinder(o.cylinder()),
      center(o.center_m),
      half_size(0.5 * o.size_m),
      radius(o.radius_m),
      cos_yaw(std::cos(o.yaw_rad)),
      sin_yaw(std::sin(o.yaw_rad)) {}

double Footprint::Distance(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = p - center;
  if (cylinder) return d.norm() - radius;
  const Eigen::Vector2d local(cos_yaw * d.x() + sin_yaw * d.y(), -sin_yaw * d.x() + cos_yaw * d.y());
  const Eigen::Vector2d q = local.cwiseAbs() - half_size;
  return q.cwiseMax(0.0).norm() + std::min(std::max(q.x(), q.y()), 0.0);
}

double Clearance(const std::vector<Footprint>& obstacles,
                 const std::vector<Eigen::Vector2d>& outline_body, const Eigen::Vector2d& p_world,
                 double yaw_rad) {
  const double c = std::cos(yaw_rad), sn = std::sin(yaw_rad);
  double best = kInf;
  for (const Footprint& o : obstacles) {
    for (const Eigen::Vector2d& b : outline_body) {
      const Eigen::Vector2d q = p_world + Eigen::Vector2d(c * b.x() - sn * b.y(), sn * b.x() + c * b.y());
      best = std::min(best, o.Distance(q));
    }
  }
  return best;
}

}  // namespace tacksim
