#pragma once
// tacksim batch as a library: a batch of closed-loop episodes written to an output directory
// (batch.json, runs.csv streamed row by row, summary.json), resumable, split into shards that
// merge into the same files, or across MPI ranks.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "batch/runs.h"
#include "batch/stats.h"
#include "sim/policy_bridge.h"
#include "sim/scene.h"

namespace tacksim {

/// The process's place in an MPI job; rank 0 of size 1 without MPI.
struct MpiContext {
  int rank = 0, size = 1;
};

/// Share k of n of a batch's seeds (contiguous blocks); unset: the whole batch.
struct Shard {
  int k = 1, n = 1;
  bool set = false;
  /// Index range [begin, end) of this share over `seeds` seeds.
  std::pair<int, int> Range(int seeds) const;
  std::string Text() const { return std::to_string(k) + "/" + std::to_string(n); }
};
/// Parses "K/N" (empty: no shard); InputError naming `flag` otherwise.
Shard ParseShard(const std::string& text, const std::string& flag = "--shard");

/// Threads to use: `jobs`, or one per hardware thread for 0; InputError when negative.
int ResolveJobs(int jobs);

struct BatchOptions {
  std::string out;          ///< output directory
  int seeds = 0;            ///< >= 1
  uint64_t first_seed = 0;
  int jobs = 1;             ///< threads (resolved, >= 1)
  Shard shard;
  bool resume = false;      ///< continue the runs.csv in `out`, skipping finished seeds
  std::string policy_file;  ///< the Q-table; empty: the scene's policy trained now
  std::string version;      ///< tacksim's, for batch.json
  /// the first this many seeds of the batch keep their trajectory.csv, as
  /// OUT/trajectories/seed_SEED.csv (at most kMaxKeptTrajectories; not under MPI ranks)
  int keep_trajectories = 0;
};

inline constexpr int kMaxKeptTrajectories = 1000;

struct BatchResult {
  BatchStats stats;
  long ran = 0, resumed = 0;  ///< episodes run now, and found done in runs.csv
  int begin = 0, end = 0;     ///< the seed indices of this batch (or shard)
  double wall_s = 0.0;
  std::string runs_path, summary_path;
};

/// What a batch tells its caller while it runs (on rank 0).
struct BatchHooks {
  std::function<void(const Scene&)> training;             ///< before the scene's policy is trained
  std::function<void(long done, long total)> progress;    ///< after each run, in seed order
};

/// Runs the batch of `scene` into `o.out`, sailed by the policy of `o.policy_file` (or trained
/// now). The output directory is checked, and the policy read, before anything is written.
/// Under MPI every rank calls this; rank 0 writes the files and alone gets a full result. Throws
/// InputError for a bad output directory, policy or resume.
BatchResult RunBatch(const Scene& scene, const BatchOptions& o, const MpiContext& mpi, const BatchHooks& hooks = {});

/// Joins the shards in `dirs` (each written with --shard) into `out`: the files one process
/// would have written. Throws InputError when they are not one batch or not all there.
BatchStats MergeShards(const std::vector<std::string>& dirs, const std::string& out, BatchIdentity* id);

}  // namespace tacksim
