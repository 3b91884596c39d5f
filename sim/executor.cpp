#include "sim/executor.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

double NoGoProjection(double bearing_rad, double upwind_rad, double no_go_rad, int tack_side) {
  const double off = WrapAngle(bearing_rad - upwind_rad);
  if (std::abs(off) >= no_go_rad) return WrapAngle(bearing_rad);
  const int side = tack_side != 0 ? tack_side : (off >= 0.0 ? 1 : -1);
  return WrapAngle(upwind_rad + side * no_go_rad);
}

PolicyExecutor::PolicyExecutor(std::shared_ptr<const Policy> policy, const Scene& scene)
    : policy_(std::move(policy)),
      upwind_rad_(scene.control.upwind_rad),
      no_go_rad_(scene.control.no_go_rad),
      approach_s_(scene.episode.goal_approach_s),
      goal_m_{scene.goal.position_m.x(), scene.goal.position_m.y()} {}

void PolicyExecutor::Track(Vec2 p) {
  const Maze& m = policy_->maze;
  if (!started_) {
    state_ = StateAt(m, p, 0);
    started_ = true;
    stats_.fine_entries += state_.fine;
    return;
  }
  State now = StateAt(m, p, state_.counter);
  if (now.fine == state_.fine && now.cell == state_.cell) return;
  // the move that happened, counted as in training: a move up a row (within a stage, into the
  // block through its bottom edge, out of it through its top edge) clears the counter, any other
  // move is a tack step; the counter is capped at the new stage's maximum.
  bool up;
  if (now.fine == state_.fine) {
    up = now.cell.row > state_.cell.row;
  } else if (now.fine) {
    up = state_.cell.row < m.block_origin.row;
  } else {
    up = now.cell.row >= m.block_origin.row + m.block_rows;
  }
  const int counter = up ? 0 : state_.counter + 1;
  now.counter = std::min(counter, MaxTacks(m, now));
  stats_.fine_entries += now.fine && !state_.fine;
  ++stats_.cell_changes;
  state_ = now;
}

GuidanceCommand PolicyExecutor::Update(const SensedPose& sensed, double t_s) {
  const Maze& m = policy_->maze;
  const Vec2 p{sensed.p_world.x(), sensed.p_world.y()};
  if (started_ && state_.fine) stats_.fine_time_s += t_s - last_t_;
  last_t_ = t_s;
  Track(p);

  GuidanceCommand cmd;
  cmd.mode = state_.fine ? "fine" : "coarse";
  cmd.cell_col = state_.cell.col;
  cmd.cell_row = state_.cell.row;
  const Cell coarse = state_.fine ? m.CoarseOfFine(state_.cell) : state_.cell;
  const CellInfo& info = state_.fine ? m.FineInfo(state_.cell) : m.CoarseInfo(state_.cell);
  Vec2 target;
  if (info.kind == CellKind::kGoalRow) {
    // the maze is over: make for the goal point itself; near the goal, for a limited time.
    cmd.mode = "goal";
    cmd.action = "approach";
    target = goal_m_;
    if (std::abs(coarse.col - m.goal.col) <= 1) {
      if (approach_start_s_ < 0.0) approach_start_s_ = t_s;
      if (t_s - approach_start_s_ >= approach_s_ - 1e-9) cmd.end = Outcome::kGoalAdjacent;
    }
  } else if (info.kind == CellKind::kBoundary) {
    // drifted into the restricted border: back toward the free columns.
    cmd.action = "recover";
    const int inward = coarse.col < m.coarse.cols / 2 ? m.spec.maze.border_cols : m.coarse.cols - 1 - m.spec.maze.border_cols;
    target = m.coarse.Centre({inward, coarse.row});
  } else if (info.kind == CellKind::kObstacle) {
    // inside an obstacle cell without touching it: hold the heading until the boat is out.
    cmd.action = "hold";
    cmd.heading_rad = sensed.yaw_rad;
    return cmd;
  } else {
    const Action a = policy_->Greedy(state_);
    cmd.action = ActionName(a);
    target = StateCentre(m, Step(m, state_, a).next);
  }
  // stay on the present tack while the target is inside the no-go zone.
  if (last_side_ == 0) last_side_ = WrapAngle(sensed.yaw_rad - upwind_rad_) >= 0.0 ? 1 : -1;
  const double bearing = std::atan2(target.y - p.y, target.x - p.x);
  cmd.heading_rad = NoGoProjection(bearing, upwind_rad_, no_go_rad_, last_side_);
  // a tack: the set heading changes sides of the wind, both within 90° of upwind.
  const double off = WrapAngle(cmd.heading_rad - upwind_rad_);
  const int side = std::abs(off) < 0.5 * kPi ? (off > 0.0 ? 1 : -1) : 0;
  if (side != 0 && side != last_side_) {
    ++stats_.tacks;
    last_side_ = side;
  }
  return cmd;
}

}  // namespace tacksim
