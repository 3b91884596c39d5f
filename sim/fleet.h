#pragma once
// several boats in one pool: each boat its own Episode (its own Bullet world, with the scene's
// wind, obstacles and seed), the other boats present in it as kinematic boxes of their hull's
// footprint, put each step where those boats are. A contact in any boat's world ends both boats'
// runs as `collision` at that step (the run ends at contact, so the boats' momentum exchange is
// not needed). See docs/physics.md, "Several boats".

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "policy/qlearning.h"
#include "sim/episode.h"
#include "sim/scene.h"

namespace tacksim {

/// How one boat's run ended.
struct FleetBoatResult {
  Outcome outcome = Outcome::kRunning;
  double time_s = 0.0;
  long steps = 0;
  double min_clearance_m = 0.0;  ///< from obstacles and the other boats' hulls
  double path_length_m = 0.0;
  int struck_boat = -1;          ///< the boat (index in the pool) it struck or was struck by, or -1
  double heading_rms_deg = 0.0, max_heel_deg = 0.0;
  int tacks = 0, fine_entries = 0;  ///< its executor's (0 for a boat that holds its heading)
  double fine_time_s = 0.0;
  std::string diverged_reason;
  std::string trajectory_csv;  ///< its trajectory.csv, when RunFleet was asked to keep it
};

/// Each boat's table: the scene's policy trained for that boat's start and goal (AsBoat), or none
/// for a boat that holds its heading or replays recorded commands.
std::vector<std::shared_ptr<const Policy>> FleetPolicies(const Scene& scene);

/// Sails every boat of `scene` (boat 0 its own, then `scene.boats`) in lock-step with seed
/// `seed`: before each physics step every boat's world gets the other boats where they are, then
/// every boat still sailing steps. A boat whose run has ended leaves the water. `sources[i]` drives
/// boat i's servos when its controller is `recorded` (sim2real's CommandPlayback of its commands
/// file: what reads logs lives above sim/); InputError naming the boat when one is missing. With
/// `keep_trajectories` each boat's trajectory.csv is kept in its result.
std::vector<FleetBoatResult> RunFleet(const Scene& scene, uint64_t seed,
                                      const std::vector<std::shared_ptr<const Policy>>& policies,
                                      const std::vector<Episode::ActuatorSource>& sources = {},
                                      bool keep_trajectories = false);

}  // namespace tacksim
