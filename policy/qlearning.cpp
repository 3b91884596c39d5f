#include "policy/qlearning.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "base/error.h"
#include "policy/moving.h"

namespace tacksim {
namespace {

// values equal but for rounding are ties: paths through the fine block and around it are worth
// exactly the same, but γ^½·γ^½ is not γ to the last bit.
bool Tied(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::max(std::abs(a), std::abs(b))); }

// randomness of training: the standard's mt19937_64 (its output is specified), our own mapping
// to [0, 1) so that no library's distribution code enters.
class TrainRng {
 public:
  explicit TrainRng(uint64_t seed) : engine_(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  int Below(int n) { return std::min(n - 1, static_cast<int>(Uniform() * n)); }

 private:
  std::mt19937_64 engine_;
};

MazeOutcome OutcomeOfCell(const Maze& m, const CellInfo& info, Cell coarse_cell) {
  switch (info.kind) {
    case CellKind::kBoundary: return MazeOutcome::kWall;
    case CellKind::kObstacle: return MazeOutcome::kCollision;
    case CellKind::kGoalRow: {
      const int d = std::abs(coarse_cell.col - m.goal.col);
      return d == 0 ? MazeOutcome::kGoal : d == 1 ? MazeOutcome::kGoalAdjacent : MazeOutcome::kTopEdge;
    }
    case CellKind::kFree: break;
  }
  return MazeOutcome::kNone;
}

Transition Arrive(const Maze& m, const State& from, const State& next, bool vertical) {
  Transition t;
  t.next = next;
  // the move's length along its axis, in coarse cells.
  const Vec2 a = StateCentre(m, from), b = StateCentre(m, next);
  t.length = vertical ? std::abs(b.y - a.y) / m.coarse.cell_h_m : std::abs(b.x - a.x) / m.coarse.cell_w_m;
  const CellInfo& info = InfoOf(m, next);
  t.reward = info.reward;
  t.terminal = info.terminal;
  t.outcome = OutcomeOfCell(m, info, CoarseCellOf(m, next));
  return t;
}

}  // namespace

const char* ActionName(Action a) {
  switch (a) {
    case Action::kLeft: return "left";
    case Action::kRight: return "right";
    case Action::kUp: return "up";
  }
  return "?";
}

const char* MazeOutcomeName(MazeOutcome o) {
  switch (o) {
    case MazeOutcome::kNone: return "none";
    case MazeOutcome::kGoal: return "goal";
    case MazeOutcome::kGoalAdjacent: return "goal_adjacent";
    case MazeOutcome::kTopEdge: return "top_edge";
    case MazeOutcome::kCollision: return "collision";
    case MazeOutcome::kWall: return "wall";  // the border columns stand for the walls; the physics says "wall"
    case MazeOutcome::kTimeout: return "timeout";
  }
  return "?";
}

std::array<bool, kActionCount> Allowed(int counter, int max_tacks) {
  if (counter <= 0) return {true, true, false};
  if (counter >= max_tacks) return {false, false, true};
  return {true, true, true};
}

int MaxTacks(const Maze& m, const State& s) {
  return s.fine ? m.spec.maze.max_tacks_fine : m.spec.maze.max_tacks;
}

State StateAt(const Maze& m, Vec2 p, int counter) {
  const Cell c = m.coarse.CellOf(p);
  if (m.InBlock(c)) return {true, m.fine.CellOf(p), std::min(counter, m.spec.maze.max_tacks_fine)};
  return {false, c, counter};
}

State StartState(const Maze& m) { return StartStateAt(m, 0.0); }

State StartStateAt(const Maze& m, double t_s) {
  State s = StateAt(m, m.spec.start_m, 0);
  if (!m.spec.movers.empty()) s.obstacle = ObstacleFeature(m, m.start, t_s);
  return s;
}

std::string MazeProblem(const Maze& m) {
  const State s = StartState(m);
  const CellInfo& info = InfoOf(m, s);
  if (info.terminal) {
    const char* what = info.kind == CellKind::kBoundary ? "a border column" :
                       info.kind == CellKind::kObstacle ? "the obstacle's cell" : "the goal row";
    return std::string("start: lies in ") + what + " of the maze (coarse cell column " + std::to_string(m.start.col) +
           ", row " + std::to_string(m.start.row) + "), where an episode ends before it begins";
  }
  if (m.goal.row != m.coarse.rows - 1)
    return "goal: must lie in the maze's goal row, its top one (row " + std::to_string(m.coarse.rows - 1) +
           "; it is in row " + std::to_string(m.goal.row) + ")";
  return "";
}

Vec2 StateCentre(const Maze& m, const State& s) {
  return s.fine ? m.fine.Centre(s.cell) : m.coarse.Centre(s.cell);
}

Transition Step(const Maze& m, const State& s, Action a) {
  const int dc = a == Action::kLeft ? -1 : a == Action::kRight ? 1 : 0;
  const int dr = a == Action::kUp ? 1 : 0;
  const int counter = a == Action::kUp ? 0 : s.counter + 1;
  if (!s.fine) {
    const Cell to{s.cell.col + dc, s.cell.row + dr};
    if (!m.InBlock(to)) return Arrive(m, s, {false, to, counter}, dr != 0);
    // entering the block: where the move's line crosses into it. An up-move crosses the block's
    // bottom edge at the coarse cell's centre line, which is the border between two fine columns
    // and belongs to the one on its +x side; a tack crosses a side at the centre line of the row,
    // the border between two fine rows, which belongs to the upper one.
    Cell f;
    if (a == Action::kUp) {
      f = {2 * (to.col - m.block_origin.col) + 1, 0};
    } else if (a == Action::kRight) {
      f = {0, 2 * (to.row - m.block_origin.row) + 1};
    } else {
      f = {m.fine.cols - 1, 2 * (to.row - m.block_origin.row) + 1};
    }
    return Arrive(m, s, {true, f, std::min(counter, m.spec.maze.max_tacks_fine)}, dr != 0);
  }
  const Cell to{s.cell.col + dc, s.cell.row + dr};
  if (m.fine.Contains(to)) return Arrive(m, s, {true, to, counter}, dr != 0);
  // leaving the block: the coarse cell of the exit position (one fine step past the edge).
  Cell c = m.CoarseOfFine(s.cell);
  if (to.col < 0) c.col = m.block_origin.col - 1;
  if (to.col >= m.fine.cols) c.col = m.block_origin.col + m.block_cols;
  if (to.row >= m.fine.rows) c.row = m.block_origin.row + m.block_rows;
  return Arrive(m, s, {false, c, counter}, dr != 0);
}

Transition StepAt(const Maze& m, const State& s, Action a, double t_s, double pace) {
  Transition t = Step(m, s, a);
  t.duration_s = t.length * m.spec.cell_time_s * pace;
  if (m.spec.movers.empty()) return t;
  const double end = t_s + t.duration_s;
  if (InfoOf(m, t.next).kind != CellKind::kBoundary &&
      (AgentOccupies(m, t.next.fine, t.next.cell, t_s + 0.5 * t.duration_s) || AgentOccupies(m, t.next.fine, t.next.cell, end))) {
    t.reward = -1.0;
    t.terminal = true;
    t.outcome = MazeOutcome::kCollision;
  }
  t.next.obstacle = ObstacleFeature(m, CoarseCellOf(m, t.next), end);
  return t;
}

double Policy::Value(const State& s) const {
  const std::array<bool, kActionCount> ok = Allowed(s.counter, MaxTacks(maze, s));
  double best = -1e300;
  for (int i = 0; i < kActionCount; ++i) {
    if (ok[i]) best = std::max(best, Q(s, static_cast<Action>(i)));
  }
  return best;
}

Action Policy::Greedy(const State& s) const {
  const std::array<bool, kActionCount> ok = Allowed(s.counter, MaxTacks(maze, s));
  const double goal_x = maze.coarse.Centre(maze.goal).x;
  const Action toward = StateCentre(maze, s).x < goal_x ? Action::kRight : Action::kLeft;
  const Action away = toward == Action::kRight ? Action::kLeft : Action::kRight;
  Action best = Action::kUp;
  bool found = false;
  for (Action a : {Action::kUp, toward, away}) {
    if (!ok[static_cast<int>(a)]) continue;
    if (!found || (Q(s, a) > Q(s, best) && !Tied(Q(s, a), Q(s, best)))) best = a, found = true;
  }
  return best;
}

Policy MakePolicy(const Maze& m, const PolicyParams& p) {
  Policy pol;
  pol.maze = m;
  pol.params = p;
  const int obstacles = m.spec.movers.empty() ? 1 : kObstacleStates;
  pol.coarse = QTable(m.coarse.cols, m.coarse.rows, p.maze.max_tacks, obstacles);
  if (m.has_block) pol.fine = QTable(m.fine.cols, m.fine.rows, p.maze.max_tacks_fine, obstacles);
  return pol;
}

Policy Train(const Maze& m, const PolicyParams& p, std::vector<EpisodeRecord>* log) {
  if (const std::string problem = MazeProblem(m); !problem.empty()) throw InputError(problem);
  Policy pol = MakePolicy(m, p);
  TrainRng rng(static_cast<uint64_t>(p.seed));
  std::vector<MazeOutcome> outcomes;
  // with obstacle agents an episode begins at a random time of their tracks, so that the table
  // meets them wherever they may be when the boat comes (no draw without agents: the static
  // game's sequence of draws is the paper's).
  double span = 0.0;
  for (const MovingTrack& t : m.spec.movers) span = std::max(span, t.span_s());
  for (int ep = 0; ep < p.episodes; ++ep) {
    double t_s = m.spec.movers.empty() ? 0.0 : rng.Uniform() * span;
    State s = StartStateAt(m, t_s);
    EpisodeRecord rec;
    double discount = 1.0;
    while (rec.outcome == MazeOutcome::kNone) {
      if (rec.steps >= p.max_steps) {
        rec.outcome = MazeOutcome::kTimeout;
        break;
      }
      // ε-greedy: the greedy action (ties at random) with probability `greedy`, else any allowed.
      const std::array<bool, kActionCount> ok = Allowed(s.counter, MaxTacks(m, s));
      Action choices[kActionCount];
      int n = 0;
      if (rng.Uniform() < p.greedy) {
        const double best = pol.Value(s);
        for (int i = 0; i < kActionCount; ++i) {
          if (ok[i] && Tied(pol.Q(s, static_cast<Action>(i)), best)) choices[n++] = static_cast<Action>(i);
        }
      }
      if (n == 0) {  // exploring, or no value compares as the best (not finite): any allowed move
        for (int i = 0; i < kActionCount; ++i) {
          if (ok[i]) choices[n++] = static_cast<Action>(i);
        }
      }
      const Action a = choices[rng.Below(n)];
      // a move's pace, uniform in 1 ± spread, with agents only
      const double pace = m.spec.movers.empty() ? 1.0 : 1.0 + m.spec.cell_time_spread * (2.0 * rng.Uniform() - 1.0);
      const Transition t = StepAt(m, s, a, t_s, pace);
      t_s += t.duration_s;
      // the target bootstraps from whichever table holds the next state: coarse and fine values
      // feed each other across the block's edge.
      const double step_discount = t.length == 1.0 ? p.gamma : std::pow(p.gamma, t.length);
      const double target = t.reward + (t.terminal ? 0.0 : step_discount * pol.Value(t.next));
      double& q = pol.Q(s, a);
      q += p.alpha * (target - q);
      rec.discounted_return += discount * t.reward;
      discount *= step_discount;
      ++rec.steps;
      if (t.terminal) rec.outcome = t.outcome;
      s = t.next;
    }
    outcomes.push_back(rec.outcome);
    if (log) {
      // over full windows only: a rate of the first few episodes is not one of the same count.
      if (outcomes.size() >= kRateWindow) {
        int collisions = 0, goals = 0;
        for (size_t i = outcomes.size() - kRateWindow; i < outcomes.size(); ++i) {
          collisions += outcomes[i] == MazeOutcome::kCollision;
          goals += outcomes[i] == MazeOutcome::kGoal || outcomes[i] == MazeOutcome::kGoalAdjacent;
        }
        rec.collision_rate = static_cast<double>(collisions) / kRateWindow;
        rec.goal_rate = static_cast<double>(goals) / kRateWindow;
      }
      log->push_back(rec);
    }
  }
  return pol;
}

double PathClearance(const Maze& m, const GreedyPath& path) {
  double best = 1e300 * 1e300;  // +inf
  for (const State& s : path.states) {
    for (const Footprint2& o : m.spec.obstacles) best = std::min(best, o.Distance(StateCentre(m, s)));
  }
  for (size_t i = 0; i < path.states.size() && i < path.times_s.size(); ++i) {
    for (const MovingTrack& t : m.spec.movers) best = std::min(best, t.At(path.times_s[i]).Distance(StateCentre(m, path.states[i])));
  }
  return best;
}

GreedyPath FollowGreedy(const Policy& p, int max_steps) {
  GreedyPath path;
  State s = StartState(p.maze);
  path.states.push_back(s);
  path.times_s.push_back(0.0);
  double t_s = 0.0;
  for (int i = 0; i < max_steps; ++i) {
    const Action a = p.Greedy(s);
    const Transition t = StepAt(p.maze, s, a, t_s);
    t_s += t.duration_s;
    path.actions.push_back(a);
    path.states.push_back(t.next);
    path.times_s.push_back(t_s);
    s = t.next;
    if (t.terminal) {
      path.outcome = t.outcome;
      return path;
    }
  }
  path.outcome = MazeOutcome::kTimeout;
  return path;
}

}  // namespace tacksim
