// tacksim fit: scene and boat parameters fitted to real logs (sim2real/fit.h).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/progress.h"
#include "base/suggest.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/plot.h"
#include "sim2real/fit.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

struct FitArgs {
  std::vector<std::string> logs, params, sets, weights;
  std::string scene, out, fitted;
  double window_s = 5.0, budget_s = 300.0, stats_window_s = 20.0, distance_weight = -1.0, shoot_s = 2.0;
  int max_evals = 200, cv_max_evals = 0, jobs = 0, profile_points = 5;
  uint64_t seed = 0;
  bool gusts = false, no_cv = false, plot = true, no_offsets = false;
};

int RunFitCmd(const FitArgs& a) {
  FitOptions o;
  o.logs = a.logs;
  o.scene = a.scene;
  o.sets = ParseOverrides(a.sets);
  for (const std::string& p : a.params) o.params.push_back(ParseFitParameter(p));
  RequireFinite("--window-s", a.window_s, true);
  for (const std::string& w : a.weights) {
    const size_t eq = w.find('=');
    const std::string term = w.substr(0, eq);
    bool known = false;
    std::vector<std::string> names;
    for (const FitTerm& t : FitTerms()) known |= term == t.name, names.push_back(t.name);
    double v = 0.0;
    if (eq == std::string::npos || !known) {
      const std::string near = ClosestMatch(term, names);
      throw InputError("--weight " + w + ": expected TERM=WEIGHT with a term of the objective" +
                       (near.empty() ? std::string(" (tacksim fit --help lists them)") : " (did you mean " + near + "?)"));
    }
    if (!ParseDecimal(w.substr(eq + 1), &v) || v < 0.0 || v > 100.0)
      throw InputError("--weight " + w + ": the weight must be a number in [0, 100]");
    if (o.weights.count(term)) throw InputError("--weight " + term + ": given twice");
    o.weights[term] = v;
  }
  if (a.distance_weight >= 0.0) {
    if (o.weights.count("distance")) throw InputError("--distance-weight: --weight distance=W says it already");
    o.weights["distance"] = a.distance_weight;
  }
  o.replay.shoot_s = a.shoot_s;
  o.replay.compare.reading.cleaning.offsets = !a.no_offsets;
  o.replay.window_s = a.window_s;
  o.replay.jobs = a.jobs;
  o.replay.seed = a.seed;
  o.gusts = a.gusts;
  o.budget_s = a.budget_s;
  o.max_evals = a.max_evals;
  o.cv_max_evals = a.cv_max_evals;
  o.cross_validate = !a.no_cv;
  o.profile_points = a.profile_points;
  o.stats_window_s = a.stats_window_s;
  StagedDir dir(a.out, "choose a new --out");  // refused before the fit's minutes, not after
  const long total =
      a.max_evals + (o.cross_validate ? static_cast<long>(o.CvMaxEvals()) * static_cast<long>(a.logs.size()) : 0L);
  Progress progress(total, "fit", "evals");
  const nlohmann::ordered_json fit = Fit(o, [&](int n, const std::string&, double) { progress.Tick(n); });
  OutputSet files;
  files.Add(dir.path() + "/fit.json", fit.dump(2) + "\n");
  files.Add(dir.path() + "/fitted.yaml", FittedYaml(o, fit, a.out));
  if (!a.fitted.empty()) {
    const std::string parent = fs::path(a.fitted).parent_path().string();
    files.Add(a.fitted, FittedYaml(o, fit, parent.empty() ? "." : parent));
  }
  files.Commit();
  if (a.plot) RunPlot({"fit", dir.path() + "/fit.json", "--out", dir.path() + "/fit.png"});
  dir.Commit();
  std::fprintf(stderr, "fit: objective %.4f -> %.4f in %d evaluations, %.1f s (%s)\n",
               fit["before"]["objective"].get<double>(), fit["after"]["objective"].get<double>(),
               fit["evaluations"].get<int>(), fit["wall_s"].get<double>(), fit["stop"].get<std::string>().c_str());
  for (const auto& p : fit["parameters"])
    std::fprintf(stderr, "  %s = %.4g (start %.4g, bounds %.4g..%.4g)\n", p["key"].get<std::string>().c_str(),
                 p["fitted"].get<double>(), p["start"].get<double>(), p["low"].get<double>(), p["high"].get<double>());
  std::printf("%s/fitted.yaml\n%s/fit.json\n", a.out.c_str(), a.out.c_str());
  if (!a.fitted.empty()) std::printf("%s\n", a.fitted.c_str());
  if (a.plot) std::printf("%s/fit.png\n", a.out.c_str());
  return 0;
}

}  // namespace

