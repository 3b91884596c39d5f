// tacksim train: the paper's Q-learning on the scene's maze.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/plot.h"
#include "policy/qlearning.h"
#include "policy/table_file.h"
#include "sim/policy_bridge.h"

namespace tacksim {
namespace {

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
  // empty until the rates' window is full
  const auto rate = [](double v) { return std::isnan(v) ? std::string() : FormatDouble(v); };
  for (size_t i = 0; i < log.size(); ++i) {
    const EpisodeRecord& r = log[i];
    s += std::to_string(i) + "," + std::to_string(r.steps) + "," + MazeOutcomeName(r.outcome) + "," +
         FormatDouble(r.discounted_return) + "," + rate(r.collision_rate) + "," + rate(r.goal_rate) + "\n";
  }
  return s;
}

// one line on stderr: the scenario, the training's time and the greedy path's end.
void SayTrained(const Maze& maze, const PolicyParams& p, const GreedyPath& path, double ms) {
  const char* scenario = !maze.spec.movers.empty()    ? "moving obstacle agents (coarse-to-fine, the nearest agent in the state)"
                         : maze.spec.obstacles.empty() ? "scenario 1 (no obstacle)"
                         : maze.has_block              ? "scenario 3 (coarse-to-fine)"
                                                       : "scenario 2 (coarse only)";
  const double clearance = PathClearance(maze, path);
  std::fprintf(stderr, "%s: %d episodes in %.2f ms (seed %d); greedy path: %zu moves, ends %s", scenario, p.episodes,
               ms, p.seed, path.actions.size(), MazeOutcomeName(path.outcome));
  if (std::isfinite(clearance)) std::fprintf(stderr, ", passes %.3f m from the obstacle", clearance);
  std::fprintf(stderr, "\n");
}

int RunTrain(const TrainArgs& a) {
  Scene scene = LoadSceneWithSets(a.scene, a.sets);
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
  SayTrained(maze, scene.policy, path, ms);
  if (a.show) std::printf("%s", ShowPolicy(policy, path).c_str());
  std::printf("%s\n", a.out.c_str());
  if (a.plot) PlotBeside("learning", a.log);
  return 0;
}

}  // namespace

Command AddTrainCommand(CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* t = app.add_subcommand("train", "train the scene's Q-learning policy (the paper's maze game)");
  t->add_option("scene", a->scene, "scene YAML file (its policy: section and obstacle select the scenario)")->required();
  t->add_option("--episodes", a->episodes, "training episodes (default: the scene's policy.episodes)");
  t->add_option("--seed", a->seed, "training seed (default: the scene's policy.seed)");
  t->add_option("--out", a->out, "Q-table file to write (YAML)")->required();
  t->add_option("--log", a->log, "per-episode CSV: steps, outcome, return, rolling collision and goal rates");
  t->add_option("--export-csv", a->export_csv, "Q-values as CSV: stage,col,row,counter,action,q");
  t->add_flag("--show", a->show, "print the maze and the greedy path");
  t->add_flag("--plot", a->plot, "also draw the learning curve from --log (the same name, .png)");
  AddSetOption(t, &a->sets);
  return {t, [a](const MpiContext&) { return RunTrain(*a); }};
}

}  // namespace tacksim
