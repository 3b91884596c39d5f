#pragma once
// pictures of pool runs: the bridge from scenes and episodes to render/'s plain snapshots, the
// video and frame recorder of tacksim run, and tacksim render for recorded trajectories.

#include <memory>
#include <string>
#include <vector>

#include "policy/maze.h"
#include "render/snapshot.h"
#include "sim/episode.h"
#include "sim/scene.h"

namespace tacksim {

/// What the pool looks like: walls, blowers, obstacles, goal, the maze (when given), wind arrows
/// sampled from the scene's own wind field (calm gusts) on a 1 m grid, and the boat's shape.
render::PoolView MakePoolView(const Scene& scene, const Maze* maze);

/// The boat as the episode has it now.
render::BoatFrame FrameOf(const Episode& e);

/// --video, --frames, --fps, --size, --camera, --aa, --no-grid, shared by run and render.
struct PictureArgs {
  std::string video, frames;
  double fps = 30.0;
  std::string size = "1280x720";
  std::string camera = "top";
  int aa = 1;
  bool no_grid = false;
  bool any() const { return !video.empty() || !frames.empty(); }
};

/// The renderer options of the flags; throws InputError naming the flag.
render::RenderOptions RenderOptionsOf(const PictureArgs& a);

/// Frames of a live run at a fixed rate in sim time: every k-th physics step from the first, so a
/// T-second run at F fps has ceil(T·F) frames (exactly T·F when T·F is whole). Video and PNG
/// frames go to temporary names and appear only at Finish.
class RunRecorder {
 public:
  RunRecorder(const Scene& scene, const Maze* maze, const PictureArgs& a);
  ~RunRecorder();
  /// Call before each Episode::Step (and so at step 0).
  void BeforeStep(const Episode& e);
  /// Commits the files; returns a line for stderr.
  std::string Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RenderArgs {
  std::string trajectory, scene, out;
  PictureArgs pictures;
};
int RunRenderCmd(const RenderArgs& a);

}  // namespace tacksim
