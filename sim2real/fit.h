#pragma once
// calibration: scene and boat parameters fitted to real logs by derivative-free optimisation
// (NLopt) of the windowed replay error (sim2real/replay.h), with leave-one-log-out
// cross-validation and each parameter's profile. docs/calibration.md.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scene_io.h"
#include "sim2real/replay.h"

namespace tacksim {

/// One fitted parameter: a scene key as `--set` names it, `[*]` standing for every element of a
/// list (`wind.blowers[*].speed_mps`), searched within [low, high].
struct FitParameter {
  std::string key;
  double low = 0.0, high = 0.0;
};

/// The most parameters one fit takes: each costs its share of the evaluations and a profile.
inline constexpr size_t kMaxFitParameters = 32;

/// "KEY=LOW:HIGH" with decimal LOW < HIGH; InputError naming `flag` otherwise.
FitParameter ParseFitParameter(const std::string& text, const std::string& flag = "--param");

struct FitOptions {
  std::vector<std::string> logs;
  std::string scene;                       ///< the base scene file
  std::vector<SceneOverride> sets;         ///< its --set overrides (not fitted)
  std::vector<FitParameter> params;
  ReplayOptions replay;                    ///< reading and windows (window_s, jobs, seed)
  bool gusts = false;                      ///< keep the scene's gusts (default off: see docs/calibration.md)
  /// The weight of each term of the objective (FitTerms) that is not its default.
  std::map<std::string, double> weights;
  double Weight(const std::string& term) const;
  double budget_s = 300.0;                 ///< wall time of the whole fit from its first read (folds and profiles too)
  int max_evals = 200;                     ///< of the fit on all logs
  int cv_max_evals = 0;                    ///< of each leave-one-log-out fold (0: max_evals)
  int CvMaxEvals() const { return cv_max_evals > 0 ? cv_max_evals : max_evals; }
  bool cross_validate = true;              ///< leave-one-log-out folds after the fit
  int profile_points = 5;                  ///< per parameter, across its bounds
  double stats_window_s = 20.0;            ///< motion statistics (sim2real/motion_stats.h) over windows of this (0: none)
};

/// The objective over a set of logs at one parameter vector.
struct FitEvaluation {
  double objective = 0.0;                  ///< Σ weight × term
  std::vector<double> terms;               ///< each term's scaled value (FitTerms' order; NaN: not measured)
  std::vector<double> per_log;             ///< mean window cost of each log
  std::vector<double> end_position_m;      ///< median end position error of each log
  std::vector<double> end_heading_rad;     ///< median end heading error of each log
  long windows = 0;
};

/// A term of the objective: an error divided by its scale (the error that counts as 1), times its
/// weight. Window terms are means over the replay windows that measure them; distribution terms
/// compare motion statistics (sim2real/motion_stats.h) of the sim's and the real boat's windows of
/// stats_window_s, pooled over the logs.
struct FitTerm {
  const char* name;
  bool window;            ///< a window term (else a distribution term)
  double scale;           ///< in SI units (m, rad, m/s, rad/s, s, or a share)
  double default_weight;
  const char* what;       ///< what is measured, and why this scale
};
/// Every term, in the order fit.json lists them.
const std::vector<FitTerm>& FitTerms();

/// One window's window terms, each scaled (NaN where the window does not measure it), in
/// FitTerms' order of the window terms.
std::vector<double> WindowTerms(const WindowResult& w);

/// The parameters at the optimiser's variables `u` in [0, 1]: low + u (high − low) each.
std::vector<double> ScaledToBounds(const std::vector<double>& u, const std::vector<FitParameter>& params);

/// Progress: after each evaluation (its number, the stage, the best objective so far).
using FitProgress = std::function<void(int evaluation, const std::string& stage, double best)>;

/// Fits; returns fit.json. The logs are read once; every evaluation loads the scene with the
/// parameters as overrides and replays every window of every log.
nlohmann::ordered_json Fit(const FitOptions& o, const FitProgress& progress = {});

/// fitted.yaml for `fit` (fit.json): a scene that extends `o.scene` (relative to `out_dir`)
/// and sets only the fitted keys and the fit's --set keys (a list whole, from the fitted scene,
/// when a key is inside one).
std::string FittedYaml(const FitOptions& o, const nlohmann::ordered_json& fit, const std::string& out_dir);

}  // namespace tacksim
