#pragma once
// tacksim compare: a real motion-capture log against a simulated trajectory.

#include <string>

namespace tacksim {

struct CompareArgs {
  std::string real, sim, out, format = "auto", transform, scene;
  double max_gap_s = 0.1, max_speed_mps = 3.0, rate_hz = 40.0, max_shift_s = 5.0;
  bool plot = true;
};
int RunCompareCmd(const CompareArgs& a);

}  // namespace tacksim
