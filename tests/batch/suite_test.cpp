// tacksim suite's library: the same seeds for every policy, the paired counts and McNemar's test,
// its tables, the same figures on any number of threads.

#include "batch/suite.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "batch/fleet_runs.h"
#include "batch/runs.h"
#include "policy/qlearning.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

using ::testing::HasSubstr;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

TEST(SuiteTest, McNemarsExactTestIsTwiceTheBinomialTail) {
  EXPECT_EQ(McNemarExact(0, 0), 1.0);
  EXPECT_NEAR(McNemarExact(0, 5), 2.0 / 32, 1e-15);
  EXPECT_NEAR(McNemarExact(4, 1), 2.0 * (1 + 5) / 32, 1e-15);
  EXPECT_NEAR(McNemarExact(3, 3), 1.0, 1e-15);  // capped at 1
  EXPECT_NEAR(McNemarExact(2, 10), 2.0 * (1 + 12 + 66) / 4096, 1e-14);
  EXPECT_EQ(McNemarExact(10, 2), McNemarExact(2, 10));
  EXPECT_LT(McNemarExact(0, 400), 1e-100);  // large counts do not overflow
}

TEST(SuiteTest, PoliciesAreParsedStrictly) {
  EXPECT_EQ(ParseSuitePolicies("executor,c2f"), (std::vector<SuitePolicy>{SuitePolicy::kExecutorAlone, SuitePolicy::kCoarseToFine}));
  for (const char* bad : {"", ",", "executor,", "c2f,c2f", "Coarse", "executor,fine"})
    EXPECT_THROW(ParseSuitePolicies(bad), InputError) << bad;
  try {
    ParseSuitePolicies("coarse,deep");
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--policies coarse,deep: 'deep': expected executor, coarse, c2f or moving"));
  }
}

// scenario 3 and its moving-obstacle version (whole runs: the goal takes some 55 s).
std::vector<SuiteScene> TwoScenes() {
  return {LoadSuiteScene(kScenes + "/scenario3_c2f.yaml"), LoadSuiteScene(kScenes + "/moving_obstacle.yaml")};
}

TEST(SuiteTest, EachPolicySailsTheSameSeedsAndIsComparedWithTheExecutorSeedBySeed) {
  const std::vector<SuiteScene> scenes = TwoScenes();
  EXPECT_EQ(scenes[0].coarse.policy.mode, PolicyMode::kCoarse);
  EXPECT_EQ(scenes[0].c2f.policy.mode, PolicyMode::kCoarseToFine);
  EXPECT_EQ(scenes[1].moving.policy.mode, PolicyMode::kMoving);
  EXPECT_EQ(scenes[1].moving.policy.episodes, kMovingEpisodes);
  SuiteOptions o;
  o.seeds = 12;
  o.first_seed = 40;
  o.jobs = 1;
  long last = 0;
  const std::vector<SuiteCell> cells = RunSuite(scenes, o, [&](long done, long total) {
    EXPECT_EQ(done, last + 1);
    EXPECT_EQ(total, 2 * 4 * 12);
    last = done;
  });
  EXPECT_EQ(last, 96);
  ASSERT_EQ(cells.size(), 8u);
  // the executor alone is an untrained table: the same runs as RunSeeds with every Q zero
  const Scene& s = scenes[0].c2f;
  const auto zero = std::make_shared<const Policy>(MakePolicy(BuildMaze(MazeSpecFromScene(s)), s.policy));
  const auto trained = std::make_shared<const Policy>(Train(BuildMaze(MazeSpecFromScene(s)), s.policy));
  std::vector<int> idx(12);
  for (int i = 0; i < 12; ++i) idx[static_cast<size_t>(i)] = i;
  std::vector<Outcome> alone, c2f;
  double clearance = 0.0;
  RunSeeds(s, zero, 40, idx, 1, [&](const RunRecord& r) {
    alone.push_back(r.outcome);
    clearance += r.min_clearance_m / 12;
  });
  RunSeeds(s, trained, 40, idx, 1, [&](const RunRecord& r) { c2f.push_back(r.outcome); });
  int goals_alone = 0, goals_c2f = 0, gained = 0, lost = 0;
  for (size_t i = 0; i < 12; ++i) {
    goals_alone += alone[i] == Outcome::kGoal;
    goals_c2f += c2f[i] == Outcome::kGoal;
    gained += c2f[i] == Outcome::kGoal && alone[i] != Outcome::kGoal;
    lost += c2f[i] != Outcome::kGoal && alone[i] == Outcome::kGoal;
  }
  EXPECT_EQ(cells[0].policy, SuitePolicy::kExecutorAlone);
  EXPECT_EQ(cells[0].stats.goal.k, goals_alone);
  EXPECT_GT(goals_alone, 6);
  EXPECT_NEAR(cells[0].stats.min_clearance_m.mean, clearance, 1e-12);
  EXPECT_TRUE(std::isnan(cells[0].goal_p));
  EXPECT_EQ(cells[2].policy, SuitePolicy::kCoarseToFine);
  EXPECT_EQ(cells[2].stats.goal.k, goals_c2f);
  EXPECT_EQ(cells[2].goal_gained, gained);
  EXPECT_EQ(cells[2].goal_lost, lost);
  EXPECT_EQ(cells[2].goal_p, McNemarExact(gained, lost));
  // for every trained cell the paired counts add up to the difference of the counts (the coarse
  // table loses seeds the executor alone won: docs/results.md)
  EXPECT_GT(cells[1].goal_lost, 0);
  for (const SuiteCell& c : cells) {
    if (c.policy == SuitePolicy::kExecutorAlone) continue;
    const SuiteCell& e = cells[c.scene == cells[0].scene ? 0 : 4];
    EXPECT_EQ(c.goal_gained - c.goal_lost, c.stats.goal.k - e.stats.goal.k);
    EXPECT_EQ(c.collision_added - c.collision_removed, c.stats.collision.k - e.stats.collision.k);
  }
  // the moving table of the moving scene: the scene's agent in the game, trained that long
  const Scene& mv = scenes[1].moving;
  const auto moving = std::make_shared<const Policy>(Train(BuildMaze(MazeSpecFromScene(mv)), mv.policy));
  ASSERT_EQ(moving->maze.spec.movers.size(), 1u);
  int goals_moving = 0;
  RunSeeds(mv, moving, 40, idx, 1, [&](const RunRecord& r) { goals_moving += r.outcome == Outcome::kGoal; });
  EXPECT_EQ(cells[7].policy, SuitePolicy::kMoving);
  EXPECT_EQ(cells[7].stats.goal.k, goals_moving);
  // the same figures on two threads
  o.jobs = 2;
  EXPECT_EQ(SuiteCsv(RunSuite(scenes, o)), SuiteCsv(cells));
  // the files: a row a cell; the tables name each scene and policy
  const std::string csv = SuiteCsv(cells);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_THAT(csv, HasSubstr("\nscenario3_c2f," + kScenes + "/scenario3_c2f.yaml,executor,12,"));
  const std::string md = SuiteMarkdown(cells, o);
  EXPECT_THAT(md, HasSubstr("| scene | executor | coarse | c2f | moving |"));
  EXPECT_THAT(md, HasSubstr("| moving_obstacle | c2f | "));
}

