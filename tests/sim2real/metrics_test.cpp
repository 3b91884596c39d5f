#include "sim2real/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tacksim {
namespace {

std::vector<Eigen::Vector2d> Line(double y, int n) {
  std::vector<Eigen::Vector2d> v;
  for (int i = 0; i < n; ++i) v.emplace_back(0.1 * i, y);
  return v;
}

TEST(CompareTest, FrechetOfKnownShapes) {
  EXPECT_DOUBLE_EQ(DiscreteFrechet(Line(0, 20), Line(0, 20)), 0.0);
  EXPECT_DOUBLE_EQ(DiscreteFrechet(Line(0, 20), Line(1, 20)), 1.0);
  // a detour: the apex must be matched with one of the straight line's two ends.
  EXPECT_DOUBLE_EQ(DiscreteFrechet({{0, 0}, {2, 0}}, {{0, 0}, {1, 1}, {2, 0}}), std::sqrt(2.0));
  // order matters (Fréchet walks forward), so a reversed track is far.
  std::vector<Eigen::Vector2d> back = Line(0, 20);
  std::reverse(back.begin(), back.end());
  EXPECT_NEAR(DiscreteFrechet(Line(0, 20), back), 1.9, 1e-12);
}

TEST(CompareTest, DtwMeanIsTheMeanDistanceAlongTheBestAlignment) {
  EXPECT_DOUBLE_EQ(DtwMeanDistance(Line(0, 20), Line(0, 20)), 0.0);
  EXPECT_DOUBLE_EQ(DtwMeanDistance(Line(0, 20), Line(0.5, 20)), 0.5);
  // the same path sampled twice as densely aligns at no cost.
  std::vector<Eigen::Vector2d> dense;
  for (int i = 0; i < 39; ++i) dense.emplace_back(0.05 * i, 0.0);
  EXPECT_NEAR(DtwMeanDistance(Line(0, 20), dense), 0.0, 0.05 * 0.5);
}

TEST(CompareTest, ABandWideEnoughGivesTheFullDistancesAndANarrowOneNoLess) {
  std::vector<Eigen::Vector2d> a, b;
  for (int i = 0; i < 300; ++i) {
    a.emplace_back(0.01 * i, std::sin(0.05 * i));
    b.emplace_back(0.01 * i, std::sin(0.05 * (i - 9)) + 0.01 * std::cos(0.3 * i));
  }
  const double f = DiscreteFrechet(a, b), d = DtwMeanDistance(a, b);
  EXPECT_DOUBLE_EQ(DiscreteFrechet(a, b, 300, 0), f);
  EXPECT_DOUBLE_EQ(DtwMeanDistance(a, b, 300, 0), d);
  EXPECT_GE(DiscreteFrechet(a, b, 3, 0), f);  // a band restricts the couplings: never shorter
  EXPECT_NEAR(DiscreteFrechet(a, b, 20, 9), f, 1e-12);  // the band around the true lag holds the best coupling
}

TEST(CompareTest, TheShiftOfADelayedCopyIsFoundAndItsRmseIsTheNoise) {
  Track2 a;
  a.dt_s = 0.025;
  for (int i = 0; i < 800; ++i) a.p_m.emplace_back(0.02 * i, std::sin(0.01 * i));
  Track2 b = a;
  // b lags a by 7 samples: b[i + 7] = a[i]; add a constant 3 cm offset as "noise".
  b.p_m.clear();
  for (int i = 0; i < 800; ++i) {
    const int k = std::max(0, i - 7);
    b.p_m.push_back(a.p_m[static_cast<size_t>(k)] + Eigen::Vector2d(0.0, 0.03));
  }
  const TrackComparison c = Compare(a, b, 1.0);
  EXPECT_EQ(c.shift_samples, 7);
  EXPECT_NEAR(c.shift_s, 0.175, 1e-12);
  EXPECT_NEAR(c.position_rmse_m, 0.03, 1e-9);
  EXPECT_TRUE(std::isnan(c.heading_rmse_rad));  // no yaw given
}

TEST(CompareTest, ResampleInterpolatesPositionsAndAnglesTheShortWay) {
  const Track2 t = Resample({0.0, 1.0}, {{0, 0}, {2, 4}}, {3.1, -3.1}, 0.25);
  ASSERT_EQ(t.p_m.size(), 5u);
  EXPECT_TRUE(t.p_m[2].isApprox(Eigen::Vector2d(1, 2)));
  EXPECT_NEAR(std::abs(t.yaw_rad[2]), 3.14159265358979, 1e-6);  // through ±π, not through 0
}

}  // namespace
}  // namespace tacksim
