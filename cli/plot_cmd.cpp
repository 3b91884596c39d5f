// tacksim plot: pictures from tacksim's outputs, drawn by the plotting script.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/temps.h"
#include "cli/commands.h"
#include "cli/drawn_track.h"
#include "cli/plot.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

struct PlotArgs {
  std::string kind, scene, metric, title, out;
  std::vector<std::string> inputs, labels;
  std::optional<double> vmin, vmax;
  std::string transform;
  bool raw = false;
};

int RunPlotCmd(const PlotArgs& a) {
  // a missing input is bad input (exit 2); rates reads a batch's folder or its summary.json.
  for (const std::string& in : a.inputs)
    ReadTextFile(a.kind == "rates" && std::filesystem::is_directory(in) ? in + "/summary.json" : in);
  if ((a.vmin || a.vmax) && a.kind != "heatmap") throw InputError("--vmin/--vmax: for plot heatmap only");
  if ((a.raw || !a.transform.empty()) && a.kind != "trajectories")
    throw InputError("--raw/--transform: for plot trajectories only");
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
    const Scene scene = LoadScene(a.scene);
    // a log is drawn as compare cleans it (unless --raw), from temporaries beside the picture:
    // its kept samples, and the samples removed, marked.
    std::vector<std::string> temps, removed;
    const auto temp_with = [&](const std::string& name, const std::string& text) {
      temps.push_back(WriteTempBeside(a.out, "." + name + ".csv", text));
      return temps.back();
    };
    try {
      for (size_t i = 0; i < a.inputs.size(); ++i) {
        const DrawnTrack d = ReadTrackToDraw(a.inputs[i], scene, a.transform, "", a.raw);
        if (!d.note.empty()) std::fprintf(stderr, "%s\n", d.note.c_str());
        // tacksim's own trajectory, or a log drawn as read (--raw): the file itself
        if (d.removed.empty() && (d.note.empty() || a.raw)) continue;
        std::string kept = "t,x,y,yaw\n", gone = "t,x,y\n";
        for (const auto& r : d.track.rows) kept += r[0] + "," + r[1] + "," + r[2] + "," + r[3] + "\n";
        for (const RemovedSample& r : d.removed)
          gone += FormatDouble(r.t_s) + "," + FormatDouble(r.p_m.x()) + "," + FormatDouble(r.p_m.y()) + "\n";
        args[1 + i] = temp_with("track" + std::to_string(i), kept);
        if (!d.removed.empty()) removed.push_back(temp_with("removed" + std::to_string(i), gone));
      }
      if (!removed.empty()) {
        args.push_back("--removed");
        args.insert(args.end(), removed.begin(), removed.end());
      }
      RunPlotOnPool(scene, args, a.out);
    } catch (...) {
      for (const std::string& t : temps) DiscardTemp(t);
      throw;
    }
    for (const std::string& t : temps) DiscardTemp(t);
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
                 "a log), rates (batch --out folders, side by side), suite (suite.csv)")
      ->required()
      ->check(CLI::IsMember({"heatmap", "learning", "polar", "trajectories", "rates", "suite"}));
  pl->add_option("inputs", a->inputs, "input files (rates: batch folders or their summary.json)")->required();
  pl->add_option("--scene", a->scene, "scene YAML file (trajectories: the pool, obstacles and goal)");
  pl->add_option("--metric", a->metric, "heatmap: the sweep.csv column to colour (default goal_or_adjacent_rate)");
  pl->add_option("--label", a->labels, "trajectories, rates: a legend label per input, in order (repeatable)");
  pl->add_option("--vmin", a->vmin, "heatmap: the colour scale's low end (percent for a rate; default 0)")
      ->check(CLI::Range(-1e12, 1e12));
  pl->add_option("--vmax", a->vmax, "heatmap: the colour scale's high end (percent for a rate; default 100)")
      ->check(CLI::Range(-1e12, 1e12));
  pl->add_option("--transform", a->transform,
                 "trajectories: a take's capture-to-pool YAML (the keys of a scene's capture: section; default the scene's)");
  pl->add_flag("--raw", a->raw,
               "trajectories: draw plain logs as read (by default a log is cleaned as compare cleans it, and the "
               "samples removed are marked)");
  pl->add_option("--title", a->title, "title of the picture");
  pl->add_option("--out", a->out, "PNG file to write")->required();
  return {pl, [a](const MpiContext&) { return RunPlotCmd(*a); }};
}

}  // namespace tacksim
