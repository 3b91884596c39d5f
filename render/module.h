#pragma once
// render/ behind dlopen. Drawing and encoding need OSMesa and OpenCV, which bring some 240
// shared libraries (LLVM, FFmpeg, GStreamer, GDAL) that cost a quarter of a second to load; the
// tacksim executable loads libtacksim_render.so only when a picture is asked for. Only these
// plain types cross between the two.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/snapshot.h"

namespace tacksim::render {

/// A drawn frame, BGR rows top to bottom; the drawing that made it owns the pixels, which hold
/// until its next Draw.
struct Image {
  int width = 0, height = 0;
  long stride = 0;  ///< bytes from one row to the next
  const unsigned char* bgr = nullptr;
};

/// The renderer (render/renderer.h) seen through the module.
class Drawing {
 public:
  virtual ~Drawing() = default;
  virtual Image Draw(const BoatFrame& f, const Trails& trails) = 0;
};

/// The video sink (render/renderer.h) seen through the module.
class Video {
 public:
  virtual ~Video() = default;
  virtual void Write(const Image& frame) = 0;
  virtual void Close() = 0;
  virtual std::string codec() const = 0;
};

inline constexpr int kModuleAbi = 4;  // 3: PoolView gained gusts and marks; 4: moving obstacles, Trails

/// What libtacksim_render.so offers. Errors are thrown as std::runtime_error (or
/// std::invalid_argument), as by the classes behind them.
struct Module {
  int abi = kModuleAbi;
  std::unique_ptr<Drawing> (*drawing)(const PoolView& pool, const RenderOptions& options) = nullptr;
  /// A video written to `path` as it comes (the caller's temporary name; it renames it when whole).
  std::unique_ptr<Video> (*video)(const std::string& path, double fps, int width, int height) = nullptr;
  /// A PNG file's bytes (the caller writes them).
  std::string (*encode_png)(const Image& image) = nullptr;
};

/// The module, loaded on the first call: $TACKSIM_RENDER_MODULE if set, else
/// libtacksim_render.so beside the executable, in ../lib from it, or in the build tree. Throws
/// std::runtime_error naming where it looked.
const Module& LoadModule();

}  // namespace tacksim::render

/// The module's one entry point.
extern "C" const tacksim::render::Module* tacksim_render_module();
