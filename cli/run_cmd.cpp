// tacksim run: the scene's trained policy sails the boat closed-loop through the PID.

#include <cmath>
#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "sim/executor.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"
#include "sim/pool_view.h"
#include "tacksim_version.h"

namespace tacksim {
namespace {

struct RunArgs {
  std::string scene, policy, out;
  uint64_t seed = 0;
  double duration_s = 0.0;  // 0: the scene's episode.timeout_s
  std::vector<std::string> sets;
  render::PictureOptions pictures;
};

void SayRun(const RunArgs& a, const Episode& e, const ExecutorStats& ex) {
  const double clearance = e.stats().min_clearance_m;
  std::fprintf(stderr, "run seed %llu: %s after %.2f s, %d tacks, %d fine entries, min clearance %s m\n",
               static_cast<unsigned long long>(a.seed), OutcomeName(e.outcome()), e.time_s(), ex.tacks,
               ex.fine_entries,
               std::isfinite(clearance) ? FormatDouble(std::round(clearance * 1000) / 1000).c_str() : "-");
}

int RunRun(const RunArgs& a) {
  const OutputDir out_dir(a.out);  // taken first: a second run into it is refused before either works
  Scene scene = LoadSceneWithSets(a.scene, a.sets);
  if (a.duration_s > 0.0 && a.duration_s < 1.0 / scene.physics.rate_hz)
    throw InputError("--duration-s " + FormatDouble(a.duration_s) + ": must be 0 (the scene's timeout) or at least one "
                     "physics step (" + FormatDouble(1.0 / scene.physics.rate_hz) + " s)");
  if (a.duration_s > 0.0) scene.episode.timeout_s = a.duration_s;
  const Maze maze = BuildMaze(MazeSpecFromScene(scene));
  // picture flags are checked (and the renderer made) before anything runs.
  std::unique_ptr<render::Recorder> recorder;
  if (a.pictures.any())
    recorder = std::make_unique<render::Recorder>(MakePoolView(scene, &maze), a.pictures, scene.physics.rate_hz,
                                                  scene.episode.timeout_s);
  if (a.policy.empty())
    std::fprintf(stderr, "no --policy: training the scene's policy (%d episodes, seed %d)\n", scene.policy.episodes,
                 scene.policy.seed);
  auto executor = std::make_unique<PolicyExecutor>(LoadOrTrainPolicy(scene, a.policy), scene);
  const PolicyExecutor* exec = executor.get();
  Episode e(scene, a.seed, std::move(executor));
  while (!e.done()) {
    if (recorder && recorder->Due(e.steps())) recorder->Add(FrameOf(e));
    e.Step();
  }
  nlohmann::ordered_json summary = EpisodeSummary(e, a.seed, TACKSIM_VERSION);
  summary["tacks"] = exec->stats().tacks;
  summary["fine_entries"] = exec->stats().fine_entries;
  summary["fine_time_s"] = exec->stats().fine_time_s;
  summary["policy"] = a.policy.empty() ? "trained on the fly" : a.policy;
  summary["maze_hash"] = maze.spec.Hash();
  OutputSet out;
  out.Add(a.out + "/trajectory.csv", TrajectoryCsv(e));
  out.Add(a.out + "/summary.json", summary.dump(2) + "\n");
  out.Commit();
  if (recorder) std::fprintf(stderr, "%s", recorder->Finish().c_str());
  SayRun(a, e, exec->stats());
  std::printf("%s/trajectory.csv\n%s/summary.json\n", a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

Command AddRunCommand(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* r = app.add_subcommand("run", "sail the scene's trained policy closed-loop through the PID");
  r->add_option("scene", a->scene, "scene YAML file")->required();
  r->add_option("--policy", a->policy, "Q-table from tacksim train (default: train the scene's policy now)");
  r->add_option("--seed", a->seed, "seed of gusts and sensor noise")->capture_default_str();
  r->add_option("--duration-s", a->duration_s, "end the run after this long, s (0: the scene's episode.timeout_s)")
      ->capture_default_str();
  AddSetOption(r, &a->sets);
  r->add_option("--out", a->out, "output directory (trajectory.csv, summary.json)")->required();
  AddPictureOptions(r, a->pictures, true);
  return {r, [a](const MpiContext&) { return RunRun(*a); }};
}

}  // namespace tacksim
