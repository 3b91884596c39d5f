#include "sim2real/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <memory>

#include <nlopt.hpp>

#include "base/error.h"
#include "base/format.h"
#include "base/quantile.h"
#include "sim2real/fit_definition.h"
#include "sim2real/motion_stats.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a deadline passed during an evaluation: some of its windows were not run.
struct OutOfTime {};

using Clock = std::chrono::steady_clock;

class Problem {
 public:
  Problem(const FitOptions& o, Clock::time_point deadline) : o_(o) {
    if (o.logs.empty()) throw InputError("fit: no logs");
    if (o.params.empty()) throw InputError("fit: no --param to fit");
    if (o.params.size() > kMaxFitParameters)
      throw InputError("--param: " + std::to_string(o.params.size()) + " parameters; the limit is " +
                       std::to_string(kMaxFitParameters));
    if (!(o.replay.window_s > 0.0)) throw InputError("--window-s: must be > 0");
    const Scene base = LoadScene(o.scene, FitOverrides(o, {}, {}));
    base_ = nlohmann::ordered_json::parse(SceneToJson(base));
    std::set<std::string> seen;
    for (const FitParameter& p : o.params) {
      if (!seen.insert(p.key).second) throw InputError("--param " + p.key + ": given twice");
      reads_capture_ |= p.key.rfind("capture.", 0) == 0;
      keys_.push_back(Expand(p, base_));
      // each bound is a value the scene takes: checked as a scene's number is, before any work.
      for (const double bound : {p.low, p.high}) {
        std::vector<SceneOverride> s = FitOverrides(o, {}, {});
        for (const std::string& k : keys_.back()) s.push_back({k, FormatDouble(bound)});
        try {
          LoadScene(o.scene, s);
        } catch (const InputError& e) {
          throw InputError("--param " + p.key + "=" + FormatDouble(p.low) + ":" + FormatDouble(p.high) + ": " +
                           FormatDouble(bound) + " is no value of the scene's: " + e.what());
        }
      }
      double mean = 0.0;
      for (const std::string& k : keys_.back()) {
        const std::vector<std::string> path = PathOf(k);
        mean += At(base_, path, path.size())->get<double>() / static_cast<double>(keys_.back().size());
      }
      start_.push_back(std::clamp(mean, p.low, p.high));
    }
    ReplayOptions r = o.replay;
    r.compare.reading.capture = base.capture;
    r.compare.reading.cleaning.upwind_rad = base.control.upwind_rad;
    for (const std::string& path : o.logs) {
      logs_.push_back(LoadLog(path, r));
      if (logs_.back().commands.t_s.empty())
        throw InputError(path + ": no recorded rudder and sheet commands to replay (capture.rudder, capture.sheet)");
      if (Clock::now() > deadline)
        throw InputError("fit: --budget-s " + FormatDouble(o.budget_s) + " ran out while reading the logs (" +
                         std::to_string(logs_.size()) + " of " + std::to_string(o.logs.size()) + " read)");
    }
  }

  const std::vector<double>& start() const { return start_; }
  size_t logs() const { return logs_.size(); }
  const std::vector<std::vector<std::string>>& keys() const { return keys_; }

  std::vector<SceneOverride> Sets(const std::vector<double>& x) const { return FitOverrides(o_, keys_, x); }

