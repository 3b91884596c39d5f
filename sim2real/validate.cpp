#include "sim2real/validate.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/quantile.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

std::string Where(const std::string& path, const YAML::Node& n) {
  return tacksim::Where(path, n.Mark().line + 1, n.Mark().column + 1);
}

std::string Resolve(const fs::path& base, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (base / p).lexically_normal().string();
}

// a run's or the defaults' keys, as the manifest names them (paths still unresolved to values).
struct RunKeys {
  std::string name, real, sim, scene, transform, body, commands;
  ReplayOptions replay;
  bool shift_given = false;  // a replay searches no shift unless the manifest asks
};

void ApplyKeys(const std::string& manifest, const fs::path& base, const YAML::Node& m, bool run, RunKeys* k) {
  CleaningOptions& cl = k->replay.compare.reading.cleaning;
  for (const auto& kv : m) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (run && key == "name") k->name = v.as<std::string>();
      else if (run && key == "real") k->real = Resolve(base, v.as<std::string>());
      else if (run && key == "sim") k->sim = Resolve(base, v.as<std::string>());
      else if (key == "scene") k->scene = Resolve(base, v.as<std::string>());
      else if (key == "transform") k->transform = Resolve(base, v.as<std::string>());
      else if (key == "body") k->body = v.as<std::string>();
      else if (key == "seed") k->replay.seed = v.as<uint64_t>();
      else if (run && key == "commands") k->replay.commands = Resolve(base, v.as<std::string>());
      else if (key == "commands_offset_s") k->replay.commands_offset_s = v.as<double>();
      else if (key == "format") k->replay.compare.reading.format = v.as<std::string>();
      else if (key == "max_gap_s") cl.max_gap_s = v.as<double>();
      else if (key == "max_speed_mps") cl.max_speed_mps = v.as<double>();
      else if (key == "max_shift_s") k->replay.compare.max_shift_s = v.as<double>(), k->shift_given = true;
      else throw InputError(Where(manifest, kv.first) + ": " + key + ": unknown key");
    } catch (const YAML::BadConversion&) {
      throw InputError(Where(manifest, v) + ": " + key + ": wrong type");
    }
  }
}

// the run's values: its scene loaded (once per file), its capture transform resolved.
CampaignRun Resolved(const std::string& manifest, const YAML::Node& r, RunKeys k,
                     std::map<std::string, std::shared_ptr<const Scene>>* scenes) {
  if (k.real.empty()) throw InputError(Where(manifest, r) + ": a run needs real (and sim, or a scene to replay in)");
  if (k.sim.empty() && k.scene.empty())
    throw InputError(Where(manifest, r) + ": a run without sim is replayed, and needs a scene");
  if (!k.replay.commands.empty() && !k.sim.empty())
    throw InputError(Where(manifest, r) + ": commands drive a replay; this run names its sim run");
  CampaignRun run;
  run.name = k.name;
  run.real = k.real;
  run.sim = k.sim;
  if (!k.scene.empty()) {
    auto& s = (*scenes)[k.scene];
    if (!s) s = std::make_shared<const Scene>(LoadScene(k.scene));
    run.scene = s;
  }
  run.replay = k.replay;
  // a compared run searches the shift, a replayed one runs on the log's clock, unless the manifest says.
  if (!k.shift_given) run.replay.compare.max_shift_s = run.sim.empty() ? 0.0 : CompareOptions{}.max_shift_s;
  run.replay.compare.reading.capture = ResolveCapture(run.scene.get(), k.transform, k.body);
  return run;
}

double Get(const nlohmann::ordered_json& j, std::initializer_list<const char*> path) {
  const nlohmann::ordered_json* p = &j;
  for (const char* k : path) {
    if (!p->contains(k)) return std::numeric_limits<double>::quiet_NaN();
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

// the finite values of one metric over the runs: n, mean, median and the worst (largest |x|).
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
    return {{"n", n}, {"mean", sum / n}, {"median", SortedQuantile(s, 0.5)}, {"worst", worst}};
  }
};

std::string Cell(double v) { return std::isfinite(v) ? FormatDouble(v) : std::string(); }

