#pragma once
// batch science: many closed-loop episodes of one scene over consecutive seeds, one record each,
// rates with Wilson intervals, and the runs.csv / summary.json formats that single processes,
// MPI ranks and merged shards all write identically.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "policy/qlearning.h"
#include "sim/episode.h"
#include "sim/scene.h"

namespace tacksim {

/// What one closed-loop episode gave.
struct RunRecord {
  uint64_t seed = 0;
  Outcome outcome = Outcome::kRunning;
  double time_s = 0.0;
  double min_clearance_m = kInf;  ///< +inf without obstacles
  double path_length_m = 0.0;
  double heading_rms_deg = 0.0;
  double max_heel_deg = 0.0;
  int tacks = 0;
  int fine_entries = 0;
  double fine_time_s = 0.0;
  std::string diverged_reason;  ///< empty unless diverged
};

/// One episode of `scene` sailed by `policy` with `seed`; no trajectory is kept.
RunRecord RunPolicyEpisode(const Scene& scene, const std::shared_ptr<const Policy>& policy, uint64_t seed);

/// runs.csv: a header line, then one line per episode in seed order.
std::string RunsCsvHeader();
std::string RunsCsvRow(const RunRecord& r);
/// Parses a row written by RunsCsvRow; throws InputError naming `where` (file:line) otherwise.
RunRecord ParseRunsCsvRow(const std::string& line, const std::string& where);
/// The records of a runs.csv text. A last line without its newline (a killed writer) is dropped;
/// anything else malformed throws InputError naming `file` and the line.
std::vector<RunRecord> ParseRunsCsv(const std::string& text, const std::string& file);

/// Wilson score interval of a binomial proportion k/n at normal quantile z (95%: 1.96).
struct Proportion {
  int k = 0, n = 0;
  double p = 0.0, lo = 0.0, hi = 0.0;
};
Proportion Wilson(int k, int n, double z = 1.959963984540054);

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

/// Runs the episodes of seeds `first + i` for every `i` in `indices` on `jobs` threads. `on_done`
/// is called on the calling thread, in the order of `indices`, as soon as each record and all
/// before it are done (so a runs.csv can be streamed in seed order whatever `jobs` is); at most
/// about `jobs` finished records wait for an earlier one.
void RunSeeds(const Scene& scene, const std::shared_ptr<const Policy>& policy, uint64_t first,
              const std::vector<int>& indices, int jobs, const std::function<void(const RunRecord&)>& on_done);

}  // namespace tacksim
