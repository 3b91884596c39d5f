// tacksim replay: the sim from a real log's start, driven by its recorded commands, compared.

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/plot.h"
#include "sim2real/replay.h"
#include "tacksim_version.h"

namespace tacksim {
namespace {

struct ReplayArgs {
  std::string real, scene, policy, out;
  std::string commands;
  double commands_offset_s = 0.0;
  uint64_t seed = 0;
  std::vector<std::string> sets;
  CaptureFlags capture;
  bool plot = true;
};

int RunReplayCmd(const ReplayArgs& a) {
  // one scene, with its --set, for the replay, the log's capture and the comparison alike.
  const Scene scene = LoadSceneWithSets(a.scene, a.sets);
  ReplayOptions o;
  o.compare = a.capture.Options(&scene);
  o.commands = a.commands;
  o.commands_offset_s = a.commands_offset_s;
  o.policy = a.policy;
  o.seed = a.seed;
  o.version = TACKSIM_VERSION;
  const ReplayResult r = ReplayToDir(a.real, scene, o, a.out);
  if (a.plot) DrawComparison(a.out, r.sim_trajectory, &scene);
  std::fprintf(stderr, "%s\n", r.line.c_str());
  std::printf("%s/sim/trajectory.csv\n%s/report.json\n", a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

Command AddReplayCommand(CLI::App& app) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* rp =
      app.add_subcommand("replay", "the sim from a real log's start, driven by its recorded commands, then compared");
  rp->add_option("real", a->real, "the real log; a plain CSV may carry its own rudder and sheet (or sail) columns")
      ->required();
  rp->add_option("--scene", a->scene, "scene YAML: the pool, wind and boat to replay in")->required();
  rp->add_option("--policy", a->policy, "Q-table for the closed loop when the log has no commands");
  rp->add_option("--seed", a->seed, "seed of the sim's gusts and sensor noise")->capture_default_str();
  rp->add_option("--commands", a->commands,
                 "CSV of t, rudder, sheet (or sail) in radians on the log's clock, for a Motive or Vicon log");
  rp->add_option("--commands-offset-s", a->commands_offset_s, "added to the commands' times")->capture_default_str();
  AddCaptureOptions(rp, &a->capture);
  AddSetOption(rp, &a->sets);
  rp->add_flag("!--no-plot", a->plot, "leave out the pictures");
  rp->add_option("--out", a->out, "output directory (sim/, report.json, pictures)")->required();
  return {rp, [a](const MpiContext&) { return RunReplayCmd(*a); }};
}

}  // namespace tacksim
