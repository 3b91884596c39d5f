// the tacksim command: one subcommand per job, each with its own --help. Bad input (file, flag,
// value) prints one line and exits 2; anything else that fails exits 1. Nothing is written
// until a run has finished, and then all-or-nothing.

#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/batch_cmd.h"
#include "cli/compare_cmd.h"
#include "cli/render_cmd.h"
#include "policy/qlearning.h"
#include "policy/table_file.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "sim/output.h"
#include "sim/polar.h"
#include "sim/scene_io.h"
#include "tacksim_version.h"

#ifdef TACKSIM_WITH_MPI
#include <mpi.h>
#endif

namespace tacksim {
namespace {

namespace fs = std::filesystem;

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

// `tacksim plot KIND DATA` into the PNG beside DATA (its extension replaced); prints the PNG's path.
void PlotBeside(const char* kind, const std::string& data) {
  const std::string png = fs::path(data).replace_extension(".png").string();
  RunPlot({kind, data, "--out", png});
  std::printf("%s\n", png.c_str());
}

void RequireFinite(const char* flag, double v, bool positive) {
  if (!std::isfinite(v) || (positive && !(v > 0.0)))
    throw InputError(std::string(flag) + ": must be " + (positive ? "a finite number > 0" : "finite"));
}

struct HoldArgs {
  std::string scene, out;
  double heading_deg = kInf;
  double duration_s = 20.0;
  uint64_t seed = 0;
  std::vector<std::string> sets;
};

int RunHold(const HoldArgs& a) {
  RequireFinite("--heading-deg", a.heading_deg, false);
  RequireFinite("--duration-s", a.duration_s, true);
  Scene scene = LoadScene(a.scene, ParseOverrides(a.sets));
  scene.episode.timeout_s = a.duration_s;
  const double heading = WrapAngle(a.heading_deg * kDegToRad);
  scene.start.heading_rad = heading;  // start on the held heading
  Episode e(scene, a.seed, std::make_unique<HoldHeading>(heading));
  e.Run();
  nlohmann::ordered_json summary = EpisodeSummary(e, a.seed, TACKSIM_VERSION);
  summary["heading_set_deg"] = a.heading_deg;
  OutputSet out;
  out.Add(a.out + "/trajectory.csv", TrajectoryCsv(e.trajectory()));
  out.Add(a.out + "/summary.json", summary.dump(2) + "\n");
  out.Commit();
  std::fprintf(stderr, "hold %.1f deg: %s after %.2f s, heading RMS %.2f deg after 5 s, path %.2f m\n",
               a.heading_deg, OutcomeName(e.outcome()), e.time_s(), e.stats().HeadingRms() * kRadToDeg,
               e.stats().path_length_m);
  std::printf("%s/trajectory.csv\n%s/summary.json\n", a.out.c_str(), a.out.c_str());
  return 0;
}

struct PolarArgs {
  std::string scene, out;
  bool plot = false;
  double wind_speed = 3.0;
  double step_deg = 10.0;
  double start_speed = 0.5;
  uint64_t seed = 0;
  std::vector<std::string> sets;
};

int RunPolarCmd(const PolarArgs& a) {
  RequireFinite("--wind-speed", a.wind_speed, true);
  RequireFinite("--step-deg", a.step_deg, true);
  if (a.step_deg > 180.0) throw InputError("--step-deg: must be <= 180");
  if (!(a.start_speed >= 0.0 && a.start_speed <= 5.0)) throw InputError("--start-speed: must be in [0, 5]");
  const Scene scene = LoadScene(a.scene, ParseOverrides(a.sets));
  PolarOptions o;
  o.wind_speed_mps = a.wind_speed;
  o.step_rad = a.step_deg * kDegToRad;
  o.seed = a.seed;
  o.start_speed_mps = a.start_speed;
  const std::vector<PolarPoint> pts = RunPolar(scene, o);
  OutputSet out;
  out.Add(a.out, PolarCsv(pts));
  out.Commit();
  double best = 0.0, best_twa = 0.0;
  for (const PolarPoint& p : pts) {
    if (p.speed_mps > best) best = p.speed_mps, best_twa = p.twa_rad * kRadToDeg;
  }
  std::fprintf(stderr, "polar in %.2f m/s wind: %zu headings, fastest %.2f m/s at %.0f deg true wind angle\n",
               a.wind_speed, pts.size(), best, best_twa);
  std::printf("%s\n", a.out.c_str());
  if (a.plot) PlotBeside("polar", a.out);
  return 0;
}

struct TrainArgs {
  std::string scene, out, log, export_csv;
  int episodes = -1;  // the scene's
  int seed = -1;      // the scene's
  bool show = false;
  bool plot = false;
  std::vector<std::string> sets;
};

std::string TrainLogCsv(const std::vector<EpisodeRecord>& log) {
  std::string s = "episode,steps,outcome,return,collision_rate,goal_rate\n";
  for (size_t i = 0; i < log.size(); ++i) {
    const EpisodeRecord& r = log[i];
    s += std::to_string(i) + "," + std::to_string(r.steps) + "," + MazeOutcomeName(r.outcome) + "," +
         FormatDouble(r.discounted_return) + "," + FormatDouble(r.collision_rate) + "," + FormatDouble(r.goal_rate) + "\n";
  }
  return s;
}

int RunTrain(const TrainArgs& a) {
  Scene scene = LoadScene(a.scene, ParseOverrides(a.sets));
  if (a.episodes == 0 || a.episodes < -1) throw InputError("--episodes: must be >= 1");
  if (a.seed < -1) throw InputError("--seed: must be >= 0");
  if (a.plot && a.log.empty()) throw InputError("--plot: needs --log (the learning curve is drawn from it)");
  if (a.episodes > 0) scene.policy.episodes = a.episodes;
  if (a.seed >= 0) scene.policy.seed = a.seed;
  const Maze maze = BuildMaze(MazeSpecFromScene(scene));
  std::vector<EpisodeRecord> log;
  const auto t0 = std::chrono::steady_clock::now();
  const Policy policy = Train(maze, scene.policy, &log);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const GreedyPath path = FollowGreedy(policy);

  OutputSet out;
  out.Add(a.out, PolicyToYaml(policy));
  if (!a.log.empty()) out.Add(a.log, TrainLogCsv(log));
  if (!a.export_csv.empty()) out.Add(a.export_csv, PolicyToCsv(policy));
  out.Commit();

  const char* scenario = maze.spec.obstacles.empty() ? "scenario 1 (no obstacle)"
                         : maze.has_block            ? "scenario 3 (coarse-to-fine)"
                                                     : "scenario 2 (coarse only)";
  const double clearance = PathClearance(maze, path);
  std::fprintf(stderr, "%s: %d episodes in %.2f ms (seed %d); greedy path: %zu moves, ends %s", scenario,
               scene.policy.episodes, ms, scene.policy.seed, path.actions.size(), MazeOutcomeName(path.outcome));
  if (std::isfinite(clearance)) std::fprintf(stderr, ", passes %.3f m from the obstacle", clearance);
  std::fprintf(stderr, "\n");
  if (a.show) std::printf("%s", ShowPolicy(policy, path).c_str());
  std::printf("%s\n", a.out.c_str());
  if (a.plot) PlotBeside("learning", a.log);
  return 0;
}

struct RunArgs {
  std::string scene, policy, out;
  uint64_t seed = 0;
  std::vector<std::string> sets;
  PictureArgs pictures;
};

void AddPictureOptions(CLI::App* c, PictureArgs& p, bool with_outputs) {
  if (with_outputs) {
    c->add_option("--video", p.video, "also write the run as a video (H.264 .mp4; MPEG-4 when H.264 is missing)");
    c->add_option("--frames", p.frames, "also write the run as PNG frames into this new directory");
  }
  c->add_option("--fps", p.fps, "frames per second of sim time (must divide physics.rate_hz)")->capture_default_str();
  c->add_option("--size", p.size, "image size WIDTHxHEIGHT")->capture_default_str();
  c->add_option("--camera", p.camera, "top (orthographic, like the motion capture) or oblique (perspective)")
      ->capture_default_str();
  c->add_option("--aa", p.aa, "anti-aliasing: draw at this many times the size and average down (1-4)")
      ->capture_default_str();
  c->add_flag("--no-grid", p.no_grid, "leave out the maze's cells");
}

// the options compare and replay share: how a log is read, brought into the pool frame and cleaned.
void AddCaptureOptions(CLI::App* app, CompareArgs* c) {
  app->add_option("--format", c->format, "auto, motive, vicon or plain")->capture_default_str();
  app->add_option("--transform", c->transform,
                  "capture-to-pool YAML (the keys of a scene's capture: section; default: the scene's)");
  app->add_option("--body", c->body, "the Motive rigid body or Vicon object to read, by name (default: the first)");
  app->add_option("--max-gap-s", c->max_gap_s, "fill occlusion gaps up to this by interpolation; longer ones split")
      ->capture_default_str();
  app->add_option("--max-speed-mps", c->max_speed_mps, "faster apparent motion is a tracking jump")->capture_default_str();
  app->add_option("--rate-hz", c->rate_hz, "the fixed rate both are resampled at")->capture_default_str();
  app->add_option("--max-shift-s", c->max_shift_s, "the time shift is searched within this")->capture_default_str();
}

int RunRun(const RunArgs& a) {
  const Scene scene = LoadScene(a.scene, ParseOverrides(a.sets));
  const Maze maze = BuildMaze(MazeSpecFromScene(scene));
  // picture flags are checked (and the renderer made) before anything runs.
  std::unique_ptr<RunRecorder> recorder;
  if (a.pictures.any()) recorder = std::make_unique<RunRecorder>(scene, &maze, a.pictures);
  std::shared_ptr<const Policy> policy;
  if (a.policy.empty()) {
    std::fprintf(stderr, "no --policy: training the scene's policy (%d episodes, seed %d)\n", scene.policy.episodes,
                 scene.policy.seed);
    policy = std::make_shared<const Policy>(Train(maze, scene.policy));
  } else {
    policy = std::make_shared<const Policy>(PolicyFromYaml(ReadTextFile(a.policy), a.policy, maze));
  }
  auto executor = std::make_unique<PolicyExecutor>(policy, scene);
  const PolicyExecutor* exec = executor.get();
  Episode e(scene, a.seed, std::move(executor));
  while (!e.done()) {
    if (recorder) recorder->BeforeStep(e);
    e.Step();
  }
  nlohmann::ordered_json summary = EpisodeSummary(e, a.seed, TACKSIM_VERSION);
  summary["tacks"] = exec->stats().tacks;
  summary["fine_entries"] = exec->stats().fine_entries;
  summary["fine_time_s"] = exec->stats().fine_time_s;
  summary["policy"] = a.policy.empty() ? "trained on the fly" : a.policy;
  summary["maze_hash"] = maze.spec.Hash();
  OutputSet out;
  out.Add(a.out + "/trajectory.csv", TrajectoryCsv(e.trajectory()));
  out.Add(a.out + "/summary.json", summary.dump(2) + "\n");
  out.Commit();
  if (recorder) std::fprintf(stderr, "%s", recorder->Finish().c_str());
  const double clearance = e.stats().min_clearance_m;
  std::fprintf(stderr, "run seed %llu: %s after %.2f s, %d tacks, %d fine entries, min clearance %s m\n",
               static_cast<unsigned long long>(a.seed), OutcomeName(e.outcome()), e.time_s(), exec->stats().tacks,
               exec->stats().fine_entries, std::isfinite(clearance) ? FormatDouble(std::round(clearance * 1000) / 1000).c_str() : "-");
  std::printf("%s/trajectory.csv\n%s/summary.json\n", a.out.c_str(), a.out.c_str());
  return 0;
}

struct PlotArgs {
  std::string kind, scene, metric, title, out;
  std::vector<std::string> inputs, labels;
};

int RunPlotCmd(const PlotArgs& a) {
  for (const std::string& in : a.inputs) ReadTextFile(in);  // a missing input is bad input (exit 2)
  std::vector<std::string> args{a.kind};
  args.insert(args.end(), a.inputs.begin(), a.inputs.end());
  if (!a.metric.empty()) args.insert(args.end(), {"--metric", a.metric});
  if (!a.title.empty()) args.insert(args.end(), {"--title", a.title});
  if (!a.labels.empty()) {
    args.push_back("--labels");
    args.insert(args.end(), a.labels.begin(), a.labels.end());
  }
  if (a.kind == "trajectories") {
    if (a.scene.empty()) throw InputError("plot trajectories: --scene is required (the pool to draw them on)");
    RunPlotOnPool(a.scene, args, a.out);
  } else {
    args.insert(args.end(), {"--out", a.out});
    RunPlot(args);
  }
  std::printf("%s\n", a.out.c_str());
  return 0;
}

int Main(int argc, char** argv, const MpiContext& mpi) {
  CLI::App app{"tacksim: an indoor autonomous-sailboat testbed on Bullet physics.\n"
               "Scenes are YAML files (see scenes/ and docs/); outputs are CSV and JSON, pictures PNG, videos MP4.\nEvery subcommand has --help; bad input exits 2 naming the file, line and key.",
               "tacksim"};
  app.set_version_flag("--version", std::string("tacksim ") + TACKSIM_VERSION);
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::simple);

