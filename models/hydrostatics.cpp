#include "models/hydrostatics.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

HullColumns BuildHullColumns(const HullParams& p, const Eigen::Vector3d& p_ref_hull,
                             double appendage_volume_m3,
                             const Eigen::Vector3d& appendage_centroid_hull) {
  HullColumns c;
  c.height_m = p.depth_m;
  c.base_z_m = -p_ref_hull.z();
  // strips along the hull, each holding the exact area of the parabolic planform over it
  // (∫ 2·b(x) dx), split evenly across the strip's mean breadth.
  const double dx = p.length_m / p.columns_long;
  const double L = p.length_m, B = p.beam_m;
  const auto planform_integral = [&](double x) { return B * (x - 4.0 * x * x * x / (3.0 * L * L)); };
  for (int i = 0; i < p.columns_long; ++i) {
    const double x0 = -0.5 * L + i * dx, x = x0 + 0.5 * dx;
    const double strip_area = planform_integral(x0 + dx) - planform_integral(x0);
    const double b = 0.5 * strip_area / dx;  // mean half-breadth over the strip
    for (int j = 0; j < p.columns_lat; ++j) {
      c.x_m.push_back(x - p_ref_hull.x());
      c.y_m.push_back(-b + (j + 0.5) * 2.0 * b / p.columns_lat - p_ref_hull.y());
      c.area_m2.push_back(strip_area / p.columns_lat);
    }
  }
  c.appendage_volume_m3 = appendage_volume_m3;
  c.appendage_centroid_body = appendage_centroid_hull - p_ref_hull;
  for (size_t i = 0; i < c.area_m2.size(); ++i) {
    const double a = c.area_m2[i], x = c.x_m[i], y = c.y_m[i];
    c.a += a, c.ax += a * x, c.ay += a * y, c.axx += a * x * x, c.axy += a * x * y, c.ayy += a * y * y;
    c.max_abs_x_m = std::max(c.max_abs_x_m, std::abs(x));
    c.max_abs_y_m = std::max(c.max_abs_y_m, std::abs(y));
  }
  return c;
}

HydrostaticResult Hydrostatics(const HullColumns& c, double rho_kgm3, double g_mps2,
                               double z_ref_world, const Eigen::Matrix3d& R_world_body) {
  // world height of a body point r is z_ref + e3ᵀ·R·r; along a column it changes at rate R(2,2).
  const Eigen::RowVector3d up_row = R_world_body.row(2);
  const double rate = R_world_body(2, 2);
  const double h = c.height_m;
  // the wet part of each column is an interval [lo, hi] of its length along body z; where the
  // column crosses the surface depends on the height of its base, z0 + R20·x + R21·y.
  const double z0 = z_ref_world + up_row.z() * c.base_z_m;
  const bool upright = rate > 1e-12, inverted = rate < -1e-12;
  const double inv_rate = upright || inverted ? 1.0 / rate : 0.0;
  double volume = 0.0, mx = 0.0, my = 0.0, mz = 0.0;  // Σ V and Σ V·r_centroid
  const size_t n = c.area_m2.size();
  const auto add = [&](size_t i, double lo, double hi) {
    const double v = c.area_m2[i] * (hi - lo);
    volume += v;
    mx += v * c.x_m[i];
    my += v * c.y_m[i];
    mz += v * (c.base_z_m + 0.5 * (lo + hi));
  };
  // one loop per attitude case, so that the common upright loop has no branch on it.
  const double spread = std::abs(up_row.x()) * c.max_abs_x_m + std::abs(up_row.y()) * c.max_abs_y_m;
  if (upright && z0 + spread <= 0.0 && z0 - spread >= -h * rate) {
    // every column's base is under water and its deck above: its wet length is linear in its
    // position, w = w0 + wx·x + wy·y, and the sums over the columns follow from the area moments.
    const double w0 = -z0 * inv_rate, wx = -up_row.x() * inv_rate, wy = -up_row.y() * inv_rate;
    volume = w0 * c.a + wx * c.ax + wy * c.ay;
    mx = w0 * c.ax + wx * c.axx + wy * c.axy;
    my = w0 * c.ay + wx * c.axy + wy * c.ayy;
    const double sum_aw2 = w0 * w0 * c.a + wx * wx * c.axx + wy * wy * c.ayy +
                           2.0 * (w0 * wx * c.ax + w0 * wy * c.ay + wx * wy * c.axy);
    mz = c.base_z_m * volume + 0.5 * sum_aw2;
  } else if (upright) {
    for (size_t i = 0; i < n; ++i) {
      const double z_base = z0 + up_row.x() * c.x_m[i] + up_row.y() * c.y_m[i];
      add(i, 0.0, std::clamp(-z_base * inv_rate, 0.0, h));
    }
  } else if (inverted) {
    for (size_t i = 0; i < n; ++i) {
      const double z_base = z0 + up_row.x() * c.x_m[i] + up_row.y() * c.y_m[i];
      add(i, std::clamp(-z_base * inv_rate, 0.0, h), h);
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      const double z_base = z0 + up_row.x() * c.x_m[i] + up_row.y() * c.y_m[i];
      add(i, 0.0, z_base < 0.0 ? h : 0.0);
    }
  }
  Eigen::Vector3d moment(mx, my, mz);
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
