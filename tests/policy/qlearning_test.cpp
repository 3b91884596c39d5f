#include "policy/qlearning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <set>
#include <tuple>
#include <vector>

#include "policy/table_file.h"
#include "tests/policy/fixtures.h"

namespace tacksim {
namespace {

MazeSpec Testbed(bool c2f = true) { return TestbedSpec(c2f); }

// 5 × 3 cells of 1 m: free columns 1–3, goal row 2 with rewards 0.1, 1, 0.1, start (1, 0).
MazeSpec Tiny() {
  MazeSpec s;
  s.pool_width_m = 5.0;
  s.pool_length_m = 3.0;
  s.maze.cols = 5;
  s.maze.rows = 3;
  s.maze.border_cols = 1;
  s.maze.goal_rewards = {0.1, 1.0, 0.1};
  s.start_m = {1.5, 0.5};
  s.goal_m = {2.5, 2.5};
  return s;
}

PolicyParams Params(const MazeSpec& s, int episodes, double greedy, int seed) {
  PolicyParams p;
  p.maze = s.maze;
  p.episodes = episodes;
  p.greedy = greedy;
  p.seed = seed;
  return p;
}

TEST(RulesTest, NoUpAfterAnUpOrFirstAndUpForcedAfterMaxTacks) {
  EXPECT_EQ(Allowed(0, 4), (std::array<bool, 3>{true, true, false}));
  for (int c = 1; c < 4; ++c) EXPECT_EQ(Allowed(c, 4), (std::array<bool, 3>{true, true, true})) << c;
  EXPECT_EQ(Allowed(4, 4), (std::array<bool, 3>{false, false, true}));
  EXPECT_EQ(Allowed(2, 2), (std::array<bool, 3>{false, false, true}));
  // a tack adds to the counter, an up clears it.
  const Maze m = BuildMaze(Testbed(false));
  const Transition t = Step(m, {false, {3, 1}, 2}, Action::kRight);
  EXPECT_EQ(t.next, (State{false, {4, 1}, 3}));
  EXPECT_EQ(Step(m, t.next, Action::kUp).next, (State{false, {4, 2}, 0}));
}

TEST(RulesTest, EveryGoalRowColumnIsReachableFromTheStartIncludingTheCentre) {
  // DESIGN.md §4: allowing up only at exactly 4 tacks would keep the column's parity.
  const Maze m = BuildMaze(Testbed(false));
  std::set<int> reached;
  ForEachReachable(m, [&](const State&, Action, const Transition& t) {
    if (t.outcome == MazeOutcome::kGoal || t.outcome == MazeOutcome::kGoalAdjacent || t.outcome == MazeOutcome::kTopEdge)
      reached.insert(t.next.cell.col);
  });
  EXPECT_EQ(reached, (std::set<int>{2, 3, 4, 5, 6, 7, 8}));
}

TEST(QLearningTest, LearnsTheClosedFormOptimumExactlyWithAlphaOne) {
  const Maze m = BuildMaze(Tiny());
  const Policy p = Train(m, Params(Tiny(), 3000, 0.5, 1));
  const double g = 0.9;
  constexpr double kTol = 1e-15;  // products of γ, a few roundings
  // Q*(s, a) = γ^k·r: k moves after this one to the best terminal reward r.
  EXPECT_NEAR(p.Q({false, {2, 1}, 2}, Action::kUp), 1.0, kTol);          // straight into the goal
  EXPECT_NEAR(p.Q({false, {1, 1}, 1}, Action::kUp), 0.1, kTol);          // a side goal cell
  EXPECT_NEAR(p.Q({false, {1, 1}, 1}, Action::kRight), g, kTol);         // then up into the goal
  EXPECT_NEAR(p.Q({false, {2, 1}, 0}, Action::kLeft), g * g, kTol);
  EXPECT_NEAR(p.Q({false, {2, 0}, 1}, Action::kUp), g * g * g, kTol);
  EXPECT_NEAR(p.Q({false, {1, 0}, 0}, Action::kRight), g * g * g * g, kTol);
  EXPECT_EQ(p.Q({false, {1, 0}, 0}, Action::kLeft), -1.0);               // into the border
  // and every reachable state-action equals value iteration on the same moves.
  Policy vi = MakePolicy(m, p.params);
  for (int sweep = 0; sweep < 50; ++sweep) {
    for (int r = 0; r < 2; ++r)
      for (int c = 1; c <= 3; ++c)
        for (int k = 0; k <= 4; ++k) {
          const State s{false, {c, r}, k};
          const std::array<bool, 3> ok = Allowed(k, 4);
          for (int a = 0; a < 3; ++a) {
            if (!ok[a]) continue;
            const Transition t = Step(m, s, static_cast<Action>(a));
            vi.Q(s, static_cast<Action>(a)) = t.reward + (t.terminal ? 0.0 : g * vi.Value(t.next));
          }
        }
  }
  int checked = 0;
  ForEachReachable(m, [&](const State& s, Action a, const Transition&) {
    EXPECT_NEAR(p.Q(s, a), vi.Q(s, a), 1e-12);
    ++checked;
  });
  EXPECT_GT(checked, 20);
}

TEST(QLearningTest, AlphaBelowOneConvergesTowardTheSameOptimum) {
  const Maze m = BuildMaze(Tiny());
  PolicyParams pp = Params(Tiny(), 20000, 0.5, 2);
  pp.alpha = 0.3;
  const Policy p = Train(m, pp);
  EXPECT_NEAR(p.Q({false, {1, 0}, 0}, Action::kRight), std::pow(0.9, 4), 1e-6);
}

TEST(QLearningTest, OneEpisodeFromZeroMovesEachValueByAlphaTimesItsTarget) {
  // from an all-zero table every target of a first visit is the move's reward (the next state's
  // values are still 0): after one episode each value is α·r of a terminal move, or 0.
  const Maze m = BuildMaze(Tiny());
  PolicyParams pp = Params(Tiny(), 1, 0.0, 5);
  pp.alpha = 0.3;
  const Policy p = Train(m, pp);
  int moved = 0;
  ForEachReachable(m, [&](const State& s, Action a, const Transition& t) {
    const double q = p.Q(s, a);
    if (q == 0.0) return;
    ++moved;
    EXPECT_TRUE(t.terminal) << s.cell.col << "," << s.cell.row;
    EXPECT_DOUBLE_EQ(q, 0.3 * t.reward);
  });
  EXPECT_EQ(moved, 1);  // one episode ends in one terminal move
}

TEST(CoarseToFineTest, AHalfMoveIsDiscountedByTheSquareRootOfGammaAndTrainingReachesThatOptimum) {
  // α = 1 and heavy exploration: every reachable value ends at value iteration's, whose moves in
  // the fine block (half a coarse cell) are discounted by γ^0.5 and across its edge by theirs.
  const Maze m = BuildMaze(Testbed());
  const Policy p = Train(m, Params(Testbed(), 20000, 0.3, 3));
  const double g = p.params.gamma;
  Policy vi = MakePolicy(m, p.params);
  std::vector<std::tuple<State, Action, Transition>> moves;
  ForEachReachable(m, [&](const State& s, Action a, const Transition& t) { moves.emplace_back(s, a, t); });
  for (int sweep = 0; sweep < 200; ++sweep)
    for (const auto& [s, a, t] : moves) vi.Q(s, a) = t.reward + (t.terminal ? 0.0 : std::pow(g, t.length) * vi.Value(t.next));
  int half = 0, unvisited = 0;
  for (const auto& [s, a, t] : moves) {
    // a pair training never tried keeps its initial 0 (a few of the fine block's corners).
    if (p.Q(s, a) == 0.0 && vi.Q(s, a) != 0.0) {
      ++unvisited;
      continue;
    }
    EXPECT_NEAR(p.Q(s, a), vi.Q(s, a), 1e-12) << s.fine << " " << s.cell.col << "," << s.cell.row << " k" << s.counter;
    if (s.fine && t.next.fine && !t.terminal) {
      ++half;
      EXPECT_NEAR(t.length, 0.5, 1e-12);  // from the cells' centres: a few roundings
    }
  }
  EXPECT_LT(unvisited, static_cast<int>(moves.size()) / 20) << unvisited << " of " << moves.size();
  EXPECT_GT(half, 50);
  // one pinned by hand: a fine cell's up whose next move is the best with value V.
  for (const auto& [s, a, t] : moves)
    if (s.fine && t.next.fine && !t.terminal && t.reward == 0.0) {
      EXPECT_NEAR(p.Q(s, a), std::sqrt(g) * p.Value(t.next), 1e-12);
      break;
    }
}

TEST(CoarseToFineTest, EnteringTheBlockFollowsTheDirectionOfApproach) {
  const Maze m = BuildMaze(Testbed());  // block: coarse columns 4–6, rows 4–6
  // from below: fine row 0, the fine column on the +x side of the coarse cell's centre line.
  for (int c = 4; c <= 6; ++c) {
    const Transition t = Step(m, {false, {c, 3}, 1}, Action::kUp);
    EXPECT_EQ(t.next, (State{true, {2 * (c - 4) + 1, 0}, 0})) << c;
    EXPECT_NEAR(t.length, 0.75, 1e-12);
  }
  // from the left and the right: the side's fine column, the upper fine row of the coarse row;
  // the counter carries over, capped at the fine maze's 2.
  EXPECT_EQ(Step(m, {false, {3, 5}, 0}, Action::kRight).next, (State{true, {0, 3}, 1}));
  EXPECT_EQ(Step(m, {false, {3, 4}, 3}, Action::kRight).next, (State{true, {0, 1}, 2}));
  EXPECT_EQ(Step(m, {false, {7, 6}, 1}, Action::kLeft).next, (State{true, {5, 5}, 2}));
  // inside: half-length moves.
  const Transition inside = Step(m, {true, {1, 1}, 1}, Action::kUp);
  EXPECT_EQ(inside.next, (State{true, {1, 2}, 0}));
  EXPECT_NEAR(inside.length, 0.5, 1e-12);
}

TEST(CoarseToFineTest, LeavingTheBlockLandsInTheCoarseCellOfTheExitPosition) {
  const Maze m = BuildMaze(Testbed());
  const Transition up = Step(m, {true, {1, 5}, 1}, Action::kUp);
  EXPECT_EQ(up.next, (State{false, {4, 7}, 0}));
  EXPECT_NEAR(up.length, 0.75, 1e-12);
  EXPECT_EQ(Step(m, {true, {4, 5}, 1}, Action::kUp).next, (State{false, {6, 7}, 0}));
  EXPECT_EQ(Step(m, {true, {0, 2}, 1}, Action::kLeft).next, (State{false, {3, 5}, 2}));
  EXPECT_EQ(Step(m, {true, {5, 0}, 0}, Action::kRight).next, (State{false, {7, 4}, 1}));
  // a fine obstacle cell is a collision.
  const Transition hit = Step(m, {true, {1, 2}, 1}, Action::kRight);
  EXPECT_TRUE(hit.terminal);
  EXPECT_EQ(hit.outcome, MazeOutcome::kCollision);
  EXPECT_EQ(hit.reward, -1.0);
}

TEST(CoarseToFineTest, GreedyPathKeepsTheRulesInBothStages) {
  const Maze m = BuildMaze(Testbed());
  const Policy p = Train(m, Params(Testbed(), 500, 0.9, 0));
  const GreedyPath path = FollowGreedy(p);
  ASSERT_EQ(path.outcome, MazeOutcome::kGoal);
  int tacks = 0;
  Action prev = Action::kLeft;
  for (size_t i = 0; i < path.actions.size(); ++i) {
    const Action a = path.actions[i];
    const int max = MaxTacks(m, path.states[i]);
    if (a == Action::kUp) {
      EXPECT_NE(prev, Action::kUp) << i;
      EXPECT_NE(i, 0u);
      tacks = 0;
    } else {
      EXPECT_LT(tacks, max) << i;
      ++tacks;
    }
    prev = a;
  }
}

TEST(QLearningTest, LearningLowersCollisionsAndRaisesGoals) {
  const Maze m = BuildMaze(Testbed());
  std::vector<EpisodeRecord> log;
  Train(m, Params(Testbed(), 500, 0.9, 0), &log);
  ASSERT_EQ(log.size(), 500u);
  EXPECT_LT(log.back().collision_rate, log[49].collision_rate);
  EXPECT_GT(log.back().goal_rate, log[49].goal_rate);
  EXPECT_GT(log.back().goal_rate, 0.6);
}

TEST(QLearningTest, TheLogsRatesAreOverFullWindowsOfItsOwnOutcomes) {
  // issue 32: a rate at episode 5 averaged 6 episodes under an axis saying 50.
  const Maze m = BuildMaze(Testbed());
  std::vector<EpisodeRecord> log;
  Train(m, Params(Testbed(), 120, 0.9, 0), &log);
  ASSERT_EQ(log.size(), 120u);
  for (size_t i = 0; i + 1 < kRateWindow; ++i) {
    EXPECT_TRUE(std::isnan(log[i].collision_rate)) << i;
    EXPECT_TRUE(std::isnan(log[i].goal_rate)) << i;
  }
  bool walls = false;
  for (size_t i = kRateWindow - 1; i < log.size(); ++i) {
    int collisions = 0, goals = 0;
    for (size_t j = i + 1 - kRateWindow; j <= i; ++j) {
      collisions += log[j].outcome == MazeOutcome::kCollision;
      goals += log[j].outcome == MazeOutcome::kGoal || log[j].outcome == MazeOutcome::kGoalAdjacent;
    }
    EXPECT_EQ(log[i].collision_rate, collisions / 50.0) << i;
    EXPECT_EQ(log[i].goal_rate, goals / 50.0) << i;
  }
  for (const EpisodeRecord& r : log) walls |= r.outcome == MazeOutcome::kWall;
  EXPECT_TRUE(walls);  // early episodes end in the border columns
  EXPECT_STREQ(MazeOutcomeName(MazeOutcome::kWall), "wall");  // the physics' word for it
}

TEST(PolicyFileTest, SameSeedSameBytesAndTheFileReadsBack) {
  const Maze m = BuildMaze(Testbed());
  const std::string a = PolicyToYaml(Train(m, Params(Testbed(), 500, 0.9, 3)));
  EXPECT_EQ(a, PolicyToYaml(Train(m, Params(Testbed(), 500, 0.9, 3))));
  EXPECT_NE(a, PolicyToYaml(Train(m, Params(Testbed(), 500, 0.9, 4))));
  EXPECT_EQ(PolicyToYaml(PolicyFromYaml(a, "p.yaml", m)), a);
}

TEST(PolicyFileTest, ATableForAnotherSceneOrVersionIsRefused) {
  const Maze m = BuildMaze(Testbed());
  const std::string y = PolicyToYaml(Train(m, Params(Testbed(), 200, 0.9, 0)));
  MazeSpec moved = Testbed();
  moved.obstacles[0].center.x = 3.0;
  try {
    PolicyFromYaml(y, "p.yaml", BuildMaze(moved));
    FAIL() << "a stale table was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml:4:12: trained for another scene"), std::string::npos) << e.what();
  }
  std::string v2 = y;
  v2.replace(v2.find("version: 1"), 10, "version: 7");
  EXPECT_THROW(PolicyFromYaml(v2, "p.yaml", m), InputError);
  EXPECT_THROW(PolicyFromYaml("format: something-else\n", "p.yaml", m), InputError);
  EXPECT_THROW(PolicyFromYaml("a: [1, 2\n", "p.yaml", m), InputError);
}

TEST(PolicyFileTest, CsvListsEveryAllowedAction) {
  const Maze m = BuildMaze(Testbed());
  const std::string csv = PolicyToCsv(Train(m, Params(Testbed(), 50, 0.9, 0)));
  EXPECT_EQ(csv.rfind("stage,col,row,counter,action,q\n", 0), 0u);
  // coarse: 121 cells × (2 + 3 + 3 + 3 + 1) allowed actions; fine: 36 × (2 + 3 + 1).
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 121 * 12 + 36 * 6);
}

}  // namespace
}  // namespace tacksim