  HoldArgs hold;
  CLI::App* h = app.add_subcommand("hold", "hold one heading with the PID and record the run");
  h->add_option("scene", hold.scene, "scene YAML file")->required();
  h->add_option("--heading-deg", hold.heading_deg, "heading to hold, degrees CCW from pool +x (90 = toward the blowers)")->required();
  h->add_option("--duration-s", hold.duration_s, "length of the run, s")->capture_default_str();
  h->add_option("--seed", hold.seed, "seed of gusts and sensor noise")->capture_default_str();
  h->add_option("--set", hold.sets, "override a scene value, KEY.PATH=VALUE (repeatable)");
  h->add_option("--out", hold.out, "output directory (trajectory.csv, summary.json)")->required();

  TrainArgs train;
  CLI::App* t = app.add_subcommand("train", "train the scene's Q-learning policy (the paper's maze game)");
  t->add_option("scene", train.scene, "scene YAML file (its policy: section and obstacle select the scenario)")->required();
  t->add_option("--episodes", train.episodes, "training episodes (default: the scene's policy.episodes)");
  t->add_option("--seed", train.seed, "training seed (default: the scene's policy.seed)");
  t->add_option("--out", train.out, "Q-table file to write (YAML)")->required();
  t->add_option("--log", train.log, "per-episode CSV: steps, outcome, return, rolling collision and goal rates");
  t->add_option("--export-csv", train.export_csv, "Q-values as CSV: stage,col,row,counter,action,q");
  t->add_flag("--show", train.show, "print the maze and the greedy path");
  t->add_flag("--plot", train.plot, "also draw the learning curve from --log (the same name, .png)");
  t->add_option("--set", train.sets, "override a scene value, KEY.PATH=VALUE (repeatable)");

