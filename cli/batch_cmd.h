#pragma once
// tacksim batch, sweep and merge: many closed-loop episodes, on threads, on MPI ranks, or in
// shards that merge into the same files.

#include <cstdint>
#include <string>
#include <vector>

namespace tacksim {

/// The process's place in an MPI job; rank 0 of size 1 without MPI.
struct MpiContext {
  int rank = 0, size = 1;
};

struct BatchArgs {
  std::string scene, policy, out, shard;
  int seeds = 0;
  uint64_t first_seed = 0;
  int jobs = 0;  ///< 0: one per hardware thread
  bool resume = false;
  bool plot = false;
  std::vector<std::string> sets;
};
int RunBatchCmd(const BatchArgs& a, const MpiContext& mpi);

struct SweepArgs {
  std::string scene, policy, out;
  std::vector<std::string> sets;  ///< KEY=V1,V2,... each
  int seeds = 0;
  uint64_t first_seed = 0;
  int jobs = 0;
  bool plot = false;
};
int RunSweepCmd(const SweepArgs& a);

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
};
int RunMergeCmd(const MergeArgs& a);

/// The plotting script (tools/tacksim_plot.py) on `args`; throws when it fails.
void RunPlot(const std::vector<std::string>& args);
/// RunPlot with the pool of `scene_file` passed as --scene-json, writing `out_png`.
void RunPlotOnPool(const std::string& scene_file, std::vector<std::string> args, const std::string& out_png);

}  // namespace tacksim
