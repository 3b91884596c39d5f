#include "models/boat.h"

#include <algorithm>
#include <cmath>

namespace tacksim {
namespace {

// inertia of a solid box of sides (a, b, c) along (x, y, z) about its centre.
Eigen::Matrix3d BoxInertia(double m, double a, double b, double c) {
  const Eigen::Vector3d d(m * (b * b + c * c), m * (a * a + c * c), m * (a * a + b * b));
  return (d / 12.0).asDiagonal();
}

// inertia of a solid cylinder of radius r and length l along x about its centre.
Eigen::Matrix3d CylinderXInertia(double m, double r, double l) {
  const double axial = 0.5 * m * r * r;
  const double transverse = m * (3.0 * r * r + l * l) / 12.0;
  return Eigen::Vector3d(axial, transverse, transverse).asDiagonal();
}

// parallel-axis theorem: inertia about a point displaced by d from the centre of mass.
Eigen::Matrix3d Shift(const Eigen::Matrix3d& I, double m, const Eigen::Vector3d& d) {
  return I + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

}  // namespace

MassProperties ComputeMassProperties(const BoatParams& b) {
  const double fin_chord = b.keel.area_m2 / b.fin_depth_m;
  struct Part {
    double m;
    Eigen::Vector3d p;
    Eigen::Matrix3d I;
  };
  const Part parts[] = {
      {b.hull_mass_kg, {0.0, 0.0, b.hull_cog_z_m},
       BoxInertia(b.hull_mass_kg, b.hull.length_m, b.hull.beam_m, b.hull.depth_m)},
      {b.fin_mass_kg, {b.keel_x_m, 0.0, -0.5 * b.fin_depth_m},
       BoxInertia(b.fin_mass_kg, fin_chord, 0.006, b.fin_depth_m)},
      {b.bulb_mass_kg, b.BulbCentre(),
       CylinderXInertia(b.bulb_mass_kg, b.bulb_radius_m, b.bulb_length_m)},
  };
  MassProperties out;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (const Part& part : parts) {
    out.mass_kg += part.m;
    first_moment += part.m * part.p;
  }
  out.cog_hull = first_moment / out.mass_kg;
  out.inertia_cog.setZero();
  for (const Part& part : parts) out.inertia_cog += Shift(part.I, part.m, part.p - out.cog_hull);
  out.inertia_cog *= b.inertia_scale;
  return out;
}

double ApparentWindAngle(const Eigen::Vector3d& v_app_body) {
  return std::atan2(-v_app_body.y(), -v_app_body.x());
}

double TrimSheet(const SailTrimParams& p, double awa_rad) {
  return std::clamp(std::abs(awa_rad) - p.target_aoa_rad, p.sheet_min_rad, p.sheet_max_rad);
}

double BoomAngle(double sheet_rad, double awa_rad) {
  // a free boom lines up with the apparent wind (boom angle = awa); the sheet stops it.
  const double limit = std::max(sheet_rad, 0.0);  // a sheet cannot push the boom past the centreline
  return std::clamp(awa_rad, -limit, limit);
}

}  // namespace tacksim
