#pragma once
// a real motion-capture log against a simulated trajectory: both read and cleaned the same way,
// aligned, compared, and written as report.json, real_aligned.csv and error.csv.

#include <string>

#include <nlohmann/json.hpp>

#include "sim/scene.h"
#include "sim2real/mocap_log.h"

namespace tacksim {

/// How a log is read: its format, the capture-to-pool transform and the cleaning.
struct LogReading {
  std::string format = "auto";  ///< auto, motive, vicon or plain
  CaptureParams capture;
  CleaningOptions cleaning;
};

struct CompareOptions {
  LogReading reading;
  double max_shift_s = 5.0;  ///< the time shift is searched within this
};

/// The capture-to-pool transform: the file `transform_file` when given, else the scene's
/// `capture:` section when there is a scene, else the formats' defaults; `body` (when not empty)
/// names the rigid body over any of them.
CaptureParams ResolveCapture(const Scene* scene, const std::string& transform_file, const std::string& body);

/// InputError naming the flag (--rate-hz, --max-gap-s, --max-speed-mps) of a value that is not > 0.
void CheckCleaning(const CleaningOptions& o);

/// The segment with the most samples.
const LogSegment& LongestSegment(const RealLog& log);

/// Compares the log `real_path` with the sim's `sim_path` and writes report.json,
/// real_aligned.csv and error.csv into `out`; returns the report. With a `scene`, time to goal
/// and clearance are compared against its goal and obstacles. The keys of `extra` (what the sim
/// run was) go into the report first.
nlohmann::ordered_json CompareToDir(const std::string& real_path, const std::string& sim_path, const Scene* scene,
                                    const CompareOptions& o, const std::string& out,
                                    const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());

}  // namespace tacksim
