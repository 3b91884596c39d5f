#include "sim/executor.h"

#include "policy/moving.h"

#include <algorithm>
#include <cmath>

namespace tacksim {

GuidanceAction GuidanceActionOf(Action a) {
  switch (a) {
    case Action::kLeft: return GuidanceAction::kLeft;
    case Action::kRight: return GuidanceAction::kRight;
    case Action::kUp: return GuidanceAction::kUp;
  }
  return GuidanceAction::kNone;
}

double NoGoProjection(double bearing_rad, double upwind_rad, double no_go_rad, int tack_side) {
  const double off = WrapAngle(bearing_rad - upwind_rad);
  if (std::abs(off) >= no_go_rad) return WrapAngle(bearing_rad);
  const int side = tack_side != 0 ? tack_side : (off >= 0.0 ? 1 : -1);
  return WrapAngle(upwind_rad + side * no_go_rad);
}

PolicyExecutor::PolicyExecutor(std::shared_ptr<const Policy> policy, const Scene& scene, Chooser chooser, bool plan)
    : policy_(std::move(policy)),
      chooser_(std::move(chooser)),
      plan_(plan || !chooser_),
      upwind_rad_(scene.control.upwind_rad),
      no_go_rad_(scene.control.no_go_rad),
      approach_s_(scene.episode.goal_approach_s),
      lookahead_(scene.control.lookahead_moves),
      tack_margin_rad_(scene.control.tack_margin_rad),
      lookout_m_(scene.control.lookout_m),
      bear_away_rad_(scene.control.tack.enabled ? scene.control.tack.bear_away_rad : 0.0),
      clearance_m_(scene.control.clearance_m),
      tack_clearance_m_(scene.control.tack_clearance_m),
      tack_s_(scene.control.tack.max_s),
      fill_speed_mps_(scene.control.tack.fill_speed_mps),
      goal_m_{scene.goal.position_m.x(), scene.goal.position_m.y()},
      tracker_(policy_->maze) {
  // a moving obstacle where it begins, for a table that plans for a standing one; a table with
  // obstacle agents sees them where they are at each update.
  for (const ObstacleParams& o : scene.obstacles) footprints_.emplace_back(PlacedAt(o, 0.0));
  if (!policy_->maze.spec.movers.empty()) agents_ = scene.obstacles;
  hull_box_.size_m = {scene.boat.hull.length_m, scene.boat.hull.beam_m};
}

bool KeepsClearOf(Vec2 me, double my_yaw_rad, Vec2 other, double other_yaw_rad, double upwind_rad, double no_go_rad,
                  double hull_length_m) {
  // in stays: past the middle of the no-go zone (a close-hauled boat pinches into its edge)
  const auto tacking = [&](double yaw) { return std::abs(WrapAngle(yaw - upwind_rad)) < 0.5 * no_go_rad; };
  if (tacking(my_yaw_rad)) return true;      // rule 13
  if (tacking(other_yaw_rad)) return false;
  // +1: heading port of the wind's axis, the wind over the starboard side (starboard tack)
  const auto tack = [&](double yaw) { return WrapAngle(yaw - upwind_rad) >= 0.0 ? 1 : -1; };
  const int mine = tack(my_yaw_rad), its = tack(other_yaw_rad);
  if (mine != its) return mine < 0;  // rule 10: port tack keeps clear of starboard tack
  const double rx = other.x - me.x, ry = other.y - me.y;
  // rule 12: clear astern keeps clear of clear ahead
  if (rx * std::cos(my_yaw_rad) + ry * std::sin(my_yaw_rad) > hull_length_m) return true;
  if (-rx * std::cos(other_yaw_rad) - ry * std::sin(other_yaw_rad) > hull_length_m) return false;
  // rule 11: overlapped, windward keeps clear
  return -rx * std::cos(upwind_rad) - ry * std::sin(upwind_rad) > 0.0;
}

void PolicyExecutor::SeeOtherBoats(const std::vector<BoatPlace>& others) {
  boats_.clear();
  boat_velocities_.clear();
  if (!tracker_.started()) return;  // not yet sensed: where it is is not known
  for (const BoatPlace& b : others) {
    if (!b.in_water) continue;
    // rule 14: the right-of-way boat too avoids a boat that cannot keep clear (stalled) or is
    // already close
    const bool close = std::hypot(b.p_world.x() - last_p_.x, b.p_world.y() - last_p_.y) < 2.0 * tack_clearance_m_ ||
                       b.v_world.norm() < fill_speed_mps_;
    if (!close && !KeepsClearOf(last_p_, last_yaw_, {b.p_world.x(), b.p_world.y()}, b.yaw_rad, upwind_rad_, no_go_rad_,
                                hull_box_.size_m.x()))
      continue;
    hull_box_.center_m = b.p_world;
    hull_box_.yaw_rad = b.yaw_rad;
    boats_.emplace_back(hull_box_);
    boat_velocities_.push_back({b.v_world.x(), b.v_world.y()});
  }
}

double PolicyExecutor::TimeToSail(double distance_m) const {
  // below this speed (a boat in stays) the other boats' motion is looked at over a bounded time
  constexpr double kSlowest = 0.2;
  return distance_m / std::max(speed_mps_, kSlowest);
}

State PolicyExecutor::Observed() const {
  State s = state_;
  s.obstacle = feature_;
  return s;
}

namespace {

/// True when `clear(q)` holds at every point q of the segment a–b past a, sampled every 10 cm.
template <class Clear>
bool ClearAlong(Vec2 a, Vec2 b, const Clear& clear) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.1)));
  for (int i = 1; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    if (!clear(Vec2{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)})) return false;
  }
  return true;
}