// validation.csv's row of one run, its figures added to the campaign's.
std::string TableRow(const CampaignRun& run, const nlohmann::ordered_json& rep, std::map<std::string, Stat>* stats) {
  const auto& m = rep["metrics"];
  const auto& cl = rep["real"]["cleaning"];
  double removed = 0.0;
  for (const auto& kv : cl["removed"].items()) removed += kv.value().get<double>();
  std::string row = run.name + "," + run.real;
  for (const char* k : {"time_shift_s", "overlap_s", "position_rmse_m", "heading_rmse_deg", "frechet_m", "dtw_mean_m",
                        "final_position_error_m"})
    row += "," + Cell(Get(m, {k}));
  const double dg = Get(m, {"time_to_goal_s", "real_minus_sim"}), dc = Get(m, {"min_clearance_m", "real_minus_sim"});
  row += "," + Cell(dg) + "," + Cell(dc);
  row += "," + FormatDouble(Get(cl, {"rows"})) + "," + FormatDouble(removed) + "," +
         std::to_string(cl["segments"].size()) + "\n";
  for (const char* k : {"time_shift_s", "position_rmse_m", "heading_rmse_deg", "frechet_m", "dtw_mean_m",
                        "final_position_error_m"})
    (*stats)[k].Add(Get(m, {k}));
  (*stats)["time_to_goal_diff_s"].Add(dg);
  (*stats)["min_clearance_diff_m"].Add(dc);
  return row;
}

}  // namespace

Campaign LoadCampaign(const std::string& manifest, const std::string& version) {
  const std::string text = ReadTextFile(manifest, "", kMaxSceneFileBytes);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowInputError(tacksim::Where(manifest, e.mark.line + 1, e.mark.column + 1), "", e.msg);
  }
  if (!root.IsMap() || !root["runs"] || !root["runs"].IsSequence() || root["runs"].size() == 0)
    throw InputError(manifest + ":1:1: expected 'runs:', a list of {name, real, sim, ...}");
  const fs::path base = fs::path(manifest).parent_path();
  RunKeys defaults;
  defaults.replay.version = version;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "defaults") {
      if (!kv.second.IsMap()) throw InputError(Where(manifest, kv.second) + ": defaults: expected a mapping");
      ApplyKeys(manifest, base, kv.second, false, &defaults);
    } else if (key != "runs") {
      throw InputError(Where(manifest, kv.first) + ": " + key + ": unknown key (defaults, runs)");
    }
  }
  Campaign c;
  c.manifest = manifest;
  std::map<std::string, std::shared_ptr<const Scene>> scenes;
  for (const YAML::Node& r : root["runs"]) {
    if (!r.IsMap()) throw InputError(Where(manifest, r) + ": a run is a mapping {name, real, sim, ...}");
    RunKeys k = defaults;
    k.name = "run" + std::to_string(c.runs.size() + 1);
    ApplyKeys(manifest, base, r, true, &k);
    for (const CampaignRun& o : c.runs)
      if (o.name == k.name) throw InputError(Where(manifest, r) + ": name " + k.name + " given twice");
    c.runs.push_back(Resolved(manifest, r, k, &scenes));
  }
  return c;
}

std::string RunCampaign(const Campaign& c, const std::string& out, const CampaignHooks& hooks) {
  StagedDir dir(out, "validate writes a new directory");
  std::string table =
      "name,real,time_shift_s,overlap_s,position_rmse_m,heading_rmse_deg,frechet_m,dtw_mean_m,final_position_error_m,"
      "time_to_goal_diff_s,min_clearance_diff_m,rows,removed,segments\n";
  std::map<std::string, Stat> stats;
  for (const CampaignRun& run : c.runs) {
    const std::string run_dir = dir.path() + "/runs/" + run.name;
    nlohmann::ordered_json rep;
    if (run.sim.empty()) {  // no sim run named: replay the log in its scene
      rep = ReplayToDir(run.real, *run.scene, run.replay, run_dir).report;
    } else {
      rep = CompareToDir(run.real, run.sim, run.scene.get(), run.replay.compare, run_dir);
    }
    if (hooks.after_run) hooks.after_run(run_dir, run);
    table += TableRow(run, rep, &stats);
    std::fprintf(stderr, "validate %s: RMSE %.4f m, shift %.3f s\n", run.name.c_str(),
                 Get(rep["metrics"], {"position_rmse_m"}), Get(rep["metrics"], {"time_shift_s"}));
  }
  nlohmann::ordered_json summary;
  summary["manifest"] = c.manifest;
  summary["runs"] = c.runs.size();
  for (const auto& [k, st] : stats) summary["metrics"][k] = st.Json();
  OutputSet files;
  files.Add(dir.path() + "/validation.csv", table);
  files.Add(dir.path() + "/summary.json", summary.dump(2) + "\n");
  files.Commit();
  if (hooks.before_commit) hooks.before_commit(dir.path());
  dir.Commit();
  return table;
}

}  // namespace tacksim
