#pragma once
// what a run leaves on disk: trajectory.csv and summary.json (written through base/files.h, so
// all-or-nothing).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/episode.h"

namespace tacksim {

/// trajectory.csv: header row, one row per logged sample.
std::string TrajectoryCsv(const std::vector<TrajectoryRow>& rows);
/// An episode's trajectory.csv: its rows and, for each moving obstacle i, the columns
/// obstacle<i>_x, obstacle<i>_y, obstacle<i>_vx, obstacle<i>_vy after them.
std::string TrajectoryCsv(const Episode& e);

/// summary.json of one episode: outcome, seed, time, clearance, path, provenance and more.
nlohmann::ordered_json EpisodeSummary(const Episode& e, uint64_t seed, const std::string& version);

}  // namespace tacksim
