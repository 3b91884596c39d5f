#include "batch/fleet_runs.h"

#include <memory>
#include <mutex>

#include "base/format.h"
#include "base/parallel.h"
#include "batch/stats.h"

namespace tacksim {

std::vector<std::vector<FleetBoatResult>> RunFleetSeeds(const Scene& scene, uint64_t first_seed, int seeds, int jobs,
                                                        const std::function<void(long done)>& progress) {
  return RunFleetSeeds(scene, FleetPolicies(scene), first_seed, seeds, jobs, progress);
}

std::vector<std::vector<FleetBoatResult>> RunFleetSeeds(const Scene& scene,
                                                        const std::vector<std::shared_ptr<const Policy>>& policies,
                                                        uint64_t first_seed, int seeds, int jobs,
                                                        const std::function<void(long done)>& progress,
                                                        const std::vector<Episode::ActuatorSource>& sources,
                                                        int keep_trajectories) {
  std::vector<std::vector<FleetBoatResult>> out(static_cast<size_t>(seeds));
  std::vector<bool> finished(out.size(), false);
  std::mutex m;
  size_t reported = 0;
  ParallelFor(out.size(), jobs, [&](size_t k) {
    std::vector<FleetBoatResult> r =
        RunFleet(scene, first_seed + k, policies, sources, static_cast<long>(k) < keep_trajectories);
    std::lock_guard<std::mutex> lock(m);
    out[k] = std::move(r);
    finished[k] = true;
    // progress in seed order: the runs finished so far without a gap
    while (reported < out.size() && finished[reported]) {
      ++reported;
      if (progress) progress(static_cast<long>(reported));
    }
  });
  return out;
}

std::string FleetRunsCsv(const std::vector<std::vector<FleetBoatResult>>& runs, uint64_t first_seed) {
  std::string s = "seed,boat,outcome,time_s,steps,min_clearance_m,path_length_m,struck_boat\n";
  for (size_t k = 0; k < runs.size(); ++k) {
    for (size_t b = 0; b < runs[k].size(); ++b) {
      const FleetBoatResult& r = runs[k][b];
      s += std::to_string(first_seed + k) + "," + std::to_string(b) + "," + OutcomeName(r.outcome) + "," + FormatDouble(r.time_s) +
           "," + std::to_string(r.steps) + "," + FormatDouble(r.min_clearance_m) + "," + FormatDouble(r.path_length_m) + "," +
           (r.struck_boat >= 0 ? std::to_string(r.struck_boat) : "") + "\n";
    }
  }
  return s;
}

std::string FleetSummaryCsv(const std::vector<std::vector<FleetBoatResult>>& runs) {
  std::string s = "boat,runs,goal_rate,goal_ci_lo,goal_ci_hi,collision_rate,collision_ci_lo,collision_ci_hi,"
                  "boat_contact_rate,boat_contact_ci_lo,boat_contact_ci_hi\n";
  const size_t boats = runs.empty() ? 0 : runs[0].size();
  const int n = static_cast<int>(runs.size());
  for (size_t b = 0; b < boats; ++b) {
    int goal = 0, collision = 0, contact = 0;
    for (const std::vector<FleetBoatResult>& r : runs) {
      goal += r[b].outcome == Outcome::kGoal;
      collision += r[b].outcome == Outcome::kCollision;
      contact += r[b].struck_boat >= 0;
    }
    s += std::to_string(b) + "," + std::to_string(n) + "," + ProportionCsv(Wilson(goal, n)) + ProportionCsv(Wilson(collision, n));
    std::string last = ProportionCsv(Wilson(contact, n));
    if (!last.empty() && last.back() == ',') last.pop_back();
    s += last + "\n";
  }
  return s;
}

}  // namespace tacksim
