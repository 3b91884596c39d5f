#include "sim2real/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "models/geometry.h"
#include "sim/scene_io.h"
#include "sim2real/metrics.h"

namespace tacksim {
namespace {

double Nan() { return std::numeric_limits<double>::quiet_NaN(); }

// time from the track's start to its first sample within the goal radius; NaN if never.
double TimeToGoal(const Track& t, const Scene& s) {
  for (size_t i = 0; i < t.p_m.size(); ++i)
    if ((t.p_m[i] - s.goal.position_m).norm() <= s.goal.radius_m) return t.t_s[i] - t.t_s.front();
  return Nan();
}

// smallest distance from the track's points (the boat's reference point) to an obstacle footprint.
double MinClearance(const Track& t, const Scene& s) {
  double best = std::numeric_limits<double>::infinity();
  for (const ObstacleParams& o : s.obstacles) {
    const Footprint f(o);
    for (const Eigen::Vector2d& p : t.p_m) best = std::min(best, f.Distance(p));
  }
  return best;
}

nlohmann::ordered_json Finite(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

nlohmann::ordered_json Metrics(const TrackComparison& c, const Track& ts, const Track& tr, const Scene* scene) {
  nlohmann::ordered_json m;
  m["time_shift_s"] = c.shift_s;
  m["overlap_s"] = c.last_s - c.first_s;
  m["position_rmse_m"] = Finite(c.position_rmse_m);
  m["heading_rmse_deg"] = Finite(c.heading_rmse_rad * kRadToDeg);
  m["frechet_m"] = Finite(c.frechet_m);
  m["dtw_mean_m"] = Finite(c.dtw_mean_m);
  m["final_position_error_m"] = Finite(c.final_position_error_m);
  if (scene) {
    const double gs = TimeToGoal(ts, *scene), gr = TimeToGoal(tr, *scene);
    const double cs = MinClearance(ts, *scene), cr = MinClearance(tr, *scene);
    m["time_to_goal_s"] = {{"sim", Finite(gs)}, {"real", Finite(gr)}, {"real_minus_sim", Finite(gr - gs)}};
    m["min_clearance_m"] = {{"sim", Finite(cs)}, {"real", Finite(cr)}, {"real_minus_sim", Finite(cr - cs)},
                            {"of", "the logged reference point to the obstacle footprints"}};
  }
  return m;
}

}  // namespace

CaptureParams ResolveCapture(const Scene* scene, const std::string& transform_file, const std::string& body) {
  CaptureParams c = !transform_file.empty() ? LoadCaptureFile(transform_file)
                    : scene                 ? scene->capture
                                            : CaptureParams{};
  if (!body.empty()) c.body = body;
  return c;
}

void CheckCleaning(const CleaningOptions& o) {
  if (!(o.max_gap_s >= 0.0)) throw InputError("--max-gap-s: must be >= 0 (0: the rule)");
  if (!(o.max_speed_mps > 0.0)) throw InputError("--max-speed-mps: must be > 0");
  if (!(o.max_yaw_rate_dps > 0.0)) throw InputError("max_yaw_rate_dps: must be > 0");
  if (!(o.jitter_m >= 0.0) || !(o.jitter_deg >= 0.0)) throw InputError("jitter_m, jitter_deg: must be >= 0");
  if (o.neighbours < 1 || !(o.neighbour_s > 0.0)) throw InputError("neighbours, neighbour_s: must be > 0");
  if (!(o.min_run_s >= 0.0)) throw InputError("min_run_s: must be >= 0");
}

Track TrackOf(const std::vector<LogSample>& samples) {
  Track t;
  for (const LogSample& q : samples) {
    t.t_s.push_back(q.t_s);
    t.p_m.push_back(q.p_m);
    t.yaw_rad.push_back(q.yaw_rad);
    t.roll_rad.push_back(q.roll_rad);
  }
  return t;
}

std::string SplitWarning(const std::string& path, const RealLog& log) {
  if (log.segments.size() < 2) return "";
  double longest = 0.0;
  for (const LogSegment& s : log.segments) longest = std::max(longest, s.t1_s - s.t0_s);
  return path + ": the log is split into " + std::to_string(log.segments.size()) + " segments at gaps over " +
         FormatFixed(log.report.max_gap_s, 2) + " s (the longest segment " + FormatFixed(longest, 1) + " s of " +
         FormatFixed(log.t1_s() - log.t0_s(), 1) + " s); all of them are compared";
}

nlohmann::ordered_json CompareLogs(const RealLog& real, const std::string& real_path, const RealLog& sim,
                                   const std::string& sim_path, const Scene* scene, const CompareOptions& o,
                                   const std::string& out, const nlohmann::ordered_json& extra, OutputSet* files) {
  const CleaningOptions& cl = o.reading.cleaning;
  Track ts = TrackOf(sim.Samples());
  for (double& t : ts.t_s) t += o.sim_clock_offset_s;  // on the real clock
  const Track tr = TrackOf(real.Samples());
  TrackComparison c = Compare(ts, tr, o.max_shift_s);
  const double log_span = real.t1_s() - real.t0_s(), span = c.last_s - c.first_s;
  if (c.compared < o.min_samples || span < o.min_overlap * log_span - 1e-9)
    throw InputError(real_path + ": only " + std::to_string(c.compared) + " of its " + std::to_string(tr.t_s.size()) +
                     " samples (" + FormatFixed(span, 2) + " s of " + FormatFixed(log_span, 2) +
                     " s) overlap the sim's track; a comparison needs at least " + std::to_string(o.min_samples) +
                     " samples over " + FormatFixed(100.0 * o.min_overlap, 0) + "% of the log" +
                     (real.report.rows > real.report.kept ? " (cleaning removed: " + real.report.WhatWasRemoved().substr(2) + ")" : ""));

  nlohmann::ordered_json rep = extra;
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  for (const auto& [path, log] : {std::pair<const std::string*, const RealLog*>{&real_path, &real}, {&sim_path, &sim}}) {
    const std::string w = SplitWarning(*path, *log);
    if (w.empty()) continue;
    std::fprintf(stderr, "warning: %s\n", w.c_str());
    warnings.push_back(w);
  }
  rep["warnings"] = warnings;
  rep["real"] = {{"file", real_path}, {"cleaning", real.report.ToJson(real.segments, cl)}};
  rep["sim"] = {{"file", sim_path}, {"cleaning", sim.report.ToJson(sim.segments, cl)}};
  rep["compared"] = {{"how", "at the real samples, the sim's track interpolated there"},
                     {"samples", c.compared},
                     {"of_kept", tr.t_s.size()},
                     {"rows_read", real.report.rows},
                     {"first_s", c.first_s},
                     {"last_s", c.last_s},
                     {"span_s", span},
                     {"log_span_s", log_span},
                     {"fraction_of_log", log_span > 0.0 ? span / log_span : 1.0}};
  rep["metrics"] = Metrics(c, ts, tr, scene);
  if (o.sim_clock_offset_s != 0.0) rep["metrics"]["sim_clock_offset_s"] = o.sim_clock_offset_s;
  // the real track on the sim's clock, and the error at each compared sample, for the pictures.
  std::string clean = "t,x,y,yaw\n", err = "t,error_m\n";
  std::vector<double> t_aligned = tr.t_s;  // ts is on the real clock but for the searched shift
  for (double& x : t_aligned) x -= c.shift_s;
  const Sampled aligned = SampleAt(ts, t_aligned);
  for (size_t i = 0; i < tr.t_s.size(); ++i) {
    const double t_sim = tr.t_s[i] - c.shift_s - o.sim_clock_offset_s;
    clean += FormatDouble(t_sim) + "," + FormatDouble(tr.p_m[i].x()) + "," + FormatDouble(tr.p_m[i].y()) + "," +
             FormatDouble(tr.yaw_rad[i]) + "\n";
    if (aligned.inside[i]) err += FormatDouble(t_sim) + "," + FormatDouble((aligned.p_m[i] - tr.p_m[i]).norm()) + "\n";
  }
  files->Add(out + "/report.json", rep.dump(2) + "\n");
  files->Add(out + "/real_aligned.csv", clean);
  files->Add(out + "/error.csv", err);
  return rep;
}

nlohmann::ordered_json CompareToDir(const std::string& real_path, const std::string& sim_path, const Scene* scene,
                                    const CompareOptions& o, const std::string& out,
                                    const nlohmann::ordered_json& extra) {
  const CleaningOptions& cl = o.reading.cleaning;
  CheckCleaning(cl);
  const RealLog real = ImportLog(ReadTextFile(real_path), real_path, o.reading.format, o.reading.capture, cl);
  // the simulator's own trajectory is read as a plain log in the pool frame, through the same cleaning.
  const RealLog sim = ImportLog(ReadTextFile(sim_path), sim_path, "plain", CaptureParams{}, cl);
  OutputSet files;
  nlohmann::ordered_json rep = CompareLogs(real, real_path, sim, sim_path, scene, o, out, extra, &files);
  files.Commit();
  return rep;
}

}  // namespace tacksim