// a scene with a second boat is sailed as a pool: each policy sails boat 0, the other boat as the
// file has it, and the cell's runs are boat 0's of RunFleet on the same seeds.
TEST(SuiteTest, APoolsFirstBoatIsSailedByEachPolicyBesideTheOthersAsTheFileHasThem) {
  SetSceneSearchPath({kScenes});  // the suite's scenes extend the scenes beside their folder
  const SuiteScene s = LoadSuiteScene(kScenes + "/suite/7_second_boat.yaml");
  SetSceneSearchPath({});
  ASSERT_EQ(s.pool.boats.size(), 1u);
  EXPECT_EQ(s.pool.policy.mode, PolicyMode::kCoarseToFine);
  SuiteOptions o;
  o.seeds = 4;
  o.first_seed = 2;
  o.jobs = 2;
  o.policies = {SuitePolicy::kExecutorAlone, SuitePolicy::kCoarse};
  long ticks = 0;
  const std::vector<SuiteCell> cells = RunSuite({s}, o, [&](long done, long total) {
    EXPECT_EQ(done, ++ticks);
    EXPECT_EQ(total, 8);
  });
  EXPECT_EQ(ticks, 8);
  ASSERT_EQ(cells.size(), 2u);
  const auto coarse = LoadOrTrainPolicy(s.coarse, "");
  for (const uint64_t seed : {2u, 5u}) {
    const std::vector<FleetBoatResult> r = RunFleet(s.coarse, seed, {coarse, nullptr});
    const RunRecord row = ParseRunsCsv(cells[1].runs_csv, "runs.csv")[seed - 2];
    EXPECT_EQ(row.seed, seed);
    EXPECT_EQ(row.outcome, r[0].outcome) << seed;
    EXPECT_EQ(row.path_length_m, r[0].path_length_m) << seed;
    EXPECT_EQ(row.tacks, r[0].tacks) << seed;
    EXPECT_GT(row.tacks, 0) << "the executor's statistics are kept";
  }
  // the other boat holds its heading under every policy: the executor alone's runs differ from
  // the coarse table's only by boat 0's table
  EXPECT_NE(cells[0].runs_csv, cells[1].runs_csv);
}

TEST(SuiteTest, AVerdictNeedsTheGoalIntervalsApart) {
  SuiteOptions o;
  o.seeds = 100;
  o.policies = {SuitePolicy::kExecutorAlone, SuitePolicy::kCoarse, SuitePolicy::kCoarseToFine};
  std::vector<SuiteCell> cells(3);
  const int goals[] = {50, 70, 62};  // 70/100's interval [0.604, 0.781] clears 50/100's [0.404, 0.596]; 62 meets it
  for (int i = 0; i < 3; ++i) {
    cells[static_cast<size_t>(i)].scene = "s";
    cells[static_cast<size_t>(i)].policy = o.policies[static_cast<size_t>(i)];
    cells[static_cast<size_t>(i)].stats.goal = Wilson(goals[i], 100);
    cells[static_cast<size_t>(i)].stats.collision = Wilson(0, 100);
  }
  const std::string md = SuiteMarkdown(cells, o);
  EXPECT_THAT(md, HasSubstr("| s | coarse | 0 / 0, — | 0 / 0, — | better |"));
  EXPECT_THAT(md, HasSubstr("| s | c2f | 0 / 0, — | 0 / 0, — | no (they overlap) |"));
  cells[1].stats.goal = Wilson(30, 100);
  EXPECT_THAT(SuiteMarkdown(cells, o), HasSubstr("| s | coarse | 0 / 0, — | 0 / 0, — | worse |"));
}

}  // namespace
}  // namespace tacksim
