// tacksim batch, sweep and merge: many closed-loop episodes, on threads, on MPI ranks, or in
// shards that merge into the same files.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/progress.h"
#include "batch/batch.h"
#include "batch/sweep.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/plot.h"
#include "sim/scene_io.h"
#include "tacksim_version.h"

namespace tacksim {
namespace {

struct BatchArgs {
  std::string scene, policy, out, shard;
  int seeds = 0;
  uint64_t first_seed = 0;
  int jobs = 0;  ///< 0: one per hardware thread
  bool resume = false;
  int keep_trajectories = 0;
  std::vector<std::string> sets;
};

void SayBatch(const Scene& scene, const BatchOptions& o, const BatchResult& r, const MpiContext& mpi) {
  std::fprintf(stderr, "batch: %ld episodes in %.2f s (%.0f episodes/s, %d thread%s%s)%s\n", r.ran, r.wall_s,
               r.wall_s > 0 ? r.ran / r.wall_s : 0.0, o.jobs, o.jobs == 1 ? "" : "s",
               mpi.size > 1 ? (" per rank, " + std::to_string(mpi.size) + " ranks").c_str() : "",
               r.resumed ? (", " + std::to_string(r.resumed) + " resumed").c_str() : "");
  std::printf("%s: %d episodes, seeds %llu-%llu\n%s%s\n%s\n", scene.name.c_str(), r.stats.n,
              static_cast<unsigned long long>(o.first_seed + r.begin),
              static_cast<unsigned long long>(o.first_seed + r.end - 1), BatchTable(r.stats).c_str(),
              r.runs_path.c_str(), r.summary_path.c_str());
}

int RunBatchCmd(const BatchArgs& a, const MpiContext& mpi) {
  BatchOptions o;
  o.out = a.out;
  o.seeds = a.seeds;
  o.first_seed = a.first_seed;
  o.jobs = ResolveJobs(a.jobs);
  o.shard = ParseShard(a.shard);
  o.resume = a.resume;
  o.version = TACKSIM_VERSION;
  o.policy_file = a.policy;
  o.keep_trajectories = a.keep_trajectories;
  const Scene scene = LoadSceneWithSets(a.scene, a.sets);
  const auto [begin, end] = o.shard.Range(o.seeds);
  Progress progress(end - begin, "batch");
  BatchHooks hooks;
  hooks.training = [](const Scene& s) {
    std::fprintf(stderr, "no --policy: training the scene's policy (%d episodes, seed %d)\n", s.policy.episodes,
                 s.policy.seed);
  };
  hooks.progress = [&](long done, long) { progress.Tick(done); };
  const BatchResult r = RunBatch(scene, o, mpi, hooks);
  if (mpi.rank == 0) SayBatch(scene, o, r, mpi);
  return 0;
}

struct SweepArgs {
  std::string scene, policy, out;
  std::vector<std::string> sets;  ///< KEY=V1,V2,... each
  int seeds = 0;
  uint64_t first_seed = 0;
  int jobs = 0;
  bool plot = false;
};

// the keys with more than one value: a heatmap's two axes.
std::vector<std::string> SweptKeys(const std::vector<SweepAxis>& axes) {
  std::vector<std::string> swept;
  for (const SweepAxis& ax : axes)
    if (ax.values.size() > 1) swept.push_back(ax.key);
  return swept;
}

int RunSweepCmd(const SweepArgs& a) {
  if (a.sets.empty()) throw InputError("--set: at least one KEY=V1,V2,... to sweep");
  const OutputDir out_dir(a.out);
  SweepOptions o{a.seeds, a.first_seed, ResolveJobs(a.jobs), a.policy};
  std::vector<SweepAxis> axes;
  for (const std::string& s : a.sets) axes.push_back(ParseSweepAxis(s));
  const std::vector<std::vector<std::string>> combos = SweepCombinations(axes);
  if (a.plot && SweptKeys(axes).size() != 2)
    throw InputError("--plot: a heatmap needs exactly two keys with more than one value each");
  // every combination is loaded (and so checked) before any runs.
  std::vector<Scene> scenes;
  for (const auto& c : combos) {
    std::vector<SceneOverride> over;
    for (size_t i = 0; i < axes.size(); ++i) over.push_back(ParseOverride(axes[i].key + "=" + c[i]));
    scenes.push_back(LoadScene(a.scene, over));
  }
  Progress progress(static_cast<long>(combos.size()) * a.seeds, "sweep");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string csv = RunSweep(axes, combos, scenes, o, [&](long done, long) { progress.Tick(done); });
  const std::string csv_path = a.out + "/sweep.csv";
  WriteFileAtomically(csv_path, csv);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "sweep: %zu combinations x %d seeds in %.1f s\n", combos.size(), a.seeds, wall_s);
  std::printf("%s%s\n", csv.c_str(), csv_path.c_str());
  if (a.plot) {
    const std::vector<std::string> swept = SweptKeys(axes);
    const std::string png = a.out + "/sweep.png";
    RunPlot({"heatmap", csv_path, "--out", png, "--keys", swept[0] + "," + swept[1]});
    std::printf("%s\n", png.c_str());
  }
  return 0;
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
};

int RunMergeCmd(const MergeArgs& a) {
  BatchIdentity id;
  const BatchStats stats = MergeShards(a.dirs, a.out, &id);
  std::printf("%s: %d episodes from %zu shards\n%s%s/runs.csv\n%s/summary.json\n", id.scene_name.c_str(), stats.n,
              a.dirs.size(), BatchTable(stats).c_str(), a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

Command AddBatchCommand(CLI::App& app) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* b = app.add_subcommand("batch", "many closed-loop runs over consecutive seeds: rates with 95% intervals");
  b->add_option("scene", a->scene, "scene YAML file")->required();
  b->add_option("--seeds", a->seeds, "number of seeds (episodes)")->required();
  b->add_option("--first-seed", a->first_seed, "first seed")->capture_default_str();
  b->add_option("--jobs", a->jobs, "threads (0: one per hardware thread); results do not depend on it")
      ->capture_default_str();
  b->add_option("--policy", a->policy, "Q-table from tacksim train (default: train the scene's policy now)");
  b->add_option("--shard", a->shard, "run share K of N (K/N) for a scheduler's job array; tacksim merge joins them");
  b->add_flag("--resume", a->resume, "continue the batch in --out from its runs.csv, skipping finished seeds");
  b->add_option("--keep-trajectories", a->keep_trajectories,
                "keep the trajectory.csv of the batch's first N seeds in OUT/trajectories/seed_SEED.csv (for tacksim "
                "plot trajectories; at most 1000)");
  AddSetOption(b, &a->sets);
  b->add_option("--out", a->out, "output directory (batch.json, runs.csv, summary.json)")->required();
  return {b, [a](const MpiContext& mpi) { return RunBatchCmd(*a, mpi); }, true};
}

Command AddSweepCommand(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* w = app.add_subcommand("sweep", "batches over every combination of scene values");
  w->add_option("scene", a->scene, "scene YAML file")->required();
  w->add_option("--set", a->sets, "KEY.PATH=V1,V2,... to sweep (repeatable: the cartesian product)")->required();
  w->add_option("--seeds", a->seeds, "seeds per combination")->required();
  w->add_option("--first-seed", a->first_seed, "first seed")->capture_default_str();
  w->add_option("--jobs", a->jobs, "threads (0: one per hardware thread)")->capture_default_str();
  w->add_option("--policy", a->policy, "Q-table from tacksim train (default: train each combination's policy)");
  w->add_flag("--plot", a->plot, "also draw sweep.png, a heatmap (two swept keys)");
  w->add_option("--out", a->out, "output directory (sweep.csv, sweep.png)")->required();
  return {w, [a](const MpiContext&) { return RunSweepCmd(*a); }};
}

Command AddMergeCommand(CLI::App& app) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* m = app.add_subcommand("merge", "join the shards of a batch (tacksim batch --shard K/N) into one");
  m->add_option("dirs", a->dirs, "the shards' output directories")->required();
  m->add_option("--out", a->out, "output directory (batch.json, runs.csv, summary.json)")->required();
  return {m, [a](const MpiContext&) { return RunMergeCmd(*a); }};
}

}  // namespace tacksim
