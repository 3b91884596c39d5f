#pragma once
// buoyancy from the submerged volume of the hull's geometry: the hull is cut into vertical
// columns over its planform, and each column contributes the part of its length below the water
// surface. Heave, heel and pitch restore by themselves; nothing is a fixed spring.

#include <vector>

#include <Eigen/Core>

#include "models/hull.h"
#include "models/wrench.h"

namespace tacksim {

/// The hull cut into prisms along body z, positions relative to the body reference point. The
/// bottom is flat, so every column starts at one height and runs to the deck.
struct HullColumns {
  std::vector<double> x_m, y_m;            ///< column centres in the body x–y plane, m
  std::vector<double> area_m2;             ///< cross-section of each column, m²
  double base_z_m = 0.0;                   ///< body z of the keel line, m
  double height_m = 0.0;                   ///< keel line to deck, m
  double appendage_volume_m3 = 0.0;        ///< keel fin and bulb, always-wet volume, m³
  Eigen::Vector3d appendage_centroid_body = Eigen::Vector3d::Zero();
  /// Area moments of the columns, Σa, Σa·x, Σa·y, Σa·x², Σa·x·y, Σa·y², and the largest |x|, |y|:
  /// while every column crosses the surface between its base and the deck, the wet volume and its
  /// moments are polynomials in these (Hydrostatics' fast path). Filled by BuildHullColumns.
  double a = 0.0, ax = 0.0, ay = 0.0, axx = 0.0, axy = 0.0, ayy = 0.0;
  double max_abs_x_m = 0.0, max_abs_y_m = 0.0;
};

/// Columns of hull `p`, moved so that positions are relative to `p_ref_hull` (the centre of
/// gravity, in hull-frame coordinates).
HullColumns BuildHullColumns(const HullParams& p, const Eigen::Vector3d& p_ref_hull,
                             double appendage_volume_m3,
                             const Eigen::Vector3d& appendage_centroid_hull);

struct HydrostaticResult {
  Wrench wrench;                 ///< body frame, about the reference point
  double volume_m3 = 0.0;        ///< submerged volume
  Eigen::Vector3d centroid_body = Eigen::Vector3d::Zero();  ///< centre of buoyancy
};

/// Buoyancy ρ·g·V acting up (world +z) at the centre of buoyancy, for a body whose reference
/// point is at height `z_ref_world` (m, water surface at 0) with orientation `R_world_body`.
HydrostaticResult Hydrostatics(const HullColumns& c, double rho_kgm3, double g_mps2,
                               double z_ref_world, const Eigen::Matrix3d& R_world_body);

}  // namespace tacksim
