// the paper's three scenarios, trained from the shipped scenes with their own seeds.

#include <gtest/gtest.h>

#include <cmath>

#include "policy/qlearning.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

struct Trained {
  Maze maze;
  Policy policy;
  GreedyPath path;
  std::vector<EpisodeRecord> log;
};

Trained TrainScene(const std::string& name) {
  const Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/" + name);
  Trained t;
  t.maze = BuildMaze(MazeSpecFromScene(s));
  t.policy = Train(t.maze, s.policy, &t.log);
  t.path = FollowGreedy(t.policy);
  return t;
}

// the greedy path reaches the goal row and never enters a −1 cell on the way.
void ExpectCleanPathToTheGoalRow(const Trained& t) {
  ASSERT_TRUE(t.path.outcome == MazeOutcome::kGoal || t.path.outcome == MazeOutcome::kGoalAdjacent ||
              t.path.outcome == MazeOutcome::kTopEdge)
      << MazeOutcomeName(t.path.outcome);
  for (const State& s : t.path.states) {
    const CellInfo& info = InfoOf(t.maze, s);
    EXPECT_GE(info.reward, 0.0);
  }
}

TEST(ScenarioTest, OneWithoutObstacleEndsInTheCentreColumnOrBesideIt) {
  const Trained t = TrainScene("scenario1_open.yaml");
  EXPECT_TRUE(t.maze.spec.obstacles.empty());
  ExpectCleanPathToTheGoalRow(t);
  EXPECT_TRUE(t.path.outcome == MazeOutcome::kGoal || t.path.outcome == MazeOutcome::kGoalAdjacent);
}

TEST(ScenarioTest, TwoAvoidsTheObstacleWithTheCoarseMazeOnly) {
  const Trained t = TrainScene("scenario2_coarse.yaml");
  EXPECT_FALSE(t.maze.has_block);
  ExpectCleanPathToTheGoalRow(t);
  for (const State& s : t.path.states) EXPECT_FALSE(s.fine);
}

TEST(ScenarioTest, ThreeUsesTheFineBlockEndsNearTheCentreAndLearnsToAvoid) {
  const Trained t = TrainScene("scenario3_c2f.yaml");
  EXPECT_TRUE(t.maze.has_block);
  ExpectCleanPathToTheGoalRow(t);
  EXPECT_TRUE(t.path.outcome == MazeOutcome::kGoal || t.path.outcome == MazeOutcome::kGoalAdjacent);
  // the learning curve of the paper's Fig. 12: collisions fall, goals rise (50-episode windows).
  EXPECT_LT(t.log.back().collision_rate, t.log[49].collision_rate);
  EXPECT_GT(t.log.back().goal_rate, t.log[49].goal_rate);
}

TEST(ScenarioTest, AtTheScenesTrainingSeedThreePassesCloserThanTwo) {
  // which of several equally valued routes a greedy path takes depends on what exploration found;
  // at the scenes' seed 0 the coarse-to-fine path hugs the obstacle's fine cells
  // (docs/policy.md gives the spread over seeds).
  const Trained two = TrainScene("scenario2_coarse.yaml"), three = TrainScene("scenario3_c2f.yaml");
  const double d2 = PathClearance(two.maze, two.path), d3 = PathClearance(three.maze, three.path);
  EXPECT_LT(d3, d2) << "scenario 2 " << d2 << " m, scenario 3 " << d3 << " m";
  EXPECT_GT(d3, 0.0);
}

// closed loop: the trained table sails the Bullet boat through the gusty blower wind.
TEST(ScenarioTest, ClosedLoopSeedZeroOfThreeSailsToTheGoalWithoutTouchingTheObstacle) {
  const Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml");
  const Trained t = TrainScene("scenario3_c2f.yaml");
  auto executor = std::make_unique<PolicyExecutor>(std::make_shared<const Policy>(t.policy), s);
  const PolicyExecutor* ex = executor.get();
  Episode e(s, 0, std::move(executor));
  const Outcome o = e.Run();
  EXPECT_TRUE(o == Outcome::kGoal || o == Outcome::kGoalAdjacent) << OutcomeName(o);
  EXPECT_GT(e.stats().min_clearance_m, 0.1);
  EXPECT_GE(ex->stats().tacks, 1);  // upwind: it had to tack
  EXPECT_LT(ex->stats().tacks, 8);
  // it sailed upwind to the goal row, not around the pool.
  EXPECT_GT(e.state().p_world.y(), 9.0);
}

}  // namespace
}  // namespace tacksim
