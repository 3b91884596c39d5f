#include "policy/params.h"

namespace tacksim {

std::pair<std::string, std::string> PolicyParams::Validate() const {
  if (maze.border_cols < 1) return {"maze.border_cols", "must be >= 1 (the borders end episodes at the sides)"};
  if (maze.cols <= 2 * maze.border_cols) return {"maze.border_cols", "leaves no free column"};
  if (static_cast<int>(maze.goal_rewards.size()) != maze.cols - 2 * maze.border_cols)
    return {"maze.goal_rewards", "must have one reward per free column (" +
                                     std::to_string(maze.cols - 2 * maze.border_cols) + ")"};
  return {};
}


}  // namespace tacksim
