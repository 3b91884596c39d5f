#include "sim/polar.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/output.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

// the acceptance for the polar in a 3 m/s uniform wind, on a 15° grid.
TEST(PolarTest, NoGoZoneReachingAndHeelLookLikeASailboat) {
  const Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/open_water.yaml");
  PolarOptions o;
  o.wind_speed_mps = 3.0;
  o.step_rad = 15.0 * kDegToRad;
  const std::vector<PolarPoint> pts = RunPolar(s, o);
  ASSERT_EQ(pts.size(), 13u);
  const auto fastest = std::max_element(pts.begin(), pts.end(),
                                        [](const PolarPoint& a, const PolarPoint& b) { return a.speed_mps < b.speed_mps; });
  const double vmax = fastest->speed_mps;
  EXPECT_GT(vmax, 0.5);
  EXPECT_LT(vmax, 1.5);
  EXPECT_GE(fastest->twa_rad, 60.0 * kDegToRad - 1e-9);
  EXPECT_LE(fastest->twa_rad, 150.0 * kDegToRad + 1e-9);
  for (const PolarPoint& p : pts) {
    const double twa_deg = p.twa_rad * kRadToDeg;
    if (twa_deg <= 30.0 + 1e-9) {  // the no-go zone
      EXPECT_LT(p.speed_mps, 0.15 * vmax) << twa_deg;
    }
    if (std::abs(twa_deg - 45.0) < 1e-9) {  // close-hauled
      EXPECT_GE(p.speed_mps, 0.3 * vmax);
    }
    if (std::abs(twa_deg - 90.0) < 1e-9) {  // beam reach
      EXPECT_GT(p.heel_rad, 5.0 * kDegToRad);
      EXPECT_LT(p.heel_rad, 35.0 * kDegToRad);
    }
  }
  // the same polar twice gives the same text.
  EXPECT_EQ(PolarCsv(pts), PolarCsv(RunPolar(s, o)));
}

}  // namespace
}  // namespace tacksim