/// True when no point of the segment a–b lies in an obstacle cell, coarse or fine; the fine cells
/// are already grown by the boat's half-beam.
bool ClearSight(const Maze& m, Vec2 a, Vec2 b) {
  return ClearAlong(a, b, [&](Vec2 q) { return InfoOf(m, StateAt(m, q, 0)).kind != CellKind::kObstacle; });
}

}  // namespace

Vec2 PolicyExecutor::LookAhead(Vec2 p, const State& now, Action first, double t_s) const {
  const Maze& m = policy_->maze;
  Transition t = StepAt(m, now, first, t_s);
  t_s += t.duration_s;
  Vec2 target = StateCentre(m, t.next);
  // a line clear of the agents where they are now, and of the other boats where they will be
  const auto clear_of_agents = [&](Vec2 c) {
    if (agents_.empty() && boats_.empty()) return true;
    return ClearAlong(p, c, [&](Vec2 q) {
      const double ahead = TimeToSail(std::hypot(q.x - p.x, q.y - p.y));
      return (agents_.empty() ? BoatDistance(q, ahead) : ObstacleDistance(q, ahead)) >= clearance_m_;
    });
  };
  for (int k = 1; k < lookahead_; ++k) {
    if (t.terminal || InfoOf(m, t.next).kind != CellKind::kFree) break;
    if (!plan_) break;
    t = StepAt(m, t.next, policy_->Greedy(t.next), t_s);
    t_s += t.duration_s;
    if (InfoOf(m, t.next).kind == CellKind::kObstacle || InfoOf(m, t.next).kind == CellKind::kBoundary) break;
    if (t.outcome == MazeOutcome::kCollision) break;
    const Vec2 c = StateCentre(m, t.next);
    if (!ClearSight(m, p, c) || !clear_of_agents(c)) break;
    target = c;
  }
  return target;
}

bool PolicyExecutor::Blocked(Vec2 p, double heading_rad, double distance_m) const {
  const Maze& m = policy_->maze;
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  // samples 10 cm apart: finer than the cells (≥ 0.36 m) and the clearance (0.25 m) they look for.
  const int n = static_cast<int>(std::ceil((distance_m < 0.0 ? lookout_m_ : distance_m) / 0.1));
  for (int i = 1; i <= n; ++i) {
    const Vec2 q{p.x + 0.1 * i * c, p.y + 0.1 * i * s};
    if (q.x < 0.0 || q.y < 0.0 || q.x >= m.spec.pool_width_m || q.y >= m.spec.pool_length_m) return true;
    if (InfoOf(m, StateAt(m, q, 0)).kind == CellKind::kBoundary) return true;
    if (ObstacleDistance(q, TimeToSail(0.1 * i)) < clearance_m_) return true;
  }
  return false;
}

