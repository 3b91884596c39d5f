#include "sim/executor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

constexpr double kTol = 1e-12;

Scene Scenario3() { return LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml"); }

/// A table whose greedy action is `a` wherever `a` is allowed.
void Prefer(QTable& t, Action a) {
  for (int c = 0; c < t.cols(); ++c)
    for (int r = 0; r < t.rows(); ++r)
      for (int k = 0; k < t.counters(); ++k) t.at({c, r}, k, a) = 1.0;
}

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
  Scene s = Scenario3();
  s.control.lookahead_moves = 1;  // the next cell itself
  s.control.tack_margin_rad = 0.0;
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  auto policy = std::make_shared<Policy>(Train(maze, s.policy));
  PolicyExecutor ex(policy, s);
  const SensedPose start = At(1.8, 0.8);
  const GuidanceCommand c = ex.Update(start, 0.0);
  EXPECT_EQ(ex.state(), (State{false, {2, 0}, 0}));
  EXPECT_EQ(c.mode, GuidanceMode::kCoarse);
  EXPECT_EQ(c.cell_col, 2);
  EXPECT_EQ(c.cell_row, 0);
  const Action a = policy->Greedy(ex.state());
  EXPECT_EQ(c.action, GuidanceActionOf(a));
  // the set heading is the no-go projection of the bearing to the next cell's centre.
  const Vec2 target = StateCentre(maze, Step(maze, ex.state(), a).next);
  const double bearing = std::atan2(target.y - 0.8, target.x - 1.8);
  EXPECT_NEAR(c.heading_rad, NoGoProjection(bearing, s.control.upwind_rad, s.control.no_go_rad, +1), kTol);
}

TEST(ExecutorTest, AimsAtTheFarthestOfTheNextMovesInClearSight) {
  Scene s = Scenario3();
  s.control.tack_margin_rad = 0.0;
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  auto policy = std::make_shared<Policy>(Train(maze, s.policy));
  for (const int k : {1, 2, 3}) {
    s.control.lookahead_moves = k;
    PolicyExecutor ex(policy, s);
    const GuidanceCommand c = ex.Update(At(1.8, 0.8), 0.0);
    // from the start, in open water, every one of the first moves is in clear sight: the
    // target is the centre of the cell after k greedy moves.
    State st = ex.state();
    for (int i = 0; i < k; ++i) st = Step(maze, st, policy->Greedy(st)).next;
    const Vec2 target = StateCentre(maze, st);
    const double bearing = std::atan2(target.y - 0.8, target.x - 1.8);
    EXPECT_NEAR(c.heading_rad, NoGoProjection(bearing, s.control.upwind_rad, s.control.no_go_rad, +1), kTol) << k;
  }
}

TEST(ExecutorTest, InOpenWaterATargetJustPastTheFarEdgeDoesNotCallForATack) {
  Scene s = Scenario3();
  s.obstacles.clear();
  s.control.lookahead_moves = 1;
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  // a table that says "left" everywhere: from the middle of the pool on starboard tack (NE) the
  // next cell's centre lies due west-north-west of a pose at the bottom right of its cell.
  Policy p = MakePolicy(maze, s.policy);
  Prefer(p.coarse, Action::kLeft);
  const auto policy = std::make_shared<Policy>(p);
  const Cell cell{5, 4};
  const Vec2 ctr = maze.coarse.Centre(cell);
  const Vec2 pose{ctr.x + 0.3, ctr.y - 0.4};
  const Vec2 next = maze.coarse.Centre({4, 4});
  const double bearing = std::atan2(next.y - pose.y, next.x - pose.x);
  const double off = WrapAngle(bearing - s.control.upwind_rad) * kRadToDeg;
  ASSERT_GT(off, 45.0);  // past the far edge of the no-go zone ...
  for (const double margin_deg : {0.0, 30.0}) {
    s.control.tack_margin_rad = margin_deg * kDegToRad;
    PolicyExecutor ex(policy, s);
    const GuidanceCommand c = ex.Update(At(pose.x, pose.y, 45.0), 0.0);
    if (off < 45.0 + margin_deg) {  // ... but within the margin: the boat stays on starboard
      EXPECT_NEAR(c.heading_rad, 45.0 * kDegToRad, kTol);
      EXPECT_EQ(ex.stats().tacks, 0);
    } else {
      EXPECT_NEAR(c.heading_rad, bearing, kTol);
      EXPECT_EQ(ex.stats().tacks, 1);
    }
  }
  // with no margin the bearing stands and the set heading has tacked.
  s.control.tack_margin_rad = 0.0;
  PolicyExecutor ex(policy, s);
  EXPECT_NEAR(ex.Update(At(pose.x, pose.y, 45.0), 0.0).heading_rad, bearing, kTol);
}

