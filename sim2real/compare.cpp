#include "sim2real/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "models/geometry.h"
#include "sim/scene_io.h"
#include "sim2real/metrics.h"

namespace tacksim {
namespace {

Track2 TrackOf(const LogSegment& s, double dt) {
  Track2 t;
  t.t0_s = s.t0_s;
  t.dt_s = dt;
  for (const LogSample& q : s.samples) {
    t.p_m.push_back(q.p_m);
    t.yaw_rad.push_back(q.yaw_rad);
  }
  return t;
}

double Nan() { return std::numeric_limits<double>::quiet_NaN(); }

// time from the track's start to its first sample within the goal radius; NaN if never.
double TimeToGoal(const Track2& t, const Scene& s) {
  for (size_t i = 0; i < t.p_m.size(); ++i)
    if ((t.p_m[i] - s.goal.position_m).norm() <= s.goal.radius_m) return i * t.dt_s;
  return Nan();
}

// smallest distance from the track's points (the boat's reference point) to an obstacle footprint.
double MinClearance(const Track2& t, const Scene& s) {
  double best = std::numeric_limits<double>::infinity();
  for (const ObstacleParams& o : s.obstacles) {
    const Footprint f(o);
    for (const Eigen::Vector2d& p : t.p_m) best = std::min(best, f.Distance(p));
  }
  return best;
}

nlohmann::ordered_json Finite(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

nlohmann::ordered_json Metrics(const TrackComparison& c, const Track2& ts, const Track2& tr, double shift_s,
                               const Scene* scene) {
  nlohmann::ordered_json m;
  m["time_shift_s"] = shift_s;
  m["overlap_s"] = c.overlap * ts.dt_s;
  m["position_rmse_m"] = c.position_rmse_m;
  m["heading_rmse_deg"] = Finite(c.heading_rmse_rad * kRadToDeg);
  m["frechet_m"] = c.frechet_m;
  m["dtw_mean_m"] = c.dtw_mean_m;
  m["final_position_error_m"] = c.final_position_error_m;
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
  if (!(o.rate_hz > 0.0)) throw InputError("--rate-hz: must be > 0");
  if (!(o.max_gap_s > 0.0)) throw InputError("--max-gap-s: must be > 0");
  if (!(o.max_speed_mps > 0.0)) throw InputError("--max-speed-mps: must be > 0");
}

const LogSegment& LongestSegment(const RealLog& log) {
  size_t best = 0;
  for (size_t i = 1; i < log.segments.size(); ++i)
    if (log.segments[i].samples.size() > log.segments[best].samples.size()) best = i;
  return log.segments[best];
}

nlohmann::ordered_json CompareToDir(const std::string& real_path, const std::string& sim_path, const Scene* scene,
                                    const CompareOptions& o, const std::string& out,
                                    const nlohmann::ordered_json& extra) {
  const CleaningOptions& cl = o.reading.cleaning;
  CheckCleaning(cl);
  const RealLog real = ImportLog(ReadTextFile(real_path), real_path, o.reading.format, o.reading.capture, cl);
  // the simulator's own trajectory is read as a plain log in the pool frame, through the same cleaning.
  const RealLog sim = ImportLog(ReadTextFile(sim_path), sim_path, "plain", CaptureParams{}, cl);
  const double dt = 1.0 / cl.rate_hz;
  const Track2 ts = TrackOf(LongestSegment(sim), dt), tr = TrackOf(LongestSegment(real), dt);
  const TrackComparison c = Compare(ts, tr, o.max_shift_s);
  // the real clock minus the sim clock at matching samples.
  const double shift_s = (tr.t0_s - ts.t0_s) + c.shift_samples * dt;

  nlohmann::ordered_json rep = extra;
  rep["real"] = {{"file", real_path}, {"cleaning", real.report.ToJson(real.segments, cl)}};
  rep["sim"] = {{"file", sim_path}, {"cleaning", sim.report.ToJson(sim.segments, cl)}};
  rep["compared"] = "the longest segment of each, resampled at " + FormatDouble(cl.rate_hz) + " Hz";
  rep["metrics"] = Metrics(c, ts, tr, shift_s, scene);
  // the real track on the sim's clock, and the error along the overlap, for the pictures.
  std::string clean = "t,x,y,yaw\n", err = "t,error_m\n";
  for (size_t i = 0; i < tr.p_m.size(); ++i)
    clean += FormatDouble(tr.t0_s + i * dt - shift_s) + "," + FormatDouble(tr.p_m[i].x()) + "," +
             FormatDouble(tr.p_m[i].y()) + "," + FormatDouble(tr.yaw_rad[i]) + "\n";
  for (long i = std::max(0, -c.shift_samples); i < static_cast<long>(ts.p_m.size()); ++i) {
    const long j = i + c.shift_samples;
    if (j >= static_cast<long>(tr.p_m.size())) break;
    err += FormatDouble(ts.t0_s + i * dt) + "," +
           FormatDouble((ts.p_m[static_cast<size_t>(i)] - tr.p_m[static_cast<size_t>(j)]).norm()) + "\n";
  }
  OutputSet files;
  files.Add(out + "/report.json", rep.dump(2) + "\n");
  files.Add(out + "/real_aligned.csv", clean);
  files.Add(out + "/error.csv", err);
  files.Commit();
  return rep;
}

}  // namespace tacksim