int PolicyExecutor::SideOf(double heading_rad) const {
  return WrapAngle(heading_rad - upwind_rad_) >= 0.0 ? 1 : -1;
}

bool PolicyExecutor::ClearHeading(Vec2 p, double* heading_rad) const {
  if (!Blocked(p, *heading_rad)) return true;
  const int side = SideOf(*heading_rad);
  constexpr double kStep = 5.0 * kDegToRad;
  for (int i = 1; i <= 18; ++i) {
    for (const int dir : {-1, 1}) {
      const double h = WrapAngle(*heading_rad + dir * i * kStep);
      if (std::abs(WrapAngle(h - upwind_rad_)) < no_go_rad_ - 1e-9) continue;  // into the no-go zone
      if (SideOf(h) != side) continue;                                         // through the wind
      if (!Blocked(p, h)) {
        *heading_rad = h;
        return true;
      }
    }
  }
  return false;
}

double PolicyExecutor::ObstacleDistance(Vec2 p, double ahead_s) const {
  double d = BoatDistance(p, ahead_s);
  for (const Footprint& f : footprints_) d = std::min(d, f.Distance({p.x, p.y}));
  return d;
}

double PolicyExecutor::BoatDistance(Vec2 p, double ahead_s) const {
  double d = kInf;
  for (size_t i = 0; i < boats_.size(); ++i) {
    const Vec2 v = boat_velocities_[i];
    d = std::min(d, boats_[i].Distance({p.x - v.x * ahead_s, p.y - v.y * ahead_s}));
  }
  return d;
}

double PolicyExecutor::AvoidingHeading(Vec2 p, double bearing_rad) const {
  const double off_target = WrapAngle(bearing_rad - upwind_rad_);
  const bool far_side = SideOf(bearing_rad) != last_side_;
  const double stay = WrapAngle(upwind_rad_ + last_side_ * no_go_rad_);
  double heading = NoGoProjection(bearing_rad, upwind_rad_, no_go_rad_, last_side_);
  // a tack costs seconds: in open water a target just past the far edge of the no-go zone does
  // not call for one; nearing an obstacle, a tack that will be needed is made while there is room.
  // a boat it keeps clear of counts as near when it will pass near here while a tack lasts
  double near_m = ObstacleDistance(p);
  for (double ahead = kBoatLookStep; !boats_.empty() && ahead <= tack_s_ + 1e-9; ahead += kBoatLookStep)
    near_m = std::min(near_m, BoatDistance(p, ahead));
  if (far_side && std::abs(off_target) < no_go_rad_ + tack_margin_rad_ && near_m >= 2.0 * tack_clearance_m_) {
    heading = stay;
  }
  // close to an obstacle the boat does not tack (it falls back while it turns) while a clear
  // heading on its present side remains.
  if (SideOf(heading) != last_side_ && near_m < tack_clearance_m_) {
    double h = stay;
    if (ClearHeading(p, &h)) return h;
  }
  double h = heading;
  if (ClearHeading(p, &h)) return h;
  // nothing on this side is clear: tack, if the other side is.
  h = SideOf(heading) == last_side_ ? WrapAngle(upwind_rad_ - last_side_ * no_go_rad_) : stay;
  if (ClearHeading(p, &h)) return h;
  return heading;
}

State MazeTracker::Next(Vec2 p) const {
  const Maze& m = *maze_;
  if (!started_) return StateAt(m, p, 0);
  State now = StateAt(m, p, state_.counter);
  if (now.fine == state_.fine && now.cell == state_.cell) return state_;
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
  return now;
}

bool MazeTracker::Update(Vec2 p) {
  const State next = Next(p);
  const bool changed = !started_ || !(next == state_);
  started_ = true;
  state_ = next;
  return changed;
}

bool PolicyExecutor::Track(Vec2 p) {
  const bool first = !tracker_.started();
  const bool was_fine = state_.fine;
  if (!tracker_.Update(p)) return false;
  if (first) {
    stats_.fine_entries += state_.fine;
    return true;
  }
  stats_.fine_entries += state_.fine && !was_fine;
  ++stats_.cell_changes;
  return true;
}

