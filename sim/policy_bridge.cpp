#include "sim/policy_bridge.h"

#include "base/files.h"
#include "policy/table_file.h"

namespace tacksim {
namespace {

// an agent's track for the game: its motion sampled every 0.1 s over one period (the sample
// time shortened so that a whole number of samples fills it), or until it stops.
MovingTrack SampleTrack(const ObstacleParams& o, const Footprint2& shape) {
  MovingTrack t;
  t.shape = shape;
  const double span = MotionSpan(o);
  t.periodic = o.motion.kind == MotionKind::kCircle || o.motion.repeat != PathRepeat::kOnce;
  const size_t n = std::max<size_t>(1, static_cast<size_t>(std::ceil(span / 0.1)));
  t.dt_s = span > 0.0 ? span / static_cast<double>(n) : 0.1;
  for (size_t k = 0; k < n + (t.periodic ? 0 : 1); ++k) {
    const ObstaclePose pose = ObstacleAt(o, t.dt_s * static_cast<double>(k));
    t.centre.push_back({pose.center.x(), pose.center.y()});
    t.velocity.push_back({pose.velocity.x(), pose.velocity.y()});
  }
  return t;
}

}  // namespace

MazeSpec MazeSpecFromScene(const Scene& s) {
  MazeSpec m;
  m.pool_width_m = s.pool.width_m;
  m.pool_length_m = s.pool.length_m;
  m.maze = s.policy.maze;
  const bool agents = s.policy.mode == PolicyMode::kMoving;
  for (const ObstacleParams& o : s.obstacles) {
    Footprint2 f;
    f.circle = o.cylinder();
    const Eigen::Vector2d c = ObstacleAt(o, 0.0).center;  // a moving one where it begins
    f.center = {c.x(), c.y()};
    f.half_x_m = 0.5 * o.size_m.x();
    f.half_y_m = 0.5 * o.size_m.y();
    f.radius_m = o.radius_m;
    f.yaw_rad = o.yaw_rad;
    if (agents && o.moving()) {
      m.movers.push_back(SampleTrack(o, f));
    } else {
      m.obstacles.push_back(f);
    }
  }
  if (agents && !m.movers.empty()) {
    m.cell_time_s = s.policy.cell_time_s;
    m.cell_time_spread = s.policy.cell_time_spread;
  }
  m.half_beam_m = 0.5 * s.boat.hull.beam_m;
  m.start_m = {s.start.position_m.x(), s.start.position_m.y()};
  m.goal_m = {s.goal.position_m.x(), s.goal.position_m.y()};
  m.coarse_to_fine = s.policy.mode != PolicyMode::kCoarse && !s.obstacles.empty();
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
