// the cost of sim-to-real work on a log: reading and cleaning a 10 Hz log, replaying it whole,
// and replaying it in 5 s windows on 1 and 2 threads (the calibration's objective is the last).
// The log is the sim's own (scenario 3, 300 s, gusts off, walls off), written as a 10 Hz plain
// log with its commands, so that the benchmark needs no file outside the repository. The last
// benchmark is one objective evaluation of `tacksim fit` over the seven real logs in
// ../shared/real-logs (skipped when they are absent).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "base/files.h"
#include "sim/episode.h"
#include "sim/output.h"
#include "sim/scene_io.h"
#include "sim2real/replay.h"

namespace tacksim {
namespace {

const std::string kScene = std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml";

Scene BenchScene() {
  return LoadScene(kScene, {ParseOverride("pool.walls=false"), ParseOverride("wind.gusts.enabled=false")});
}

// a 300 s log at 10 Hz (every fourth row of the 40 Hz trajectory), written once.
const std::string& LogPath() {
  static const std::string path = [] {
    Scene s = BenchScene();
    s.episode.timeout_s = 300.0;
    s.start.heading_rad = 60.0 * kDegToRad;
    Episode e(s, 1, std::make_unique<HoldHeading>(s.start.heading_rad));
    e.Run();
    std::vector<TrajectoryRow> rows;
    for (size_t i = 0; i < e.trajectory().size(); i += 4) rows.push_back(e.trajectory()[i]);
    const std::string p = (std::filesystem::temp_directory_path() / "tacksim_bench_log.csv").string();
    WriteFileAtomically(p, TrajectoryCsv(rows));
    return p;
  }();
  return path;
}

void BM_LoadLog10Hz300s(benchmark::State& state) {
  ReplayOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(LoadLog(LogPath(), o));
}
BENCHMARK(BM_LoadLog10Hz300s)->Unit(benchmark::kMillisecond);

void BM_ReplayWindows5s(benchmark::State& state) {
  const Scene scene = BenchScene();
  ReplayOptions o;
  o.window_s = 5.0;
  o.jobs = static_cast<int>(state.range(0));
  const LoadedLog log = LoadLog(LogPath(), o);
  size_t n = 0;
  for (auto _ : state) n = ReplayWindows(log, scene, o).size();
  state.counters["windows"] = static_cast<double>(n);
}
BENCHMARK(BM_ReplayWindows5s)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// the seven real logs and the fitted lab scene with the gusts off, read as tacksim fit reads them
// for its 5 s windows; false (the benchmark skipped) when ../shared/real-logs is not here.
bool SevenLogs(benchmark::State& state, Scene* scene, ReplayOptions* o, std::vector<LoadedLog>* logs) {
  const std::filesystem::path dir = std::filesystem::path(TACKSIM_SOURCE_DIR) / ".." / "shared" / "real-logs";
  if (!std::filesystem::is_directory(dir)) {
    state.SkipWithError("../shared/real-logs is not here");
    return false;
  }
  *scene = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/lab2019_fitted.yaml");
  scene->wind.gusts.enabled = false;
  o->window_s = 5.0;
  o->compare.reading.capture = scene->capture;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".csv") logs->push_back(LoadLog(e.path().string(), *o));
  return true;
}

// one evaluation of the calibration's objective before the distribution terms: every 5 s window
// of the seven real logs, replayed in the fitted lab scene with the gusts off.
void BM_FitObjectiveSevenRealLogs(benchmark::State& state) {
  Scene scene;
  ReplayOptions o;
  std::vector<LoadedLog> logs;
  if (!SevenLogs(state, &scene, &o, &logs)) return;
  size_t n = 0;
  for (auto _ : state) {
    n = 0;
    for (const LoadedLog& log : logs)
      for (const WindowResult& w : ReplayWindows(log, scene, o)) n += w.status == "ok";
  }
  state.counters["logs"] = static_cast<double>(logs.size());
  state.counters["windows"] = static_cast<double>(n);
}
BENCHMARK(BM_FitObjectiveSevenRealLogs)->Unit(benchmark::kMillisecond)->UseRealTime();

// the whole evaluation of tacksim fit today: the 5 s windows (end point and shooting terms) and
// the 20 s windows with their tracks (the distribution terms' motion statistics).
void BM_FitObjectiveWithLongWindows(benchmark::State& state) {
  Scene scene;
  ReplayOptions o;
  std::vector<LoadedLog> logs;
  if (!SevenLogs(state, &scene, &o, &logs)) return;
  ReplayOptions long_o = o;
  long_o.window_s = 20.0;
  long_o.window_trajectories = true;
  size_t n = 0;
  for (auto _ : state) {
    n = 0;
    for (const LoadedLog& log : logs) {
      for (const WindowResult& w : ReplayWindows(log, scene, o)) n += w.status == "ok";
      for (const WindowResult& w : ReplayWindows(log, scene, long_o)) n += w.status == "ok";
    }
  }
  state.counters["windows"] = static_cast<double>(n);
}
BENCHMARK(BM_FitObjectiveWithLongWindows)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace tacksim

BENCHMARK_MAIN();