GuidanceCommand PolicyExecutor::Update(const SensedPose& sensed, double t_s) {
  const Maze& m = policy_->maze;
  const Vec2 p{sensed.p_world.x(), sensed.p_world.y()};
  if (tracker_.started() && state_.fine) stats_.fine_time_s += t_s - last_t_;
  if (tracker_.started() && t_s > last_t_) speed_mps_ = std::hypot(p.x - last_p_.x, p.y - last_p_.y) / (t_s - last_t_);
  last_p_ = p;
  last_yaw_ = sensed.yaw_rad;
  last_t_ = t_s;
  const bool moved = Track(p);
  const Cell coarse = CoarseCellOf(m, state_);
  if (!agents_.empty() && moved) feature_ = ObstacleFeature(m, coarse, t_s);
  for (size_t i = 0; i < agents_.size(); ++i) {
    if (agents_[i].moving()) footprints_[i] = Footprint(PlacedAt(agents_[i], t_s));
  }

  GuidanceCommand cmd;
  cmd.mode = state_.fine ? GuidanceMode::kFine : GuidanceMode::kCoarse;
  cmd.cell_col = state_.cell.col;
  cmd.cell_row = state_.cell.row;
  const CellInfo& info = InfoOf(m, state_);
  Vec2 target;
  if (info.kind == CellKind::kGoalRow) {
    // the maze is over: make for the goal point itself; near the goal, for a limited time.
    cmd.mode = GuidanceMode::kGoal;
    cmd.action = GuidanceAction::kApproach;
    target = goal_m_;
    if (std::abs(coarse.col - m.goal.col) <= 1) {
      if (approach_start_s_ < 0.0) approach_start_s_ = t_s;
      if (t_s - approach_start_s_ >= approach_s_ - 1e-9) cmd.end = Outcome::kGoalAdjacent;
    }
  } else if (info.kind == CellKind::kBoundary) {
    // drifted into the restricted border: back toward the free columns.
    cmd.action = GuidanceAction::kRecover;
    const int inward = coarse.col < m.coarse.cols / 2 ? m.spec.maze.border_cols : m.coarse.cols - 1 - m.spec.maze.border_cols;
    target = m.coarse.Centre({inward, coarse.row});
  } else if (info.kind == CellKind::kObstacle) {
    // inside an obstacle cell without touching it: hold the heading until the boat is out.
    cmd.action = GuidanceAction::kHold;
    cmd.heading_rad = sensed.yaw_rad;
    return cmd;
  } else {
    const State now = Observed();
    const Action a = Move(now);
    cmd.action = GuidanceActionOf(a);
    target = LookAhead(p, now, a, t_s);
  }
  if (last_side_ == 0) last_side_ = SideOf(sensed.yaw_rad);
  const double bearing = std::atan2(target.y - p.y, target.x - p.x);
  cmd.heading_rad = NoGoProjection(bearing, upwind_rad_, no_go_rad_, last_side_);
  if (info.kind == CellKind::kFree) cmd.heading_rad = AvoidingHeading(p, bearing);
  // the helm bears away after a tack only where that heading is clear for twice the lookout.
  const double lower = WrapAngle(cmd.heading_rad + SideOf(cmd.heading_rad) * bear_away_rad_);
  if (Blocked(p, lower, 2.0 * lookout_m_)) cmd.bear_away_max_rad = 0.0;
  const int side = SideOf(cmd.heading_rad);
  if (side != last_side_) {
    ++stats_.tacks;
    last_side_ = side;
  }
  return cmd;
}

bool StepToNextDecision(Episode& e, const PolicyExecutor& executor, State* decided) {
  long made = 0;
  while (!e.done()) {
    if (e.ControlDue()) {
      e.SenseAhead();
      if (made > 0 && e.sensed().valid) {
        const State next = executor.NextState(e.sensed());
        if (!(next == *decided)) {
          *decided = next;
          return true;
        }
      }
    }
    e.Step();
    ++made;
  }
  if (executor.started()) *decided = executor.state();
  return false;
}

}  // namespace tacksim
