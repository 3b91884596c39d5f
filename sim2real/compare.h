#pragma once
// a real motion-capture log against a simulated trajectory: both read and cleaned the same way,
// aligned, compared, and written as report.json, real_aligned.csv and error.csv.

#include <string>

#include <nlohmann/json.hpp>

#include "base/files.h"
#include "sim/scene.h"
#include "sim2real/metrics.h"
#include "sim2real/mocap_log.h"

namespace tacksim {

/// How a log is read: its format, the capture-to-pool transform and the cleaning.
struct LogReading {
  std::string format = "auto";  ///< auto, motive, vicon or plain
  CaptureParams capture;
  CleaningOptions cleaning;
};

/// How a log and a sim track are compared (docs/sim-to-real.md, "What is compared").
struct CompareOptions {
  LogReading reading;
  double sim_clock_offset_s = 0.0;  ///< the real clock at the sim's t = 0 (a replay's start)
  double max_shift_s = 5.0;         ///< a further shift (metrics.time_shift_s) is searched within ± this (0: none)
  long min_samples = 20;            ///< fewer real samples compared is an error
  double min_overlap = 0.5;         ///< comparing less of the log's span than this fraction is an error
};

/// The capture-to-pool transform: the file `transform_file` when given, else the scene's
/// `capture:` section when there is a scene, else the formats' defaults; `body` (when not empty)
/// names the rigid body over any of them.
CaptureParams ResolveCapture(const Scene* scene, const std::string& transform_file, const std::string& body);

/// InputError naming the flag (--max-gap-s, --max-speed-mps, ...) of a value out of its range.
void CheckCleaning(const CleaningOptions& o);

/// Every kept sample of a log as a track.
Track TrackOf(const std::vector<LogSample>& samples);

/// The warning for a log split at gaps, or "" when it is one segment.
std::string SplitWarning(const std::string& path, const RealLog& log);

/// The comparison of two read logs (the sim's track as `sim`): its report, and its files
/// (report.json, real_aligned.csv, error.csv under `out`) added to `files` uncommitted. Throws
/// InputError when less of the log is compared than `o` allows; warns on stderr (and in the
/// report) when a log is split.
nlohmann::ordered_json CompareLogs(const RealLog& real, const std::string& real_path, const RealLog& sim,
                                   const std::string& sim_path, const Scene* scene, const CompareOptions& o,
                                   const std::string& out, const nlohmann::ordered_json& extra, OutputSet* files);

/// Compares the log `real_path` with the sim's `sim_path` and writes report.json,
/// real_aligned.csv and error.csv into `out`; returns the report. With a `scene`, time to goal
/// and clearance are compared against its goal and obstacles. The keys of `extra` (what the sim
/// run was) go into the report first. Nothing is written when CompareLogs throws.
nlohmann::ordered_json CompareToDir(const std::string& real_path, const std::string& sim_path, const Scene* scene,
                                    const CompareOptions& o, const std::string& out,
                                    const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());

}  // namespace tacksim
