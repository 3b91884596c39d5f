#include "batch/suite.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "base/csv.h"
#include "base/error.h"
#include "base/format.h"
#include "batch/fleet_runs.h"
#include "batch/runs.h"
#include "policy/qlearning.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

bool Reached(Outcome o) { return o == Outcome::kGoal; }
bool Struck(Outcome o) { return o == Outcome::kCollision; }

// the policy `p` sails `s` with: an untrained table of the scene's own maze, or its maze trained.
std::shared_ptr<const Policy> PolicyFor(const SuiteScene& s, SuitePolicy p) {
  switch (p) {
    case SuitePolicy::kExecutorAlone:
      return std::make_shared<const Policy>(MakePolicy(BuildMaze(MazeSpecFromScene(s.c2f)), s.c2f.policy));
    case SuitePolicy::kCoarse: return LoadOrTrainPolicy(s.coarse, "");
    case SuitePolicy::kCoarseToFine: return LoadOrTrainPolicy(s.c2f, "");
    case SuitePolicy::kMoving: return LoadOrTrainPolicy(s.moving, "");
  }
  return nullptr;
}

const Scene& SceneFor(const SuiteScene& s, SuitePolicy p) {
  return p == SuitePolicy::kCoarse ? s.coarse : p == SuitePolicy::kMoving ? s.moving : s.c2f;
}

// a scene with other boats: `p` sails boat 0, the others as the file has them; boat 0's runs.
void SailPool(const SuiteScene& s, SuitePolicy p, const SuiteOptions& o, const std::function<void()>& tick,
              const std::function<void(const RunRecord&)>& add) {
  std::vector<std::shared_ptr<const Policy>> policies = FleetPolicies(s.pool);
  policies[0] = PolicyFor(s, p);
  const auto runs = RunFleetSeeds(SceneFor(s, p), policies, o.first_seed, o.seeds, o.jobs, [&](long) { tick(); });
  for (size_t k = 0; k < runs.size(); ++k) {
    const FleetBoatResult& b = runs[k][0];
    RunRecord r;
    r.seed = o.first_seed + k;
    r.outcome = b.outcome;
    r.time_s = b.time_s;
    r.min_clearance_m = b.min_clearance_m;
    r.path_length_m = b.path_length_m;
    r.heading_rms_deg = b.heading_rms_deg;
    r.max_heel_deg = b.max_heel_deg;
    r.tacks = b.tacks;
    r.fine_entries = b.fine_entries;
    r.fine_time_s = b.fine_time_s;
    r.diverged_reason = b.diverged_reason;
    add(r);
  }
}

constexpr SuitePolicy kAllPolicies[] = {SuitePolicy::kExecutorAlone, SuitePolicy::kCoarse, SuitePolicy::kCoarseToFine,
                                        SuitePolicy::kMoving};

std::string Rate(const Proportion& p) {
  return FormatFixed(p.p, 3) + " [" + FormatFixed(p.lo, 3) + ", " + FormatFixed(p.hi, 3) + "]";
}

std::string Pvalue(double p) {
  if (!std::isfinite(p)) return "—";
  return p < 1e-4 ? "<0.0001" : FormatFixed(p, 4);
}

}  // namespace

const char* SuitePolicyName(SuitePolicy p) {
  switch (p) {
    case SuitePolicy::kExecutorAlone: return "executor";
    case SuitePolicy::kCoarse: return "coarse";
    case SuitePolicy::kCoarseToFine: return "c2f";
    case SuitePolicy::kMoving: return "moving";
  }
  return "?";
}

