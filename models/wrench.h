#pragma once
// a force and a moment about one reference point, both in one frame (the body frame unless a
// name says otherwise).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tacksim {

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< N·m about the reference point

  Wrench& operator+=(const Wrench& o) {
    force += o.force;
    torque += o.torque;
    return *this;
  }
  bool IsFinite() const { return force.allFinite() && torque.allFinite(); }
};

/// The wrench of force `f` applied at `r` (both in one frame, `r` from the reference point).
inline Wrench ForceAt(const Eigen::Vector3d& f, const Eigen::Vector3d& r) {
  return Wrench{f, r.cross(f)};
}

}  // namespace tacksim
