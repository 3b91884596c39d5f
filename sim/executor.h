#pragma once
// the closed loop's top layer: a trained Q-table sails the boat. At the control rate the sensed
// position projects to a maze cell, the table's greedy action names the next cell, and the set
// heading is the bearing to that cell's centre, moved out of the no-go zone.

#include <functional>
#include <memory>

#include "policy/qlearning.h"
#include "sim/episode.h"
#include "sim/scene.h"

namespace tacksim {

/// The heading that sails toward `bearing_rad`: the bearing itself when it is at least `no_go_rad`
/// from `upwind_rad`, otherwise a close-hauled heading (upwind ± no-go). Which one: `tack_side`
/// (+1 port of the wind's axis, −1 starboard) when it is set, so that the boat stays on its tack
/// until the target leaves the no-go zone on the other side (the layline); otherwise the side
/// nearer the bearing.
double NoGoProjection(double bearing_rad, double upwind_rad, double no_go_rad, int tack_side = 0);

/// Whether a boat at `me` heading `my_yaw_rad` must keep clear of one at `other` heading
/// `other_yaw_rad`, by the right-of-way rules of sailing (World Sailing, Racing Rules of Sailing
/// 2021–2024, rules 10–13; COLREGs rule 12 alike): a boat tacking (its heading inside the no-go
/// zone past its middle) keeps clear; on opposite tacks the port-tack boat keeps clear (the wind over its port
/// side: heading starboard of the wind's axis); on the same tack a boat clear astern keeps clear
/// of one clear ahead (more than a hull length ahead along its heading), and when overlapped the
/// windward boat keeps clear. Both boats tacking each keep clear.
bool KeepsClearOf(Vec2 me, double my_yaw_rad, Vec2 other, double other_yaw_rad, double upwind_rad, double no_go_rad,
                  double hull_length_m);

/// The guidance action of a maze move.
GuidanceAction GuidanceActionOf(Action a);

struct ExecutorStats {
  int tacks = 0;             ///< turns of the set heading through the wind
  int fine_entries = 0;      ///< coarse → fine hand-overs
  double fine_time_s = 0.0;  ///< time spent in the fine stage
  int cell_changes = 0;
};

/// The maze state of a sailing boat: the cell its sensed position projects to, and the tack
/// counter as training counts it (a move up a row clears it, any other move is a tack step).
class MazeTracker {
 public:
  explicit MazeTracker(const Maze& maze) : maze_(&maze) {}
  /// The state the boat is in when next seen at `p` (the first sighting: counter 0).
  State Next(Vec2 p) const;
  /// Moves to Next(p); true when the state changed (or this is the first sighting).
  bool Update(Vec2 p);
  bool started() const { return started_; }
  const State& state() const { return state_; }

 private:
  const Maze* maze_;
  bool started_ = false;
  State state_;
};

class PolicyExecutor : public Guidance {
 public:
  /// Where the move at the present state comes from when not from the table (Python's maze
  /// action mode: the agent's move).
  using Chooser = std::function<Action(const State& s)>;

  /// Sails the greedy moves of `policy`. With a chooser the move at the present state is the
  /// chooser's, and the look-ahead goes on with the greedy moves of `policy` after it when
  /// `plan` is true (the agent's own table: tacksim run's way of sailing it), or stops at the
  /// first move when false (`policy` then gives only the maze).
  PolicyExecutor(std::shared_ptr<const Policy> policy, const Scene& scene, Chooser chooser = {},
                 bool plan = false);
  GuidanceCommand Update(const SensedPose& sensed, double t_s) override;

  const State& state() const { return tracker_.state(); }
  /// state() with the obstacle agents' feature the table reads (0 without agents).
  State observed() const { return Observed(); }
  /// Whether an Update has seen the boat yet (state() is its state from then on).
  bool started() const { return tracker_.started(); }
  /// The state the next Update at `sensed` will be in.
  State NextState(const SensedPose& sensed) const {
    return tracker_.Next({sensed.p_world.x(), sensed.p_world.y()});
  }
  const ExecutorStats& stats() const { return stats_; }
  /// The other boats this boat must keep clear of (KeepsClearOf, from where it was last sensed),
  /// kept clear of from the next Update as the obstacles are (lookout, clearance, look-ahead),
  /// each where its velocity takes it by the time the boat would be there; a boat with right of
  /// way over this one is left out (this boat stands on) unless it is within twice the tack
  /// clearance or slower than the tack's fill speed (rule 14: avoid contact if reasonably
  /// possible); a boat out of the water is left out.
  void SeeOtherBoats(const std::vector<BoatPlace>& others) override;

