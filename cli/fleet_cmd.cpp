// tacksim fleet: a pool of several boats (the scene's `boats:`), many seeds: each boat's run per
// seed (runs.csv) and each boat's rates (summary.csv).

#include <chrono>
#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/progress.h"
#include "batch/batch.h"
#include "batch/fleet_runs.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "sim2real/replay.h"

namespace tacksim {
namespace {

struct FleetArgs {
  std::string scene, out;
  int seeds = 0;
  uint64_t first_seed = 0;
  int jobs = 0;
  int keep_trajectories = 0;
  std::vector<std::string> sets;
};

int RunFleetCmd(const FleetArgs& a) {
  if (a.seeds < 1) throw InputError("--seeds: must be >= 1");
  if (a.keep_trajectories < 0 || a.keep_trajectories > kMaxKeptTrajectories)
    throw InputError("--keep-trajectories: must be in [0, " + std::to_string(kMaxKeptTrajectories) + "]");
  const Scene scene = LoadSceneWithSets(a.scene, a.sets);
  if (scene.boats.empty()) throw InputError(a.scene + ": boats: the scene has one boat (tacksim batch sails it)");
  std::vector<LogCommands> commands;  // the recorded boats' (read before anything is written)
  const std::vector<Episode::ActuatorSource> sources = RecordedBoatSources(scene, &commands);
  const std::vector<std::shared_ptr<const Policy>> policies = FleetPolicies(scene);
  const OutputDir out_dir(a.out);
  Progress progress(a.seeds, "fleet");
  const auto t0 = std::chrono::steady_clock::now();
  const auto runs = RunFleetSeeds(scene, policies, a.first_seed, a.seeds, ResolveJobs(a.jobs),
                                  [&](long done) { progress.Tick(done); }, sources, a.keep_trajectories);
  progress.Finish();
  const std::string summary = FleetSummaryCsv(runs);
  OutputSet files;
  files.Add(a.out + "/runs.csv", FleetRunsCsv(runs, a.first_seed));
  files.Add(a.out + "/summary.csv", summary);
  for (size_t k = 0; k < runs.size() && static_cast<int>(k) < a.keep_trajectories; ++k)
    for (size_t b = 0; b < runs[k].size(); ++b)
      files.Add(a.out + "/trajectories/seed_" + std::to_string(a.first_seed + k) + "_boat_" + std::to_string(b) + ".csv",
                runs[k][b].trajectory_csv);
  files.Commit();
  std::fprintf(stderr, "fleet: %zu boats x %d seeds in %.1f s\n", scene.boats.size() + 1, a.seeds,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::printf("%s%s/runs.csv\n%s/summary.csv\n", summary.c_str(), a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

Command AddFleetCommand(CLI::App& app) {
  auto a = std::make_shared<FleetArgs>();
  CLI::App* f = app.add_subcommand("fleet", "several boats in one pool (the scene's boats:), many seeds: each boat's outcome");
  f->add_option("scene", a->scene, "scene YAML file with a boats: list")->required();
  f->add_option("--seeds", a->seeds, "number of seeds (runs of the whole pool)")->required();
  f->add_option("--first-seed", a->first_seed, "first seed")->capture_default_str();
  f->add_option("--jobs", a->jobs, "threads (0: one per hardware thread); results do not depend on it")
      ->capture_default_str();
  f->add_option("--keep-trajectories", a->keep_trajectories,
                 "keep each boat's trajectory.csv of the first N seeds in OUT/trajectories/seed_SEED_boat_B.csv (for "
                 "tacksim plot trajectories; at most 1000)");
  AddSetOption(f, &a->sets);
  f->add_option("--out", a->out, "output directory (runs.csv: a row per seed and boat; summary.csv: each boat's rates)")
      ->required();
  return {f, [a](const MpiContext&) { return RunFleetCmd(*a); }};
}

}  // namespace tacksim