  RunArgs run;
  CLI::App* r = app.add_subcommand("run", "sail the scene's trained policy closed-loop through the PID");
  r->add_option("scene", run.scene, "scene YAML file")->required();
  r->add_option("--policy", run.policy, "Q-table from tacksim train (default: train the scene's policy now)");
  r->add_option("--seed", run.seed, "seed of gusts and sensor noise")->capture_default_str();
  r->add_option("--set", run.sets, "override a scene value, KEY.PATH=VALUE (repeatable)");
  r->add_option("--out", run.out, "output directory (trajectory.csv, summary.json)")->required();
  AddPictureOptions(r, run.pictures, true);

  RenderArgs rend;
  CLI::App* rd = app.add_subcommand("render", "draw a recorded trajectory (from tacksim or any t,x,y,yaw CSV)");
  rd->add_option("trajectory", rend.trajectory, "trajectory CSV: t,x,y,yaw at least; other columns as tacksim writes them")
      ->required();
  rd->add_option("--scene", rend.scene, "scene YAML file: the pool to draw it in")->required();
  rd->add_option("--out", rend.out, "FILE.mp4 (video), FILE.png (one still with the whole trail) or a new DIR (PNG frames)")
      ->required();
  AddPictureOptions(rd, rend.pictures, false);

  PolarArgs polar;
  CLI::App* p = app.add_subcommand("polar", "steady speed against true wind angle in a uniform wind");
  p->add_option("scene", polar.scene, "scene YAML file (its boat and control; wind replaced)")->required();
  p->add_option("--wind-speed", polar.wind_speed, "uniform true wind speed, m/s")->capture_default_str();
  p->add_option("--step-deg", polar.step_deg, "true wind angle step, degrees")->capture_default_str();
  p->add_option("--start-speed", polar.start_speed, "surge speed each heading starts with, m/s")->capture_default_str();
  p->add_option("--seed", polar.seed, "seed of sensor noise")->capture_default_str();
  p->add_option("--set", polar.sets, "override a scene value, KEY.PATH=VALUE (repeatable)");
  p->add_option("--out", polar.out, "output CSV file")->required();
  p->add_flag("--plot", polar.plot, "also draw the polar diagram (the same name, .png)");

