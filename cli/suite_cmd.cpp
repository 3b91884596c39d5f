// tacksim suite: every scene of a folder sailed by the executor alone and by each trained table,
// the same seeds each: suite.csv, suite.md (the tables), suite.png and each one's runs.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/progress.h"
#include "batch/suite.h"
#include "cli/commands.h"
#include "cli/plot.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

struct SuiteArgs {
  std::string dir, out, policies = "executor,coarse,c2f,moving";
  int seeds = 1000;
  uint64_t first_seed = 0;
  int jobs = 0;
  bool no_plot = false;
};

// the folder's scenes, by file name.
std::vector<std::string> SuiteFiles(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a directory (a folder of suite scenes)");
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".yaml") continue;
    // a FIFO or a device named .yaml is refused, not skipped: the suite would be another one
    if (!e.is_regular_file(ec)) throw InputError(e.path().string() + ": not a regular file (a suite scene)");
    files.push_back(e.path().string());
  }
  if (ec) throw InputError(dir + ": " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir + ": no .yaml scenes");
  return files;
}

int RunSuiteCmd(const SuiteArgs& a) {
  SuiteOptions o;
  o.seeds = a.seeds;
  o.first_seed = a.first_seed;
  o.jobs = ResolveJobs(a.jobs);
  o.policies = ParseSuitePolicies(a.policies);
  // the suite's scenes extend the scenes of the folder above; every scene is loaded (and so
  // checked) before any runs
  AddSceneSearchPath(fs::absolute(a.dir).lexically_normal().parent_path().string());
  std::vector<SuiteScene> scenes;
  for (const std::string& f : SuiteFiles(a.dir)) scenes.push_back(LoadSuiteScene(f));
  const OutputDir out_dir(a.out);
  std::error_code ec;  // refused before the runs, not after them
  if (fs::exists(fs::symlink_status(a.out + "/runs", ec)) && !fs::is_directory(fs::symlink_status(a.out + "/runs", ec)))
    throw InputError(a.out + "/runs: exists and is not a directory (the suite's runs go there)");
  Progress progress(static_cast<long>(scenes.size() * o.policies.size()) * o.seeds, "suite");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SuiteCell> cells = RunSuite(scenes, o, [&](long done, long) { progress.Tick(done); });
  progress.Finish();
  // the tables, and each scene and policy's runs as tacksim batch writes them (for analyses of
  // one's own), all or nothing
  const std::string csv = a.out + "/suite.csv", md = a.out + "/suite.md", table = SuiteMarkdown(cells, o);
  OutputSet files;
  files.Add(csv, SuiteCsv(cells));
  files.Add(md, table);
  for (const SuiteCell& c : cells)
    files.Add(a.out + "/runs/" + fs::path(c.file).stem().string() + "." + SuitePolicyName(c.policy) + ".csv", c.runs_csv);
  files.Commit();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "suite: %zu scenes x %zu policies x %d seeds in %.1f s\n", scenes.size(), o.policies.size(),
               o.seeds, wall_s);
  std::printf("%s%s\n%s\n", table.c_str(), csv.c_str(), md.c_str());
  if (!a.no_plot) {
    const std::string png = a.out + "/suite.png";
    RunPlot({"suite", csv, "--out", png});
    std::printf("%s\n", png.c_str());
  }
  return 0;
}

}  // namespace

Command AddSuiteCommand(CLI::App& app) {
  auto a = std::make_shared<SuiteArgs>();
  CLI::App* s = app.add_subcommand(
      "suite", "every scene of a folder sailed by the executor alone and by each trained table, the same seeds each");
  s->add_option("dir", a->dir,
                "folder of scene YAML files, run in file-name order (scenes/suite); they may extend the scenes of the "
                "folder above")
      ->required();
  s->add_option("--seeds", a->seeds, "seeds per scene and policy")->capture_default_str();
  s->add_option("--first-seed", a->first_seed, "first seed")->capture_default_str();
  s->add_option("--jobs", a->jobs, "threads (0: one per hardware thread); results do not depend on it")
      ->capture_default_str();
  s->add_option("--policies", a->policies,
                "which, comma-separated: executor (an untrained table: the executor's geometry alone), coarse "
                "(the coarse maze's table, trained), c2f (the coarse-to-fine table, trained), moving (the table that "
                "sees obstacle agents move, trained 100,000 episodes)")
      ->capture_default_str();
  s->add_flag("--no-plot", a->no_plot, "leave out suite.png (it needs matplotlib)");
  s->add_option("--out", a->out, "output directory (suite.csv, suite.md, suite.png, runs/SCENE.POLICY.csv)")->required();
  return {s, [a](const MpiContext&) { return RunSuiteCmd(*a); }};
}

}  // namespace tacksim
