#pragma once
// what a run leaves on disk: trajectory.csv, summary.json, polar.csv; written all-or-nothing so
// that a failure never leaves a partial file behind.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/episode.h"

namespace tacksim {

/// The shortest text that reads back to the same double ("inf", "-inf", "nan" for those), so
/// that identical runs give identical bytes.
std::string FormatDouble(double v);

/// trajectory.csv: header row, one row per logged sample.
std::string TrajectoryCsv(const std::vector<TrajectoryRow>& rows);

/// summary.json of one episode: outcome, seed, time, clearance, path, provenance and more.
nlohmann::ordered_json EpisodeSummary(const Episode& e, uint64_t seed, const std::string& version);

/// Files written into one directory all-or-nothing: each goes to a temporary name first, and
/// only when all are written are they renamed into place. On failure, whatever was created
/// (temporary files, the directory itself) is removed and InputError names the path.
class OutputSet {
 public:
  void Add(std::string path, std::string content) { files_.emplace_back(std::move(path), std::move(content)); }
  void Commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace tacksim