  BatchArgs batch;
  CLI::App* b = app.add_subcommand("batch", "many closed-loop runs over consecutive seeds: rates with 95% intervals");
  b->add_option("scene", batch.scene, "scene YAML file")->required();
  b->add_option("--seeds", batch.seeds, "number of seeds (episodes)")->required();
  b->add_option("--first-seed", batch.first_seed, "first seed")->capture_default_str();
  b->add_option("--jobs", batch.jobs, "threads (0: one per hardware thread); results do not depend on it")
      ->capture_default_str();
  b->add_option("--policy", batch.policy, "Q-table from tacksim train (default: train the scene's policy now)");
  b->add_option("--shard", batch.shard, "run share K of N (K/N) for a scheduler's job array; tacksim merge joins them");
  b->add_flag("--resume", batch.resume, "continue the batch in --out from its runs.csv, skipping finished seeds");
  b->add_option("--set", batch.sets, "override a scene value, KEY.PATH=VALUE (repeatable)");
  b->add_option("--out", batch.out, "output directory (batch.json, runs.csv, summary.json)")->required();

  SweepArgs sweep;
  CLI::App* w = app.add_subcommand("sweep", "batches over every combination of scene values");
  w->add_option("scene", sweep.scene, "scene YAML file")->required();
  w->add_option("--set", sweep.sets, "KEY.PATH=V1,V2,... to sweep (repeatable: the cartesian product)")->required();
  w->add_option("--seeds", sweep.seeds, "seeds per combination")->required();
  w->add_option("--first-seed", sweep.first_seed, "first seed")->capture_default_str();
  w->add_option("--jobs", sweep.jobs, "threads (0: one per hardware thread)")->capture_default_str();
  w->add_option("--policy", sweep.policy, "Q-table from tacksim train (default: train each combination's policy)");
  w->add_flag("--plot", sweep.plot, "also draw sweep.png, a heatmap (two swept keys)");
  w->add_option("--out", sweep.out, "output directory (sweep.csv, sweep.png)")->required();

