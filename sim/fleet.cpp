#include "sim/fleet.h"

#include "base/error.h"
#include "sim/executor.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"

namespace tacksim {

std::vector<std::shared_ptr<const Policy>> FleetPolicies(const Scene& scene) {
  std::vector<std::shared_ptr<const Policy>> out;
  for (size_t i = 0; i <= scene.boats.size(); ++i) {
    const bool untrained = i > 0 && scene.boats[i - 1].controller != BoatController::kPolicy;
    out.push_back(untrained ? nullptr : LoadOrTrainPolicy(scene.AsBoat(i), ""));
  }
  return out;
}

std::vector<FleetBoatResult> RunFleet(const Scene& scene, uint64_t seed,
                                      const std::vector<std::shared_ptr<const Policy>>& policies,
                                      const std::vector<Episode::ActuatorSource>& sources, bool keep_trajectories) {
  const size_t n = scene.boats.size() + 1;
  std::vector<std::unique_ptr<Episode>> boats;
  for (size_t i = 0; i < n; ++i) {
    const Scene s = scene.AsBoat(i);
    std::unique_ptr<Guidance> g;
    if (i < policies.size() && policies[i]) {
      g = std::make_unique<PolicyExecutor>(policies[i], s);
    } else {
      g = std::make_unique<HoldHeading>(s.start.heading_rad);
    }
    boats.push_back(std::make_unique<Episode>(s, seed, std::move(g)));
    boats.back()->set_logging(keep_trajectories);
    if (i > 0 && scene.boats[i - 1].controller == BoatController::kRecorded) {
      if (i >= sources.size() || !sources[i])
        throw InputError("boats[" + std::to_string(i - 1) + "].controller: recorded: its commands (" + scene.boats[i - 1].commands +
                         ") are replayed by tacksim fleet only");
      boats.back()->set_actuator_source(sources[i]);
    }
    boats.back()->AddOtherBoats(n - 1);
  }
  std::vector<FleetBoatResult> out(n);
  std::vector<BoatPlace> places(n);
  std::vector<BoatPlace> others(n - 1);
  std::vector<bool> was_done(n);
  for (;;) {
    bool sailing = false;
    for (size_t i = 0; i < n; ++i) {
      const BoatState& st = boats[i]->state();
      places[i] = {st.p_world.head<2>(), st.v_world.head<2>(), st.yaw_rad, !boats[i]->done(), boats[i]->sail_wake()};
      sailing = sailing || !boats[i]->done();
    }
    if (!sailing) break;
    // each world gets the others where they are now (a step's lag, 1/240 s by default), then all
    // step: the order of the boats does not matter.
    for (size_t i = 0; i < n; ++i) {
      if (boats[i]->done()) continue;
      for (size_t j = 0, k = 0; j < n; ++j)
        if (j != i) others[k++] = places[j];
      boats[i]->PlaceOtherBoats(others);
    }
    for (size_t i = 0; i < n; ++i) {
      was_done[i] = boats[i]->done();
      if (!was_done[i]) boats[i]->Step();
    }
    // a contact between two boats, seen in either's world, ends both at this step.
    for (size_t i = 0; i < n; ++i) {
      const int s = boats[i]->struck_boat();
      if (was_done[i] || s < 0 || boats[i]->outcome() != Outcome::kCollision) continue;
      const size_t j = static_cast<size_t>(s) < i ? static_cast<size_t>(s) : static_cast<size_t>(s) + 1;
      out[i].struck_boat = static_cast<int>(j);
      if (!was_done[j]) {
        boats[j]->EndAs(Outcome::kCollision);
        if (boats[j]->outcome() == Outcome::kCollision && out[j].struck_boat < 0) out[j].struck_boat = static_cast<int>(i);
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const Episode& e = *boats[i];
    out[i].outcome = e.outcome();
    out[i].time_s = e.time_s();
    out[i].steps = e.steps();
    out[i].min_clearance_m = e.stats().min_clearance_m;
    out[i].path_length_m = e.stats().path_length_m;
    out[i].heading_rms_deg = e.stats().HeadingRms() * kRadToDeg;
    out[i].max_heel_deg = e.stats().max_abs_roll_rad * kRadToDeg;
    if (const auto* ex = dynamic_cast<const PolicyExecutor*>(&e.guidance())) {
      out[i].tacks = ex->stats().tacks;
      out[i].fine_entries = ex->stats().fine_entries;
      out[i].fine_time_s = ex->stats().fine_time_s;
    }
    if (e.outcome() == Outcome::kDiverged) out[i].diverged_reason = e.diverged_reason();
    if (keep_trajectories) out[i].trajectory_csv = TrajectoryCsv(e);
  }
  return out;
}

}  // namespace tacksim