  /// Throws OutOfTime when `deadline` passes before every window has run.
  FitEvaluation Evaluate(const std::vector<double>& x, const std::vector<size_t>& which,
                         Clock::time_point deadline) const {
    ReplayOptions ro = o_.replay;
    ro.deadline = deadline;
    const Scene scene = LoadScene(o_.scene, Sets(x));
    const std::vector<FitTerm>& terms = FitTerms();
    const size_t nw = WindowTermCount();
    FitEvaluation ev;
    std::vector<double> sum(nw, 0.0);
    std::vector<long> count(nw, 0);
    for (size_t li : which) {
      // a fitted capture key (a command's scale, say) changes how the log reads: read it again.
      std::unique_ptr<LoadedLog> again;
      if (reads_capture_) {
        ReplayOptions r = o_.replay;
        r.compare.reading.capture = scene.capture;
        again = std::make_unique<LoadedLog>(LoadLog(o_.logs[li], r));
      }
      const std::vector<WindowResult> ws = ReplayWindows(again ? *again : logs_[li], scene, ro);
      std::vector<double> log_sum(nw, 0.0);
      std::vector<long> log_count(nw, 0);
      long n = 0;
      std::vector<double> ep, eh;
      for (const WindowResult& w : ws) {
        if (w.status == kOutOfTime) throw OutOfTime{};
        if (w.status != "ok") continue;
        const std::vector<double> t = WindowTerms(w);
        for (size_t k = 0; k < nw; ++k)
          if (std::isfinite(t[k])) log_sum[k] += t[k], ++log_count[k];
        ++n;
        ep.push_back(w.end_position_error_m);
        eh.push_back(w.end_heading_error_rad);
      }
      // the log's cost: its window terms' means, weighted.
      double cost = 0.0;
      for (size_t k = 0; k < nw; ++k) {
        if (log_count[k]) cost += o_.Weight(terms[k].name) * log_sum[k] / static_cast<double>(log_count[k]);
        sum[k] += log_sum[k];
        count[k] += log_count[k];
      }
      ev.per_log.push_back(n ? cost : std::numeric_limits<double>::quiet_NaN());
      ev.end_position_m.push_back(Median(ep));
      ev.end_heading_rad.push_back(Median(eh));
      ev.windows += n;
    }
    if (ev.windows == 0) throw InputError("fit: no window of the logs could be replayed");
    ev.terms.assign(terms.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t k = 0; k < nw; ++k)
      if (count[k]) ev.terms[k] = sum[k] / static_cast<double>(count[k]);
    // the distribution terms: the motion statistics of the sim's long windows against the real
    // boat's, pooled over the logs.
    if (NeedsDistribution()) {
      const auto [real, sim] = MotionStatsOf(scene, which, deadline);
      const std::vector<double> d = DistributionTerms(real, sim);
      for (size_t k = 0; k < d.size(); ++k) ev.terms[nw + k] = d[k];
    }
    for (size_t k = 0; k < terms.size(); ++k)
      if (std::isfinite(ev.terms[k])) ev.objective += o_.Weight(terms[k].name) * ev.terms[k];
    return ev;
  }

  // whether any distribution term has a weight (and there are long windows to measure it on).
  bool NeedsDistribution() const {
    if (o_.stats_window_s <= 0.0) return false;
    const std::vector<FitTerm>& terms = FitTerms();
    for (size_t k = WindowTermCount(); k < terms.size(); ++k)
      if (o_.Weight(terms[k].name) != 0.0) return true;
    return false;
  }

  static size_t WindowTermCount() {
    size_t n = 0;
    for (const FitTerm& t : FitTerms()) n += t.window;
    return n;
  }

  // |sim − real| / scale of each distribution statistic (NaN where either is not known).
  static std::vector<double> DistributionTerms(const MotionStats& r, const MotionStats& s) {
    const double real[] = {r.speed_median_mps, r.speed_p25_mps, r.slow_share, r.upwind_share,
                           r.hard_onsets ? static_cast<double>(r.onsets_reaching_90) / r.hard_onsets : kNaN,
                           r.reach_heel_rad, r.irons_duration_median_s, r.irons_speed_median_mps};
    const double sim[] = {s.speed_median_mps, s.speed_p25_mps, s.slow_share, s.upwind_share,
                          s.hard_onsets ? static_cast<double>(s.onsets_reaching_90) / s.hard_onsets : kNaN,
                          s.reach_heel_rad, s.irons_duration_median_s, s.irons_speed_median_mps};
    const std::vector<FitTerm>& terms = FitTerms();
    std::vector<double> out;
    for (size_t k = 0; k < std::size(real); ++k)
      out.push_back(std::abs(sim[k] - real[k]) / terms[WindowTermCount() + k].scale);
    return out;
  }

