#pragma once
// off-screen drawing of a pool run with OSMesa (software OpenGL: no display, no GPU), and the
// PNG and video files the frames go to (OpenCV).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sim/snapshot.h"

namespace tacksim::render {

class Renderer {
 public:
  Renderer(PoolView pool, RenderOptions options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// One frame (BGR, width × height): the pool with its obstacles where `f` has them, the boat at
  /// `f`, and the trails (the boat's, the moving obstacles').
  cv::Mat Draw(const BoatFrame& f, const Trails& trails);
  /// The pixel (x right, y down, in the output image) a world point is drawn at, by the camera of
  /// the last Draw (the oblique camera follows the boat).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_world) const;

  const RenderOptions& options() const { return options_; }
  /// Where the top camera's HUD goes (output pixels): a band above the pool or a column beside
  /// it, never over it; empty without a HUD or with the oblique camera (a panel at the top left).
  const cv::Rect& hud_rect() const { return hud_rect_; }
  /// The top camera's scale, output pixels per metre (0 for the oblique camera).
  double pixels_per_m() const { return pixels_per_m_; }
  /// Where the last Draw put each line and key entry of its HUD (output pixels): no two meet.
  const std::vector<cv::Rect>& hud_boxes() const { return hud_boxes_; }
  /// The HUD's lines for a frame: the scene's name, time, speed, heading and set heading, mode
  /// and action, outcome.
  std::vector<std::string> HudLines(const BoatFrame& f) const;

 private:
  struct Gl;  // the OSMesa context and buffer
  void DrawPool(const BoatFrame& f);
  void DrawBoat(const BoatFrame& f);
  // the HUD over `img`, or (img null) only its layout measured; false when something did not fit.
  bool DrawHud(cv::Mat* img, const BoatFrame& f);
  // the HUD band's height: `band_px`, or taller (a line at a time, up to half the image) until
  // the widest lines and every key entry fit the image's width.
  int FitBand(int band_px);
  void Follow(const Eigen::Vector3d& p_world);
  // each camera's projection and view (and the HUD's place), from the pool and the options.
  void FrameTop();
  void FrameOblique();
  void FrameFollow();
  // the keys from (*x, *y) on, in columns of `rows` entries beside text that reaches down to
  // `text_bottom`; leaves (*x, *y) past the last; false when some did not fit.
  bool DrawKeys(cv::Mat* img, int* x, int* y, int rows, int text_bottom);

  PoolView pool_;
  RenderOptions options_;
  Eigen::Matrix4d projection_, view_;
  double wind_min_ = 0.0, wind_max_ = 1.0;  // the arrows' colour scale
  cv::Rect hud_rect_;
  std::vector<cv::Rect> hud_boxes_;
  bool trail_drawn_ = false;           // the last frame drew a trail (its key entry)
  bool obstacle_trail_drawn_ = false;  // and a moving obstacle's
  double pixels_per_m_ = 0.0;
  std::unique_ptr<Gl> gl_;
};

/// The PNG file of an image, in memory (written by the caller, through base/files.h's writer, so
/// that a write error is named as every other output's); throws std::runtime_error.
std::string EncodePng(const cv::Mat& image);

/// An H.264 (avc1) video, or MPEG-4 (mp4v) with a warning on stderr when this OpenCV cannot
/// write H.264, written to `path` as it comes (the caller names a temporary and renames it when
/// whole). Close() finishes the file. Frames of the wrong size are refused (VideoWriter would
/// drop them silently).
class VideoSink {
 public:
  VideoSink(const std::string& path, double fps, int width, int height);
  ~VideoSink();
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;
  void Write(const cv::Mat& frame);
  void Close();
  const std::string& codec() const { return codec_; }
  long frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_, codec_;
  int width_, height_;
  long frames_ = 0;
};

}  // namespace tacksim::render
