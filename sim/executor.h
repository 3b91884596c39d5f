#pragma once
// the closed loop's top layer: a trained Q-table sails the boat. At the control rate the sensed
// position projects to a maze cell, the table's greedy action names the next cell, and the set
// heading is the bearing to that cell's centre, moved out of the no-go zone.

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

struct ExecutorStats {
  int tacks = 0;             ///< turns of the set heading through the wind
  int fine_entries = 0;      ///< coarse → fine hand-overs
  double fine_time_s = 0.0;  ///< time spent in the fine stage
  int cell_changes = 0;
};

class PolicyExecutor : public Guidance {
 public:
  PolicyExecutor(std::shared_ptr<const Policy> policy, const Scene& scene);
  GuidanceCommand Update(const SensedPose& sensed, double t_s) override;

  const State& state() const { return state_; }
  const ExecutorStats& stats() const { return stats_; }

 private:
  void Track(Vec2 p);

  std::shared_ptr<const Policy> policy_;
  double upwind_rad_, no_go_rad_, approach_s_;
  Vec2 goal_m_;
  bool started_ = false;
  State state_;
  double last_t_ = 0.0;
  double approach_start_s_ = -1.0;
  int last_side_ = 0;
  ExecutorStats stats_;
};

}  // namespace tacksim