  static constexpr size_t kExamples = 4;

  // one window's track for the pictures: where and when it starts, its positions.
  static Json ExampleJson(const std::string& log, double start_s, const Track& t) {
    Json x = Json::array(), y = Json::array();
    for (const Eigen::Vector2d& p : t.p_m) x.push_back(p.x()), y.push_back(p.y());
    return {{"log", log}, {"start_s", start_s}, {"x_m", x}, {"y_m", y}};
  }

  // the motion statistics of the logs `which` over windows of stats_window_s: the real samples
  // and the sim's track at their times (and the logged rudder at them, in both).
  // Returned as JSON, the sim's with the medians of its windows' heading and position RMSE.
  std::pair<Json, Json> Motion(const std::vector<double>& x, const std::vector<size_t>& which,
                               Clock::time_point deadline) const {
    const Scene scene = LoadScene(o_.scene, Sets(x));
    MotionStatsPool real(scene.control.upwind_rad), sim(scene.control.upwind_rad);
    std::vector<double> heading_rmse, position_rmse;
    Json real_examples = Json::array(), sim_examples = Json::array();  // a window of each of the first logs
    LongWindows(scene, which, deadline, &real, &sim, &heading_rmse, &position_rmse, &real_examples, &sim_examples);
    Json real_json = real.Stats().ToJson(), sim_json = sim.Stats().ToJson();
    real_json["examples"] = real_examples;
    sim_json["examples"] = sim_examples;
    sim_json["window_heading_rmse_deg_median"] = heading_rmse.empty() ? Json() : Json(Median(heading_rmse));
    sim_json["window_position_rmse_m_median"] = position_rmse.empty() ? Json() : Json(Median(position_rmse));
    return {real_json, sim_json};
  }

  // the motion statistics of the logs `which`, real and sim, for the distribution terms.
  std::pair<MotionStats, MotionStats> MotionStatsOf(const Scene& scene, const std::vector<size_t>& which,
                                                    Clock::time_point deadline) const {
    MotionStatsPool real(scene.control.upwind_rad), sim(scene.control.upwind_rad);
    LongWindows(scene, which, deadline, &real, &sim, nullptr, nullptr, nullptr, nullptr);
    return {real.Stats(), sim.Stats()};
  }