  MergeArgs merge;
  CLI::App* m = app.add_subcommand("merge", "join the shards of a batch (tacksim batch --shard K/N) into one");
  m->add_option("dirs", merge.dirs, "the shards' output directories")->required();
  m->add_option("--out", merge.out, "output directory (batch.json, runs.csv, summary.json)")->required();

  PlotArgs plot;
  CLI::App* pl = app.add_subcommand("plot", "draw a picture from tacksim's outputs (matplotlib)");
  pl->add_option("kind", plot.kind, "heatmap (sweep.csv), learning (train --log), polar (polar.csv), trajectories")
      ->required()
      ->check(CLI::IsMember({"heatmap", "learning", "polar", "trajectories"}));
  pl->add_option("inputs", plot.inputs, "input files")->required();
  pl->add_option("--scene", plot.scene, "scene YAML file (trajectories: the pool, obstacles and goal)");
  pl->add_option("--metric", plot.metric, "heatmap: the sweep.csv column to colour (default goal_or_adjacent_rate)");
  pl->add_option("--label", plot.labels, "trajectories: a legend label per input, in order (repeatable)");
  pl->add_option("--title", plot.title, "title of the picture");
  pl->add_option("--out", plot.out, "PNG file to write")->required();

  CompareArgs cmp;
  CLI::App* cp = app.add_subcommand("compare", "a real motion-capture log against a simulated trajectory");
  cp->add_option("--real", cmp.real, "the real log: OptiTrack Motive or Vicon CSV export, or plain CSV with t,x,y,yaw")->required();
  cp->add_option("--sim", cmp.sim, "the simulated trajectory.csv (tacksim run)")->required();
  AddCaptureOptions(cp, &cmp);
  cp->add_option("--scene", cmp.scene,
                 "scene YAML: its capture: section (unless --transform), time-to-goal and clearance differences, "
                 "and the overlay picture");
  cp->add_flag("!--no-plot", cmp.plot, "leave out error.png and overlay.png");
  cp->add_option("--out", cmp.out, "output directory (report.json, real_aligned.csv, error.csv, pictures)")->required();

