#pragma once
// the paper's maze game and its tabular Q-learning: actions left tack, right tack and up, the tack
// counter in the state, and — for coarse-to-fine — one decision process whose states are coarse
// cells outside the obstacle's block and fine cells inside it, each part with its own table.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "policy/maze.h"
#include "policy/params.h"

namespace tacksim {

enum class Action : int { kLeft = 0, kRight = 1, kUp = 2 };
constexpr int kActionCount = 3;
const char* ActionName(Action a);

/// Which actions the rules allow with `counter` tack steps since the last up: none up at 0 (just
/// after an up, or first), only up at `max_tacks`, all three otherwise.
std::array<bool, kActionCount> Allowed(int counter, int max_tacks);

/// A state of the game: the stage, the cell in that stage's grid, the tack counter, and — in a
/// maze with obstacle agents — the nearest agent's feature (policy/moving.h; 0 in any other maze).
struct State {
  bool fine = false;
  Cell cell;
  int counter = 0;
  int obstacle = 0;
  bool operator==(const State& o) const {
    return fine == o.fine && cell == o.cell && counter == o.counter && obstacle == o.obstacle;
  }
};

/// How a training episode (or a greedy path) ended.
enum class MazeOutcome { kNone, kGoal, kGoalAdjacent, kTopEdge, kCollision, kWall, kTimeout };
const char* MazeOutcomeName(MazeOutcome o);

struct Transition {
  State next;
  double length = 1.0;  ///< of the move, in coarse cells: 1 coarse, 1/2 fine, 3/4 across the block's edge
  double reward = 0.0;
  bool terminal = false;
  MazeOutcome outcome = MazeOutcome::kNone;
  double duration_s = 0.0;  ///< StepAt: length × the maze's cell time
};

/// The start state: the start point's cell (fine if it lies in the block), counter 0.
State StartState(const Maze& m);
/// What makes the maze unfit for training, or "": its start must be a cell that does not end an
/// episode (not a border column, the obstacle's cell or the goal row), and its goal in the goal
/// (top) row. A start in a border column sent training out of the grid (found by fuzzing).
std::string MazeProblem(const Maze& m);
/// The state of a pool position with a given counter (the projection execution uses).
State StateAt(const Maze& m, Vec2 p_m, int counter);
/// The cell of a state, in its stage's grid.
inline const CellInfo& InfoOf(const Maze& m, const State& s) {
  return s.fine ? m.FineInfo(s.cell) : m.CoarseInfo(s.cell);
}
/// The coarse cell of a state (a fine state's: the coarse cell it lies in).
inline Cell CoarseCellOf(const Maze& m, const State& s) { return s.fine ? m.CoarseOfFine(s.cell) : s.cell; }
/// Max tack steps in the stage of `s`.
int MaxTacks(const Maze& m, const State& s);

/// One move. Entering the block from the coarse maze lands in the fine cell where the move's
/// straight line crosses into the block (projected with the grids' border rule); leaving it lands
/// in the coarse cell of the exit position.
Transition Step(const Maze& m, const State& s, Action a);

/// A move of the game begun at time `t_s` of the obstacle agents' tracks: Step's move, lasting
/// its length × the maze's cell time. It ends in `collision` (reward −1) when an agent occupies
/// the cell it arrives in half way through the move or at its end; otherwise the next state holds
/// the nearest agent's feature at its end. `pace` scales the move's duration (training draws it,
/// as the boat's time per cell varies). Without agents it is Step.
Transition StepAt(const Maze& m, const State& s, Action a, double t_s, double pace = 1.0);
/// The start state with the agents as they are at `t_s`.
State StartStateAt(const Maze& m, double t_s);
/// Q(s, a) of one stage, indexed by (col, row, counter, obstacle feature, action); the feature's
/// dimension is 1 but in a maze with obstacle agents.
class QTable {
 public:
  QTable() = default;
  QTable(int cols, int rows, int max_counter, int obstacles = 1)
      : cols_(cols), rows_(rows), counters_(max_counter + 1), obstacles_(obstacles),
        q_(static_cast<size_t>(cols * rows * (max_counter + 1)) * obstacles * kActionCount, 0.0) {}
  double& at(Cell c, int counter, Action a) { return q_[Index(c, counter, 0, a)]; }
  double at(Cell c, int counter, Action a) const { return q_[Index(c, counter, 0, a)]; }
  double& at(Cell c, int counter, int obstacle, Action a) { return q_[Index(c, counter, obstacle, a)]; }
  double at(Cell c, int counter, int obstacle, Action a) const { return q_[Index(c, counter, obstacle, a)]; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  int counters() const { return counters_; }
  int obstacles() const { return obstacles_; }
  bool empty() const { return q_.empty(); }
  /// The values in index order: (((row · cols + col) · counters + counter) · obstacles + obstacle) · 3 + action.
  double* data() { return q_.data(); }
  const double* data() const { return q_.data(); }

 private:
  size_t Index(Cell c, int counter, int obstacle, Action a) const {
    return (((static_cast<size_t>(c.row) * cols_ + c.col) * counters_ + counter) * obstacles_ + obstacle) * kActionCount +
           static_cast<int>(a);
  }
  int cols_ = 0, rows_ = 0, counters_ = 0, obstacles_ = 1;
  std::vector<double> q_;
};

/// A trained policy: the mazes, the tables, the parameters it was trained with.
struct Policy {
  Maze maze;
  PolicyParams params;
  QTable coarse, fine;  ///< fine is empty without a block

