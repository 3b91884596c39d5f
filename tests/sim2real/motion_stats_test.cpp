#include "sim2real/motion_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "base/angles.h"

namespace tacksim {
namespace {

TEST(MotionStatsTest, SpeedUpwindShareTurnRateAndHardRudderTurnsOfKnownTracks) {
  MotionStatsPool pool(0.5 * kPi);  // the wind from +y
  // 20 s straight upwind at 0.4 m/s, rudder amidships, at 10 Hz.
  Track straight;
  std::vector<double> amidships;
  for (int i = 0; i <= 200; ++i) {
    straight.t_s.push_back(0.1 * i);
    straight.p_m.emplace_back(1.0, 1.0 + 0.04 * i);
    straight.yaw_rad.push_back(0.5 * kPi);
    amidships.push_back(0.0);
  }
  pool.Add(straight, amidships);
  MotionStats s = pool.Stats();
  EXPECT_NEAR(s.speed_median_mps, 0.4, 1e-9);
  EXPECT_NEAR(s.upwind_share, 1.0, 1e-12);
  EXPECT_NEAR(s.yaw_rate_median_rps[0], 0.0, 1e-12);
  EXPECT_EQ(s.hard_onsets, 0);
  // every 1 s speed is 0.4 m/s: all in the 0.40–0.45 bin (up to rounding at the edge, 0.35–0.40),
  // every turn rate zero.
  ASSERT_EQ(s.speed_histogram.size(), static_cast<size_t>(MotionStats::kSpeedBins));
  EXPECT_NEAR(s.speed_histogram[7] + s.speed_histogram[8], 1.0, 1e-12);
  EXPECT_NEAR(s.turn_histogram[0], 1.0, 1e-12);
  // then 20 s across the wind, hard rudder from 5 s, turning at 0.3 rad/s from then on: 90° after 5.2 s.
  Track turn;
  std::vector<double> hard;
  double yaw = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    if (t > 5.0 + 1e-9) yaw += 0.03;
    turn.t_s.push_back(t);
    turn.p_m.emplace_back(0.04 * i, 5.0);
    turn.yaw_rad.push_back(WrapAngle(yaw));
    hard.push_back(t >= 5.0 - 1e-9 ? 0.6 : 0.0);
  }
  pool.Add(turn, hard);
  s = pool.Stats();
  EXPECT_EQ(s.hard_onsets, 1);
  EXPECT_EQ(s.onsets_reaching_90, 1);
  EXPECT_NEAR(s.yaw_rate_median_rps[2], 0.3, 1e-9);
  EXPECT_LT(s.upwind_share, 0.75);  // the second track spends most of its time off the wind
  EXPECT_GT(s.upwind_share, 0.5);
  // the turning part's 0.3 rad/s sits in the 0.3–0.4 bin (or at its edge, 0.2–0.3); shares sum to 1.
  double speeds = 0.0, turns = 0.0;
  for (double h : s.speed_histogram) speeds += h;
  for (double h : s.turn_histogram) turns += h;
  EXPECT_NEAR(speeds, 1.0, 1e-12);
  EXPECT_NEAR(turns, 1.0, 1e-12);
  EXPECT_GT(s.turn_histogram[2] + s.turn_histogram[3], 0.3);
}

// a 12 s track at 10 Hz with hard rudder from 1 s, turning at `rate_rps` from then on.
void AddTurn(MotionStatsPool* pool, double rate_rps) {
  Track t;
  std::vector<double> rudder;
  for (int i = 0; i <= 120; ++i) {
    const double ti = 0.1 * i;
    t.t_s.push_back(ti);
    t.p_m.emplace_back(0.04 * i, 5.0);
    t.yaw_rad.push_back(WrapAngle(std::max(0.0, ti - 1.0) * rate_rps));
    rudder.push_back(i >= 10 ? 0.6 : 0.0);
  }
  pool->Add(t, rudder);
}

TEST(MotionStatsTest, AHardRudderTurnCountsWhenItReaches90DegreesWithinEightSeconds) {
  // 90° at 7.1 s after the onset (and 101° at 8 s): counted, by both the 90° and the 8 s.
  MotionStatsPool reaching(0.5 * kPi);
  AddTurn(&reaching, 0.5 * kPi / 7.1);
  EXPECT_EQ(reaching.Stats().hard_onsets, 1);
  EXPECT_EQ(reaching.Stats().onsets_reaching_90, 1);
  // 90° at 8.3 s: too late.
  MotionStatsPool late(0.5 * kPi);
  AddTurn(&late, 0.5 * kPi / 8.3);
  EXPECT_EQ(late.Stats().hard_onsets, 1);
  EXPECT_EQ(late.Stats().onsets_reaching_90, 0);
}

TEST(MotionStatsTest, ASpeedBeyondTheLastBinFallsInIt) {
  // 2 m/s (the last bin opens at 23 × 0.05 = 1.15 m/s) and 0.125 m/s (bin 2, 0.10–0.15).
  for (const auto& [speed, bin] : {std::pair{2.0, MotionStats::kSpeedBins - 1}, std::pair{0.125, 2}}) {
    MotionStatsPool pool(0.5 * kPi);
    Track t;
    for (int i = 0; i <= 50; ++i) {
      t.t_s.push_back(0.1 * i);
      t.p_m.emplace_back(speed * 0.1 * i, 1.0);
      t.yaw_rad.push_back(0.0);
    }
    pool.Add(t, std::vector<double>(t.t_s.size(), 0.0));
    const MotionStats s = pool.Stats();
    EXPECT_NEAR(s.speed_histogram[static_cast<size_t>(bin)], 1.0, 1e-12) << speed;
  }
}

TEST(MotionStatsTest, AStayInIronsIsTimedFromTheLastSampleBeforeToTheFirstAfterAndHeelIsSignedByTack) {
  // the wind from +y; 0.3 m/s throughout at 10 Hz. 5 s at 30° (60° off the wind, port tack,
  // heeling 0.1 rad to starboard), then turning at 27 °/s through the wind onto 150° (starboard
  // tack, heeling to port). Within 30° of upwind from 6.11 s to 8.33 s: the samples 6.1 and 8.4
  // bound the stay, 2.3 s.
  MotionStatsPool pool(0.5 * kPi);
  Track t;
  Eigen::Vector2d p(1.0, 1.0);
  for (int i = 0; i <= 150; ++i) {
    const double ti = 0.1 * i;
    const double yaw = std::min(150.0, ti < 5.0 ? 30.0 : 30.0 + 27.0 * (ti - 5.0)) * kDegToRad;
    if (i) p += 0.03 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    t.t_s.push_back(ti);
    t.p_m.push_back(p);
    t.yaw_rad.push_back(yaw);
    t.roll_rad.push_back(yaw < 0.5 * kPi ? 0.1 : -0.1);
  }
  pool.Add(t, std::vector<double>(t.t_s.size(), 0.0));
  const MotionStats s = pool.Stats();
  EXPECT_EQ(s.irons_stays, 1);
  EXPECT_NEAR(s.irons_duration_median_s, 2.3, 1e-9);
  EXPECT_EQ(s.irons_crossed_share, 1.0);
  EXPECT_LT(s.irons_speed_median_mps, 0.3 + 1e-9);  // the chord of a turning path: a little under
  EXPECT_GT(s.irons_speed_median_mps, 0.25);
  EXPECT_NEAR(s.reach_heel_rad, 0.1, 1e-12);  // to leeward on both tacks
  EXPECT_GT(s.reach_heel_samples, 50);
  EXPECT_EQ(s.slow_share, 0.0);
}

}  // namespace
}  // namespace tacksim
