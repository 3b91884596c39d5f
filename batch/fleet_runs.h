#pragma once
// many seeds of a pool of several boats (sim/fleet.h): a row per seed and boat, and each boat's
// rates with Wilson intervals. The rows are the same for any number of threads.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/fleet.h"
#include "sim/scene.h"

namespace tacksim {

/// RunFleet for seeds first_seed … first_seed + seeds − 1 on `jobs` threads (each boat's table
/// trained once); result[k] is seed first_seed + k's. `progress(done)` counts seeds, in order.
std::vector<std::vector<FleetBoatResult>> RunFleetSeeds(const Scene& scene, uint64_t first_seed, int seeds, int jobs,
                                                        const std::function<void(long done)>& progress = {});
/// The same with the boats' tables given (FleetPolicies' order: boat 0, then `scene.boats`), the
/// recorded boats' command sources (RunFleet's `sources`; each run starts from a copy), and the
/// trajectories kept of the first `keep_trajectories` seeds.
std::vector<std::vector<FleetBoatResult>> RunFleetSeeds(const Scene& scene,
                                                        const std::vector<std::shared_ptr<const Policy>>& policies,
                                                        uint64_t first_seed, int seeds, int jobs,
                                                        const std::function<void(long done)>& progress = {},
                                                        const std::vector<Episode::ActuatorSource>& sources = {},
                                                        int keep_trajectories = 0);

/// `seed,boat,outcome,time_s,steps,min_clearance_m,path_length_m,struck_boat` (struck_boat empty
/// when none), seeds in order, boats in order within a seed.
std::string FleetRunsCsv(const std::vector<std::vector<FleetBoatResult>>& runs, uint64_t first_seed);

/// `boat,runs,goal_rate,goal_ci_lo,goal_ci_hi,collision_rate,…,boat_contact_rate,…`: each boat's
/// goal and collision rates and the share of its runs that ended on another boat, Wilson 95%.
std::string FleetSummaryCsv(const std::vector<std::vector<FleetBoatResult>>& runs);

}  // namespace tacksim
