// the cost of the physics: a bare Bullet step of one body, one full tacksim step (all forces,
// sensors, control), and a 60 s heading-hold episode, with its real-time factor and its cost
// against the bare Bullet steps it contains, both measured in the same run.

#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <memory>

#include "benchmarks/bare_world.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

// the testbed's blowers and gusts, without walls so that 60 s of sailing never ends early.
Scene BenchScene(double timeout_s) {
  Scene s = LoadScene(kScenes + "/testbed.yaml", {ParseOverride("pool.walls=false")});
  s.episode.timeout_s = timeout_s;
  s.start.heading_rad = 45.0 * kDegToRad;
  return s;
}

double BareStepSeconds(int steps) {
  BareWorld w;
  for (int i = 0; i < 1000; ++i) w.Step();  // warm up
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) w.Step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
}

void BM_BareBulletStep(benchmark::State& state) {
  BareWorld w;
  for (auto _ : state) w.Step();
}
BENCHMARK(BM_BareBulletStep);

void BM_FullPhysicsStep(benchmark::State& state) {
  const Scene s = BenchScene(1e6);
  Episode e(s, 0, std::make_unique<HoldHeading>(45.0 * kDegToRad));
  for (int i = 0; i < 2400; ++i) e.Step();  // warm up past the start
  for (auto _ : state) e.Step();
  benchmark::DoNotOptimize(e.state().p_world.x());
}
BENCHMARK(BM_FullPhysicsStep);

void BM_HoldEpisode60s(benchmark::State& state) {
  const Scene s = BenchScene(60.0);
  long steps = 0;
  double episode_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Episode e(s, 0, std::make_unique<HoldHeading>(45.0 * kDegToRad));
    e.Run();
    episode_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    steps = e.steps();
    benchmark::DoNotOptimize(e.state().p_world.x());
  }
  // the same number of bare steps, timed in this run, for the ratio.
  const double bare_s = BareStepSeconds(static_cast<int>(steps)) * steps;
  const double per_episode_s = episode_s / state.iterations();
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["real_time_factor"] = 60.0 / per_episode_s;
  state.counters["x_bare_bullet"] = per_episode_s / bare_s;
  state.counters["bare_us_per_step"] = 1e6 * bare_s / steps;
}
BENCHMARK(BM_HoldEpisode60s)->Unit(benchmark::kMillisecond);

// scenario 3 sailed by its trained table, seed 0, from construction to outcome.
void ClosedLoop(benchmark::State& state, const std::vector<SceneOverride>& sets) {
  Scene s = LoadScene(kScenes + "/scenario3_c2f.yaml", sets);
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  const auto policy = std::make_shared<const Policy>(Train(maze, s.policy));
  double sim_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Episode e(s, 0, std::make_unique<PolicyExecutor>(policy, s));
    e.Run();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim_s += e.time_s();
  }
  state.counters["sim_s"] = sim_s / state.iterations();
  state.counters["real_time_factor"] = sim_s / wall_s;
}

// as shipped: the run ends at the goal.
void BM_ClosedLoopScenario3(benchmark::State& state) { ClosedLoop(state, {}); }
BENCHMARK(BM_ClosedLoopScenario3)->Unit(benchmark::kMillisecond);

// the fast preset (120 Hz physics; docs/physics.md, "The physics rate"), seed 0 to its outcome.
void BM_ClosedLoopScenario3Fast(benchmark::State& state) { ClosedLoop(state, {ParseOverride("physics.preset=fast")}); }
BENCHMARK(BM_ClosedLoopScenario3Fast)->Unit(benchmark::kMillisecond);

// the whole 120 s timeout: no walls, a goal too small to reach and an approach that never gives
// up, so the boat keeps sailing (and manoeuvring at the goal) until the clock runs out.
void BM_ClosedLoopEpisode120s(benchmark::State& state) {
  ClosedLoop(state, {ParseOverride("pool.walls=false"), ParseOverride("goal.radius_m=0.001"),
                     ParseOverride("episode.goal_approach_s=1000")});
}
BENCHMARK(BM_ClosedLoopEpisode120s)->Unit(benchmark::kMillisecond);

// what a new version of a scene costs (Python's reset(options={"overrides": ...}), each part
// alone: the overrides applied to the file as parsed, the model, the maze, an episode begun.
const std::vector<SceneOverride> kVersionOverrides = {ParseOverride("wind.blowers[*].speed_mps=3.0")};

void BM_SceneVersionOverrides(benchmark::State& state) {
  const SceneSource source(kScenes + "/testbed.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(source.With(kVersionOverrides));
}
BENCHMARK(BM_SceneVersionOverrides)->Unit(benchmark::kMicrosecond);

void BM_SceneVersionModel(benchmark::State& state) {
  const Scene s = SceneSource(kScenes + "/testbed.yaml").With(kVersionOverrides);
  for (auto _ : state) benchmark::DoNotOptimize(MakeSceneModel(s));
}
BENCHMARK(BM_SceneVersionModel)->Unit(benchmark::kMicrosecond);

void BM_SceneVersionMaze(benchmark::State& state) {
  const Scene s = SceneSource(kScenes + "/testbed.yaml").With(kVersionOverrides);
  for (auto _ : state) benchmark::DoNotOptimize(MakePolicy(BuildMaze(MazeSpecFromScene(s)), s.policy));
}
BENCHMARK(BM_SceneVersionMaze)->Unit(benchmark::kMicrosecond);

void BM_EpisodeBegun(benchmark::State& state) {
  const auto model = MakeSceneModel(SceneSource(kScenes + "/testbed.yaml").With(kVersionOverrides));
  for (auto _ : state) {
    Episode e(model, 0, std::make_unique<HoldHeading>(0.785));
    benchmark::DoNotOptimize(e.state());
  }
}
BENCHMARK(BM_EpisodeBegun)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tacksim

BENCHMARK_MAIN();
