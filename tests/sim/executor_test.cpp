#include "sim/executor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

constexpr double kTol = 1e-12;

Scene Scenario3() { return LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml"); }

SensedPose At(double x, double y, double yaw_deg = 45.0) {
  SensedPose s;
  s.valid = true;
  s.p_world = Eigen::Vector2d(x, y);
  s.yaw_rad = yaw_deg * kDegToRad;
  return s;
}

TEST(NoGoProjectionTest, BearingsOutsideTheZoneStandAndInsideGoCloseHauled) {
  const double up = 0.5 * kPi, ng = 45.0 * kDegToRad;
  EXPECT_NEAR(NoGoProjection(0.0, up, ng), 0.0, kTol);                          // a beam reach
  EXPECT_NEAR(NoGoProjection(40.0 * kDegToRad, up, ng), 40.0 * kDegToRad, kTol);  // free of the zone
  EXPECT_NEAR(NoGoProjection(60.0 * kDegToRad, up, ng), 45.0 * kDegToRad, kTol);  // nearer side
  EXPECT_NEAR(NoGoProjection(100.0 * kDegToRad, up, ng), 135.0 * kDegToRad, kTol);
  // inside the zone the present tack holds, whichever side the bearing is on (layline rule).
  EXPECT_NEAR(NoGoProjection(100.0 * kDegToRad, up, ng, -1), 45.0 * kDegToRad, kTol);
  EXPECT_NEAR(NoGoProjection(0.5 * kPi, up, ng, +1), 135.0 * kDegToRad, kTol);
  EXPECT_NEAR(NoGoProjection(-0.5 * kPi, up, ng, +1), -0.5 * kPi, kTol);  // running: no zone
}

TEST(ExecutorTest, TakesTheTablesGreedyActionForAPoseInAKnownCell) {
  const Scene s = Scenario3();
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  auto policy = std::make_shared<Policy>(Train(maze, s.policy));
  PolicyExecutor ex(policy, s);
  const SensedPose start = At(1.8, 0.8);
  const GuidanceCommand c = ex.Update(start, 0.0);
  EXPECT_EQ(ex.state(), (State{false, {2, 0}, 0}));
  EXPECT_EQ(c.mode, "coarse");
  EXPECT_EQ(c.cell_col, 2);
  EXPECT_EQ(c.cell_row, 0);
  const Action a = policy->Greedy(ex.state());
  EXPECT_EQ(c.action, ActionName(a));
  // the set heading is the no-go projection of the bearing to the next cell's centre.
  const Vec2 target = StateCentre(maze, Step(maze, ex.state(), a).next);
  const double bearing = std::atan2(target.y - 0.8, target.x - 1.8);
  EXPECT_NEAR(c.heading_rad, NoGoProjection(bearing, s.control.upwind_rad, s.control.no_go_rad, +1), kTol);
}

TEST(ExecutorTest, HandsOverCoarseToFineToCoarseAtTheBlocksEdgesCountingLikeTraining) {
  const Scene s = Scenario3();
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  PolicyExecutor ex(std::make_shared<Policy>(MakePolicy(maze, s.policy)), s);
  const auto centre = [&](bool fine, int c, int r) {
    const Vec2 v = fine ? maze.fine.Centre({c, r}) : maze.coarse.Centre({c, r});
    return At(v.x, v.y);
  };
  ex.Update(centre(false, 3, 3), 0.0);
  ex.Update(centre(false, 4, 3), 0.1);  // a tack step: counter 1
  EXPECT_EQ(ex.state(), (State{false, {4, 3}, 1}));
  // up into the block: fine, counter cleared.
  const Vec2 inside = maze.fine.Centre({1, 0});
  ex.Update(At(inside.x, inside.y), 0.2);
  EXPECT_EQ(ex.state(), (State{true, {1, 0}, 0}));
  EXPECT_EQ(ex.stats().fine_entries, 1);
  const GuidanceCommand f = ex.Update(centre(true, 0, 0), 0.3);  // a fine tack step
  EXPECT_EQ(ex.state(), (State{true, {0, 0}, 1}));
  EXPECT_EQ(f.mode, "fine");
  // out of the block's left side: coarse again, the counter carried on.
  ex.Update(centre(false, 3, 4), 0.4);
  EXPECT_EQ(ex.state(), (State{false, {3, 4}, 2}));
  EXPECT_NEAR(ex.stats().fine_time_s, 0.2, 1e-9);
}

TEST(ExecutorTest, InTheGoalRowNearTheGoalItMakesForTheGoalThenEndsGoalAdjacent) {
  const Scene s = Scenario3();
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  PolicyExecutor ex(std::make_shared<Policy>(MakePolicy(maze, s.policy)), s);
  const Vec2 c = maze.coarse.Centre({6, 10});
  GuidanceCommand g = ex.Update(At(c.x, c.y), 10.0);
  EXPECT_EQ(g.mode, "goal");
  EXPECT_EQ(g.end, Outcome::kRunning);
  g = ex.Update(At(c.x, c.y), 10.0 + s.episode.goal_approach_s);
  EXPECT_EQ(g.end, Outcome::kGoalAdjacent);
}

}  // namespace
}  // namespace tacksim
