#pragma once
// render/'s small shared pieces: the colour scale and the way angles are printed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Core>

#include "sim/snapshot.h"

namespace tacksim::render {

inline constexpr double kPi = 3.14159265358979323846;

// blue → cyan → green → yellow → red over [0, 1].
inline Eigen::Vector3d Speed(double x) {
  x = std::clamp(x, 0.0, 1.0);
  const double stops[5][3] = {{0.1, 0.2, 0.9}, {0.0, 0.8, 0.9}, {0.1, 0.8, 0.2}, {0.95, 0.85, 0.1}, {0.9, 0.15, 0.1}};
  const double s = x * 4;
  const int i = std::min(3, static_cast<int>(s));
  const double f = s - i;
  return {stops[i][0] + f * (stops[i + 1][0] - stops[i][0]), stops[i][1] + f * (stops[i + 1][1] - stops[i][1]),
          stops[i][2] + f * (stops[i + 1][2] - stops[i][2])};
}

// an angle in whole degrees, 0–359, or "-" when there is none.
inline std::string Deg(double rad) {
  if (!std::isfinite(rad)) return "-";
  char b[32];
  double d = std::fmod(rad * 180 / kPi, 360.0);
  if (d < 0) d += 360;
  std::snprintf(b, sizeof b, "%.0f deg", d);
  return b;
}

// the HUD's text scale: 1 for a 720-pixel side, growing with the image.
inline double HudScale(const RenderOptions& o) { return std::min(o.width, o.height) / 720.0; }

}  // namespace tacksim::render
