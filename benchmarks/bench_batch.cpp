// batch throughput: closed-loop episodes of scenario 3 per second on 1 and 2 threads, measured in
// one run so that their ratio is fair (the issue asks for at least 1.8x on 2 cores). Peak memory
// of 100 against 10,000 episodes is measured on the command (BENCHMARKS.md).

#include <benchmark/benchmark.h>

#include <memory>
#include <numeric>

#include "batch/runs.h"
#include "batch/stats.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

void BM_BatchScenario3(benchmark::State& state) {
  const Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml");
  const auto policy = std::make_shared<const Policy>(Train(BuildMaze(MazeSpecFromScene(s)), s.policy));
  std::vector<int> seeds(40);
  std::iota(seeds.begin(), seeds.end(), 0);
  const int threads = static_cast<int>(state.range(0));
  long episodes = 0;
  for (auto _ : state) {
    RunSeeds(s, policy, 0, seeds, threads, [&](const RunRecord& r) { benchmark::DoNotOptimize(r.time_s); });
    episodes += static_cast<long>(seeds.size());
  }
  state.counters["episodes_per_s"] = benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchScenario3)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace tacksim

BENCHMARK_MAIN();
