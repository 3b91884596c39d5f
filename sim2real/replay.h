#pragma once
// a real log replayed: the sim started where and as the real boat started, driven by the log's
// recorded rudder and sheet (open loop) or, when it has none, by the scene's policy (closed loop),
// then compared with the log.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/scene.h"
#include "sim2real/compare.h"

namespace tacksim {

struct ReplayOptions {
  CompareOptions compare;          ///< how the log is read and compared
  std::string commands;            ///< a CSV of t, rudder, sheet (or sail) for a log that has none
  double commands_offset_s = 0.0;  ///< added to the commands' times to put them on the log's clock
  std::string policy;              ///< a Q-table for the closed loop (empty: trained now)
  uint64_t seed = 0;               ///< of the sim's gusts and sensor noise
  std::string version;             ///< tacksim's, for sim/summary.json
};

struct ReplayResult {
  nlohmann::ordered_json report;  ///< the comparison (report.json)
  std::string line;               ///< a one-line summary for the terminal
  std::string sim_trajectory;     ///< the replayed trajectory.csv
};

/// Replays `real_path` in `scene` (fully resolved: the same scene serves the replay and the
/// comparison's goal and clearance) into `out` (sim/trajectory.csv, sim/summary.json, then the
/// comparison's files).
ReplayResult ReplayToDir(const std::string& real_path, const Scene& scene, const ReplayOptions& o,
                         const std::string& out);

}  // namespace tacksim
