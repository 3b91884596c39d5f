// training the paper's policy: 500 Q-learning episodes per scenario (the paper reports 2.5 hours
// a scenario on an i7-6700HQ).

#include <benchmark/benchmark.h>

#include "policy/qlearning.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

void BM_Train500(benchmark::State& state, const char* scene_file) {
  const Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/" + scene_file);
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  for (auto _ : state) {
    Policy p = Train(maze, s.policy);
    benchmark::DoNotOptimize(p.coarse.at({5, 5}, 0, Action::kLeft));
  }
  state.counters["episodes"] = s.policy.episodes;
}
BENCHMARK_CAPTURE(BM_Train500, scenario1_open, "scenario1_open.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Train500, scenario2_coarse, "scenario2_coarse.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Train500, scenario3_c2f, "scenario3_c2f.yaml")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tacksim

BENCHMARK_MAIN();
