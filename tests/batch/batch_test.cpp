#include "batch/runs.h"
#include "batch/stats.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

TEST(WilsonTest, MatchesPublishedIntervals) {
  // Newcombe (1998), Statistics in Medicine 17:857, table I: 81/263 → 0.2553–0.3662, 15/148 →
  // 0.0624–0.1605, 0/20 → 0–0.1611, 1/29 → 0.0061–0.1718.
  const Proportion a = Wilson(81, 263);
  EXPECT_NEAR(a.p, 81.0 / 263.0, 1e-15);
  EXPECT_NEAR(a.lo, 0.2553, 5e-5);
  EXPECT_NEAR(a.hi, 0.3662, 5e-5);
  const Proportion b = Wilson(15, 148);
  EXPECT_NEAR(b.lo, 0.0624, 5e-5);
  EXPECT_NEAR(b.hi, 0.1605, 5e-5);
  const Proportion c = Wilson(0, 20);
  EXPECT_EQ(c.lo, 0.0);
  EXPECT_NEAR(c.hi, 0.1611, 5e-5);
  const Proportion d = Wilson(1, 29);
  EXPECT_NEAR(d.lo, 0.0061, 5e-5);
  EXPECT_NEAR(d.hi, 0.1718, 5e-5);
  // symmetric: k/n and (n−k)/n mirror each other; all successes reach 1.
  const Proportion e = Wilson(263 - 81, 263);
  EXPECT_NEAR(e.lo, 1.0 - a.hi, 1e-12);
  EXPECT_NEAR(e.hi, 1.0 - a.lo, 1e-12);
  EXPECT_EQ(Wilson(20, 20).hi, 1.0);
  EXPECT_EQ(Wilson(0, 0).n, 0);
}

TEST(SpreadTest, MeanAndInterpolatedPercentiles) {
  const Spread s = SpreadOf({5, 1, 4, 2, 3});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.p50, 3.0);
  EXPECT_DOUBLE_EQ(s.p25, 2.0);
  EXPECT_DOUBLE_EQ(s.p5, 1.2);  // 1 + 0.2·(2 − 1)
  EXPECT_DOUBLE_EQ(s.p95, 4.8);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_EQ(SpreadOf({}).n, 0);
}

RunRecord Sample(uint64_t seed, Outcome o, double clearance) {
  RunRecord r;
  r.seed = seed;
  r.outcome = o;
  r.time_s = 61.25 + seed;
  r.min_clearance_m = clearance;
  r.path_length_m = 12.5;
  r.heading_rms_deg = 3.0;
  r.max_heel_deg = 14.0;
  r.tacks = 3;
  r.fine_entries = 1;
  r.fine_time_s = 4.5;
  return r;
}

TEST(RunsCsvTest, RowsRoundTripAndATornLastLineIsDropped) {
  RunRecord d = Sample(7, Outcome::kDiverged, kInf);
  d.diverged_reason = "speed 25 m/s, beyond max_speed_mps";
  const std::vector<RunRecord> in{Sample(5, Outcome::kGoal, 0.4172), Sample(6, Outcome::kCollision, -0.001), d};
  std::string text = RunsCsvHeader();
  for (const RunRecord& r : in) text += RunsCsvRow(r);
  std::vector<RunRecord> out = ParseRunsCsv(text, "runs.csv");
  ASSERT_EQ(out.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(RunsCsvRow(out[i]), RunsCsvRow(in[i]));
  EXPECT_EQ(out[2].diverged_reason, "speed 25 m/s; beyond max_speed_mps");  // no comma in a field
  EXPECT_TRUE(std::isinf(out[2].min_clearance_m));
  // a killed writer: half a row without its newline.
  out = ParseRunsCsv(text + "8,goal,61.", "runs.csv");
  EXPECT_EQ(out.size(), 3u);
  // a broken row in the middle names its line.
  try {
    ParseRunsCsv(RunsCsvHeader() + "5,goal,1,2\n", "runs.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv:2"), std::string::npos) << e.what();
  }
}

TEST(BatchStatsTest, CountsRatesAndSpreadsFromTheRecords) {
  std::vector<RunRecord> r;
  for (uint64_t i = 0; i < 8; ++i) r.push_back(Sample(i, Outcome::kGoal, 0.5));
  r.push_back(Sample(8, Outcome::kGoalAdjacent, 0.3));
  r.push_back(Sample(9, Outcome::kCollision, -0.01));
  const BatchStats s = ComputeBatchStats(r);
  EXPECT_EQ(s.n, 10);
  EXPECT_EQ(s.goal.k, 8);
  EXPECT_EQ(s.goal_or_adjacent.k, 9);
  EXPECT_EQ(s.collision_free.k, 9);
  EXPECT_EQ(s.collision.k, 1);
  EXPECT_NEAR(s.min_clearance_m.mean, (8 * 0.5 + 0.3 - 0.01) / 10, 1e-12);
  EXPECT_EQ(s.time_to_goal_s.n, 9);  // goal and goal_adjacent runs only
  EXPECT_NEAR(s.time_to_goal_s.mean, 61.25 + 4.0, 1e-12);
}

class RunSeedsTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RunSeedsTest, DeliversInSeedOrderAndTheSameRecordsOnAnyNumberOfThreads) {
  Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/" + GetParam());
  s.episode.timeout_s = 8.0;  // short runs: this is about order and determinism
  const auto policy = std::make_shared<const Policy>(Train(BuildMaze(MazeSpecFromScene(s)), s.policy));
  const std::vector<int> idx{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  std::vector<std::string> one, three;
  RunSeeds(s, policy, 100, idx, 1, [&](const RunRecord& r) { one.push_back(RunsCsvRow(r)); });
  RunSeeds(s, policy, 100, idx, 3, [&](const RunRecord& r) { three.push_back(RunsCsvRow(r)); });
  ASSERT_EQ(one.size(), idx.size());
  EXPECT_EQ(one, three);
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i].rfind(std::to_string(100 + i) + ",", 0), 0u) << one[i];
  // different seeds, different runs.
  EXPECT_NE(one[0].substr(4), one[1].substr(4));
}

// the paper's scenario 3, and the same with its obstacle moving (a kinematic body in each world).
INSTANTIATE_TEST_SUITE_P(Scenes, RunSeedsTest, ::testing::Values("scenario3_c2f.yaml", "moving_obstacle.yaml"));

}  // namespace
}  // namespace tacksim
