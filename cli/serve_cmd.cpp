// tacksim serve: the pool behind a ZeroMQ socket, driven by a controller in its own process,
// in lock-step (request and reply) or in real time (live/, docs/live.md).

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <memory>

#include "base/angles.h"
#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/quantile.h"
#include "base/temps.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "live/server.h"
#include "sim/scene_io.h"
#include "tacksim_version.h"

namespace tacksim {
namespace {

struct ServeArgs {
  std::string scene, out, policy;
  bool lockstep = false, realtime = false;
  uint64_t seed = 0;
  std::vector<std::string> sets;
  double failsafe_rudder_deg = 0.0;
  std::string failsafe_sheet = "ease";
  live::ServeOptions serve;
};

int RunServe(const ServeArgs& a) {
  if (a.lockstep == a.realtime) throw InputError("serve: give --lockstep or --realtime");
  if (a.failsafe_sheet != "ease" && a.failsafe_sheet != "hold")
    throw InputError("--failsafe-sheet " + a.failsafe_sheet + ": expected ease or hold");
  // the endpoints are checked before anything is loaded or made.
  for (const std::string& e : {a.serve.bind, a.serve.commands_bind}) {
    if (e.empty()) continue;
    const std::string problem = live::EndpointProblem(e, a.serve.allow_remote);
    if (!problem.empty())
      throw InputError((e == a.serve.bind ? "--bind " : "--commands-bind ") + e + ": " + problem);
  }
  if (a.realtime && a.serve.commands_bind.empty()) live::CommandsEndpoint(a.serve.bind);
  std::unique_ptr<OutputDir> out_dir;
  if (!a.out.empty()) out_dir = std::make_unique<OutputDir>(a.out);
  const std::vector<SceneOverride> sets = ParseOverrides(a.sets);
  live::SessionOptions so;
  so.load = [path = a.scene, sets](const std::vector<SceneOverride>& more) {
    std::vector<SceneOverride> all = sets;
    all.insert(all.end(), more.begin(), more.end());
    return LoadScene(path, all);
  };
  so.seed = a.seed;
  so.policy_file = a.policy;
  so.out_dir = a.out;
  so.version = TACKSIM_VERSION;
  so.mode = a.lockstep ? "lockstep" : "realtime";
  live::Session session(so);
  session.set_failsafe({a.failsafe_rudder_deg * kDegToRad, a.failsafe_sheet == "ease"});

  live::ServeOptions o = a.serve;
  o.on_ready = [&a](const std::vector<std::string>& endpoints) {
    std::printf("%s", a.lockstep ? "lockstep" : "realtime");
    for (const std::string& e : endpoints) std::printf(" %s", e.c_str());
    std::printf("\n");
    std::fflush(stdout);
  };
  // the first SIGINT or SIGTERM ends the serving, and the session's files are written.
  std::atomic<bool> stop{false};
  SetStopFlag(&stop);
  struct Unset {
    ~Unset() { SetStopFlag(nullptr); }
  } unset;
  if (a.lockstep) {
    live::ServeLockstep(session, o, &stop);
    std::fprintf(stderr, "serve: %d episodes, %ld commands\n", session.episode_index() + 1,
                 session.commands_received());
  } else {
    const live::RealtimeStats st = live::ServeRealtime(session, o, &stop);
    std::fprintf(stderr,
                 "serve: %.1f s of sim in %.1f s of wall time, %ld frames, %ld commands, %ld "
                 "dropped, %ld fail-safes\n",
                 st.sim_s, st.wall_s, st.frames, st.commands, st.dropped, st.failsafes);
    if (!st.frame_gaps_s.empty())
      std::fprintf(stderr, "serve: frames published every %.3f ms (median), p99 %.3f ms, max %.3f ms\n",
                   1e3 * Median(st.frame_gaps_s), 1e3 * Quantile(st.frame_gaps_s, 0.99),
                   1e3 * *std::max_element(st.frame_gaps_s.begin(), st.frame_gaps_s.end()));
  }
  return 0;
}

}  // namespace

Command AddServeCommand(CLI::App& app) {
  auto a = std::make_shared<ServeArgs>();
  CLI::App* s = app.add_subcommand("serve",
                                   "serve the pool to a controller in another process over ZeroMQ, "
                                   "in lock-step or in real time");
  s->add_option("scene", a->scene, "scene YAML file")->required();
  s->add_flag("--lockstep", a->lockstep,
              "request and reply: reset, step for a duration, the state back (REP socket)");
  s->add_flag("--realtime", a->realtime,
              "paced by the wall clock: capture frames, events and status published (PUB), "
              "commands taken (PULL)");
  s->add_option("--bind", a->serve.bind,
                "the REP (lock-step) or PUB (real time) endpoint; a * port picks a free one")
      ->capture_default_str();
  s->add_option("--commands-bind", a->serve.commands_bind,
                "real time: the PULL endpoint commands come to (default: --bind's port + 1)");
  s->add_flag(
      "--allow-remote", a->serve.allow_remote,
      "bind an address other than loopback (any controller that reaches it can drive the boat)");
  s->add_option("--speed", a->serve.speed, "real time: sim seconds per wall second")
      ->capture_default_str();
  s->add_option("--silence-s", a->serve.silence_s,
                "real time: fail safe after this long without a boat command, s")
      ->capture_default_str();
  s->add_option("--failsafe-rudder-deg", a->failsafe_rudder_deg,
                "the fail-safe's rudder command, degrees")
      ->capture_default_str();
  s->add_option("--failsafe-sheet", a->failsafe_sheet,
                "the fail-safe's sheet: ease (out to the trim law's most) or hold")
      ->capture_default_str();
  s->add_option("--duration-s", a->serve.duration_s,
                "stop after this much wall time, s (0: when stopped, or in lock-step closed)")
      ->capture_default_str();
  s->add_option("--seed", a->seed, "the first episode's seed (a reset gives its own)")
      ->capture_default_str();
  s->add_option("--policy", a->policy,
                "maze control's Q-table (default: the scene's policy, trained at reset)");
  AddSetOption(s, &a->sets);
  s->add_option("--out", a->out,
                "output directory: each episode's trajectory.csv, summary.json, commands.csv");
  return {s, [a](const MpiContext&) { return RunServe(*a); }};
}

}  // namespace tacksim
