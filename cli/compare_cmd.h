#pragma once
// tacksim compare: a real motion-capture log against a simulated trajectory.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scene.h"

namespace tacksim {

struct CompareArgs {
  std::string real, sim, out, format = "auto", transform, scene;
  std::string body;  ///< the rigid body or object to read, over the transform's
  std::optional<CaptureParams> capture;  ///< already resolved (replay: the scene with its --set)
  double max_gap_s = 0.1, max_speed_mps = 3.0, rate_hz = 40.0, max_shift_s = 5.0;
  bool plot = true;
};
/// Compares and writes report.json, real_aligned.csv, error.csv (and the pictures) into a.out;
/// returns the report. The keys of `extra` (what the sim run was) go into the report first.
nlohmann::ordered_json CompareToDir(const CompareArgs& a,
                                    const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());
int RunCompareCmd(const CompareArgs& a);

/// tacksim validate MANIFEST --out DIR: a campaign of real runs, each compared with its sim run.
struct ValidateArgs {
  std::string manifest, out;
  bool plot = true;
};
int RunValidateCmd(const ValidateArgs& a);

/// tacksim replay REAL --scene SCENE --out DIR: the sim from the real start, driven by the log's
/// rudder and sheet when it has them (open loop), else by the scene's policy; then compared.
struct ReplayArgs {
  std::string real, scene, policy;
  std::string commands;          ///< a CSV of t, rudder, sheet (or sail) for a log that has none
  double commands_offset_s = 0.0;  ///< added to the commands' times to put them on the log's clock
  uint64_t seed = 0;
  std::vector<std::string> sets;
  CompareArgs compare;  ///< format, transform, cleaning and the output directory
};
/// Replays into a.compare.out and returns the comparison report; `line` gets a one-line summary.
nlohmann::ordered_json ReplayToDir(const ReplayArgs& a, std::string* line);
int RunReplayCmd(const ReplayArgs& a);

}  // namespace tacksim
