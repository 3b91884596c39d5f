#pragma once
// A file to draw over the pool (`render`, `plot trajectories`): tacksim's own trajectory.csv as
// written, or a log — a Motive or Vicon take, or a plain log such as the lab's — read and cleaned
// as `compare` and `replay` read it (docs/sim-to-real.md), with the samples the cleaning removed.

#include <string>
#include <vector>

#include "sim/pool_view.h"
#include "sim/scene.h"
#include "sim2real/mocap_log.h"

namespace tacksim {

struct DrawnTrack {
  RecordedTrack track;                 ///< t, x, y, yaw at least
  std::vector<RemovedSample> removed;  ///< empty for tacksim's own trajectories and for --raw
  std::string note;                    ///< for stderr: what was read, and what the cleaning removed
};

/// True when `header` (a CSV's first line) is that of tacksim's own trajectory.csv.
bool IsTacksimTrajectory(const std::string& header);

/// The track in `path`: a log cleaned through `transform` or the scene's capture section, unless
/// `raw` (a plain log then drawn as read); InputError naming the file otherwise.
DrawnTrack ReadTrackToDraw(const std::string& path, const Scene& scene, const std::string& transform,
                           const std::string& body, bool raw);

}  // namespace tacksim