 private:
  // the long windows (stats_window_s) of the logs `which` replayed in `scene`: the real samples
  // and the sim's track at their times (and the logged rudder at them, in both) into the pools;
  // optionally each window's heading and position RMSE and a window of each of the first logs.
  void LongWindows(const Scene& scene, const std::vector<size_t>& which, Clock::time_point deadline,
                   MotionStatsPool* real, MotionStatsPool* sim, std::vector<double>* heading_rmse,
                   std::vector<double>* position_rmse, Json* real_examples, Json* sim_examples) const {
    ReplayOptions r = o_.replay;
    r.deadline = deadline;
    r.window_s = o_.stats_window_s;
    r.window_trajectories = true;
    r.compare.reading.capture = scene.capture;
    for (size_t li : which) {
      bool example = real_examples && real_examples->size() < kExamples;
      const LoadedLog& base = logs_[li];
      std::unique_ptr<LoadedLog> again;
      if (reads_capture_) again = std::make_unique<LoadedLog>(LoadLog(o_.logs[li], r));
      for (const WindowResult& w : ReplayWindows(again ? *again : base, scene, r)) {
        if (w.status == kOutOfTime) throw OutOfTime{};
        if (w.status != "ok") continue;
        if (heading_rmse) heading_rmse->push_back(w.heading_rmse_rad * kRadToDeg);
        if (position_rmse) position_rmse->push_back(w.position_rmse_m);
        Track rt;
        std::vector<double> rudder;
        size_t cursor = 0;
        for (const LogSample& q : base.samples) {
          if (q.t_s < w.start_s || q.t_s > w.t1_s) continue;
          rt.t_s.push_back(q.t_s);
          rt.p_m.push_back(q.p_m);
          rt.yaw_rad.push_back(q.yaw_rad);
          rt.roll_rad.push_back(q.roll_rad);
          double r_rad = 0.0, sheet_rad = 0.0;
          CommandsAt(base.commands, q.t_s, &cursor, &r_rad, &sheet_rad);
          rudder.push_back(r_rad);
        }
        const Sampled at = SampleAt(TrackOf(w.trajectory, w.start_s), rt.t_s);
        Track sim_at;
        std::vector<double> sim_rudder;
        for (size_t i = 0; i < rt.t_s.size(); ++i) {
          if (!at.inside[i]) continue;
          sim_at.t_s.push_back(rt.t_s[i]);
          sim_at.p_m.push_back(at.p_m[i]);
          sim_at.yaw_rad.push_back(at.yaw_rad[i]);
          sim_at.roll_rad.push_back(at.roll_rad[i]);
          sim_rudder.push_back(rudder[i]);
        }
        if (rt.t_s.empty() || sim_at.t_s.empty()) continue;
        real->Add(rt, rudder);
        sim->Add(sim_at, sim_rudder);
        if (example) {
          const std::string log = fs::path(o_.logs[li]).filename().string();
          real_examples->push_back(ExampleJson(log, w.start_s, rt));
          sim_examples->push_back(ExampleJson(log, w.start_s, sim_at));
          example = false;
        }
      }
    }
  }

  const FitOptions& o_;
  Json base_;
  std::vector<std::vector<std::string>> keys_;
  std::vector<double> start_;
  std::vector<LoadedLog> logs_;
  bool reads_capture_ = false;
};

struct Run {
  std::vector<double> x;
  double objective = 0.0;
  int evaluations = 0;
  std::string stop;  // NLopt's reason, or "time budget"
  Json history = Json::array();
  FitEvaluation first, best;  // at the start point (the optimiser's first call) and at x
};

