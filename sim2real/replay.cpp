#include "sim2real/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>

#include "base/csv.h"
#include "base/error.h"
#include "base/files.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"

namespace tacksim {
namespace {

// recorded actuator positions: t and rudder, and sheet (or sail), radians, on the log's clock.
struct Commands {
  std::string file;
  std::vector<double> t, rudder, sheet;
  long rows = 0, skipped = 0;  ///< data rows, and rows left out for an empty command cell
};

// reads the t, rudder and sheet (or sail) columns of a CSV, `offset_s` added to its times; false
// when the header lacks them. A cell that is not a number throws naming the file and line.
bool ReadCommands(const std::string& text, const std::string& path, double offset_s, Commands* c) {
  const std::vector<std::string> lines = CsvLines(text);
  if (lines.empty()) return false;
  std::map<std::string, int> col;
  const std::vector<std::string> head = CsvCells(lines[0]);
  for (size_t i = 0; i < head.size(); ++i) col[head[i]] = static_cast<int>(i);
  const char* sheet = col.count("sheet") ? "sheet" : "sail";
  if (!col.count("t") || !col.count("rudder") || !col.count(sheet)) return false;
  c->file = path;
  for (size_t li = 1; li < lines.size(); ++li) {
    const std::vector<std::string> f = CsvCells(lines[li]);
    if (f.size() == 1 && f[0].empty()) continue;
    ++c->rows;
    bool empty = false;
    const auto at = [&](const char* n) {
      const size_t i = static_cast<size_t>(col[n]);
      if (i >= f.size() || f[i].empty()) {
        empty = true;
        return 0.0;
      }
      char* end = nullptr;
      const double v = std::strtod(f[i].c_str(), &end);
      if (*end != '\0' || !std::isfinite(v))
        throw InputError(path + ":" + std::to_string(li + 1) + ": " + n + ": not a number: '" + f[i] + "'");
      return v;
    };
    const double t = at("t"), r = at("rudder"), sh = at(sheet);
    if (empty) {
      ++c->skipped;
      continue;
    }
    if (!c->t.empty() && t + offset_s <= c->t.back())
      throw InputError(path + ":" + std::to_string(li + 1) + ": t: not after the previous row");
    c->t.push_back(t + offset_s);
    c->rudder.push_back(r);
    c->sheet.push_back(sh);
  }
  return true;
}

// the replay's scene: the real boat's start (pose, and surge from the first two samples) and
// the log's length.
Scene StartLikeTheLog(const Scene& base, const LogSegment& seg) {
  Scene s = base;
  const LogSample& p0 = seg.samples[0];
  const LogSample& p1 = seg.samples[1];
  const Eigen::Vector2d v = (p1.p_m - p0.p_m) / (p1.t_s - p0.t_s);
  s.start.position_m = p0.p_m;
  s.start.heading_rad = p0.yaw_rad;
  s.start.speed_mps = std::clamp(v.dot(Eigen::Vector2d(std::cos(p0.yaw_rad), std::sin(p0.yaw_rad))), 0.0, 2.0);
  s.episode.timeout_s = seg.samples.back().t_s - p0.t_s;
  return s;
}

// the recorded commands: a side file (ReplayOptions::commands), else a plain log's own columns.
// False when there are none (closed loop).
bool FindCommands(const ReplayOptions& o, const std::string& real_path, const std::string& text,
                  const RealLog& real, const LogSegment& seg, Commands* cmd) {
  bool open_loop = false;
  if (!o.commands.empty()) {
    if (!ReadCommands(ReadTextFile(o.commands), o.commands, o.commands_offset_s, cmd))
      throw InputError(o.commands + ":1: expected columns t, rudder and sheet (or sail)");
    open_loop = true;
  } else if (real.report.format == "plain") {
    open_loop = ReadCommands(text, real_path, o.commands_offset_s, cmd);
  }
  if (!open_loop) return false;
  if (cmd->t.size() < 2)
    throw InputError(cmd->file + ": fewer than two rows with rudder and sheet (" + std::to_string(cmd->skipped) +
                     " with empty cells)");
  const double t0 = seg.samples.front().t_s, t1 = seg.samples.back().t_s;
  if (cmd->t.front() > t0 + 0.5 || cmd->t.back() < t1 - 0.5)
    std::fprintf(stderr, "warning: %s: the commands cover %.2f-%.2f s of the log's %.2f-%.2f s; the ends are held\n",
                 cmd->file.c_str(), cmd->t.front(), cmd->t.back(), t0, t1);
  return true;
}

// the recorded commands interpolated on the sim's clock (`t0_s` on the log's).
Episode::ActuatorSource Playback(const Commands& cmd, double t0_s) {
  size_t k = 0;
  return [&cmd, t0_s, k](double t, double* rudder, double* sheet) mutable {
    const double tt = t + t0_s;
    while (k + 1 < cmd.t.size() && cmd.t[k + 1] <= tt) ++k;
    const size_t j = std::min(k + 1, cmd.t.size() - 1);
    const double f =
        j == k || cmd.t[j] <= cmd.t[k] ? 0.0 : std::clamp((tt - cmd.t[k]) / (cmd.t[j] - cmd.t[k]), 0.0, 1.0);
    *rudder = cmd.rudder[k] + f * (cmd.rudder[j] - cmd.rudder[k]);
    *sheet = cmd.sheet[k] + f * (cmd.sheet[j] - cmd.sheet[k]);
    return true;
  };
}

}  // namespace

ReplayResult ReplayToDir(const std::string& real_path, const Scene& scene, const ReplayOptions& o,
                         const std::string& out) {
  CheckCleaning(o.compare.reading.cleaning);
  const std::string text = ReadTextFile(real_path);
  const RealLog real = ImportLog(text, real_path, o.compare.reading.format, o.compare.reading.capture,
                                 o.compare.reading.cleaning);
  const LogSegment& seg = LongestSegment(real);
  if (seg.samples.size() < 2) throw InputError(real_path + ": too short to replay (fewer than two samples)");
  const Scene s = StartLikeTheLog(scene, seg);
  Commands cmd;
  const bool open_loop = FindCommands(o, real_path, text, real, seg, &cmd);
  std::unique_ptr<Guidance> guidance;
  if (open_loop) {
    guidance = std::make_unique<HoldHeading>(seg.samples[0].yaw_rad);  // steers nothing: the actuators are replayed
  } else {
    if (o.policy.empty())
      std::fprintf(stderr, "no rudder and sheet columns: closed loop with the scene's policy (trained now)\n");
    guidance = std::make_unique<PolicyExecutor>(LoadOrTrainPolicy(s, o.policy), s);
  }
  Episode e(s, o.seed, std::move(guidance));
  if (open_loop) e.set_actuator_source(Playback(cmd, seg.samples[0].t_s));
  e.Run();
  nlohmann::ordered_json summary = EpisodeSummary(e, o.seed, o.version);
  summary["replay_of"] = real_path;
  summary["replay"] = open_loop ? "open loop: recorded rudder and sheet" : "closed loop: the scene's policy";
  if (open_loop)
    summary["commands"] = {{"file", cmd.file},         {"rows", cmd.rows},
                           {"used", cmd.t.size()},     {"skipped_empty", cmd.skipped},
                           {"offset_s", o.commands_offset_s}};
  ReplayResult res;
  res.sim_trajectory = out + "/sim/trajectory.csv";
  OutputSet files;
  files.Add(res.sim_trajectory, TrajectoryCsv(e.trajectory()));
  files.Add(out + "/sim/summary.json", summary.dump(2) + "\n");
  files.Commit();
  nlohmann::ordered_json what = {{"replay", summary["replay"]}};
  if (open_loop) what["commands"] = summary["commands"];
  res.report = CompareToDir(real_path, res.sim_trajectory, &scene, o.compare, out, what);
  const auto& m = res.report["metrics"];
  char b[256];
  std::snprintf(b, sizeof b, "replay (%s): %s after %.1f s; against the log: RMSE %.4f m, Frechet %.4f m, shift %.3f s",
                open_loop ? "open loop" : "closed loop", OutcomeName(e.outcome()), e.time_s(),
                m["position_rmse_m"].get<double>(), m["frechet_m"].get<double>(), m["time_shift_s"].get<double>());
  res.line = b;
  return res;
}

}  // namespace tacksim
