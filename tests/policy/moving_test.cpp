// the maze game with obstacle agents that move: their sampled tracks, the obstacle feature of a
// state, moves that strike an agent where it will be, training, and the version-2 table file.

#include "policy/moving.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "policy/qlearning.h"
#include "policy/table_file.h"
#include "tests/policy/fixtures.h"

namespace tacksim {
namespace {

// a 0.2 m buoy towed back and forth along y = 5 m between x 1.5 m and 6.5 m at `speed` m/s, from
// x = 4 m toward +x and round again (a loop of the crossing scene's run), sampled every 0.1 s over its period.
MovingTrack Crossing(double speed = 0.25) {
  MovingTrack t;
  t.shape.circle = true;
  t.shape.radius_m = 0.2;
  t.shape.center = {4.0, 5.0};
  const double period = 2.0 * 5.0 / speed;
  const int n = static_cast<int>(std::lround(period / 0.1));
  t.dt_s = period / n;
  for (int k = 0; k < n; ++k) {
    // the distance along the closed route 4 → 6.5 → 1.5 → 4
    const double s = std::fmod(speed * k * t.dt_s, 10.0);
    double x, vx;
    if (s <= 2.5) {
      x = 4.0 + s, vx = speed;
    } else if (s <= 7.5) {
      x = 6.5 - (s - 2.5), vx = -speed;
    } else {
      x = 1.5 + (s - 7.5), vx = speed;
    }
    t.centre.push_back({x, 5.0});
    t.velocity.push_back({vx, 0.0});
  }
  return t;
}

MazeSpec CrossingSpec() {
  MazeSpec s = TestbedSpec();
  s.obstacles.clear();
  s.movers = {Crossing()};
  return s;
}

PolicyParams Params(int episodes, int seed = 0) {
  PolicyParams p;
  p.episodes = episodes;
  p.seed = seed;
  return p;
}

// the greedy table's collision rate in the game, over `n` starts at random times of the agents'
// tracks with random paces (as training draws them).
double GreedyCollisionRate(const Policy& p, int n) {
  const Maze& m = p.maze;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int collisions = 0;
  for (int i = 0; i < n; ++i) {
    double t = u(rng) * m.spec.movers[0].span_s();
    State s = StartStateAt(m, t);
    for (int k = 0; k < 500; ++k) {
      const Transition tr = StepAt(m, s, p.Greedy(s), t, 1.0 + m.spec.cell_time_spread * (2.0 * u(rng) - 1.0));
      t += tr.duration_s;
      s = tr.next;
      if (tr.terminal) {
        collisions += tr.outcome == MazeOutcome::kCollision;
        break;
      }
    }
  }
  return static_cast<double>(collisions) / n;
}

TEST(MovingTrackTest, ItsSamplesAreExactLinearBetweenAndRepeatEachPeriodOrStopAtTheEnd) {
  const MovingTrack t = Crossing();
  ASSERT_EQ(t.centre.size(), 400u);
  EXPECT_DOUBLE_EQ(t.span_s(), 40.0);
  for (size_t k : {0u, 7u, 123u, 399u}) {
    const double at = t.dt_s * k;
    EXPECT_NEAR(t.CentreAt(at).x, t.centre[k].x, 1e-12);
    EXPECT_NEAR(t.CentreAt(at + t.span_s()).x, t.centre[k].x, 1e-9) << "one period later";
  }
  EXPECT_NEAR(t.CentreAt(0.5 * t.dt_s).x, 0.5 * (t.centre[0].x + t.centre[1].x), 1e-12);
  EXPECT_NEAR(t.CentreAt(10.0).x, 6.5, 1e-9);   // at the far end after 2.5 m
  EXPECT_NEAR(t.CentreAt(30.0).x, 1.5, 1e-9);   // at the near end after 7.5 m
  EXPECT_DOUBLE_EQ(t.VelocityAt(12.0).x, -0.25);
  MovingTrack once = t;
  once.periodic = false;
  once.centre.resize(101);  // 10 s, to x = 6.5
  once.velocity.resize(101);
  EXPECT_DOUBLE_EQ(once.span_s(), 100 * t.dt_s);
  EXPECT_NEAR(once.CentreAt(50.0).x, once.centre.back().x, 1e-12);
  EXPECT_EQ(once.VelocityAt(50.0).x, 0.0) << "a track that stops is still after its end";
}

TEST(ObstacleFeatureTest, ItIsTheNearestAgentsCellOffsetInAWindowOrFarAndItsAxisOfMotion) {
  // every value decodes to what encodes it
  for (int f = 0; f < kObstacleStates; ++f) {
    int dx = 99, dy = 99;
    if (FeatureOffset(f, &dx, &dy)) {
      EXPECT_LE(std::abs(dx), kObstacleWindow);
      EXPECT_LE(std::abs(dy), kObstacleWindow);
      EXPECT_EQ((1 + (dx + 2) + (dy + 2) * 5) * kObstacleDirections + FeatureDirection(f), f);
    } else {
      EXPECT_EQ(f / kObstacleDirections, 0) << "far";
    }
  }
  const Maze m = BuildMaze(CrossingSpec());
  const Cell agent = m.coarse.CellOf({4.0, 5.0});  // at t = 0, going +x
  int dx, dy;
  const int f = ObstacleFeature(m, {agent.col - 1, agent.row - 2}, 0.0);
  ASSERT_TRUE(FeatureOffset(f, &dx, &dy));
  EXPECT_EQ(dx, 1);
  EXPECT_EQ(dy, 2);
  EXPECT_STREQ(DirectionName(FeatureDirection(f)), "+x");
  EXPECT_STREQ(DirectionName(FeatureDirection(ObstacleFeature(m, {agent.col, agent.row - 1}, 12.0))), "-x");
  EXPECT_FALSE(FeatureOffset(ObstacleFeature(m, {agent.col, agent.row - 3}, 0.0), &dx, &dy)) << "three rows off is far";
  // a still agent, and no agent at all
  MazeSpec still = CrossingSpec();
  for (Vec2& v : still.movers[0].velocity) v = {0.01, 0.0};
  EXPECT_EQ(FeatureDirection(ObstacleFeature(BuildMaze(still), agent, 0.0)), 0);
  EXPECT_EQ(ObstacleFeature(BuildMaze(TestbedSpec()), agent, 0.0), 0);
}

TEST(MovingGameTest, AMoveStrikesTheAgentWhereItWillBeAndLastsItsLengthTimesTheCellTime) {
  const Maze m = BuildMaze(CrossingSpec());
  ASSERT_TRUE(m.has_block) << "the block lies around the agent where it starts when none stands still";
  EXPECT_EQ(m.block_origin.col, m.coarse.CellOf({4.0, 5.0}).col - 1);
  for (const CellInfo& c : m.coarse_cells) EXPECT_NE(c.kind, CellKind::kObstacle) << "an agent is no standing cell";
  // a coarse move up into row 4 from below the block's left column: free of the agent at any time.
  const State below{false, {2, 3}, 1};
  const Transition clear = StepAt(m, below, Action::kUp, 0.0, 1.5);
  EXPECT_EQ(clear.outcome, MazeOutcome::kNone);
  EXPECT_DOUBLE_EQ(clear.duration_s, 1.0 * m.spec.cell_time_s * 1.5);
  // the same move up into the agent's row of column 2 (x 1.45–2.18 m): struck when the agent is
  // at the near end of its run (t ≈ 30 s), clear when it is at the far end (t ≈ 10 s).
  const State under{false, {2, 4}, 1};
  EXPECT_EQ(StepAt(m, under, Action::kUp, 30.0 - 0.5 * m.spec.cell_time_s).outcome, MazeOutcome::kCollision);
  const Transition away = StepAt(m, under, Action::kUp, 10.0 - 0.5 * m.spec.cell_time_s);
  EXPECT_EQ(away.outcome, MazeOutcome::kNone);
  int dx, dy;
  ASSERT_FALSE(FeatureOffset(away.next.obstacle, &dx, &dy)) << "the agent is 6 columns away: far";
  // half way through the move counts too: going +x, the agent is in column 2 at t = 32.95 s
  // (x 2.04–2.44 m) and out of it at the move's end, 34 s (x 2.3–2.7 m).
  EXPECT_EQ(StepAt(m, under, Action::kUp, 34.0 - m.spec.cell_time_s).outcome, MazeOutcome::kCollision);
  EXPECT_EQ(StepAt(m, under, Action::kUp, 33.0).outcome, MazeOutcome::kNone)
      << "begun a second later: the agent is past by half way (x 2.31–2.71 m)";
  // the next state's feature is the agent's at the move's end: it starts at x 4 m (column 5) and
  // is in column 6 when a move from two rows below it ends
  const State low{false, {5, 2}, 1};
  const Transition up = StepAt(m, low, Action::kUp, 0.0);
  ASSERT_TRUE(FeatureOffset(up.next.obstacle, &dx, &dy));
  EXPECT_EQ(dx, 1);
  EXPECT_EQ(dy, 2);
  EXPECT_EQ(up.next.obstacle, ObstacleFeature(m, up.next.cell, up.duration_s));
  // without agents StepAt is Step, for every reachable move
  const Maze still = BuildMaze(TestbedSpec());
  ForEachReachable(still, [&](const State& s, Action a, const Transition& t) {
    const Transition at = StepAt(still, s, a, 12.0);
    EXPECT_TRUE(at.next == t.next && at.reward == t.reward && at.terminal == t.terminal && at.outcome == t.outcome);
  });
}

TEST(MovingGameTest, TrainingWithTheAgentMovingLowersTheGreedyTablesCollisionsInTheGame) {
  const Maze m = BuildMaze(CrossingSpec());
  const Policy untrained = MakePolicy(m, Params(1));
  const Policy some = Train(m, Params(2000));
  const Policy more = Train(m, Params(50000));
  const double r0 = GreedyCollisionRate(untrained, 2000), r1 = GreedyCollisionRate(some, 2000),
               r2 = GreedyCollisionRate(more, 2000);
  EXPECT_GT(r0, 0.1) << "the untrained staircase crosses the agent's row whenever it comes";
  EXPECT_LT(r1, r0);
  EXPECT_LT(r2, 0.5 * r0);
  EXPECT_EQ(PolicyToYaml(more), PolicyToYaml(Train(m, Params(50000)))) << "the same seed trains the same table";
  // episodes begin at random times of the track: the start state (never met again: it has
  // counter 0 in row 0) has values with the agent far going +x and far going −x
  const State start = StartState(m);
  for (const int dir : {1, 2}) {
    State s = start;
    s.obstacle = dir;  // far, that direction
    EXPECT_NE(more.Q(s, Action::kLeft) + more.Q(s, Action::kRight), 0.0) << DirectionName(dir);
  }
}

TEST(MovingTableFileTest, AVersionTwoTableReadsBackAndOnlyIntoAMazeWithTheSameAgents) {
  const Maze m = BuildMaze(CrossingSpec());
  const std::string y = PolicyToYaml(Train(m, Params(3000)));
  EXPECT_NE(y.find("version: 2\n"), std::string::npos);
  EXPECT_NE(y.find("mode: moving\n"), std::string::npos);
  EXPECT_NE(y.find("obstacles: 130\n"), std::string::npos);
  EXPECT_EQ(PolicyToYaml(PolicyFromYaml(y, "m.yaml", m)), y);
  // a slower agent is another maze; a table without agents (version 1) does not fit this one
  MazeSpec slower = CrossingSpec();
  slower.movers = {Crossing(0.2)};
  EXPECT_THROW(PolicyFromYaml(y, "m.yaml", BuildMaze(slower)), InputError);
  const Maze plain = BuildMaze(TestbedSpec());
  EXPECT_THROW(PolicyFromYaml(PolicyToYaml(Train(plain, Params(10))), "p.yaml", m), InputError);
  EXPECT_THROW(PolicyFromYaml(y, "m.yaml", plain), InputError);
  // a state listed twice is refused, naming the file and line
  const size_t row = y.find("    - [");
  const std::string line = y.substr(row, y.find('\n', row) + 1 - row);
  std::string twice = y;
  twice.insert(row, line);
  try {
    PolicyFromYaml(twice, "m.yaml", m);
    FAIL() << "a state listed twice was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("listed twice"), std::string::npos) << e.what();
  }
  const std::string csv = PolicyToCsv(PolicyFromYaml(y, "m.yaml", m));
  EXPECT_EQ(csv.rfind("stage,col,row,counter,obstacle_dx,obstacle_dy,obstacle_motion,action,q\n", 0), 0u);
}

}  // namespace
}  // namespace tacksim