  ReplayArgs rep;
  CLI::App* rp = app.add_subcommand("replay", "the sim from a real log's start, driven by its recorded commands, then compared");
  rp->add_option("real", rep.real, "the real log; a plain CSV may carry its own rudder and sheet (or sail) columns")
      ->required();
  rp->add_option("--scene", rep.scene, "scene YAML: the pool, wind and boat to replay in")->required();
  rp->add_option("--policy", rep.policy, "Q-table for the closed loop when the log has no commands");
  rp->add_option("--seed", rep.seed, "seed of the sim's gusts and sensor noise")->capture_default_str();
  rp->add_option("--commands", rep.commands,
                 "CSV of t, rudder, sheet (or sail) in radians on the log's clock, for a Motive or Vicon log");
  rp->add_option("--commands-offset-s", rep.commands_offset_s, "added to the commands' times")->capture_default_str();
  AddCaptureOptions(rp, &rep.compare);
  rp->add_option("--set", rep.sets, "override a scene value, KEY.PATH=VALUE (repeatable)");
  rp->add_flag("!--no-plot", rep.compare.plot, "leave out the pictures");
  rp->add_option("--out", rep.compare.out, "output directory (sim/, report.json, pictures)")->required();

  ValidateArgs val;
  CLI::App* va = app.add_subcommand("validate", "a campaign: every real run of a manifest against its sim run");
  va->add_option("manifest", val.manifest, "manifest YAML: defaults {scene, format, transform, ...}, runs [{name, real, sim, ...}]")
      ->required();
  va->add_flag("!--no-plot", val.plot, "leave out the pictures");
  va->add_option("--out", val.out, "a new output directory (validation.csv, summary.json, campaign.png, runs/NAME/)")
      ->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string first = argc > 1 ? argv[1] : "";
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) known |= sub->get_name() == first;
    if (!first.empty() && first[0] != '-' && !known) {
      std::fprintf(stderr, "tacksim: unknown command '%s' (see tacksim --help)\n", first.c_str());
      return kExitBadInput;
    }
    std::fprintf(stderr, "tacksim: %s (see tacksim --help)\n", e.what());
    return kExitBadInput;
  }
  if (t->parsed()) return RunTrain(train);
  if (r->parsed()) return RunRun(run);
  if (h->parsed()) return RunHold(hold);
  if (p->parsed()) return RunPolarCmd(polar);
  if (b->parsed()) return RunBatchCmd(batch, mpi);
  if (mpi.rank != 0) return 0;  // only batch is split across ranks; the others run on rank 0
  if (w->parsed()) return RunSweepCmd(sweep);
  if (m->parsed()) return RunMergeCmd(merge);
  if (pl->parsed()) return RunPlotCmd(plot);
  if (rd->parsed()) return RunRenderCmd(rend);
  if (cp->parsed()) return RunCompareCmd(cmp);
  if (va->parsed()) return RunValidateCmd(val);
  if (rp->parsed()) return RunReplayCmd(rep);
  return kExitBadInput;
}

}  // namespace
}  // namespace tacksim

namespace tacksim {
namespace {

// errors end the whole MPI job, or the ranks still running would wait for the one that failed.
int Fail(const MpiContext& mpi, int code) {
#ifdef TACKSIM_WITH_MPI
  if (mpi.size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#else
  (void)mpi;
#endif
  return code;
}

}  // namespace
}  // namespace tacksim

int main(int argc, char** argv) {
  tacksim::MpiContext mpi;
#ifdef TACKSIM_WITH_MPI
  // under mpirun (or any launcher that sets the Open MPI or PMI environment) join the job;
  // a plain start stays a single process.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (launched) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi.size);
  }
#endif
  int code;
  try {
    code = tacksim::Main(argc, argv, mpi);
  } catch (const tacksim::PolicyFileError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    code = tacksim::Fail(mpi, tacksim::kExitBadInput);
  } catch (const tacksim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    code = tacksim::Fail(mpi, tacksim::kExitBadInput);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tacksim: %s\n", e.what());
    code = tacksim::Fail(mpi, tacksim::kExitFailure);
  }
#ifdef TACKSIM_WITH_MPI
  if (launched) MPI_Finalize();
#endif
  return code;
}
