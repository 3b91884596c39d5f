#pragma once
// the policy's parameters: the maze's layout and the Q-learning schedule. Plain data; the scene
// loader (sim/) reads them from the scene's `policy:` section.

#include <string>
#include <utility>
#include <vector>

namespace tacksim {

struct MazeParams {
  int cols = 11;         ///< coarse columns across the pool (x)
  int rows = 11;         ///< coarse rows along the pool (y); the last is the goal row
  int border_cols = 2;   ///< restricted columns on each side (reward −1, terminal)
  std::vector<double> goal_rewards{0.1, 0.2, 0.5, 1.0, 0.5, 0.2, 0.1};  ///< goal row, left to right
  int max_tacks = 4;       ///< up is forced after this many tack steps (coarse)
  int max_tacks_fine = 2;  ///< the same in the fine maze
};

/// Which maze guides the boat past an obstacle: the coarse one alone (scenario 2), the coarse
/// one with the fine block around the obstacle (scenario 3), or coarse-to-fine with the obstacle
/// agents moving in the game and the nearest one's relative cell and motion in the state (see
/// docs/policy.md). Without an obstacle: scenario 1.
enum class PolicyMode { kCoarse, kCoarseToFine, kMoving };

struct PolicyParams {
  PolicyMode mode = PolicyMode::kCoarseToFine;
  double alpha = 1.0;        ///< learning rate, (0, 1]
  double gamma = 0.9;        ///< discount, [0, 1]
  double greedy = 0.9;       ///< probability of the greedy action while training, [0, 1]
  int episodes = 500;
  int seed = 0;              ///< training seed
  int max_steps = 1000;      ///< per training episode
  double cell_time_s = 2.1;       ///< mode moving: how long a move of one coarse cell lasts in the game, on average
  double cell_time_spread = 0.8;  ///< mode moving: training draws each move's time from cell_time_s × (1 ± spread)
  MazeParams maze;

  /// Checks across fields; returns (key under `policy.`, what is wrong) or an empty key.
  std::pair<std::string, std::string> Validate() const;
};

}  // namespace tacksim
