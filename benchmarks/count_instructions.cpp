// The work to count under callgrind (benchmarks/instructions.sh runs it): each phase is one
// function that callgrind collects on its own, so instruction counts of the episode and of the
// bare Bullet steps it contains come from one run, and the machine's load does not move them.
//
//   count_instructions hold         a 60 s heading hold, walls off, seed 0 (14,400 steps), then
//                                   as many bare steps of one free body in a plain Bullet world
//   count_instructions closed-loop  scenario 3 sailed by its trained table, seeds 0..9, as a
//                                   batch sails them (one shared scene model, logging off)
//   count_instructions closed-loop KEY=VALUE...   the same with scene overrides (physics.preset=fast)
//
// Run directly it prints what it did (steps, simulated seconds) and no counts.

#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "batch/runs.h"
#include "benchmarks/bare_world.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {

// the phases callgrind collects (benchmarks/instructions.sh names them): kept out of line.
__attribute__((noinline)) void CountBareSteps(BareWorld* w, long steps) {
  for (long i = 0; i < steps; ++i) w->Step();
}

__attribute__((noinline)) long CountHoldEpisode(const Scene& s) {
  Episode e(s, 0, std::make_unique<HoldHeading>(s.start.heading_rad));
  e.Run();
  return e.steps();
}

__attribute__((noinline)) void CountClosedLoopEpisodes(const std::shared_ptr<const SceneModel>& model,
                                                       const std::shared_ptr<const Policy>& policy, long* steps,
                                                       double* sim_s, long* free_steps) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    auto executor = std::make_unique<PolicyExecutor>(policy, model->scene);
    Episode e(model, seed, std::move(executor));
    e.set_logging(false);
    e.Run();
    *steps += e.steps();
    *sim_s += e.time_s();
    *free_steps += e.free_steps_taken();
  }
}

}  // namespace tacksim

int main(int argc, char** argv) {
  using namespace tacksim;
  const std::string scenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";
  const char* mode = argc >= 2 ? argv[1] : "";
  std::vector<SceneOverride> sets;
  for (int i = 2; i < argc; ++i) sets.push_back(ParseOverride(argv[i]));
  if (std::strcmp(mode, "hold") == 0 && sets.empty()) {
    Scene s = LoadScene(scenes + "/testbed.yaml", {ParseOverride("pool.walls=false")});
    s.episode.timeout_s = 60.0;
    s.start.heading_rad = 45.0 * kDegToRad;
    const long steps = CountHoldEpisode(s);
    BareWorld w;
    CountBareSteps(&w, steps);
    std::printf("hold: %ld steps, then %ld bare steps\n", steps, steps);
    return 0;
  }
  if (std::strcmp(mode, "closed-loop") == 0) {
    const Scene s = LoadScene(scenes + "/scenario3_c2f.yaml", sets);
    const auto policy = std::make_shared<const Policy>(Train(BuildMaze(MazeSpecFromScene(s)), s.policy));
    const auto model = MakeSceneModel(s);
    long steps = 0, free_steps = 0;
    double sim_s = 0.0;
    CountClosedLoopEpisodes(model, policy, &steps, &sim_s, &free_steps);
    std::printf("closed-loop: 10 seeds, %ld steps, %.3f s simulated, %ld free steps\n", steps, sim_s, free_steps);
    return 0;
  }
  std::fprintf(stderr, "usage: count_instructions hold|closed-loop (under benchmarks/instructions.sh)\n");
  return 2;
}
