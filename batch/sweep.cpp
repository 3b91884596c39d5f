#include "batch/sweep.h"

#include "base/error.h"
#include "base/format.h"
#include "batch/runs.h"
#include "batch/stats.h"
#include "sim/policy_bridge.h"

namespace tacksim {
namespace {

// one sweep.csv row's figures after the swept values.
std::string SweepRow(const BatchStats& s) {
  return std::to_string(s.n) + "," + ProportionCsv(s.goal) + ProportionCsv(s.goal_or_adjacent) +
         ProportionCsv(s.collision) +
         (s.min_clearance_m.n ? FormatFixed(s.min_clearance_m.mean, 4) : "") + "," +
         (s.time_to_goal_s.n ? FormatFixed(s.time_to_goal_s.mean, 3) : "") + "," +
         FormatFixed(s.heading_rms_deg.mean, 3) + "," + FormatFixed(s.mean_tacks, 3) + "\n";
}

}  // namespace

SweepAxis ParseSweepAxis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("--set " + text + ": expected KEY=V1,V2,...");
  SweepAxis ax;
  ax.key = text.substr(0, eq);
  const std::string rest = text.substr(eq + 1);
  size_t pos = 0;
  while (pos <= rest.size()) {
    const size_t comma = rest.find(',', pos);
    const std::string v = rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (v.empty()) throw InputError("--set " + text + ": empty value in the list");
    ax.values.push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return ax;
}

std::vector<std::vector<std::string>> SweepCombinations(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<std::string>> combos{{}};
  for (const SweepAxis& ax : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : combos)
      for (const std::string& v : ax.values) {
        next.push_back(c);
        next.back().push_back(v);
      }
    combos = std::move(next);
  }
  return combos;
}

std::string RunSweep(const std::vector<SweepAxis>& axes, const std::vector<std::vector<std::string>>& combos,
                     const std::vector<Scene>& scenes, const SweepOptions& o,
                     const std::function<void(long, long)>& progress) {
  if (o.seeds < 1) throw InputError("--seeds: must be >= 1");
  for (const Scene& s : scenes) s.RequireOneBoat();
  std::string csv;
  for (const SweepAxis& ax : axes) csv += ax.key + ",";
  csv +=
      "episodes,goal_rate,goal_ci_lo,goal_ci_hi,goal_or_adjacent_rate,goal_or_adjacent_ci_lo,goal_or_adjacent_ci_hi,"
      "collision_rate,collision_ci_lo,collision_ci_hi,mean_min_clearance_m,mean_time_to_goal_s,mean_heading_rms_deg,"
      "mean_tacks\n";
  const long total = static_cast<long>(combos.size()) * o.seeds;
  long done = 0;
  std::vector<int> indices(static_cast<size_t>(o.seeds));
  for (int i = 0; i < o.seeds; ++i) indices[static_cast<size_t>(i)] = i;
  for (size_t c = 0; c < combos.size(); ++c) {
    BatchAccumulator acc;
    RunSeeds(scenes[c], LoadOrTrainPolicy(scenes[c], o.policy_file), o.first_seed, indices, o.jobs, [&](const RunRecord& r) {
      acc.Add(r);
      if (progress) progress(++done, total);
    });
    for (const std::string& v : combos[c]) csv += v + ",";
    csv += SweepRow(acc.Stats());
  }
  return csv;
}

}  // namespace tacksim