TEST(ExecutorTest, NearTheObstacleItDoesNotTackAndSteersClearOfIt) {
  Scene s = Scenario3();
  s.control.lookahead_moves = 1;
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  // a table that says "right" everywhere, asked on port tack (NW) just south-east of the obstacle
  // (a 0.4 m box at (4, 5)): a tack there would fall back onto it.
  Policy p = MakePolicy(maze, s.policy);
  Prefer(p.coarse, Action::kRight);
  Prefer(p.fine, Action::kRight);
  const auto policy = std::make_shared<Policy>(p);
  const Vec2 pose{4.45, 4.6};  // 0.25 m east and 0.2 m south of the box's corner
  PolicyExecutor ex(policy, s);
  const GuidanceCommand c = ex.Update(At(pose.x, pose.y, 135.0), 0.0);
  EXPECT_EQ(ex.stats().tacks, 0);
  EXPECT_GE(WrapAngle(c.heading_rad - s.control.upwind_rad), 0.0);  // still port of the wind
  // and the leg it chose keeps the clearance over the lookout, as does the helm's overshoot past
  // it over twice that when the overshoot is allowed.
  const Footprint box(s.obstacles[0]);
  const auto clear = [&](double heading, double distance) {
    for (double d = 0.05; d <= distance; d += 0.05) {
      const Eigen::Vector2d q(pose.x + d * std::cos(heading), pose.y + d * std::sin(heading));
      if (box.Distance(q) < s.control.clearance_m) return false;
    }
    return true;
  };
  EXPECT_TRUE(clear(c.heading_rad, s.control.lookout_m)) << c.heading_rad * kRadToDeg;
  EXPECT_FALSE(clear(135.0 * kDegToRad, s.control.lookout_m)) << "close-hauled would hit it";
  const double lower = c.heading_rad + s.control.tack.bear_away_rad;  // port side: away from the wind
  EXPECT_EQ(c.bear_away_max_rad == 0.0, !clear(lower, 2.0 * s.control.lookout_m));
  // far from the obstacle the same table tacks the boat at once.
  PolicyExecutor open(policy, s);
  open.Update(At(2.0, 2.0, 135.0), 0.0);
  EXPECT_EQ(open.stats().tacks, 1);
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
  EXPECT_EQ(f.mode, GuidanceMode::kFine);
  // out of the block's left side: coarse again, the counter carried on.
  ex.Update(centre(false, 3, 4), 0.4);
  EXPECT_EQ(ex.state(), (State{false, {3, 4}, 2}));
  EXPECT_NEAR(ex.stats().fine_time_s, 0.2, 1e-9);
}

TEST(ExecutorTest, TheTackCounterStopsAtTheStagesMaximumHoweverManyTacksTheBoatMakes) {
  // the boat crosses columns back and forth in one row, seven tack steps: the counter counts to
  // the coarse maximum (4) and stays there, as training's state space has no counter beyond it;
  // then an up clears it, and in the fine block the maximum is 2.
  const Scene s = Scenario3();
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  MazeTracker t(maze);
  const auto at = [&](bool fine, int c, int r) { return fine ? maze.fine.Centre({c, r}) : maze.coarse.Centre({c, r}); };
  t.Update(at(false, 2, 1));
  std::vector<int> counters;
  for (int i = 0; i < 7; ++i) {
    t.Update(at(false, i % 2 ? 2 : 3, 1));
    counters.push_back(t.state().counter);
  }
  EXPECT_EQ(counters, (std::vector<int>{1, 2, 3, 4, 4, 4, 4}));
  t.Update(at(false, 3, 2));
  EXPECT_EQ(t.state(), (State{false, {3, 2}, 0}));
  t.Update(at(true, 1, 0));  // into the block: fine, cleared
  counters.clear();
  for (int i = 0; i < 4; ++i) {
    t.Update(at(true, i % 2 ? 1 : 2, 0));
    counters.push_back(t.state().counter);
  }
  EXPECT_EQ(counters, (std::vector<int>{1, 2, 2, 2}));
}

TEST(ExecutorTest, InTheGoalRowNearTheGoalItMakesForTheGoalThenEndsGoalAdjacent) {
  const Scene s = Scenario3();
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  PolicyExecutor ex(std::make_shared<Policy>(MakePolicy(maze, s.policy)), s);
  const Vec2 c = maze.coarse.Centre({6, 10});
  GuidanceCommand g = ex.Update(At(c.x, c.y), 10.0);
  EXPECT_EQ(g.mode, GuidanceMode::kGoal);
  EXPECT_EQ(g.end, Outcome::kRunning);
  g = ex.Update(At(c.x, c.y), 10.0 + s.episode.goal_approach_s);
  EXPECT_EQ(g.end, Outcome::kGoalAdjacent);
}

