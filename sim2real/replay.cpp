#include "sim2real/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <Eigen/QR>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/parallel.h"
#include "base/quantile.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"

namespace tacksim {
namespace {

// the replay's scene: the boat started in the fitted state, for `duration_s`.
Scene StartScene(const Scene& base, const FittedStart& f, double duration_s) {
  Scene s = base;
  s.start.position_m = f.p_m;
  s.start.heading_rad = f.heading_rad;
  // within the ranges a scene file allows (a glitch in the fit must not launch the boat).
  s.start.speed_mps = std::clamp(f.surge_mps, -1.0, 5.0);
  s.start.sway_mps = std::clamp(f.sway_mps, -2.0, 2.0);
  s.start.yaw_rate_rps = std::clamp(f.yaw_rate_rps, -2.0 * kPi, 2.0 * kPi);
  s.start.heel_rad = std::clamp(f.heel_rad, -0.5, 0.5);  // heeled as the log's boat was (within ±29°)
  s.episode.timeout_s = duration_s;
  return s;
}

nlohmann::ordered_json StartJson(const FittedStart& f) {
  return {{"samples", f.samples},
          {"x_m", f.p_m.x()},
          {"y_m", f.p_m.y()},
          {"heading_deg", f.heading_rad * kRadToDeg},
          {"surge_mps", f.surge_mps},
          {"sway_mps", f.sway_mps},
          {"yaw_rate_dps", f.yaw_rate_rps * kRadToDeg},
          {"heel_deg", f.heel_rad * kRadToDeg}};
}

nlohmann::ordered_json ContactsJson(const Episode& e, double t0_s) {
  nlohmann::ordered_json c = nlohmann::ordered_json::array();
  for (const Episode::Contact& k : e.contacts())
    c.push_back({{"t_s", k.t_s + t0_s}, {"with", k.kind == Outcome::kWall ? "wall" : "obstacle"}});
  return c;
}

// the percentiles of one column of the windows that ran.
nlohmann::ordered_json Distribution(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const auto q = [&](double p) { return SortedQuantile(v, p); };
  double mean = 0.0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  return {{"median", q(0.5)}, {"p10", q(0.1)}, {"p25", q(0.25)}, {"p75", q(0.75)}, {"p90", q(0.9)}, {"mean", mean}};
}

double FitSpan(const LoadedLog& log, const ReplayOptions& o) {
  return o.fit_span_s > 0.0 ? o.fit_span_s : 10.0 * log.log.report.median_interval_s;
}

// multiple shooting: surge speed, yaw rate and heel at the compared samples `t` (log indices `at`)
// up to `end_s`, the sim's at the same times. Speed and turn rate from the samples nearest half a
// second either side (a baseline of 0.8 s at least), for the real boat and the sim alike.
WindowResult::Shoot Shooting(const LoadedLog& log, const std::vector<double>& t, const std::vector<size_t>& at,
                             const Sampled& sim, double end_s) {
  constexpr double kHalf = 0.5, kMinBase = 0.8;
  WindowResult::Shoot s;
  size_t last = 0;
  while (last < t.size() && t[last] <= end_s + 1e-9) ++last;
  for (size_t k = 0; k < last; ++k) {
    if (!sim.inside[k]) continue;
    const LogSample& r = log.samples[at[k]];
    if (std::isfinite(r.roll_rad) && !sim.roll_rad.empty()) {
      s.heel_rad += std::abs(sim.roll_rad[k] - r.roll_rad);
      ++s.heel_samples;
    }
    size_t a = k, b = k;
    while (a > 0 && sim.inside[a - 1] && t[a - 1] >= t[k] - kHalf - 1e-9) --a;
    while (b + 1 < last && sim.inside[b + 1] && t[b + 1] <= t[k] + kHalf + 1e-9) ++b;
    const double dt = t[b] - t[a];
    if (dt < kMinBase || t[k] - t[a] < 0.5 * kMinBase || t[b] - t[k] < 0.5 * kMinBase) continue;
    const LogSample &ra = log.samples[at[a]], &rb = log.samples[at[b]];
    const Eigen::Vector2d real_bow(std::cos(r.yaw_rad), std::sin(r.yaw_rad)),
        sim_bow(std::cos(sim.yaw_rad[k]), std::sin(sim.yaw_rad[k]));
    const double real_u = (rb.p_m - ra.p_m).dot(real_bow) / dt, sim_u = (sim.p_m[b] - sim.p_m[a]).dot(sim_bow) / dt;
    const double real_r = WrapAngle(rb.yaw_rad - ra.yaw_rad) / dt, sim_r = WrapAngle(sim.yaw_rad[b] - sim.yaw_rad[a]) / dt;
    s.surge_mps += std::abs(sim_u - real_u);
    s.yaw_rate_rps += std::abs(sim_r - real_r);
    ++s.motion_samples;
  }
  if (s.motion_samples) {
    s.surge_mps /= static_cast<double>(s.motion_samples);
    s.yaw_rate_rps /= static_cast<double>(s.motion_samples);
  }
  if (s.heel_samples) s.heel_rad /= static_cast<double>(s.heel_samples);
  return s;
}

WindowResult RunWindow(const LoadedLog& log, const Scene& scene, const ReplayOptions& o, int index) {
  WindowResult w;
  w.index = index;
  w.t0_s = log.log.t0_s() + index * o.window_s;
  w.t1_s = w.t0_s + o.window_s;
  // the window starts at its first moment with enough samples around it for the fit: its own
  // start, or a later sample within its first half (tracking lost at the start).
  const double span = FitSpan(log, o);
  w.start_s = w.t0_s;
  w.start = FitStart(log.samples, w.start_s, span);
  for (size_t i = 0; !w.start.ok && i < log.samples.size(); ++i) {
    const double ti = log.samples[i].t_s;
    if (ti <= w.t0_s) continue;
    if (ti > w.t0_s + 0.5 * o.window_s) break;
    const FittedStart f = FitStart(log.samples, ti, span);
    if (f.ok) w.start = f, w.start_s = ti;
  }
  if (!w.start.ok) {
    w.status = "skipped: no time in its first half with 4 samples within " + FormatFixed(0.5 * span, 2) + " s";
    return w;
  }
  std::vector<double> t;
  std::vector<size_t> at;
  for (size_t i = 0; i < log.samples.size(); ++i)
    if (log.samples[i].t_s >= w.start_s && log.samples[i].t_s <= w.t1_s + 1e-9) at.push_back(i), t.push_back(log.samples[i].t_s);
  // its end: the last sample in it, in its second half at least.
  if (t.empty() || t.back() < w.t0_s + 0.5 * o.window_s) {
    w.status = "skipped: no sample in its second half";
    return w;
  }
  w.end_s = t.back();
  Episode e(StartScene(scene, w.start, w.t1_s - w.start_s), o.seed, std::make_unique<HoldHeading>(w.start.heading_rad));
  e.set_run_to_timeout(true);
  e.set_actuator_source(CommandPlayback(log.commands, w.start_s));
  e.Run();
  w.contacts = static_cast<int>(e.contacts().size());
  const Sampled sim = SampleAt(TrackOf(e.trajectory(), w.start_s), t);
  double sp = 0.0, sy = 0.0;
  long last = -1;  // the last sample of the distances' 1 s thinning
  for (size_t k = 0; k < t.size(); ++k) {
    if (!sim.inside[k]) continue;
    const LogSample& r = log.samples[at[k]];
    if (last < 0 || t[k] >= t[last] + 1.0 - 1e-9 || k + 1 == t.size()) {
      if (last >= 0) {
        w.real_distance_m += (r.p_m - log.samples[at[last]].p_m).norm();
        w.sim_distance_m += (sim.p_m[k] - sim.p_m[last]).norm();
      }
      last = static_cast<long>(k);
    }
    const double dp = (sim.p_m[k] - r.p_m).norm(), dy = WrapAngle(sim.yaw_rad[k] - r.yaw_rad);
    sp += dp * dp;
    sy += dy * dy;
    ++w.samples;
    w.end_position_error_m = dp;
    w.end_heading_error_rad = std::abs(dy);
  }
  const double n = static_cast<double>(std::max(1L, w.samples));
  w.position_rmse_m = std::sqrt(sp / n);
  w.heading_rmse_rad = std::sqrt(sy / n);
  w.shoot = Shooting(log, t, at, sim, w.start_s + o.shoot_s);
  if (o.window_trajectories) w.trajectory = e.trajectory();
  return w;
}

std::string WindowsCsv(const std::vector<WindowResult>& ws) {
  std::string s =
      "window,t0_s,t1_s,start_s,end_s,status,samples,end_position_error_m,end_heading_error_deg,position_rmse_m,heading_rmse_deg,"
      "contacts,start_x_m,start_y_m,start_heading_deg,start_surge_mps,start_sway_mps,start_yaw_rate_dps,"
      "shoot_surge_error_mps,shoot_yaw_rate_error_dps,shoot_heel_error_deg\n";
  for (const WindowResult& w : ws) {
    const bool ok = w.status == "ok";
    const auto num = [&](double v) { return ok ? FormatDouble(v) : std::string(); };
    std::string status = w.status;
    std::replace(status.begin(), status.end(), ',', ';');
    s += std::to_string(w.index) + "," + FormatDouble(w.t0_s) + "," + FormatDouble(w.t1_s) + "," + num(w.start_s) + "," +
         num(w.end_s) + "," + status + "," +
         std::to_string(w.samples) + "," + num(w.end_position_error_m) + "," + num(w.end_heading_error_rad * kRadToDeg) +
         "," + num(w.position_rmse_m) + "," + num(w.heading_rmse_rad * kRadToDeg) + "," + std::to_string(w.contacts) +
         "," + num(w.start.p_m.x()) + "," + num(w.start.p_m.y()) + "," + num(w.start.heading_rad * kRadToDeg) + "," +
         num(w.start.surge_mps) + "," + num(w.start.sway_mps) + "," + num(w.start.yaw_rate_rps * kRadToDeg) + "," +
         (ok && w.shoot.motion_samples ? FormatDouble(w.shoot.surge_mps) : std::string()) + "," +
         (ok && w.shoot.motion_samples ? FormatDouble(w.shoot.yaw_rate_rps * kRadToDeg) : std::string()) + "," +
         (ok && w.shoot.heel_samples ? FormatDouble(w.shoot.heel_rad * kRadToDeg) : std::string()) + "\n";
  }
  return s;
}

void WarnCoverage(const LogCommands& cmd, double t0, double t1) {
  if (cmd.t_s.front() > t0 + 0.5 || cmd.t_s.back() < t1 - 0.5)
    std::fprintf(stderr, "warning: %s: the commands cover %.2f-%.2f s of the log's %.2f-%.2f s; the ends are held\n",
                 cmd.file.c_str(), cmd.t_s.front(), cmd.t_s.back(), t0, t1);
}

ReplayResult Windowed(const LoadedLog& log, const Scene& scene, const ReplayOptions& o, const std::string& out) {
  if (log.commands.t_s.empty())
    throw InputError(log.path + ": a windowed replay needs recorded rudder and sheet commands (capture.rudder, "
                     "capture.sheet or --commands)");
  const std::vector<WindowResult> ws = ReplayWindows(log, scene, o);
  if (ws.empty())
    throw InputError(log.path + ": the log's " + FormatFixed(log.log.t1_s() - log.log.t0_s(), 1) +
                     " s hold no window of " + FormatDouble(o.window_s) + " s");
  std::vector<double> ep, eh, rp, rh;
  long ok = 0, contacts = 0;
  for (const WindowResult& w : ws) {
    if (w.status != "ok") continue;
    ++ok;
    contacts += w.contacts;
    ep.push_back(w.end_position_error_m);
    eh.push_back(w.end_heading_error_rad * kRadToDeg);
    rp.push_back(w.position_rmse_m);
    rh.push_back(w.heading_rmse_rad * kRadToDeg);
  }
  nlohmann::ordered_json rep;
  rep["replay"] = "windowed, open loop: recorded rudder and sheet, each window from the log's state at its start";
  rep["real"] = {{"file", log.path}, {"cleaning", log.log.report.ToJson(log.log.segments, o.compare.reading.cleaning)}};
  rep["commands"] = {{"file", log.commands.file}, {"rows", log.commands.rows}, {"used", log.commands.t_s.size()},
                     {"skipped", log.commands.skipped}, {"offset_s", o.commands_offset_s}};
  rep["windows"] = {{"window_s", o.window_s},     {"fit_span_s", FitSpan(log, o)},
                    {"seed", o.seed},             {"count", ws.size()},
                    {"ok", ok},                   {"skipped", static_cast<long>(ws.size()) - ok},
                    {"contacts", contacts},       {"end_position_error_m", Distribution(ep)},
                    {"end_heading_error_deg", Distribution(eh)}, {"position_rmse_m", Distribution(rp)},
                    {"heading_rmse_deg", Distribution(rh)}};
  OutputSet files;
  files.Add(out + "/report.json", rep.dump(2) + "\n");
  files.Add(out + "/windows.csv", WindowsCsv(ws));
  if (o.window_trajectories)
    for (const WindowResult& w : ws)
      if (w.status == "ok") {
        char name[32];
        std::snprintf(name, sizeof name, "/windows/%04d.csv", w.index);
        files.Add(out + name, TrajectoryCsv(w.trajectory));
      }
  files.Commit();
  ReplayResult res;
  res.report = rep;
  char b[256];
  std::snprintf(b, sizeof b,
                "replay in %zu windows of %.3g s (%ld run): at their ends, position error median %.3f m, heading error "
                "median %.1f deg",
                ws.size(), o.window_s, ok, ep.empty() ? 0.0 : rep["windows"]["end_position_error_m"]["median"].get<double>(),
                eh.empty() ? 0.0 : rep["windows"]["end_heading_error_deg"]["median"].get<double>());
  res.line = b;
  return res;
}

// a whole replay starts at the first sample with enough samples after it for the fit (one-sided).
FittedStart FirstStart(const LoadedLog& log, const ReplayOptions& o, double* t0) {
  const double first = log.log.t0_s(), last = log.log.t1_s();
  FittedStart start;
  for (const LogSample& q : log.samples) {
    if (q.t_s > last - 0.05 * (last - first)) break;  // not within the last 5% of the log
    *t0 = q.t_s;
    if ((start = FitStart(log.samples, *t0, 2.0 * FitSpan(log, o))).ok) break;
  }
  if (!start.ok) throw InputError(log.path + ": cannot fit the start state anywhere in the log: " + start.why);
  if (*t0 > first)
    std::fprintf(stderr, "warning: %s: the replay starts at %.2f s, the first sample with enough after it for the fit\n",
                 log.path.c_str(), *t0);
  return start;
}

// sim/summary.json of a whole replay.
nlohmann::ordered_json ReplaySummary(const Episode& e, const LoadedLog& log, const ReplayOptions& o,
                                     const FittedStart& start, double t0) {
  nlohmann::ordered_json summary = EpisodeSummary(e, o.seed, o.version);
  summary["replay_of"] = log.path;
  summary["replay"] = log.commands.t_s.empty() ? "closed loop: the scene's policy" : "open loop: recorded rudder and sheet";
  summary["start"] = StartJson(start);
  summary["start"]["fit_span_s"] = FitSpan(log, o);
  summary["start"]["t_s"] = t0;
  summary["contacts"] = ContactsJson(e, t0);
  if (!log.commands.t_s.empty())
    summary["commands"] = {{"file", log.commands.file}, {"rows", log.commands.rows},
                           {"used", log.commands.t_s.size()}, {"skipped", log.commands.skipped},
                           {"offset_s", o.commands_offset_s}};
  return summary;
}

// the contacts' warning on stderr, and the terminal's one line.
std::string ReplayLine(const Episode& e, const LoadedLog& log, const ReplayOptions& o, double t0,
                       const nlohmann::ordered_json& m) {
  if (!e.contacts().empty())
    std::fprintf(stderr, "warning: %s: the sim made %zu contact%s with the walls or an obstacle (the first at %.2f s)%s\n",
                 log.path.c_str(), e.contacts().size(), e.contacts().size() == 1 ? "" : "s", e.contacts()[0].t_s + t0,
                 o.stop_at_contact ? " and stopped there (--stop-at-contact)" : "; it went on");
  char b[320];
  std::snprintf(b, sizeof b,
                "replay (%s): %s after %.1f s of the log's %.1f s; against the log: RMSE %.4f m, heading RMSE %.1f deg, "
                "Frechet %.4f m, shift %.3f s",
                log.commands.t_s.empty() ? "closed loop" : "open loop", OutcomeName(e.outcome()), e.time_s(),
                log.log.t1_s() - log.log.t0_s(), m["position_rmse_m"].get<double>(),
                m["heading_rmse_deg"].is_number() ? m["heading_rmse_deg"].get<double>() : 0.0,
                m["frechet_m"].get<double>(), m["time_shift_s"].get<double>());
  return b;
}

}  // namespace

Episode::ActuatorSource CommandPlayback(const LogCommands& cmd, double t0_s) {
  size_t cursor = 0;
  return [&cmd, t0_s, cursor](double t, double* rudder, double* sheet) mutable {
    CommandsAt(cmd, t + t0_s, &cursor, rudder, sheet);
    return true;
  };
}

std::vector<Episode::ActuatorSource> RecordedBoatSources(const Scene& scene, std::vector<LogCommands>* keep) {
  keep->assign(scene.boats.size() + 1, LogCommands{});
  std::vector<Episode::ActuatorSource> out(scene.boats.size() + 1);
  for (size_t i = 0; i < scene.boats.size(); ++i) {
    const OtherBoatParams& b = scene.boats[i];
    if (b.controller != BoatController::kRecorded) continue;
    const std::string key = "boats[" + std::to_string(i) + "].commands";
    LogCommands& cmd = (*keep)[i + 1];
    const CaptureParams& cap = scene.capture;
    if (!ReadCommands(ReadTextFile(b.commands, key), b.commands, cap, 0.0, &cmd))
      throw InputError(b.commands + ":1: " + key + ": expected the columns capture.columns.t, capture.rudder.column and "
                       "capture.sheet.column name (" + cap.columns.t + ", " + cap.rudder.column + ", " + cap.sheet.column + ")");
    if (cmd.t_s.size() < 2)
      throw InputError(b.commands + ": " + key + ": fewer than two rows with rudder and sheet (" + std::to_string(cmd.skipped) +
                       " left out)");
    out[i + 1] = CommandPlayback(cmd, cmd.t_s.front());
  }
  return out;
}

void CommandsAt(const LogCommands& c, double t, size_t* cursor, double* rudder, double* sheet) {
  size_t& k = *cursor;
  if (k >= c.t_s.size() || c.t_s[k] > t) k = 0;  // an earlier time than the last call's: from the start
  while (k + 1 < c.t_s.size() && c.t_s[k + 1] <= t) ++k;
  const size_t j = std::min(k + 1, c.t_s.size() - 1);
  const double f = j == k ? 0.0 : std::clamp((t - c.t_s[k]) / (c.t_s[j] - c.t_s[k]), 0.0, 1.0);
  *rudder = c.rudder_rad[k] + f * (c.rudder_rad[j] - c.rudder_rad[k]);
  *sheet = c.sheet_rad[k] + f * (c.sheet_rad[j] - c.sheet_rad[k]);
}

Track TrackOf(const std::vector<TrajectoryRow>& rows, double t0_s) {
  Track t;
  for (const TrajectoryRow& r : rows) {
    t.t_s.push_back(r.t + t0_s);
    t.p_m.emplace_back(r.x, r.y);
    t.yaw_rad.push_back(r.yaw);
    t.roll_rad.push_back(r.roll);
  }
  return t;
}

FittedStart FitStart(const std::vector<LogSample>& samples, double t_s, double span_s) {
  FittedStart f;
  std::vector<const LogSample*> near;
  for (const LogSample& s : samples)
    if (std::abs(s.t_s - t_s) <= 0.5 * span_s + 1e-9) near.push_back(&s);
  f.samples = static_cast<int>(near.size());
  if (near.size() < 4) {
    f.why = "fewer than 4 samples within " + FormatFixed(0.5 * span_s, 2) + " s of its start";
    return f;
  }
  // least squares: value(t) = a + b·τ + c·τ² with τ = (t − t_s)/span, the heading unwrapped from
  // the first sample. A parabola, not a line: at a log's start the samples all lie after t_s,
  // where a line's slope would be the velocity half a span later.
  const long n = static_cast<long>(near.size());
  bool roll = true;
  for (const LogSample* s : near) roll &= std::isfinite(s->roll_rad);
  Eigen::MatrixXd A(n, 3), B(n, 4);
  double yaw = near[0]->yaw_rad;
  for (long i = 0; i < n; ++i) {
    const LogSample& s = *near[static_cast<size_t>(i)];
    yaw += WrapAngle(s.yaw_rad - yaw);
    const double tau = (s.t_s - t_s) / span_s;
    A.row(i) << 1.0, tau, tau * tau;
    B.row(i) << s.p_m.x(), s.p_m.y(), yaw, roll ? s.roll_rad : 0.0;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 3) {
    f.why = "its start samples span too little time";
    return f;
  }
  const Eigen::Matrix<double, 3, 4> c = qr.solve(B);  // rows: value, slope·span, curvature·span²
  const Eigen::Vector4d value = c.row(0).transpose(), slope = c.row(1).transpose() / span_s;
  f.ok = true;
  f.p_m = value.head<2>();
  f.heading_rad = WrapAngle(value.z());
  const Eigen::Vector2d fwd(std::cos(f.heading_rad), std::sin(f.heading_rad)), port(-fwd.y(), fwd.x());
  f.surge_mps = slope.head<2>().dot(fwd);
  f.sway_mps = slope.head<2>().dot(port);
  f.yaw_rate_rps = slope.z();
  f.heel_rad = value.w();
  return f;
}

LoadedLog LoadLog(const std::string& real_path, const ReplayOptions& o) {
  CheckCleaning(o.compare.reading.cleaning);
  LoadedLog l;
  l.path = real_path;
  l.log = ImportLog(ReadTextFile(real_path), real_path, o.compare.reading.format, o.compare.reading.capture,
                    o.compare.reading.cleaning);
  l.samples = l.log.Samples();
  if (static_cast<long>(l.samples.size()) < o.compare.min_samples)
    throw InputError(real_path + ": only " + std::to_string(l.samples.size()) + " usable samples of " +
                     std::to_string(l.log.report.rows) + " rows; a replay needs at least " +
                     std::to_string(o.compare.min_samples));
  if (!o.commands.empty()) {
    if (!ReadCommands(ReadTextFile(o.commands), o.commands, o.compare.reading.capture, o.commands_offset_s, &l.commands))
      throw InputError(o.commands + ":1: expected the columns capture.columns.t, capture.rudder.column and "
                       "capture.sheet.column name (" + o.compare.reading.capture.columns.t + ", " +
                       o.compare.reading.capture.rudder.column + ", " + o.compare.reading.capture.sheet.column + ")");
  } else {
    l.commands = l.log.commands;
    for (double& t : l.commands.t_s) t += o.commands_offset_s;
  }
  if (!l.commands.file.empty() && l.commands.t_s.size() < 2)
    throw InputError(l.commands.file + ": fewer than two rows with rudder and sheet (" +
                     std::to_string(l.commands.skipped) + " left out)");
  if (l.commands.t_s.size() >= 2) WarnCoverage(l.commands, l.log.t0_s(), l.log.t1_s());
  return l;
}

std::vector<WindowResult> ReplayWindows(const LoadedLog& log, const Scene& scene, const ReplayOptions& o) {
  if (!(o.window_s > 0.0)) throw InputError("--window-s: must be > 0");
  const int n = static_cast<int>(std::floor((log.log.t1_s() - log.log.t0_s()) / o.window_s + 1e-9));
  std::vector<WindowResult> ws(static_cast<size_t>(std::max(0, n)));
  ParallelFor(ws.size(), o.jobs, [&](size_t i) {
    if (std::chrono::steady_clock::now() > o.deadline) {
      ws[i].index = static_cast<int>(i);
      ws[i].status = kOutOfTime;
      return;
    }
    ws[i] = RunWindow(log, scene, o, static_cast<int>(i));
  });
  return ws;
}

ReplayResult ReplayToDir(const std::string& real_path, const Scene& scene, const ReplayOptions& o,
                         const std::string& out) {
  const LoadedLog log = LoadLog(real_path, o);
  // a policy where the recorded commands sail the boat would be read and then ignored: refused.
  if (!o.policy.empty() && !log.commands.t_s.empty())
    throw InputError("--policy " + o.policy + ": " + real_path +
                     " has recorded rudder and sheet commands, and they drive the replay; no policy is used");
  if (o.window_s > 0.0) return Windowed(log, scene, o, out);
  double t0 = 0.0;
  const FittedStart start = FirstStart(log, o, &t0);
  const Scene s = StartScene(scene, start, log.log.t1_s() - t0);
  const bool open_loop = !log.commands.t_s.empty();
  std::unique_ptr<Guidance> guidance;
  if (open_loop) {
    guidance = std::make_unique<HoldHeading>(start.heading_rad);  // steers nothing: the actuators are replayed
  } else {
    if (o.policy.empty())
      std::fprintf(stderr, "no rudder and sheet columns: closed loop with the scene's policy (trained now)\n");
    guidance = std::make_unique<PolicyExecutor>(LoadOrTrainPolicy(s, o.policy), s);
  }
  Episode e(s, o.seed, std::move(guidance));
  e.set_run_to_timeout(!o.stop_at_contact);
  if (open_loop) e.set_actuator_source(CommandPlayback(log.commands, t0));
  e.Run();
  const nlohmann::ordered_json summary = ReplaySummary(e, log, o, start, t0);
  nlohmann::ordered_json what = {
      {"replay", summary["replay"]},
      {"start", summary["start"]},
      {"sim_covers_s", e.time_s()},
      {"sim_covers_fraction", e.time_s() / std::max(1e-9, log.log.t1_s() - log.log.t0_s())},
      {"contacts", summary["contacts"]},
      {"at_contact", o.stop_at_contact ? "stop" : "go on"}};
  if (open_loop) what["commands"] = summary["commands"];
  CompareOptions co = o.compare;
  co.sim_clock_offset_s = t0;
  // the sim's files and the comparison's are written together: a refused comparison leaves nothing.
  ReplayResult res;
  const std::string trajectory = TrajectoryCsv(e.trajectory());
  res.sim_trajectory = out + "/sim/trajectory.csv";
  OutputSet files;
  files.Add(res.sim_trajectory, trajectory);
  files.Add(out + "/sim/summary.json", summary.dump(2) + "\n");
  const RealLog sim = ImportLog(trajectory, res.sim_trajectory, "plain", CaptureParams{}, o.compare.reading.cleaning);
  res.report = CompareLogs(log.log, real_path, sim, res.sim_trajectory, &scene, co, out, what, &files);
  files.Commit();
  res.line = ReplayLine(e, log, o, t0, res.report["metrics"]);
  return res;
}

}  // namespace tacksim