std::vector<SuitePolicy> ParseSuitePolicies(const std::string& text, const std::string& flag) {
  if (text.empty()) throw InputError(flag + ": empty; expected executor, coarse, c2f or moving, comma-separated");
  std::vector<SuitePolicy> out;
  size_t b = 0;
  for (;;) {
    const size_t e = text.find(',', b);
    const std::string name = text.substr(b, e == std::string::npos ? std::string::npos : e - b);
    bool found = false;
    for (SuitePolicy p : kAllPolicies)
      if (name == SuitePolicyName(p)) {
        if (std::find(out.begin(), out.end(), p) != out.end())
          throw InputError(flag + " " + text + ": " + Quoted(name) + " twice");
        out.push_back(p);
        found = true;
      }
    if (!found) throw InputError(flag + " " + text + ": " + Quoted(name) + ": expected executor, coarse, c2f or moving");
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

SuiteScene LoadSuiteScene(const std::string& file) {
  const SceneSource source(file);
  const Scene pool = source.With({});
  for (size_t i = 0; i < pool.boats.size(); ++i)
    if (pool.boats[i].controller == BoatController::kRecorded)
      throw InputError(file + ": boats[" + std::to_string(i) + "].controller: recorded: a suite does not replay commands "
                       "(tacksim fleet does)");
  return {file, source.With({ParseOverride("policy.mode=coarse")}), source.With({ParseOverride("policy.mode=c2f")}),
          source.With({ParseOverride("policy.mode=moving"), ParseOverride("policy.episodes=" + std::to_string(kMovingEpisodes))}),
          source.With({})};
}

double McNemarExact(int b, int c) {
  const int n = b + c, k = std::min(b, c);
  if (n == 0) return 1.0;
  // 2 · P(X ≤ k), X ~ Binomial(n, 1/2), summed in logs (n is at most the seeds)
  double tail = 0.0;
  for (int i = 0; i <= k; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, 2.0 * tail);
}

std::vector<SuiteCell> RunSuite(const std::vector<SuiteScene>& scenes, const SuiteOptions& o,
                                const std::function<void(long, long)>& progress) {
  if (o.seeds < 1) throw InputError("--seeds: must be >= 1");
  if (o.policies.empty()) throw InputError("--policies: at least one");
  std::vector<int> indices(static_cast<size_t>(o.seeds));
  for (int i = 0; i < o.seeds; ++i) indices[static_cast<size_t>(i)] = i;
  const long total = static_cast<long>(scenes.size() * o.policies.size()) * o.seeds;
  long done = 0;
  std::vector<SuiteCell> cells;
  for (const SuiteScene& s : scenes) {
    std::vector<Outcome> executor;  // the executor alone's outcome of each seed, when it sailed
    for (SuitePolicy p : o.policies) {
      SuiteCell cell;
      cell.scene = s.c2f.name;
      cell.file = s.file;
      cell.policy = p;
      std::vector<Outcome> outcomes;
      BatchAccumulator acc;
      cell.runs_csv = RunsCsvHeader();
      const auto tick = [&] {
        if (progress) progress(++done, total);
      };
      const auto add = [&](const RunRecord& r) {
        acc.Add(r);
        outcomes.push_back(r.outcome);
        cell.runs_csv += RunsCsvRow(r);
      };
      if (s.pool.boats.empty()) {
        RunSeeds(SceneFor(s, p), PolicyFor(s, p), o.first_seed, indices, o.jobs, [&](const RunRecord& r) {
          add(r);
          tick();
        });
      } else {
        SailPool(s, p, o, tick, add);
      }
      cell.stats = acc.Stats();
      if (p == SuitePolicy::kExecutorAlone) {
        executor = outcomes;
      } else if (!executor.empty()) {
        for (size_t i = 0; i < outcomes.size(); ++i) {
          cell.goal_gained += Reached(outcomes[i]) && !Reached(executor[i]);
          cell.goal_lost += !Reached(outcomes[i]) && Reached(executor[i]);
          cell.collision_added += Struck(outcomes[i]) && !Struck(executor[i]);
          cell.collision_removed += !Struck(outcomes[i]) && Struck(executor[i]);
        }
        cell.goal_p = McNemarExact(cell.goal_gained, cell.goal_lost);
        cell.collision_p = McNemarExact(cell.collision_added, cell.collision_removed);
      }
      cells.push_back(cell);
    }
  }
  return cells;
}

std::string SuiteCsv(const std::vector<SuiteCell>& cells) {
  std::string csv =
      "scene,file,policy,episodes,goal_rate,goal_ci_lo,goal_ci_hi,goal_or_adjacent_rate,goal_or_adjacent_ci_lo,"
      "goal_or_adjacent_ci_hi,collision_rate,collision_ci_lo,collision_ci_hi,wall_rate,wall_ci_lo,wall_ci_hi,"
      "timeout_rate,timeout_ci_lo,timeout_ci_hi,mean_min_clearance_m,mean_time_to_goal_s,goal_gained,goal_lost,"
      "goal_p,collision_added,collision_removed,collision_p\n";
  const auto prob = [](double p) { return std::isfinite(p) ? FormatDouble(p) : std::string(); };
  for (const SuiteCell& c : cells) {
    const BatchStats& s = c.stats;
    const bool paired = std::isfinite(c.goal_p);
    csv += CsvField(c.scene) + "," + CsvField(c.file) + "," + SuitePolicyName(c.policy) + "," + std::to_string(s.n) +
           "," + ProportionCsv(s.goal) + ProportionCsv(s.goal_or_adjacent) + ProportionCsv(s.collision) +
           ProportionCsv(s.wall) + ProportionCsv(s.timeout) +
           (s.min_clearance_m.n ? FormatFixed(s.min_clearance_m.mean, 4) : "") + "," +
           (s.time_to_goal_s.n ? FormatFixed(s.time_to_goal_s.mean, 3) : "") + "," +
           (paired ? std::to_string(c.goal_gained) + "," + std::to_string(c.goal_lost) : ",") + "," + prob(c.goal_p) +
           "," + (paired ? std::to_string(c.collision_added) + "," + std::to_string(c.collision_removed) : ",") + "," +
           prob(c.collision_p) + "\n";
  }
  return csv;
}

std::string SuiteMarkdown(const std::vector<SuiteCell>& cells, const SuiteOptions& o) {
  std::vector<std::string> scenes;
  for (const SuiteCell& c : cells)
    if (std::find(scenes.begin(), scenes.end(), c.scene) == scenes.end()) scenes.push_back(c.scene);
  const auto find = [&](const std::string& scene, SuitePolicy p) -> const SuiteCell* {
    for (const SuiteCell& c : cells)
      if (c.scene == scene && c.policy == p) return &c;
    return nullptr;
  };
  std::string md;
  const auto table = [&](const char* title, const Proportion BatchStats::*rate) {
    md += std::string("**") + title + "**, " + std::to_string(o.seeds) + " seeds from " + std::to_string(o.first_seed) +
          " each (Wilson 95% intervals)\n\n| scene |";
    for (SuitePolicy p : o.policies) md += std::string(" ") + SuitePolicyName(p) + " |";
    md += "\n|---|";
    for (size_t i = 0; i < o.policies.size(); ++i) md += "---|";
    md += "\n";
    for (const std::string& s : scenes) {
      md += "| " + s + " |";
      for (SuitePolicy p : o.policies) md += " " + Rate(find(s, p)->stats.*rate) + " |";
      md += "\n";
    }
    md += "\n";
  };
  table("Goal rate", &BatchStats::goal);
  table("Collision rate", &BatchStats::collision);
  // the verdicts: a trained policy beats the executor alone when their goal intervals do not meet
  const bool have_executor =
      std::find(o.policies.begin(), o.policies.end(), SuitePolicy::kExecutorAlone) != o.policies.end();
  if (!have_executor) return md;
  md += "**Against the executor alone** (the same seeds; gained/lost: seeds that reached the goal with the "
        "trained table and not without it, and the other way; p: McNemar's exact test)\n\n"
        "| scene | policy | goal: gained / lost, p | collision: added / removed, p | goal intervals apart |\n"
        "|---|---|---|---|---|\n";
  for (const std::string& s : scenes) {
    const SuiteCell* e = find(s, SuitePolicy::kExecutorAlone);
    for (SuitePolicy p : o.policies) {
      if (p == SuitePolicy::kExecutorAlone) continue;
      const SuiteCell* c = find(s, p);
      const char* verdict = c->stats.goal.lo > e->stats.goal.hi   ? "better"
                            : c->stats.goal.hi < e->stats.goal.lo ? "worse"
                                                                  : "no (they overlap)";
      md += "| " + s + " | " + SuitePolicyName(p) + " | " + std::to_string(c->goal_gained) + " / " +
            std::to_string(c->goal_lost) + ", " + Pvalue(c->goal_p) + " | " + std::to_string(c->collision_added) +
            " / " + std::to_string(c->collision_removed) + ", " + Pvalue(c->collision_p) + " | " + verdict + " |\n";
    }
  }
  return md + "\n";
}

}  // namespace tacksim