TEST(RightOfWayTest, PortKeepsClearOfStarboardTheTackingBoatOfBothAsternOfAheadWindwardOfLeeward) {
  const double up = 0.5 * kPi, ng = 45.0 * kDegToRad, hull = 0.465, d = kDegToRad;
  const auto clear = [&](Vec2 me, double my_deg, Vec2 other, double other_deg) {
    return KeepsClearOf(me, my_deg * d, other, other_deg * d, up, ng, hull);
  };
  // rule 10: heading 45° the wind (from +y) is over the port side
  EXPECT_TRUE(clear({2, 2}, 45, {3, 2}, 135));
  EXPECT_FALSE(clear({3, 2}, 135, {2, 2}, 45));
  // rule 13: in stays (past the middle of the no-go zone) a boat keeps clear of all; pinching
  // into the zone's edge is still sailing
  EXPECT_TRUE(clear({3, 2}, 135 - 30, {2, 2}, 45));
  EXPECT_FALSE(clear({2, 2}, 45, {3, 2}, 100));
  EXPECT_FALSE(clear({3, 2}, 130, {2, 2}, 45)) << "130°: 40° off the wind, inside the zone but not past its middle";
  EXPECT_TRUE(clear({2, 2}, 80, {3, 2}, 100)) << "both in stays: both keep clear";
  EXPECT_TRUE(clear({3, 2}, 100, {2, 2}, 80));
  // rule 12: the same tack, one clear ahead (0.71 m along the heading, more than a hull)
  EXPECT_TRUE(clear({2, 2}, 45, {2.5, 2.5}, 45));
  EXPECT_FALSE(clear({2.5, 2.5}, 45, {2, 2}, 45));
  // rule 11: overlapped (abeam), the windward (higher y) keeps clear
  EXPECT_TRUE(clear({2, 2}, 45, {2.3, 1.7}, 45));
  EXPECT_FALSE(clear({2.3, 1.7}, 45, {2, 2}, 45));
  // of any two boats under way one keeps clear, and on opposite tacks only one
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.0, 8.0), yaw(-kPi, kPi);
  int opposite = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 a{x(rng), x(rng)}, b{x(rng), x(rng)};
    const double ya = yaw(rng), yb = yaw(rng);
    if (std::abs(WrapAngle(ya - up)) < 0.5 * ng || std::abs(WrapAngle(yb - up)) < 0.5 * ng) continue;
    const bool ab = KeepsClearOf(a, ya, b, yb, up, ng, hull), ba = KeepsClearOf(b, yb, a, ya, up, ng, hull);
    ASSERT_TRUE(ab || ba) << i;
    if ((WrapAngle(ya - up) >= 0.0) != (WrapAngle(yb - up) >= 0.0)) {
      ++opposite;
      ASSERT_NE(ab, ba) << i;
    }
  }
  EXPECT_GT(opposite, 5000);
}

TEST(ExecutorTest, ABoatItMustKeepClearOfTurnsItAsideAndOneWithoutRightOfWayDoesNot) {
  Scene s = Scenario3();
  s.control.lookahead_moves = 1;
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  Policy p = MakePolicy(maze, s.policy);
  Prefer(p.coarse, Action::kUp);
  Prefer(p.fine, Action::kUp);
  const auto policy = std::make_shared<Policy>(p);
  // two control ticks 0.1 s apart sailing 0.42 m/s on a heading, with or without another boat
  // seen between them
  const auto command = [&](Vec2 at, double yaw_deg, const std::vector<BoatPlace>& others) {
    PolicyExecutor ex(policy, s);
    const double c = std::cos(yaw_deg * kDegToRad), sn = std::sin(yaw_deg * kDegToRad);
    ex.Update(At(at.x, at.y, yaw_deg), 0.0);
    if (!others.empty()) ex.SeeOtherBoats(others);
    return ex.Update(At(at.x + 0.042 * c, at.y + 0.042 * sn, yaw_deg), 0.1).heading_rad;
  };
  const auto boat = [](double x, double y, double yaw_deg, double speed) {
    BoatPlace b;
    b.p_world = {x, y};
    b.yaw_rad = yaw_deg * kDegToRad;
    b.v_world = speed * Eigen::Vector2d(std::cos(b.yaw_rad), std::sin(b.yaw_rad));
    return b;
  };
  // on port tack from (2, 2), a starboard-tack boat 1.4 m off at (3.4, 2) on a collision course
  // (both at (2.7, 2.7) in 2.3 s): the executor turns away from where it will be
  const double alone = command({2.0, 2.0}, 45.0, {});
  const double giving_way = command({2.0, 2.0}, 45.0, {boat(3.4, 2.0, 135.0, 0.42)});
  EXPECT_GT(std::abs(WrapAngle(giving_way - alone)), 4.0 * kDegToRad) << alone * kRadToDeg << " " << giving_way * kRadToDeg;
  // where it is now, it is not in the way: only its motion puts it there
  EXPECT_EQ(command({2.0, 2.0}, 45.0, {boat(3.4, 2.0, 135.0, 0.0)}), alone) << "stalled, 1.4 m off, not in the leg";
  // the mirror image: on starboard tack it has right of way, and stands on
  const double alone_stbd = command({6.0, 2.0}, 135.0, {});
  EXPECT_EQ(command({6.0, 2.0}, 135.0, {boat(4.6, 2.0, 45.0, 0.42)}), alone_stbd);
  // rule 14: one already close is avoided by the right-of-way boat too
  EXPECT_NE(command({6.0, 2.0}, 135.0, {boat(5.55, 2.35, 45.0, 0.42)}), alone_stbd);
  // a boat out of the water is not there
  BoatPlace gone = boat(3.4, 2.0, 135.0, 0.42);
  gone.in_water = false;
  EXPECT_EQ(command({2.0, 2.0}, 45.0, {gone}), alone);
}

}  // namespace
}  // namespace tacksim
