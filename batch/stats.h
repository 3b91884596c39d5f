#pragma once
// a batch's figures: rates with Wilson intervals, spreads with percentiles, and summary.json.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "batch/runs.h"

namespace tacksim {

/// Wilson score interval of a binomial proportion k/n at normal quantile z (95%: 1.96).
struct Proportion {
  int k = 0, n = 0;
  double p = 0.0, lo = 0.0, hi = 0.0;
};
Proportion Wilson(int k, int n, double z = 1.959963984540054);
/// "p,lo,hi," to 4 decimals: a rate's three cells in sweep.csv and suite.csv.
std::string ProportionCsv(const Proportion& p);

/// Mean and percentiles (linear interpolation between order statistics) of a sample.
struct Spread {
  int n = 0;
  double mean = 0.0, p5 = 0.0, p25 = 0.0, p50 = 0.0, p75 = 0.0, p95 = 0.0, min = 0.0, max = 0.0;
};
Spread SpreadOf(std::vector<double> v);

/// The batch's figures from its records (any order).
struct BatchStats {
  int n = 0;
  int by_outcome[7] = {0, 0, 0, 0, 0, 0, 0};  ///< indexed by Outcome
  Proportion goal, goal_or_adjacent, collision, collision_free, wall, timeout, diverged;
  Spread min_clearance_m;  ///< over the runs with an obstacle (finite clearance)
  Spread time_to_goal_s;   ///< over the runs ending goal or goal_adjacent
  Spread heading_rms_deg;
  double mean_tacks = 0.0;
};
BatchStats ComputeBatchStats(const std::vector<RunRecord>& records);

/// The same figures gathered run by run, keeping only what percentiles need (three numbers a
/// run), so that a batch's memory hardly grows with its size.
class BatchAccumulator {
 public:
  void Add(const RunRecord& r);
  BatchStats Stats() const;

 private:
  int n_ = 0;
  int by_outcome_[7] = {0, 0, 0, 0, 0, 0, 0};
  std::vector<double> clearance_, to_goal_, rms_;
  double tacks_ = 0.0;
};

/// What identifies a batch: resuming and merging refuse outputs of another one.
struct BatchIdentity {
  std::string scene_name, scene_sha256, maze_hash, policy, tacksim_version;
  uint64_t first_seed = 0;
  int seeds = 0;
  nlohmann::ordered_json ToJson() const;
};

/// summary.json: identity, counts, rates with Wilson 95% intervals, clearance and time to goal.
nlohmann::ordered_json BatchSummaryJson(const BatchIdentity& id, const BatchStats& s);

/// A few lines for the terminal: each rate with its interval, clearance and time to goal.
std::string BatchTable(const BatchStats& s);

}  // namespace tacksim
