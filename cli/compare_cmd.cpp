#include "cli/compare_cmd.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "cli/batch_cmd.h"
#include "policy/table_file.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "tacksim_version.h"
#include "sim/compare.h"
#include "sim/csv.h"
#include "sim/episode.h"
#include "sim/mocap_log.h"
#include "sim/output.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

std::string Where(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1) + ":" + std::to_string(n.Mark().column + 1);
}

/// The capture-to-pool transform: one already resolved, else --transform FILE, else the scene's
/// `capture:` section, else the formats' defaults; --body names the rigid body over any.
CaptureParams CaptureOf(const CompareArgs& a) {
  CaptureParams c = a.capture            ? *a.capture
                    : !a.transform.empty() ? LoadCaptureFile(a.transform)
                    : !a.scene.empty()     ? LoadScene(a.scene).capture
                                           : CaptureParams{};
  if (!a.body.empty()) c.body = a.body;
  return c;
}

CleaningOptions CleaningOf(const CompareArgs& a) {
  if (!(a.rate_hz > 0.0)) throw InputError("--rate-hz: must be > 0");
  if (!(a.max_gap_s > 0.0)) throw InputError("--max-gap-s: must be > 0");
  if (!(a.max_speed_mps > 0.0)) throw InputError("--max-speed-mps: must be > 0");
  CleaningOptions o;
  o.max_gap_s = a.max_gap_s;
  o.max_speed_mps = a.max_speed_mps;
  o.rate_hz = a.rate_hz;
  return o;
}

const LogSegment& Longest(const RealLog& log) {
  size_t best = 0;
  for (size_t i = 1; i < log.segments.size(); ++i)
    if (log.segments[i].samples.size() > log.segments[best].samples.size()) best = i;
  return log.segments[best];
}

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

}  // namespace

nlohmann::ordered_json CompareToDir(const CompareArgs& a, const nlohmann::ordered_json& extra) {
  const CaptureParams frame = CaptureOf(a);
  const CleaningOptions o = CleaningOf(a);
  const RealLog real = ImportLog(ReadTextFile(a.real), a.real, a.format, frame, o);
  // the simulator's own trajectory is read as a plain log in the pool frame, through the same cleaning.
  const RealLog sim = ImportLog(ReadTextFile(a.sim), a.sim, "plain", CaptureParams{}, o);
  const double dt = 1.0 / a.rate_hz;
  const Track2 ts = TrackOf(Longest(sim), dt), tr = TrackOf(Longest(real), dt);
  const TrackComparison c = Compare(ts, tr, a.max_shift_s);
  // the real clock minus the sim clock at matching samples.
  const double shift_s = (tr.t0_s - ts.t0_s) + c.shift_samples * dt;

  nlohmann::ordered_json rep = extra;
  rep["real"] = {{"file", a.real}, {"cleaning", real.report.ToJson(real.segments, o)}};
  rep["sim"] = {{"file", a.sim}, {"cleaning", sim.report.ToJson(sim.segments, o)}};
  rep["compared"] = "the longest segment of each, resampled at " + FormatDouble(a.rate_hz) + " Hz";
  nlohmann::ordered_json m;
  m["time_shift_s"] = shift_s;
  m["overlap_s"] = c.overlap * dt;
  m["position_rmse_m"] = c.position_rmse_m;
  m["heading_rmse_deg"] = Finite(c.heading_rmse_rad * kRadToDeg);
  m["frechet_m"] = c.frechet_m;
  m["dtw_mean_m"] = c.dtw_mean_m;
  m["final_position_error_m"] = c.final_position_error_m;
  if (!a.scene.empty()) {
    const Scene s = LoadScene(a.scene);
    const double gs = TimeToGoal(ts, s), gr = TimeToGoal(tr, s);
    const double cs = MinClearance(ts, s), cr = MinClearance(tr, s);
    m["time_to_goal_s"] = {{"sim", Finite(gs)}, {"real", Finite(gr)}, {"real_minus_sim", Finite(gr - gs)}};
    m["min_clearance_m"] = {{"sim", Finite(cs)}, {"real", Finite(cr)}, {"real_minus_sim", Finite(cr - cs)},
                            {"of", "the logged reference point to the obstacle footprints"}};
  }
  rep["metrics"] = m;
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
  OutputSet out;
  out.Add(a.out + "/report.json", rep.dump(2) + "\n");
  out.Add(a.out + "/real_aligned.csv", clean);
  out.Add(a.out + "/error.csv", err);
  out.Commit();
  if (a.plot) {
    RunPlot({"error", a.out + "/error.csv", "--out", a.out + "/error.png"});
    if (!a.scene.empty()) {
      RunPlotOnPool(a.scene, {"trajectories", a.sim, a.out + "/real_aligned.csv", "--labels", "sim", "real", "--title",
                              "real against sim"},
                    a.out + "/overlay.png");
    }
  }
  return rep;
}

