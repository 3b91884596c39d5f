#include "sim2real/validate.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "base/csv.h"
#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/quantile.h"
#include "sim/scene_io.h"
#include "sim/yaml_reader.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

std::string Resolve(const fs::path& base, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (base / p).lexically_normal().string();
}

// what a manifest's defaults: may set, and a run too (a run's own keys override the defaults).
struct ManifestDefaults {
  std::string scene, transform, body, format = "auto";
  uint64_t seed = 0;
  double commands_offset_s = 0.0, max_gap_s = 0.0, max_speed_mps = 3.0;
  double max_shift_s = -1.0;  // below its range: not given (a compared run then searches, a replay does not)
  template <class A>
  void Serialize(A& a) {
    a.String("scene", scene);
    a.String("transform", transform);
    a.String("body", body);
    a.Choice("format", format, {"auto", "motive", "vicon", "plain"});
    a.Seed("seed", seed);
    a.Scalar("commands_offset_s", commands_offset_s,
             Between(-1e7, 1e7, "a servo log's clock against the capture's: seconds to days, as --commands-offset-s"));
    a.Scalar("max_gap_s", max_gap_s, Between(0.0, 3600.0, "0: the log's own rule; a gap up to an hour"));
    a.Scalar("max_speed_mps", max_speed_mps, Between(0.01, 100.0, "the fastest the tracked body may move"));
    a.Scalar("max_shift_s", max_shift_s, Between(0.0, 3600.0, "a clock shift searched within this"));
  }
};

// one run of runs:.
struct ManifestRun {
  std::string name, real, sim, commands;
  ManifestDefaults d;
  template <class A>
  void Serialize(A& a) {
    a.String("name", name);
    a.String("real", real);
    a.String("sim", sim);
    a.String("commands", commands);
    d.Serialize(a);
  }
};

// the manifest's root: defaults: and runs: (read by hand, each run over a copy of the defaults).
struct ManifestRoot {
  ManifestDefaults defaults;
  template <class A>
  void Serialize(A& a) {
    a.Struct("defaults", defaults);
    a.Known("runs");  // read below, run by run
  }
};

// the run's values: its paths resolved against the manifest's folder, its scene loaded (once
// per file), its capture transform resolved. `where` is the run's place in the manifest.
CampaignRun Resolved(const std::string& where, const fs::path& base, const ManifestRun& k, const std::string& version,
                     std::map<std::string, std::shared_ptr<const Scene>>* scenes) {
  if (k.real.empty()) throw InputError(where + ": a run needs real (and sim, or a scene to replay in)");
  if (k.sim.empty() && k.d.scene.empty()) throw InputError(where + ": a run without sim is replayed, and needs a scene");
  if (!k.commands.empty() && !k.sim.empty())
    throw InputError(where + ": commands drive a replay; this run names its sim run");
  CampaignRun run;
  run.name = k.name;
  run.real = Resolve(base, k.real);
  run.sim = Resolve(base, k.sim);
  if (!k.d.scene.empty()) {
    auto& s = (*scenes)[Resolve(base, k.d.scene)];
    if (!s) s = std::make_shared<const Scene>(LoadScene(Resolve(base, k.d.scene)));
    run.scene = s;
  }
  ReplayOptions& r = run.replay;
  r.version = version;
  r.seed = k.d.seed;
  r.commands = Resolve(base, k.commands);
  r.commands_offset_s = k.d.commands_offset_s;
  r.compare.reading.format = k.d.format;
  r.compare.reading.cleaning.max_gap_s = k.d.max_gap_s;
  r.compare.reading.cleaning.max_speed_mps = k.d.max_speed_mps;
  // a compared run searches the shift, a replayed one runs on the log's clock, unless the manifest says.
  r.compare.max_shift_s = k.d.max_shift_s >= 0.0 ? k.d.max_shift_s : run.sim.empty() ? 0.0 : CompareOptions{}.max_shift_s;
  r.compare.reading.capture = ResolveCapture(run.scene.get(), Resolve(base, k.d.transform), k.d.body);
  if (run.scene) r.compare.reading.cleaning.upwind_rad = run.scene->control.upwind_rad;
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
  std::string row = CsvField(run.name) + "," + CsvField(run.real);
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
  return LoadCampaignFromString(ReadTextFile(manifest, "", kMaxSceneFileBytes), manifest,
                                fs::path(manifest).parent_path().string(), version);
}

Campaign LoadCampaignFromString(const std::string& text, const std::string& manifest, const std::string& base_dir,
                                const std::string& version) {
  const YAML::Node root = yaml::ParseYaml(text, manifest);
  yaml::LoadContext ctx;
  const fs::path base(base_dir);
  ManifestRoot m;
  yaml::YamlReader(root, manifest, base.string(), "", &ctx, false).Read(m);
  const YAML::Node runs = root["runs"];
  if (!runs || !runs.IsSequence() || runs.size() == 0)
    throw InputError(yaml::Where(manifest, runs ? runs.Mark() : root.Mark()) + ": runs: expected a list of {name, real, sim, ...}");
  if (runs.size() > kMaxCampaignRuns)
    throw InputError(yaml::Where(manifest, runs.Mark()) + ": runs: has " + std::to_string(runs.size()) +
                     " runs; the limit is " + std::to_string(kMaxCampaignRuns));
  Campaign c;
  c.manifest = manifest;
  std::map<std::string, std::shared_ptr<const Scene>> scenes;
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string key = "runs[" + std::to_string(i) + "]";
    ManifestRun k;
    k.d = m.defaults;
    k.name = "run" + std::to_string(i + 1);
    yaml::YamlReader(runs[i], manifest, base.string(), key, &ctx, false).Read(k);
    // the name is a folder under runs/: never a path that leaves it.
    const std::string at = ctx.where_set.count(key + ".name") ? ctx.where_set[key + ".name"] : yaml::Where(manifest, runs[i].Mark());
    if (const std::string problem = NameProblem(k.name, kMaxRunNameLength); !problem.empty())
      throw InputError(at + ": " + key + ".name: " + problem);
    for (const CampaignRun& o : c.runs)
      if (o.name == k.name) throw InputError(at + ": " + key + ".name: " + Quoted(k.name) + " is given twice");
    c.runs.push_back(Resolved(yaml::Where(manifest, runs[i].Mark()), base, k, version, &scenes));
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
