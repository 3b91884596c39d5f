#pragma once
// pictures of runs through the loaded render module (render/module.h): the picture options that
// run and render share, and the recorder that turns a stream of snapshots into a video and/or a
// directory of PNG frames, all under temporary names until Finish().

#include <memory>
#include <string>
#include <vector>

#include "base/progress.h"
#include "render/module.h"
#include "sim/snapshot.h"

namespace tacksim::render {

/// --video, --frames, --fps, --size, --camera, --aa, --no-grid.
struct PictureOptions {
  std::string video, frames;
  double fps = 30.0;
  std::string size = "auto";   ///< WIDTHxHEIGHT, or auto: from the pool's shape (top) or 1280x720 (oblique)
  std::string hud = "on";
  std::string camera = "top";
  int aa = 1;
  bool no_grid = false;
  bool any() const { return !video.empty() || !frames.empty(); }
};

/// Whether `path` is named as a video (.mp4, .m4v, .mov, or .avi, .mkv, .webm, which FrameSink
/// refuses: the writer fills only MP4 containers), case aside.
bool LooksLikeVideo(const std::string& path);

/// The renderer options of the flags for drawing `pool`; throws InputError naming the flag.
RenderOptions RenderOptionsOf(const PictureOptions& a, const PoolView& pool);

/// Where frames go: a video and/or a new directory of PNGs, both under temporary names until
/// Finish(); dropped unfinished, nothing is left behind.
class FrameSink {
 public:
  FrameSink(const PictureOptions& a, const RenderOptions& o);
  ~FrameSink();
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  void Write(const Image& img);
  /// Commits the files; returns a line for each.
  std::string Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Frames of a live run at a fixed rate in sim time: every `every`-th physics step from the first
/// (frames fall on physics steps), with the trails of the frames before.
class Recorder {
 public:
  /// `physics_rate_hz` must be a whole multiple of the frame rate: InputError naming --fps otherwise.
  /// A progress line on a terminal counts frames against the most a run of `max_duration_s` has.
  Recorder(const PoolView& pool, const PictureOptions& a, double physics_rate_hz, double max_duration_s);
  ~Recorder();
  /// Whether the step `step` is drawn.
  bool Due(long step) const { return step % every_ == 0; }
  /// Draws and writes one frame.
  void Add(const BoatFrame& f);
  /// Commits the files; returns a line for stderr.
  std::string Finish();

 private:
  long every_ = 1, frames_ = 0;
  std::unique_ptr<Progress> progress_;
  std::unique_ptr<Drawing> drawing_;
  std::unique_ptr<FrameSink> sink_;
  Trails trails_;
};

}  // namespace tacksim::render
