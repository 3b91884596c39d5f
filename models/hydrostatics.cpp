#include "models/hydrostatics.h"

#include <algorithm>

namespace tacksim {

HullColumns BuildHullColumns(const HullParams& p, const Eigen::Vector3d& p_ref_hull,
                             double appendage_volume_m3,
                             const Eigen::Vector3d& appendage_centroid_hull) {
  HullColumns c;
  c.height_m = p.depth_m;
  const double dx = p.length_m / p.columns_long;
  for (int i = 0; i < p.columns_long; ++i) {
    const double x = -0.5 * p.length_m + (i + 0.5) * dx;
    const double b = p.HalfBreadth(x);
    const double dy = 2.0 * b / p.columns_lat;
    for (int j = 0; j < p.columns_lat; ++j) {
      const double y = -b + (j + 0.5) * dy;
      c.base_body.push_back(Eigen::Vector3d(x, y, 0.0) - p_ref_hull);
      c.area_m2.push_back(dx * dy);
    }
  }
  c.appendage_volume_m3 = appendage_volume_m3;
  c.appendage_centroid_body = appendage_centroid_hull - p_ref_hull;
  return c;
}

HydrostaticResult Hydrostatics(const HullColumns& c, double rho_kgm3, double g_mps2,
                               double z_ref_world, const Eigen::Matrix3d& R_world_body) {
  // world height of a body point r is z_ref + e3ᵀ·R·r; along a column it changes at rate R(2,2).
  const Eigen::RowVector3d up_row = R_world_body.row(2);
  const double rate = R_world_body(2, 2);
  const double h = c.height_m;
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // Σ V·r_centroid
  for (size_t i = 0; i < c.base_body.size(); ++i) {
    const Eigen::Vector3d& base = c.base_body[i];
    const double z_base = z_ref_world + up_row.dot(base);
    // the wet part of the column, as an interval [lo, hi] of length along body z.
    double lo = 0.0, hi = 0.0;
    if (std::abs(rate) < 1e-12) {
      hi = z_base < 0.0 ? h : 0.0;
    } else {
      const double tau_surface = -z_base / rate;
      if (rate > 0.0) {
        hi = std::clamp(tau_surface, 0.0, h);
      } else {
        lo = std::clamp(tau_surface, 0.0, h);
        hi = h;
      }
    }
    const double v = c.area_m2[i] * (hi - lo);
    volume += v;
    moment += v * Eigen::Vector3d(base.x(), base.y(), base.z() + 0.5 * (lo + hi));
  }
  // keel fin and bulb: wet while their centroid is below the surface.
  if (c.appendage_volume_m3 > 0.0 && z_ref_world + up_row.dot(c.appendage_centroid_body) < 0.0) {
    volume += c.appendage_volume_m3;
    moment += c.appendage_volume_m3 * c.appendage_centroid_body;
  }
  HydrostaticResult out;
  out.volume_m3 = volume;
  if (volume <= 0.0) return out;
  out.centroid_body = moment / volume;
  // Archimedes: ρ·g·V up in the world, expressed in the body frame, at the centre of buoyancy.
  const Eigen::Vector3d up_body = up_row.transpose();
  const Eigen::Vector3d f = rho_kgm3 * g_mps2 * volume * up_body;
  out.wrench = Wrench{f, out.centroid_body.cross(f)};
  return out;
}

}  // namespace tacksim
