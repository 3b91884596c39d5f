#include "sim2real/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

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

// a smooth sim track at 40 Hz: a boat sailing a slow S.
Track SimTrack(double seconds) {
  Track t;
  for (int i = 0; i <= static_cast<int>(seconds * 40); ++i) {
    const double s = 0.025 * i;
    t.t_s.push_back(s);
    t.p_m.emplace_back(0.4 * s, 2.0 * std::sin(0.1 * s));
    t.yaw_rad.push_back(std::atan2(0.2 * std::cos(0.1 * s), 0.4));
  }
  return t;
}

// the sim's track as a real log would hold it: every `dt_s`, `delay_s` late on its clock, plus `offset`.
Track RealCopy(const Track& sim, double dt_s, double delay_s, const Eigen::Vector2d& offset) {
  std::vector<double> t;
  for (double s = 0.0; s <= sim.t_s.back(); s += dt_s) t.push_back(s);
  const Sampled at = SampleAt(sim, t);
  Track r;
  for (size_t i = 0; i < t.size(); ++i) {
    r.t_s.push_back(t[i] + delay_s);
    r.p_m.push_back(at.p_m[i] + offset);
    r.yaw_rad.push_back(at.yaw_rad[i]);
  }
  return r;
}

TEST(CompareTest, TheShiftOfADelayedCopyIsFoundBetweenSimSamplesAndItsRmseIsTheOffset) {
  const Track sim = SimTrack(60.0);
  // 0.33 s is no whole number of the sim's 25 ms samples: the grid's best is refined.
  const Track real = RealCopy(sim, 0.1, 0.33, {0.0, 0.03});
  const TrackComparison c = Compare(sim, real, 2.0);
  EXPECT_NEAR(c.shift_s, 0.33, 2e-3);
  EXPECT_NEAR(c.position_rmse_m, 0.03, 2e-4);
  EXPECT_LT(c.heading_rmse_rad, 1e-3);
  EXPECT_NEAR(c.last_s - c.first_s, 60.0 - 0.33, 0.2);  // the overlap after the shift
  // without a search the clocks are taken as they are.
  EXPECT_EQ(Compare(sim, real, 0.0).shift_s, 0.0);
}

TEST(CompareTest, NoiseOnTheRealSamplesComesBackUnbiased) {
  // errors are measured at the real samples: interpolating noisy real samples (as resampling both
  // tracks did) would average the noise away; interpolating the smooth sim does not.
  const Track sim = SimTrack(300.0);
  Track real = RealCopy(sim, 0.1, 0.0, Eigen::Vector2d::Zero());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.02);
  for (Eigen::Vector2d& p : real.p_m) p += Eigen::Vector2d(n(rng), n(rng));
  const TrackComparison c = Compare(sim, real, 0.0);
  EXPECT_NEAR(c.position_rmse_m, 0.02 * std::sqrt(2.0), 0.02 * std::sqrt(2.0) * 0.03);
  EXPECT_EQ(c.compared, static_cast<long>(real.t_s.size()));
}

TEST(CompareTest, SamplingInterpolatesPositionsAndAnglesTheShortWayAndMarksTimesOutside) {
  Track t;
  t.t_s = {0.0, 1.0};
  t.p_m = {{0, 0}, {2, 4}};
  t.yaw_rad = {3.1, -3.1};
  const Sampled s = SampleAt(t, {-0.5, 0.5, 1.0, 1.5});
  EXPECT_EQ(s.inside, (std::vector<char>{0, 1, 1, 0}));
  EXPECT_TRUE(s.p_m[1].isApprox(Eigen::Vector2d(1, 2)));
  EXPECT_NEAR(std::abs(s.yaw_rad[1]), 3.14159265358979, 1e-6);  // through ±π, not through 0
  EXPECT_EQ(ShiftedRmse(t, t, 5.0), std::numeric_limits<double>::infinity());  // no overlap
}

}  // namespace
}  // namespace tacksim