int RunCompareCmd(const CompareArgs& a) {
  const nlohmann::ordered_json rep = CompareToDir(a);
  const auto& m = rep["metrics"];
  std::fprintf(stderr, "compare: shift %.3f s, position RMSE %.4f m, Frechet %.4f m, DTW %.4f m over %.1f s\n",
               m["time_shift_s"].get<double>(), m["position_rmse_m"].get<double>(), m["frechet_m"].get<double>(),
               m["dtw_mean_m"].get<double>(), m["overlap_s"].get<double>());
  std::printf("%s/report.json\n", a.out.c_str());
  if (a.plot) std::printf("%s/error.png\n", a.out.c_str());
  if (a.plot && !a.scene.empty()) std::printf("%s/overlay.png\n", a.out.c_str());
  return 0;
}

}  // namespace tacksim

namespace tacksim {
namespace {

namespace fs = std::filesystem;

std::string Resolve(const fs::path& base, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (base / p).lexically_normal().string();
}

struct Stat {
  std::vector<double> v;
  void Add(double x) {
    if (std::isfinite(x)) v.push_back(x);
  }
  nlohmann::ordered_json Json() const {
    if (v.empty()) return {{"n", 0}};
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    double sum = 0.0, worst = 0.0;
    for (double x : s) {
      sum += x;
      if (std::abs(x) > std::abs(worst)) worst = x;
    }
    const size_t n = s.size();
    const double median = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    return {{"n", n}, {"mean", sum / n}, {"median", median}, {"worst", worst}};
  }
};

double Get(const nlohmann::ordered_json& j, std::initializer_list<const char*> path) {
  const nlohmann::ordered_json* p = &j;
  for (const char* k : path) {
    if (!p->contains(k)) return std::numeric_limits<double>::quiet_NaN();
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

int RunValidateCmd(const ValidateArgs& a) {
  const std::string text = ReadTextFile(a.manifest);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(a.manifest + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap() || !root["runs"] || !root["runs"].IsSequence() || root["runs"].size() == 0)
    throw InputError(a.manifest + ":1:1: expected 'runs:', a list of {name, real, sim, ...}");
  const fs::path base = fs::path(a.manifest).parent_path();
  CompareArgs defaults;
  defaults.plot = a.plot;
  // what a replayed run adds to its comparison: the sim's seed and a commands file.
  struct Replayed {
    uint64_t seed = 0;
    std::string commands;
    double commands_offset_s = 0.0;
  };
  Replayed replay_defaults;
  const auto apply = [&](const YAML::Node& m, CompareArgs* c, Replayed* rp, std::string* name, bool run) {
    for (const auto& kv : m) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      try {
        if (run && key == "name") *name = v.as<std::string>();
        else if (run && key == "real") c->real = Resolve(base, v.as<std::string>());
        else if (run && key == "sim") c->sim = Resolve(base, v.as<std::string>());
        else if (key == "scene") c->scene = Resolve(base, v.as<std::string>());
        else if (key == "transform") c->transform = Resolve(base, v.as<std::string>());
        else if (key == "body") c->body = v.as<std::string>();
        else if (key == "seed") rp->seed = v.as<uint64_t>();
        else if (run && key == "commands") rp->commands = Resolve(base, v.as<std::string>());
        else if (key == "commands_offset_s") rp->commands_offset_s = v.as<double>();
        else if (key == "format") c->format = v.as<std::string>();
        else if (key == "rate_hz") c->rate_hz = v.as<double>();
        else if (key == "max_gap_s") c->max_gap_s = v.as<double>();
        else if (key == "max_speed_mps") c->max_speed_mps = v.as<double>();
        else if (key == "max_shift_s") c->max_shift_s = v.as<double>();
        else throw InputError(Where(a.manifest, kv.first) + ": " + key + ": unknown key");
      } catch (const YAML::BadConversion&) {
        throw InputError(Where(a.manifest, v) + ": " + key + ": wrong type");
      }
    }
  };
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "defaults") {
      std::string unused;
      if (!kv.second.IsMap()) throw InputError(Where(a.manifest, kv.second) + ": defaults: expected a mapping");
      apply(kv.second, &defaults, &replay_defaults, &unused, false);
    } else if (key != "runs") {
      throw InputError(Where(a.manifest, kv.first) + ": " + key + ": unknown key (defaults, runs)");
    }
  }
  std::error_code ec;
  if (fs::exists(a.out, ec)) throw InputError(a.out + ": exists; validate writes a new directory");
  const fs::path out(a.out);
  const std::string tmp = (out.parent_path() / ("." + out.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
  struct Run {
    std::string name;
    CompareArgs c;
    Replayed replay;
  };
  std::vector<Run> runs;
  for (const YAML::Node& r : root["runs"]) {
    if (!r.IsMap()) throw InputError(Where(a.manifest, r) + ": a run is a mapping {name, real, sim, ...}");
    CompareArgs c = defaults;
    Replayed rp = replay_defaults;
    std::string name = "run" + std::to_string(runs.size() + 1);
    apply(r, &c, &rp, &name, true);
    if (c.real.empty()) throw InputError(Where(a.manifest, r) + ": a run needs real (and sim, or a scene to replay in)");
    if (c.sim.empty() && c.scene.empty())
      throw InputError(Where(a.manifest, r) + ": a run without sim is replayed, and needs a scene");
    if (!rp.commands.empty() && !c.sim.empty())
      throw InputError(Where(a.manifest, r) + ": commands drive a replay; this run names its sim run");
    for (const Run& o : runs)
      if (o.name == name) throw InputError(Where(a.manifest, r) + ": name " + name + " given twice");
    runs.push_back({name, c, rp});
  }
  std::string table =
      "name,real,time_shift_s,overlap_s,position_rmse_m,heading_rmse_deg,frechet_m,dtw_mean_m,final_position_error_m,"
      "time_to_goal_diff_s,min_clearance_diff_m,rows,removed,segments\n";
  std::map<std::string, Stat> stats;
  const char* metrics[] = {"time_shift_s", "position_rmse_m", "heading_rmse_deg", "frechet_m", "dtw_mean_m",
                           "final_position_error_m"};
  try {
    for (auto& [name, c, replay] : runs) {
      c.out = tmp + "/runs/" + name;
      nlohmann::ordered_json rep;
      if (c.sim.empty()) {  // no sim run named: replay the log in its scene
        ReplayArgs ra;
        ra.real = c.real;
        ra.scene = c.scene;
        ra.seed = replay.seed;
        ra.commands = replay.commands;
        ra.commands_offset_s = replay.commands_offset_s;
        ra.compare = c;
        std::string line;
        rep = ReplayToDir(ra, &line);
      } else {
        rep = CompareToDir(c);
      }
      const auto& m = rep["metrics"];
      const auto& cl = rep["real"]["cleaning"];
      const double removed = Get(cl, {"removed", "occluded"}) + Get(cl, {"removed", "all_zero"}) +
                             Get(cl, {"removed", "repeated"}) + Get(cl, {"removed", "jumps"});
      std::string row = name + "," + c.real;
      for (const char* k : {"time_shift_s", "overlap_s", "position_rmse_m", "heading_rmse_deg", "frechet_m", "dtw_mean_m",
                            "final_position_error_m"}) {
        const double v = Get(m, {k});
        row += "," + (std::isfinite(v) ? FormatDouble(v) : std::string());
      }
      const double dg = Get(m, {"time_to_goal_s", "real_minus_sim"}), dc = Get(m, {"min_clearance_m", "real_minus_sim"});
      row += "," + (std::isfinite(dg) ? FormatDouble(dg) : std::string()) + "," +
             (std::isfinite(dc) ? FormatDouble(dc) : std::string());
      row += "," + FormatDouble(Get(cl, {"rows"})) + "," + FormatDouble(removed) + "," +
             std::to_string(cl["segments"].size()) + "\n";
      table += row;
      for (const char* k : metrics) stats[k].Add(Get(m, {k}));
      stats["time_to_goal_diff_s"].Add(dg);
      stats["min_clearance_diff_m"].Add(dc);
      std::fprintf(stderr, "validate %s: RMSE %.4f m, shift %.3f s\n", name.c_str(), Get(m, {"position_rmse_m"}),
                   Get(m, {"time_shift_s"}));
    }
    nlohmann::ordered_json summary;
    summary["manifest"] = a.manifest;
    summary["runs"] = runs.size();
    for (const auto& [k, st] : stats) summary["metrics"][k] = st.Json();
    OutputSet o;
    o.Add(tmp + "/validation.csv", table);
    o.Add(tmp + "/summary.json", summary.dump(2) + "\n");
    o.Commit();
    if (a.plot) RunPlot({"campaign", tmp + "/validation.csv", "--out", tmp + "/campaign.png"});
    fs::rename(tmp, a.out, ec);
    if (ec) throw std::runtime_error(a.out + ": cannot write: " + ec.message());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  std::printf("%zu runs\n%s", runs.size(), table.c_str());
  std::printf("%s/validation.csv\n%s/summary.json\n", a.out.c_str(), a.out.c_str());
  if (a.plot) std::printf("%s/campaign.png\n", a.out.c_str());
  return 0;
}

}  // namespace tacksim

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

}  // namespace

nlohmann::ordered_json ReplayToDir(const ReplayArgs& a, std::string* line) {
  const Scene base = LoadScene(a.scene, ParseOverrides(a.sets));
  CompareArgs c = a.compare;
  c.real = a.real;
  if (c.scene.empty()) c.scene = a.scene;
  if (c.transform.empty()) c.capture = base.capture;  // with the replay's --set
  const CaptureParams frame = CaptureOf(c);
  c.capture = frame;
  const CleaningOptions o = CleaningOf(a.compare);
  const std::string text = ReadTextFile(a.real);
  const RealLog real = ImportLog(text, a.real, a.compare.format, frame, o);
  const LogSegment& seg = Longest(real);
  if (seg.samples.size() < 2) throw InputError(a.real + ": too short to replay (fewer than two samples)");
  // start where and as the real boat started: pose, and surge from the first two samples.
  Scene s = base;
  const LogSample& p0 = seg.samples[0];
  const LogSample& p1 = seg.samples[1];
  const Eigen::Vector2d v = (p1.p_m - p0.p_m) / (p1.t_s - p0.t_s);
  s.start.position_m = p0.p_m;
  s.start.heading_rad = p0.yaw_rad;
  s.start.speed_mps = std::clamp(v.dot(Eigen::Vector2d(std::cos(p0.yaw_rad), std::sin(p0.yaw_rad))), 0.0, 2.0);
  s.episode.timeout_s = seg.samples.back().t_s - p0.t_s;
  // the recorded commands: a side file (--commands), else a plain log's own columns.
  Commands cmd;
  bool open_loop = false;
  if (!a.commands.empty()) {
    if (!ReadCommands(ReadTextFile(a.commands), a.commands, a.commands_offset_s, &cmd))
      throw InputError(a.commands + ":1: expected columns t, rudder and sheet (or sail)");
    open_loop = true;
  } else if (real.report.format == "plain") {
    open_loop = ReadCommands(text, a.real, a.commands_offset_s, &cmd);
  }
  if (open_loop && cmd.t.size() < 2)
    throw InputError(cmd.file + ": fewer than two rows with rudder and sheet (" + std::to_string(cmd.skipped) + " with empty cells)");
  if (open_loop && (cmd.t.front() > p0.t_s + 0.5 || cmd.t.back() < seg.samples.back().t_s - 0.5))
    std::fprintf(stderr, "warning: %s: the commands cover %.2f-%.2f s of the log's %.2f-%.2f s; the ends are held\n",
                 cmd.file.c_str(), cmd.t.front(), cmd.t.back(), p0.t_s, seg.samples.back().t_s);
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  std::shared_ptr<const Policy> policy;
  std::unique_ptr<Guidance> guidance;
  if (open_loop) {
    guidance = std::make_unique<HoldHeading>(p0.yaw_rad);  // steers nothing: the actuators are replayed
  } else {
    if (a.policy.empty()) {
      std::fprintf(stderr, "no rudder and sheet columns: closed loop with the scene's policy (trained now)\n");
      policy = std::make_shared<const Policy>(Train(maze, s.policy));
    } else {
      policy = std::make_shared<const Policy>(PolicyFromYaml(ReadTextFile(a.policy), a.policy, maze));
    }
    guidance = std::make_unique<PolicyExecutor>(policy, s);
  }
  Episode e(s, a.seed, std::move(guidance));
  if (open_loop) {
    const double t0 = p0.t_s;
    size_t k = 0;
    e.set_actuator_source([&cmd, t0, k](double t, double* rudder, double* sheet) mutable {
      const double tt = t + t0;
      while (k + 1 < cmd.t.size() && cmd.t[k + 1] <= tt) ++k;
      const size_t j = std::min(k + 1, cmd.t.size() - 1);
      const double f = j == k || cmd.t[j] <= cmd.t[k] ? 0.0 : std::clamp((tt - cmd.t[k]) / (cmd.t[j] - cmd.t[k]), 0.0, 1.0);
      *rudder = cmd.rudder[k] + f * (cmd.rudder[j] - cmd.rudder[k]);
      *sheet = cmd.sheet[k] + f * (cmd.sheet[j] - cmd.sheet[k]);
      return true;
    });
  }
  e.Run();
  nlohmann::ordered_json summary = EpisodeSummary(e, a.seed, TACKSIM_VERSION);
  summary["replay_of"] = a.real;
  summary["replay"] = open_loop ? "open loop: recorded rudder and sheet" : "closed loop: the scene's policy";
  if (open_loop)
    summary["commands"] = {{"file", cmd.file}, {"rows", cmd.rows}, {"used", cmd.t.size()}, {"skipped_empty", cmd.skipped},
                           {"offset_s", a.commands_offset_s}};
  OutputSet out;
  out.Add(a.compare.out + "/sim/trajectory.csv", TrajectoryCsv(e.trajectory()));
  out.Add(a.compare.out + "/sim/summary.json", summary.dump(2) + "\n");
  out.Commit();
  c.sim = a.compare.out + "/sim/trajectory.csv";
  nlohmann::ordered_json what = {{"replay", summary["replay"]}};
  if (open_loop) what["commands"] = summary["commands"];
  const nlohmann::ordered_json rep = CompareToDir(c, what);
  const auto& m = rep["metrics"];
  char b[256];
  std::snprintf(b, sizeof b, "replay (%s): %s after %.1f s; against the log: RMSE %.4f m, Frechet %.4f m, shift %.3f s",
                open_loop ? "open loop" : "closed loop", OutcomeName(e.outcome()), e.time_s(),
                m["position_rmse_m"].get<double>(), m["frechet_m"].get<double>(), m["time_shift_s"].get<double>());
  *line = b;
  return rep;
}

int RunReplayCmd(const ReplayArgs& a) {
  std::string line;
  ReplayToDir(a, &line);
  std::fprintf(stderr, "%s\n", line.c_str());
  std::printf("%s/sim/trajectory.csv\n%s/report.json\n", a.compare.out.c_str(), a.compare.out.c_str());
  return 0;
}

}  // namespace tacksim