 private:
  /// Moves the tracker to `p`; true when its state changed (or this is the first sighting).
  bool Track(Vec2 p);
  Action Move(const State& s) const { return chooser_ ? chooser_(s) : policy_->Greedy(s); }
  /// The tracker's state with the nearest obstacle agent's feature as it was when the boat entered
  /// its cell (as the game's state holds it from the move's end), when the table has agents.
  State Observed() const;

  std::shared_ptr<const Policy> policy_;
  Chooser chooser_;
  bool plan_;
  /// The target the boat steers for from `p` in state `now` at `t_s`: the centre of the next cell
  /// of the greedy path, or of the farthest of the next `lookahead_` whose straight line from `p`
  /// crosses no obstacle cell, so that a staircase of tack and up moves is sailed as one
  /// close-hauled leg. With obstacle agents the path's moves are the game's (StepAt: the agents
  /// where their motion takes them), it ends before a move the game calls a collision, and its
  /// line keeps the clearance from every obstacle where it is now.
  Vec2 LookAhead(Vec2 p, const State& now, Action first, double t_s) const;

  /// +1 when a heading points port of the wind's axis (upwind + [0, π)), −1 starboard.
  int SideOf(double heading_rad) const;
  /// Distance (m) from `p` to the nearest obstacle footprint; +inf without obstacles. The other
  /// boats of a pool are where their velocity takes them in `ahead_s` seconds.
  double ObstacleDistance(Vec2 p, double ahead_s = 0.0) const;
  /// The same for the other boats alone.
  double BoatDistance(Vec2 p, double ahead_s) const;
  /// Seconds the boat takes to sail `distance_m` at its present speed (at least kSlowest).
  double TimeToSail(double distance_m) const;
  /// True when the leg from `p` on `heading_rad` comes within the clearance of an obstacle, meets
  /// a border cell or leaves the pool within `distance_m` (the lookout distance when negative).
  bool Blocked(Vec2 p, double heading_rad, double distance_m = -1.0) const;
  /// Leaves `*heading_rad` if its leg is clear, else turns it to the nearest clear heading (5°
  /// steps, up to 90°) outside the no-go zone on the same side; false when there is none.
  bool ClearHeading(Vec2 p, double* heading_rad) const;
  /// The heading toward `bearing_rad` with the tacking rules: out of the no-go zone, on the
  /// present tack unless the target is well past the far edge, no tack near an obstacle, and
  /// clear of obstacles and the border over the lookout.
  double AvoidingHeading(Vec2 p, double bearing_rad) const;

  double upwind_rad_, no_go_rad_, approach_s_;
  int lookahead_;
  double tack_margin_rad_, lookout_m_, bear_away_rad_, clearance_m_, tack_clearance_m_;
  double tack_s_, fill_speed_mps_;  ///< how long a tack may last (the helm's limit): a boat kept clear of is watched that far ahead
  static constexpr double kBoatLookStep = 0.25;  ///< s, the other boats' motion sampled this often
  std::vector<Footprint> footprints_;
  /// with obstacle agents in the table: the scene's obstacles, whose footprints follow them.
  std::vector<ObstacleParams> agents_;
  ObstacleParams hull_box_;        ///< the hull's footprint, for the other boats of a pool
  std::vector<Footprint> boats_;   ///< the other boats' hulls where SeeOtherBoats last put them
  std::vector<Vec2> boat_velocities_;  ///< and their velocities, m/s
  Vec2 last_p_{0.0, 0.0};
  double last_yaw_ = 0.0;
  double speed_mps_ = 0.0;  ///< the boat's speed over the last control tick, from sensed positions
  int feature_ = 0;  ///< the agents' feature, taken at each change of the tracker's state
  Vec2 goal_m_;
  MazeTracker tracker_;
  const State& state_ = tracker_.state();
  double last_t_ = 0.0;
  double approach_start_s_ = -1.0;
  int last_side_ = 0;
  ExecutorStats stats_;
};

/// Steps `e`, which `executor` guides, to the executor's next decision: the first control tick
/// at which it will be in another maze state than `*decided` (the state the last move was chosen
/// for), stopping before that tick's control runs so that the next move is the one it sails; or
/// to the end of the run. Returns true when it stopped at a decision, with `*decided` the new
/// state; otherwise `*decided` is the executor's present state (once it has seen the boat).
/// Python's maze action mode and tacksim serve's maze moves step this way.
bool StepToNextDecision(Episode& e, const PolicyExecutor& executor, State* decided);

}  // namespace tacksim
