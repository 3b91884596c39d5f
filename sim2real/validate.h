#pragma once
// a validation campaign: every real run of a manifest compared with its sim run (or replayed in
// its scene when it names none), one table row each and the campaign's aggregates.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/scene.h"
#include "sim2real/replay.h"

namespace tacksim {

/// The most runs a manifest may list: a day's campaign is tens, and each run is a replay.
inline constexpr size_t kMaxCampaignRuns = 1000;
/// A run's name is its folder under runs/: one path component of at most this many characters.
inline constexpr size_t kMaxRunNameLength = 64;

/// One run of a manifest, its paths resolved against the manifest's folder and its scene loaded.
struct CampaignRun {
  std::string name, real, sim;          ///< sim empty: replayed in `scene`
  std::shared_ptr<const Scene> scene;   ///< null when the run names none
  ReplayOptions replay;                 ///< reading, comparison and, for a replay, its commands
};

struct Campaign {
  std::string manifest;
  std::vector<CampaignRun> runs;
};

/// Reads a manifest: `defaults: {scene, format, transform, body, max_gap_s,
/// max_speed_mps, max_shift_s, seed, commands_offset_s}` and `runs: [{name, real, sim, commands, ...}]`.
/// InputError naming the file, line and key of anything wrong.
Campaign LoadCampaign(const std::string& manifest_path, const std::string& version);

/// LoadCampaign of YAML text (for the fuzzer and tests): `name` stands for the file in messages,
/// relative paths resolve against `base_dir`.
Campaign LoadCampaignFromString(const std::string& yaml, const std::string& name, const std::string& base_dir,
                                const std::string& version);

/// What the pictures of a campaign need: where each run's files went.
struct CampaignHooks {
  /// After a run's comparison is written into `dir`.
  std::function<void(const std::string& dir, const CampaignRun& run)> after_run;
  /// After validation.csv and summary.json are written into `dir`, before it is renamed into place.
  std::function<void(const std::string& dir)> before_commit;
};

/// Compares every run into the new directory `out` (runs/NAME/, validation.csv, summary.json),
/// all-or-nothing; returns validation.csv's text. Prints one line per run on stderr.
std::string RunCampaign(const Campaign& c, const std::string& out, const CampaignHooks& hooks = {});

}  // namespace tacksim
