#pragma once
// the polar diagram: steady speed against true wind angle in a uniform wind, each heading held
// by the PID from rest.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace tacksim {

struct PolarOptions {
  double wind_speed_mps = 3.0;   ///< uniform wind replacing the scene's wind, > 0
  double step_rad = 10.0 * kDegToRad;
  double start_speed_mps = 0.5;   ///< each point starts with way on, as a sailor would
  double settle_s = 40.0;        ///< time held before averaging
  double average_s = 15.0;       ///< averaging window after settling
  uint64_t seed = 0;
};

struct PolarPoint {
  double twa_rad = 0.0;
  double speed_mps = 0.0;     ///< mean speed over ground along the held heading
  double heel_rad = 0.0;      ///< mean |roll|
  double leeway_rad = 0.0;    ///< mean drift angle, atan2(v, u)
  double vmg_mps = 0.0;       ///< mean velocity made good toward the wind
  double rudder_rad = 0.0;    ///< mean rudder angle
  double boom_rad = 0.0;      ///< mean |boom angle|
  double heading_rms_rad = 0.0;
  std::string outcome;
};

/// One point per true wind angle from 0 to 180° in `step_rad`. The scene's blowers, gusts and
/// current are removed and the ambient wind set to `wind_speed_mps` along its own direction
/// (toward −y when it has none).
std::vector<PolarPoint> RunPolar(const Scene& scene, const PolarOptions& o);

/// polar.csv text.
std::string PolarCsv(const std::vector<PolarPoint>& points);

}  // namespace tacksim