std::string StopReason(nlopt::result r) {
  switch (r) {
    case nlopt::MAXEVAL_REACHED: return "max evaluations";
    case nlopt::MAXTIME_REACHED: return "time budget";
    case nlopt::XTOL_REACHED: return "parameters converged (xtol)";
    case nlopt::FTOL_REACHED: return "objective converged (ftol)";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff limited";
    default: return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

// the objective as NLopt calls it: the variables in [0, 1] scaled onto the bounds (the start's
// own u maps back to the start exactly); an exception stops the optimiser and is rethrown after
// it, and a deadline that passes during a call stops it as its time budget.
struct Objective {
  const Problem& p;
  const FitOptions& o;
  const std::vector<size_t>& which;
  const std::string& stage;
  int* evaluations;
  const FitProgress& progress;
  Clock::time_point deadline;
  std::vector<double> u0;
  nlopt::opt* opt = nullptr;
  Run run;
  std::exception_ptr error;
  bool out_of_time = false;
  double best = kInf;

  std::vector<double> X(const std::vector<double>& u) const { return u == u0 ? p.start() : ScaledToBounds(u, o.params); }
  static double Call(const std::vector<double>& u, std::vector<double>&, void* data) {
    Objective& c = *static_cast<Objective*>(data);
    try {
      if (Clock::now() > c.deadline) throw OutOfTime{};
      const std::vector<double> x = c.X(u);
      const FitEvaluation ev = c.p.Evaluate(x, c.which, c.deadline);
      const double f = ev.objective;
      if (c.run.history.empty()) c.run.first = ev;
      if (f < c.best || c.run.history.empty()) c.run.best = ev, c.run.x = x;
      c.best = std::min(c.best, f);
      c.run.history.push_back({{"evaluation", c.run.history.size() + 1}, {"objective", f}, {"x", x}});
      ++*c.evaluations;
      if (c.progress) c.progress(*c.evaluations, c.stage, c.best);
      return f;
    } catch (const OutOfTime&) {
      c.out_of_time = true;
    } catch (...) {
      c.error = std::current_exception();
    }
    c.opt->force_stop();
    return kInf;
  }
};

// one optimisation on the logs `which`, from the start, until `deadline` and within `max_evals`.
// Its run holds no evaluation when the deadline passed during the first.
Run Optimise(const Problem& p, const FitOptions& o, const std::vector<size_t>& which, Clock::time_point deadline,
             int max_evals, const std::string& stage, int* evaluations, const FitProgress& progress) {
  const size_t n = o.params.size();
  nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
  opt.set_lower_bounds(0.0);
  opt.set_upper_bounds(1.0);
  opt.set_maxeval(max_evals);
  opt.set_xtol_abs(1e-3);
  opt.set_ftol_abs(1e-4);
  opt.set_initial_step(0.15);
  std::vector<double> u(n);
  for (size_t i = 0; i < n; ++i)
    u[i] = (p.start()[i] - o.params[i].low) / std::max(1e-300, o.params[i].high - o.params[i].low);
  Objective obj{p, o, which, stage, evaluations, progress, deadline, u, &opt, Run{}, nullptr, false, kInf};
  opt.set_min_objective(&Objective::Call, &obj);
  double f = 0.0;
  nlopt::result r = nlopt::FAILURE;
  try {
    r = opt.optimize(u, f);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED;
  }
  if (obj.error) std::rethrow_exception(obj.error);
  // the best point evaluated (NLopt's, which it returns in u, is the same point).
  Run run = std::move(obj.run);
  run.objective = run.history.empty() ? kInf : run.best.objective;
  run.evaluations = static_cast<int>(run.history.size());
  run.stop = obj.out_of_time ? "time budget" : StopReason(r);
  return run;
}

Json EvaluationJson(const FitEvaluation& e, const std::vector<std::string>& logs, const std::vector<size_t>& which) {
  Json per = Json::array();
  for (size_t k = 0; k < which.size(); ++k)
    per.push_back({{"log", logs[which[k]]},
                   {"cost", e.per_log[k]},
                   {"end_position_error_m_median", e.end_position_m[k]},
                   {"end_heading_error_deg_median", e.end_heading_rad[k] * kRadToDeg}});
  Json terms = Json::object();
  for (size_t k = 0; k < FitTerms().size() && k < e.terms.size(); ++k)
    terms[FitTerms()[k].name] = std::isfinite(e.terms[k]) ? Json(e.terms[k]) : Json();
  return {{"objective", e.objective}, {"terms", terms}, {"windows", e.windows}, {"logs", per}};
}

// the time left until `end`, in seconds.
double Left(Clock::time_point end) { return std::chrono::duration<double>(end - Clock::now()).count(); }

// leave-one-log-out: each fold fits on all logs but one, from the same start, within an equal
// share of the time until `deadline`, and is measured on the one left out. A fold the deadline
// cuts is reported as such.
Json CrossValidate(const Problem& p, const FitOptions& o, Clock::time_point deadline, int* evaluations,
                   const FitProgress& progress) {
  Json folds = Json::array();
  for (size_t k = 0; k < p.logs(); ++k) {
    const Clock::time_point fold_end =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                           std::max(0.0, Left(deadline)) / static_cast<double>(p.logs() - k)));
    std::vector<size_t> train;
    for (size_t i = 0; i < p.logs(); ++i)
      if (i != k) train.push_back(i);
    try {
      const Run r = Optimise(p, o, train, fold_end, o.CvMaxEvals(), "fold " + std::to_string(k + 1), evaluations, progress);
      if (r.history.empty()) throw OutOfTime{};
      const FitEvaluation held_before = p.Evaluate(p.start(), {k}, deadline),
                          held_after = p.Evaluate(r.x, {k}, deadline);
      Json fold = {{"held_out", o.logs[k]},
                   {"fitted", r.x},
                   {"evaluations", r.evaluations},
                   {"stop", r.stop},
                   {"train_objective", r.objective},
                   {"held_out_before", EvaluationJson(held_before, o.logs, {k})},
                   {"held_out_after", EvaluationJson(held_after, o.logs, {k})}};
      if (o.stats_window_s > 0.0) {
        const auto [real, before_k] = p.Motion(p.start(), {k}, deadline);
        fold["held_out_motion"] = {{"real", real}, {"sim_before", before_k}, {"sim_after", p.Motion(r.x, {k}, deadline).second}};
      }
      folds.push_back(fold);
    } catch (const OutOfTime&) {
      folds.push_back({{"held_out", o.logs[k]}, {"skipped", "out of time (--budget-s)"}});
    }
  }
  return folds;
}

