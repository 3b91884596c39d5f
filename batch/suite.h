#pragma once
// tacksim suite as a library: every scene of a folder sailed by each of several policies over the
// same seeds, summarised as one row per scene and policy (rates with Wilson intervals) and, for
// each trained policy, a paired comparison with the executor alone on the same seeds.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "batch/stats.h"
#include "sim/scene.h"

namespace tacksim {

/// The policies a suite sails: the executor with an untrained table (every Q zero: its geometry
/// alone), the coarse maze's table trained, the coarse-to-fine table trained, and the table of
/// policy mode `moving` trained for kMovingEpisodes (on a scene without obstacle agents that is
/// the coarse-to-fine table trained that long).
enum class SuitePolicy { kExecutorAlone, kCoarse, kCoarseToFine, kMoving };
const char* SuitePolicyName(SuitePolicy p);  ///< executor, coarse, c2f, moving
/// Training episodes of the suite's moving table: its 78,650 coarse states need far more than the
/// paper's 500; in the crossing scene's game the greedy table's collision rate falls from 10.4%
/// (2,000 episodes) to 6.7% (20,000) and 4.5% (100,000). About 0.5 s of training.
inline constexpr int kMovingEpisodes = 100000;
/// Parses a comma-separated list of names; InputError naming `flag` otherwise.
std::vector<SuitePolicy> ParseSuitePolicies(const std::string& text, const std::string& flag = "--policies");

struct SuiteOptions {
  int seeds = 1000;  ///< per scene and policy, >= 1
  uint64_t first_seed = 0;
  int jobs = 1;  ///< threads (resolved)
  std::vector<SuitePolicy> policies{SuitePolicy::kExecutorAlone, SuitePolicy::kCoarse, SuitePolicy::kCoarseToFine,
                                    SuitePolicy::kMoving};
};

/// One scene of the suite: its file and the scene as each policy sails it (the file with
/// `policy.mode` set to the policy's maze; moving also with kMovingEpisodes). A scene with other
/// boats (`boats`) is sailed as a pool (RunFleet): the policy sails boat 0, the others sail as the
/// file has them (`pool`), the same for every policy, and boat 0's runs fill the table.
struct SuiteScene {
  std::string file;
  Scene coarse, c2f, moving;
  Scene pool;  ///< the file as written (its other boats' tables are trained from it)
};
/// Loads `file` (as written, and with policy.mode coarse, c2f and moving); InputError as LoadScene.
SuiteScene LoadSuiteScene(const std::string& file);

/// McNemar's exact two-sided test: of the seeds where two policies differ, `b` went one way and
/// `c` the other; the probability of a split at least as uneven under no difference.
double McNemarExact(int b, int c);

struct SuiteCell {
  std::string scene, file;
  SuitePolicy policy = SuitePolicy::kExecutorAlone;
  BatchStats stats;
  /// Against the executor alone on the same seeds (when it is in the suite; NaN otherwise): seeds
  /// this policy reached the goal and the executor did not, and the other way, and McNemar's p.
  int goal_gained = 0, goal_lost = 0;
  double goal_p = std::numeric_limits<double>::quiet_NaN();
  int collision_added = 0, collision_removed = 0;
  double collision_p = std::numeric_limits<double>::quiet_NaN();
  std::string runs_csv;  ///< its runs, as tacksim batch's runs.csv has them
};

/// Sails every scene with every policy of `o`, the same seeds each. `progress(done, total)`
/// counts episodes.
std::vector<SuiteCell> RunSuite(const std::vector<SuiteScene>& scenes, const SuiteOptions& o,
                                const std::function<void(long done, long total)>& progress = {});

/// suite.csv: one row per scene and policy.
std::string SuiteCsv(const std::vector<SuiteCell>& cells);
/// The suite as Markdown: a table of goal rates and one of collision rates (scene by policy, with
/// intervals), and for each scene whether a trained policy beats the executor alone.
std::string SuiteMarkdown(const std::vector<SuiteCell>& cells, const SuiteOptions& o);

}  // namespace tacksim
