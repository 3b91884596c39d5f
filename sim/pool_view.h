#pragma once
// the bridge from scenes and episodes to the plain snapshots that render/ draws, and recorded
// trajectories (tacksim's own or anyone's t,x,y,yaw CSV) read back as snapshots.

#include <map>
#include <string>
#include <vector>

#include "policy/maze.h"
#include "sim/episode.h"
#include "sim/scene.h"
#include "sim/snapshot.h"

namespace tacksim {

/// What the pool looks like: walls, blowers, obstacles, goal, the maze (when given), wind arrows
/// sampled from the scene's own wind field (calm gusts) on a 1 m grid, and the boat's shape.
render::PoolView MakePoolView(const Scene& scene, const Maze* maze);

/// The boat as the episode has it now, and its moving obstacles where they are.
render::BoatFrame FrameOf(const Episode& e);
/// Appends where the episode has the boat and its moving obstacles now (FrameOf's places, without
/// the rest of a frame).
void AddToTrails(const Episode& e, render::Trails* trails);

/// A trajectory CSV with t,x,y,yaw at least; other columns as tacksim writes them.
struct RecordedTrack {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, int> col;
  bool Has(const char* n) const { return col.count(n) > 0; }
  /// The number in column `name` of `row`; render::kUnknown when absent, empty or not a number.
  double Num(size_t row, const char* name) const;
  /// The text in column `name` of `row`; empty when absent.
  std::string Str(size_t row, const char* name) const;
};

/// Reads a trajectory CSV; InputError naming the file and line when a t, x, y or yaw cell is not
/// a number or a column is missing.
RecordedTrack ReadRecordedTrack(const std::string& path);
/// The same from the file's text already read (`path` for messages).
RecordedTrack RecordedTrackFromCsv(const std::string& text, const std::string& path);

/// The boat at `time_s`, interpolated between rows (angles the short way round); `z_default`
/// when the file has no z. Moving obstacles where its obstacle<i>_x and _y columns have them.
render::BoatFrame FrameAt(const RecordedTrack& t, double time_s, double z_default);
/// The whole track's trails: the boat's x, y and each moving obstacle's obstacle<i>_x, _y, row by row.
render::Trails TrailsOf(const RecordedTrack& t);

}  // namespace tacksim