// the calibration issue's acceptance figures: medians over the folds of each held-out log's
// statistics (real, the base scene's sim, the fold's fitted sim), nulls and skipped folds left out.
Json HeldOutSummary(const Json& all_folds) {
  Json folds = Json::array();
  for (const Json& f : all_folds)
    if (!f.contains("skipped")) folds.push_back(f);
  const auto median_of = [&](const std::function<Json(const Json&)>& get) {
    std::vector<double> v;
    for (const Json& f : folds)
      if (const Json x = get(f); x.is_number()) v.push_back(x.get<double>());
    return v.empty() ? Json() : Json(Median(v));
  };
  Json out = {{"folds", folds.size()}};
  for (const auto& [fold_key, run] : {std::pair{"held_out_before", "sim_before"}, {"held_out_after", "sim_after"}}) {
    const char* key = fold_key;  // a structured binding is not captured by a lambda in C++17
    out["end_position_error_m_median"][run] =
        median_of([&](const Json& f) { return f[key]["logs"][0]["end_position_error_m_median"]; });
  }
  if (folds.empty() || !folds[0].contains("held_out_motion")) return out;
  for (const char* stat : {"speed_1s_median_mps", "share_below_0.15mps", "share_within_45deg_of_upwind",
                           "share_reaching_90deg", "reach_heel_deg", "window_heading_rmse_deg_median",
                           "window_position_rmse_m_median"})
    for (const char* run : {"real", "sim_before", "sim_after"}) {
      const Json v = median_of([&](const Json& f) { return f["held_out_motion"][run].value(stat, Json()); });
      if (!v.is_null()) out[stat][run] = v;
    }
  return out;
}

// each parameter's profile: the objective across its bounds, the others at `x`; cut short (and
// said so) when the deadline passes.
Json Profiles(const Problem& p, const FitOptions& o, const std::vector<double>& x_fit, Clock::time_point deadline,
              int* evaluations) {
  std::vector<size_t> all(p.logs());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  Json profiles = Json::array();
  try {
    for (size_t i = 0; i < o.params.size() && o.profile_points > 1; ++i) {
      Json pts = Json::array();
      for (int k = 0; k < o.profile_points; ++k) {
        std::vector<double> x = x_fit;
        x[i] = o.params[i].low + (o.params[i].high - o.params[i].low) * k / (o.profile_points - 1);
        pts.push_back({{"value", x[i]}, {"objective", p.Evaluate(x, all, deadline).objective}});
        ++*evaluations;
      }
      profiles.push_back({{"key", o.params[i].key}, {"others_at", "the fit"}, {"points", pts}});
    }
  } catch (const OutOfTime&) {
    profiles.push_back({{"skipped", "the remaining profiles: out of time (--budget-s)"}});
  }
  return profiles;
}

}  // namespace