Command AddFitCommand(CLI::App& app) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* f = app.add_subcommand("fit", "fit scene and boat parameters to real logs (windowed replay error, NLopt)");
  f->add_option("logs", a->logs, "real logs with recorded rudder and sheet (read through the scene's capture section)")
      ->required();
  f->add_option("--scene", a->scene, "the base scene; fitted.yaml extends it")->required();
  f->add_option("--param", a->params,
                "KEY=LOW:HIGH, a scene key as --set names it ([*]: every element of a list), e.g. "
                "wind.blowers[*].speed_mps=1.5:4 (repeatable, at most " + std::to_string(kMaxFitParameters) +
                    "; LOW and HIGH decimal numbers the key takes)")
      ->required();
  AddSetOption(f, &a->sets);
  f->add_option("--window-s", a->window_s, "replay windows of this length")->capture_default_str();
  std::string terms;
  for (const FitTerm& t : FitTerms())
    terms += std::string("\n    ") + t.name + " (" + FormatDouble(t.default_weight) + "): " + t.what;
  f->add_option("--weight", a->weights,
                "TERM=WEIGHT, a term of the objective and its weight (repeatable); the terms, with their default "
                "weights (docs/calibration.md):" + terms);
  f->add_option("--distance-weight", a->distance_weight, "the same as --weight distance=W");
  f->add_option("--shoot-s", a->shoot_s,
                "each window's first this many seconds measure surge, yaw rate and heel (multiple shooting)")
      ->capture_default_str();
  f->add_option("--budget-s", a->budget_s, "wall time of the whole fit from its first read: reading the logs, cross-validation and profiles "
                "included (a stage it cuts short is named in fit.json's budget)")
      ->capture_default_str();
  f->add_option("--max-evals", a->max_evals, "objective evaluations of the fit on all logs")->capture_default_str();
  f->add_option("--cv-max-evals", a->cv_max_evals, "objective evaluations of each leave-one-log-out fold (0: --max-evals)")
      ->capture_default_str();
  f->add_option("--jobs", a->jobs, "threads for the windows (0: one per core)")->capture_default_str();
  f->add_option("--seed", a->seed, "of every window's sim (common random numbers)")->capture_default_str();
  f->add_option("--profile-points", a->profile_points, "objective profile points per parameter")->capture_default_str();
  f->add_option("--stats-window-s", a->stats_window_s,
                 "motion statistics (1 s speed, time near upwind, turn rates, hard-rudder turns) over windows of "
                 "this, real against sim (0: none)")
      ->capture_default_str();
  f->add_flag("--gusts", a->gusts, "keep the scene's gusts (default: off, so that evaluations differ only by the parameters)");
  f->add_flag("--no-cv", a->no_cv, "skip the leave-one-log-out folds");
  f->add_flag("--no-offsets", a->no_offsets,
              "keep the logs' compass and heel as they are (default: each one's offset estimated from both tacks and "
              "removed, as replay does)");
  AddNoPlotFlag(f, &a->plot, "leave out fit.png (objective history, profiles, motion real against sim)");
  f->add_option("--out", a->out, "output directory (new): fitted.yaml, fit.json")->required();
  f->add_option("--fitted", a->fitted,
                "also write the fitted scene to this file (replaced if it exists; extends the base scene relative to it)");
  return {f, [a](const MpiContext&) { return RunFitCmd(*a); }};
}

}  // namespace tacksim
