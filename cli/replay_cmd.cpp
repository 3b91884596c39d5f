// tacksim replay: the sim from a real log's start, driven by its recorded commands, compared.

#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/files.h"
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
  bool plot = true, stop_at_contact = false, window_trajectories = false;
  double window_s = 0.0, fit_span_s = 0.0;
  int jobs = 0;
};

int RunReplayCmd(const ReplayArgs& a) {
  const OutputDir out_dir(a.out);
  // one scene, with its --set, for the replay, the log's capture and the comparison alike.
  const Scene scene = LoadSceneWithSets(a.scene, a.sets);
  ReplayOptions o;
  o.compare = a.capture.Options(&scene);
  o.commands = a.commands;
  o.commands_offset_s = a.commands_offset_s;
  o.policy = a.policy;
  o.seed = a.seed;
  o.version = TACKSIM_VERSION;
  o.stop_at_contact = a.stop_at_contact;
  RequireFinite("--fit-span-s", a.fit_span_s, false);
  if (a.fit_span_s < 0.0) throw InputError("--fit-span-s: must be >= 0 (0: 10 median sample intervals)");
  RequireFinite("--window-s", a.window_s, false);
  if (a.window_s < 0.0) throw InputError("--window-s: must be >= 0 (0: the whole log)");
  if (a.jobs < 0) throw InputError("--jobs: must be >= 0 (0: one per core)");
  o.fit_span_s = a.fit_span_s;
  o.window_s = a.window_s;
  o.window_trajectories = a.window_trajectories;
  o.jobs = a.jobs;
  const ReplayResult r = ReplayToDir(a.real, scene, o, a.out);
  const bool windows = o.window_s > 0.0;
  if (a.plot && !windows) DrawComparison(a.out, r.sim_trajectory, &scene);
  std::fprintf(stderr, "%s\n", r.line.c_str());
  if (windows) std::printf("%s/windows.csv\n%s/report.json\n", a.out.c_str(), a.out.c_str());
  else std::printf("%s/sim/trajectory.csv\n%s/report.json\n", a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

Command AddReplayCommand(CLI::App& app) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* rp =
      app.add_subcommand("replay", "the sim from a real log's start, driven by its recorded commands, then compared");
  rp->add_option("real", a->real, "the real log; a plain CSV may carry its own rudder and sheet columns (capture.rudder, capture.sheet)")
      ->required();
  rp->add_option("--scene", a->scene, "scene YAML: the pool, wind and boat to replay in")->required();
  rp->add_option("--policy", a->policy, "Q-table for the closed loop when the log has no commands");
  rp->add_option("--seed", a->seed, "seed of the sim's gusts and sensor noise")->capture_default_str();
  rp->add_option("--commands", a->commands,
                 "CSV of the commands (columns and mapping: the capture section; t, rudder, sheet by default) on the "
                 "log's clock, for a Motive or Vicon log");
  rp->add_option("--commands-offset-s", a->commands_offset_s, "added to the commands' times")->capture_default_str();
  rp->add_flag("--stop-at-contact", a->stop_at_contact,
               "end the replay at the first wall or obstacle contact (default: record it and go on)");
  rp->add_option("--fit-span-s", a->fit_span_s,
                 "the start state (position, heading, surge, sway, yaw rate) is a parabola fitted through this much "
                 "of the log (0: 10 median sample intervals)")
      ->capture_default_str();
  rp->add_option("--window-s", a->window_s,
                 "replay in consecutive windows of this length, each from the log's state at its start "
                 "(windows.csv; 0: the whole log)")
      ->capture_default_str();
  rp->add_option("--jobs", a->jobs, "threads for the windows (0: one per core)")->capture_default_str();
  rp->add_flag("--window-trajectories", a->window_trajectories, "write each window's sim track (windows/NNNN.csv)");
  a->capture.max_shift_s = 0.0;  // a replay runs on the log's own clock unless a search is asked for
  AddCaptureOptions(rp, &a->capture);
  AddSetOption(rp, &a->sets);
  AddNoPlotFlag(rp, &a->plot, "leave out the pictures");
  rp->add_option("--out", a->out, "output directory (sim/, report.json, pictures)")->required();
  return {rp, [a](const MpiContext&) { return RunReplayCmd(*a); }};
}

}  // namespace tacksim