Json Fit(const FitOptions& o, const FitProgress& progress) {
  // the budget holds from the first read: reading and cleaning the logs count.
  const Clock::time_point t_start = Clock::now();
  const auto at = [&](double share) {
    return t_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(share * o.budget_s));
  };
  const Clock::time_point deadline = at(1.0);
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
  const Problem p(o, deadline);
  std::vector<size_t> all(p.logs());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  int evaluations = 0;
  // the budget: the fit on all logs until 40% of it (80% without folds), the folds until 85%,
  // the motion statistics and profiles in what is left.
  const bool cv = o.cross_validate && p.logs() > 1;
  const Run main = Optimise(p, o, all, at(cv ? 0.4 : 0.8), o.max_evals, "fit", &evaluations, progress);
  if (main.history.empty())
    throw InputError("fit: --budget-s " + FormatDouble(o.budget_s) + " ran out before the first evaluation (at the start "
                     "point) had replayed every window of the logs; give it more time or shorter logs");
  const FitEvaluation& before = main.first;
  const FitEvaluation& after = main.best;
  Json out_of_time = Json::array();
  if (main.stop == "time budget") out_of_time.push_back("fit");

  Json params = Json::array();
  for (size_t i = 0; i < o.params.size(); ++i)
    params.push_back({{"key", o.params[i].key},
                      {"sets", p.keys()[i]},
                      {"low", o.params[i].low},
                      {"high", o.params[i].high},
                      {"start", p.start()[i]},
                      {"fitted", main.x[i]}});
  Json fit;
  fit["scene"] = o.scene;
  fit["logs"] = o.logs;
  Json definition = Json::array();
  for (const FitTerm& t : FitTerms())
    definition.push_back({{"term", t.name},
                          {"kind", t.window ? "window (mean over the windows that measure it)" : "distribution (pooled long windows)"},
                          {"scale", t.scale},
                          {"weight", o.Weight(t.name)},
                          {"what", t.what}});
  fit["objective_definition"] = {
      {"objective", "sum over the terms of weight x error / scale"},
      {"windows", "of " + FormatDouble(o.replay.window_s) + " s from the log's state, driven by its commands; "
                  "surge, yaw rate and heel over their first " + FormatDouble(o.replay.shoot_s) + " s"},
      {"long_windows_s", o.stats_window_s},
      {"seed", o.replay.seed},
      {"gusts", o.gusts},
      {"terms", definition}};
  fit["algorithm"] = "NLopt LN_SBPLX (Subplex, bounded, derivative-free), variables scaled to [0, 1]";
  fit["parameters"] = params;
  fit["stop"] = main.stop;
  fit["before"] = EvaluationJson(before, o.logs, all);
  fit["after"] = EvaluationJson(after, o.logs, all);
  fit["history"] = main.history;
  if (o.stats_window_s > 0.0) {
    try {
      const auto [real, sim_before] = p.Motion(p.start(), all, deadline);
      fit["motion"] = {{"window_s", o.stats_window_s},
                       {"real", real},
                       {"sim_before", sim_before},
                       {"sim_after", p.Motion(main.x, all, deadline).second}};
    } catch (const OutOfTime&) {
      fit["motion"] = {{"window_s", o.stats_window_s}, {"skipped", "out of time (--budget-s)"}};
      out_of_time.push_back("motion");
    }
  }
  fit["cross_validation"] = cv ? CrossValidate(p, o, at(0.85), &evaluations, progress) : Json::array();
  for (const Json& f : fit["cross_validation"])
    if (f.contains("skipped")) out_of_time.push_back("fold " + f["held_out"].get<std::string>());
  if (cv) fit["held_out_summary"] = HeldOutSummary(fit["cross_validation"]);
  fit["profiles"] = Profiles(p, o, main.x, deadline, &evaluations);
  if (!fit["profiles"].empty() && fit["profiles"].back().contains("skipped")) out_of_time.push_back("profiles");
  fit["evaluations"] = evaluations;
  fit["wall_s"] = elapsed();
  fit["budget"] = {{"budget_s", o.budget_s}, {"cut_short", out_of_time}};
  return fit;
}

}  // namespace tacksim