  double Q(const State& s, Action a) const { return (s.fine ? fine : coarse).at(s.cell, s.counter, s.obstacle, a); }
  double& Q(const State& s, Action a) { return (s.fine ? fine : coarse).at(s.cell, s.counter, s.obstacle, a); }
  /// max over the allowed actions of Q(s, ·).
  double Value(const State& s) const;
  /// The greedy action. Ties (equal Q) go to up, then to the tack toward the goal's column, then
  /// to the other tack.
  Action Greedy(const State& s) const;
};

/// An empty policy (all Q = 0) for a maze.
Policy MakePolicy(const Maze& m, const PolicyParams& p);

/// The training log's rates are over this many episodes, the last ones.
inline constexpr size_t kRateWindow = 50;

struct EpisodeRecord {
  int steps = 0;
  MazeOutcome outcome = MazeOutcome::kNone;
  double discounted_return = 0.0;  ///< Σ γ^t·r_t (the paper's eq. 3)
  /// over the last kRateWindow episodes; NaN before there are that many (no rate of fewer).
  double collision_rate = std::numeric_limits<double>::quiet_NaN();
  double goal_rate = std::numeric_limits<double>::quiet_NaN();  ///< goal or goal_adjacent, likewise
};

/// Tabular Q-learning, Q(s,a) ← Q(s,a) + α·[r + γ^ℓ·max_a' Q(s',a') − Q(s,a)], with ℓ the move's
/// length in coarse cells (so that discounting follows distance sailed: a fine step is half a
/// coarse one; ℓ = 1 everywhere in the coarse maze, which is the paper's update), ε-greedy with the
/// greedy action taken with probability `greedy` (ties broken at random while training), all
/// randomness from `seed`. Terminal moves bootstrap nothing.
Policy Train(const Maze& m, const PolicyParams& p, std::vector<EpisodeRecord>* log = nullptr);

/// The greedy path from the start state (the agents as they start): every state visited, and how it ended.
struct GreedyPath {
  std::vector<State> states;   ///< including the start and the terminal state
  std::vector<double> times_s;  ///< when each state is reached in the game (0 for the start)
  std::vector<Action> actions;
  MazeOutcome outcome = MazeOutcome::kNone;
};
GreedyPath FollowGreedy(const Policy& p, int max_steps = 500);

/// Centre (m) of the cell of a state, in the pool frame.
Vec2 StateCentre(const Maze& m, const State& s);

/// Closest approach (m) of a path's cell centres to any obstacle's footprint (an agent's where it
/// is when the path reaches the cell); +inf without one.
double PathClearance(const Maze& m, const GreedyPath& path);

}  // namespace tacksim
