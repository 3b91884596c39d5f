// tacksim validate: a campaign of real runs, each compared with its sim run or replayed.

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/plot.h"
#include "sim2real/validate.h"
#include "tacksim_version.h"

namespace tacksim {
namespace {

struct ValidateArgs {
  std::string manifest, out;
  bool plot = true;
};

int RunValidateCmd(const ValidateArgs& a) {
  const Campaign c = LoadCampaign(a.manifest, TACKSIM_VERSION);
  CampaignHooks hooks;
  if (a.plot) {
    hooks.after_run = [](const std::string& dir, const CampaignRun& run) {
      DrawComparison(dir, run.sim.empty() ? dir + "/sim/trajectory.csv" : run.sim, run.scene.get());
    };
    hooks.before_commit = [](const std::string& dir) {
      RunPlot({"campaign", dir + "/validation.csv", "--out", dir + "/campaign.png"});
    };
  }
  const std::string table = RunCampaign(c, a.out, hooks);
  std::printf("%zu runs\n%s", c.runs.size(), table.c_str());
  std::printf("%s/validation.csv\n%s/summary.json\n", a.out.c_str(), a.out.c_str());
  if (a.plot) std::printf("%s/campaign.png\n", a.out.c_str());
  return 0;
}

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  CLI::App* va = app.add_subcommand("validate", "a campaign: every real run of a manifest against its sim run");
  va->add_option("manifest", a->manifest,
                 "manifest YAML: defaults {scene, format, transform, ...}, runs [{name, real, sim, ...}]: at most " +
                     std::to_string(kMaxCampaignRuns) + " runs, each name one folder name of at most " +
                     std::to_string(kMaxRunNameLength) + " characters (docs/sim-to-real.md)")
      ->required();
  AddNoPlotFlag(va, &a->plot, "leave out the pictures");
  va->add_option("--out", a->out, "a new output directory (validation.csv, summary.json, campaign.png, runs/NAME/)")
      ->required();
  return {va, [a](const MpiContext&) { return RunValidateCmd(*a); }};
}

}  // namespace tacksim
