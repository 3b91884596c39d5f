#include "batch/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/format.h"
#include "base/quantile.h"

namespace tacksim {
namespace {

nlohmann::ordered_json ProportionJson(const Proportion& p) {
  return {{"k", p.k}, {"n", p.n}, {"rate", p.p}, {"ci95", {p.lo, p.hi}}};
}

nlohmann::ordered_json SpreadJson(const Spread& s) {
  if (s.n == 0) return {{"n", 0}};
  return {{"n", s.n},     {"mean", s.mean}, {"min", s.min}, {"p5", s.p5},   {"p25", s.p25},
          {"p50", s.p50}, {"p75", s.p75},   {"p95", s.p95}, {"max", s.max}};
}

}  // namespace

Proportion Wilson(int k, int n, double z) {
  Proportion p;
  p.k = k;
  p.n = n;
  if (n <= 0) return p;
  const double nn = n, ph = k / nn, z2 = z * z;
  const double centre = (ph + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(ph * (1 - ph) / nn + z2 / (4 * nn * nn));
  p.p = ph;
  p.lo = k == 0 ? 0.0 : std::max(0.0, centre - half);
  p.hi = k == n ? 1.0 : std::min(1.0, centre + half);
  return p;
}

std::string ProportionCsv(const Proportion& p) {
  return FormatFixed(p.p, 4) + "," + FormatFixed(p.lo, 4) + "," + FormatFixed(p.hi, 4) + ",";
}

Spread SpreadOf(std::vector<double> v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  s.min = v.front();
  s.max = v.back();
  s.p5 = SortedQuantile(v, 0.05);
  s.p25 = SortedQuantile(v, 0.25);
  s.p50 = SortedQuantile(v, 0.50);
  s.p75 = SortedQuantile(v, 0.75);
  s.p95 = SortedQuantile(v, 0.95);
  return s;
}

void BatchAccumulator::Add(const RunRecord& r) {
  ++n_;
  ++by_outcome_[static_cast<int>(r.outcome)];
  if (std::isfinite(r.min_clearance_m)) clearance_.push_back(r.min_clearance_m);
  if (r.outcome == Outcome::kGoal || r.outcome == Outcome::kGoalAdjacent) to_goal_.push_back(r.time_s);
  rms_.push_back(r.heading_rms_deg);
  tacks_ += r.tacks;
}

BatchStats BatchAccumulator::Stats() const {
  BatchStats s;
  s.n = n_;
  std::copy(std::begin(by_outcome_), std::end(by_outcome_), s.by_outcome);
  const auto count = [&](Outcome o) { return s.by_outcome[static_cast<int>(o)]; };
  s.goal = Wilson(count(Outcome::kGoal), s.n);
  s.goal_or_adjacent = Wilson(count(Outcome::kGoal) + count(Outcome::kGoalAdjacent), s.n);
  s.collision = Wilson(count(Outcome::kCollision), s.n);
  s.collision_free = Wilson(s.n - count(Outcome::kCollision), s.n);
  s.wall = Wilson(count(Outcome::kWall), s.n);
  s.timeout = Wilson(count(Outcome::kTimeout), s.n);
  s.diverged = Wilson(count(Outcome::kDiverged), s.n);
  s.min_clearance_m = SpreadOf(clearance_);
  s.time_to_goal_s = SpreadOf(to_goal_);
  s.heading_rms_deg = SpreadOf(rms_);
  s.mean_tacks = s.n ? tacks_ / s.n : 0.0;
  return s;
}

BatchStats ComputeBatchStats(const std::vector<RunRecord>& records) {
  BatchAccumulator acc;
  for (const RunRecord& r : records) acc.Add(r);
  return acc.Stats();
}

nlohmann::ordered_json BatchIdentity::ToJson() const {
  return {{"scene_name", scene_name}, {"scene_sha256", scene_sha256}, {"maze_hash", maze_hash},
          {"policy", policy},         {"first_seed", first_seed},     {"seeds", seeds},
          {"tacksim_version", tacksim_version}};
}

nlohmann::ordered_json BatchSummaryJson(const BatchIdentity& id, const BatchStats& s) {
  nlohmann::ordered_json j = id.ToJson();
  j["episodes"] = s.n;
  nlohmann::ordered_json outcomes;
  for (Outcome o : {Outcome::kGoal, Outcome::kGoalAdjacent, Outcome::kCollision, Outcome::kWall, Outcome::kTimeout,
                    Outcome::kDiverged}) {
    outcomes[OutcomeName(o)] = s.by_outcome[static_cast<int>(o)];
  }
  j["outcomes"] = outcomes;
  j["rates"] = {{"goal", ProportionJson(s.goal)},
                {"goal_or_adjacent", ProportionJson(s.goal_or_adjacent)},
                {"collision", ProportionJson(s.collision)},
                {"collision_free", ProportionJson(s.collision_free)},
                {"wall", ProportionJson(s.wall)},
                {"timeout", ProportionJson(s.timeout)},
                {"diverged", ProportionJson(s.diverged)}};
  j["interval"] = "Wilson score, 95%";
  j["min_clearance_m"] = SpreadJson(s.min_clearance_m);
  j["time_to_goal_s"] = SpreadJson(s.time_to_goal_s);
  j["time_to_goal_over"] = "runs ending goal or goal_adjacent";
  j["heading_rms_deg"] = SpreadJson(s.heading_rms_deg);
  j["mean_tacks"] = s.mean_tacks;
  return j;
}

std::string BatchTable(const BatchStats& s) {
  char buf[160];
  std::string out;
  const auto rate = [&](const char* name, const Proportion& p) {
    std::snprintf(buf, sizeof buf, "  %-18s %5d / %-5d %6.1f%%   95%% CI %5.1f%% – %5.1f%%\n", name, p.k, p.n,
                  100 * p.p, 100 * p.lo, 100 * p.hi);
    out += buf;
  };
  rate("goal", s.goal);
  rate("goal or adjacent", s.goal_or_adjacent);
  rate("collision-free", s.collision_free);
  rate("wall", s.wall);
  rate("timeout", s.timeout);
  if (s.diverged.k) rate("diverged", s.diverged);
  if (s.min_clearance_m.n) {
    std::snprintf(buf, sizeof buf, "  min clearance      mean %.3f m, median %.3f m, 5%% %.3f m\n", s.min_clearance_m.mean,
                  s.min_clearance_m.p50, s.min_clearance_m.p5);
    out += buf;
  }
  if (s.time_to_goal_s.n) {
    std::snprintf(buf, sizeof buf, "  time to goal       mean %.1f s, median %.1f s, 95%% %.1f s\n", s.time_to_goal_s.mean,
                  s.time_to_goal_s.p50, s.time_to_goal_s.p95);
    out += buf;
  }
  return out;
}

}  // namespace tacksim
