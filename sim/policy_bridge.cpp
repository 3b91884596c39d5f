#include "sim/policy_bridge.h"

#include "base/files.h"
#include "policy/table_file.h"

namespace tacksim {

MazeSpec MazeSpecFromScene(const Scene& s) {
  MazeSpec m;
  m.pool_width_m = s.pool.width_m;
  m.pool_length_m = s.pool.length_m;
  m.maze = s.policy.maze;
  for (const ObstacleParams& o : s.obstacles) {
    Footprint2 f;
    f.circle = o.cylinder();
    const Eigen::Vector2d c = ObstacleAt(o, 0.0).center;  // a moving one where it begins
    f.center = {c.x(), c.y()};
    f.half_x_m = 0.5 * o.size_m.x();
    f.half_y_m = 0.5 * o.size_m.y();
    f.radius_m = o.radius_m;
    f.yaw_rad = o.yaw_rad;
    m.obstacles.push_back(f);
  }
  m.half_beam_m = 0.5 * s.boat.hull.beam_m;
  m.start_m = {s.start.position_m.x(), s.start.position_m.y()};
  m.goal_m = {s.goal.position_m.x(), s.goal.position_m.y()};
  m.coarse_to_fine = s.policy.mode == PolicyMode::kCoarseToFine && !s.obstacles.empty();
  return m;
}

std::string PolicyLabel(const Scene& s, const std::string& file) {
  if (!file.empty()) return file;
  return "trained on the fly (" + std::to_string(s.policy.episodes) + " episodes, seed " +
         std::to_string(s.policy.seed) + ")";
}

std::shared_ptr<const Policy> LoadOrTrainPolicy(const Scene& s, const std::string& file) {
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  if (!file.empty()) return std::make_shared<const Policy>(PolicyFromYaml(ReadTextFile(file, "", kMaxTableFileBytes), file, maze));
  return std::make_shared<const Policy>(Train(maze, s.policy));
}

}  // namespace tacksim
