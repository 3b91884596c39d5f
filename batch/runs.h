#pragma once
// many closed-loop episodes of one scene over consecutive seeds, one record each, on threads and
// delivered in seed order; and runs.csv, the record format that single processes, MPI ranks and
// merged shards all write identically.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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
  std::string trajectory_csv;   ///< the episode's trajectory.csv when it was kept (not in runs.csv)
};

/// One episode of the scene of `model` sailed by `policy` with `seed`; its trajectory is kept
/// (as `tacksim run` writes it) only when `keep_trajectory`.
RunRecord RunPolicyEpisode(const std::shared_ptr<const SceneModel>& model, const std::shared_ptr<const Policy>& policy,
                           uint64_t seed, bool keep_trajectory = false);

/// runs.csv: a header line, then one line per episode in seed order.
std::string RunsCsvHeader();
std::string RunsCsvRow(const RunRecord& r);
/// Parses a row written by RunsCsvRow; throws InputError naming `where` (file:line) otherwise.
RunRecord ParseRunsCsvRow(const std::string& line, const std::string& where);
/// The records of a runs.csv text. A last line without its newline (a killed writer) is dropped;
/// anything else malformed throws InputError naming `file` and the line.
std::vector<RunRecord> ParseRunsCsv(const std::string& text, const std::string& file);

/// Runs the episodes of seeds `first + i` for every `i` in `indices` on `jobs` threads. `on_done`
/// is called on the calling thread, in the order of `indices`, as soon as each record and all
/// before it are done (so a runs.csv can be streamed in seed order whatever `jobs` is); at most
/// about `jobs` finished records wait for an earlier one. Episodes of index below `keep_below`
/// keep their trajectories.
void RunSeeds(const Scene& scene, const std::shared_ptr<const Policy>& policy, uint64_t first,
              const std::vector<int>& indices, int jobs, const std::function<void(const RunRecord&)>& on_done,
              int keep_below = 0);

}  // namespace tacksim
