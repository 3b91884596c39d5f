// tacksim plot: pictures from tacksim's outputs, drawn by the plotting script.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "cli/commands.h"
#include "cli/plot.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

struct PlotArgs {
  std::string kind, scene, metric, title, out;
  std::vector<std::string> inputs, labels;
  std::optional<double> vmin, vmax;
};

int RunPlotCmd(const PlotArgs& a) {
  // a missing input is bad input (exit 2); rates reads a batch's folder or its summary.json.
  for (const std::string& in : a.inputs)
    ReadTextFile(a.kind == "rates" && std::filesystem::is_directory(in) ? in + "/summary.json" : in);
  if ((a.vmin || a.vmax) && a.kind != "heatmap") throw InputError("--vmin/--vmax: for plot heatmap only");
  if (a.vmin && a.vmax && !(*a.vmin < *a.vmax))
    throw InputError("--vmin " + FormatDouble(*a.vmin) + " --vmax " + FormatDouble(*a.vmax) + ": needs vmin < vmax");
  std::vector<std::string> args{a.kind};
  args.insert(args.end(), a.inputs.begin(), a.inputs.end());
  if (!a.metric.empty()) args.insert(args.end(), {"--metric", a.metric});
  if (!a.title.empty()) args.insert(args.end(), {"--title", a.title});
  if (a.vmin) args.insert(args.end(), {"--vmin", FormatDouble(*a.vmin)});
  if (a.vmax) args.insert(args.end(), {"--vmax", FormatDouble(*a.vmax)});
  if (!a.labels.empty()) {
    args.push_back("--labels");
    args.insert(args.end(), a.labels.begin(), a.labels.end());
  }
  if (a.kind == "trajectories") {
    if (a.scene.empty()) throw InputError("plot trajectories: --scene is required (the pool to draw them on)");
    RunPlotOnPool(LoadScene(a.scene), args, a.out);
  } else {
    args.insert(args.end(), {"--out", a.out});
    RunPlot(args);
  }
  std::printf("%s\n", a.out.c_str());
  return 0;
}

}  // namespace

Command AddPlotCommand(CLI::App& app) {
  auto a = std::make_shared<PlotArgs>();
  CLI::App* pl = app.add_subcommand("plot", "draw a picture from tacksim's outputs (matplotlib)");
  pl->add_option("kind", a->kind,
                 "heatmap (sweep.csv), learning (train --log), polar (polar.csv), trajectories (trajectory.csv or "
                 "a log), rates (batch --out folders, side by side)")
      ->required()
      ->check(CLI::IsMember({"heatmap", "learning", "polar", "trajectories", "rates"}));
  pl->add_option("inputs", a->inputs, "input files (rates: batch folders or their summary.json)")->required();
  pl->add_option("--scene", a->scene, "scene YAML file (trajectories: the pool, obstacles and goal)");
  pl->add_option("--metric", a->metric, "heatmap: the sweep.csv column to colour (default goal_or_adjacent_rate)");
  pl->add_option("--label", a->labels, "trajectories, rates: a legend label per input, in order (repeatable)");
  pl->add_option("--vmin", a->vmin, "heatmap: the colour scale's low end (percent for a rate; default 0)")
      ->check(CLI::Range(-1e12, 1e12));
  pl->add_option("--vmax", a->vmax, "heatmap: the colour scale's high end (percent for a rate; default 100)")
      ->check(CLI::Range(-1e12, 1e12));
  pl->add_option("--title", a->title, "title of the picture");
  pl->add_option("--out", a->out, "PNG file to write")->required();
  return {pl, [a](const MpiContext&) { return RunPlotCmd(*a); }};
}

}  // namespace tacksim
