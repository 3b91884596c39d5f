#pragma once
// tacksim sweep as a library: one batch per combination of scene values, summarised in one
// sweep.csv row each (rates with Wilson intervals, mean clearance, time to goal, heading RMS).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace tacksim {

/// One swept key and its values, from "KEY=V1,V2,...".
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};
/// Parses "KEY=V1,V2,..."; InputError naming the flag otherwise.
SweepAxis ParseSweepAxis(const std::string& text);

/// Every combination of the axes' values, the last axis fastest.
std::vector<std::vector<std::string>> SweepCombinations(const std::vector<SweepAxis>& axes);

struct SweepOptions {
  int seeds = 0;            ///< per combination, >= 1
  uint64_t first_seed = 0;
  int jobs = 1;             ///< threads (resolved)
  std::string policy_file;  ///< empty: each combination's policy trained now
};

/// sweep.csv: one row per combination, `scenes[c]` being the scene with `combos[c]` set.
/// `progress(done, total)` counts episodes.
std::string RunSweep(const std::vector<SweepAxis>& axes, const std::vector<std::vector<std::string>>& combos,
                     const std::vector<Scene>& scenes, const SweepOptions& o,
                     const std::function<void(long done, long total)>& progress = {});

}  // namespace tacksim
