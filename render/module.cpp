// the inside of libtacksim_render.so: the renderer and the video sink behind render/module.h.

#include "render/module.h"

#include <opencv2/core.hpp>

#include "render/renderer.h"

namespace tacksim::render {
namespace {

Image ImageOf(const cv::Mat& m) {
  return {m.cols, m.rows, static_cast<long>(m.step[0]), m.data};
}

cv::Mat MatOf(const Image& i) {
  // a view, not a copy: OpenCV reads the pixels where the drawing keeps them.
  return cv::Mat(i.height, i.width, CV_8UC3, const_cast<unsigned char*>(i.bgr), static_cast<size_t>(i.stride));
}

class ModuleDrawing final : public Drawing {
 public:
  ModuleDrawing(const PoolView& pool, const RenderOptions& o) : r_(pool, o) {}
  Image Draw(const BoatFrame& f, const Trails& trails) override {
    last_ = r_.Draw(f, trails);
    return ImageOf(last_);
  }

 private:
  Renderer r_;
  cv::Mat last_;
};

class ModuleVideo final : public Video {
 public:
  ModuleVideo(const std::string& path, double fps, int width, int height) : v_(path, fps, width, height) {}
  void Write(const Image& frame) override { v_.Write(MatOf(frame)); }
  void Close() override { v_.Close(); }
  std::string codec() const override { return v_.codec(); }

 private:
  VideoSink v_;
};

const Module kModule{
    kModuleAbi,
    [](const PoolView& pool, const RenderOptions& o) -> std::unique_ptr<Drawing> {
      return std::make_unique<ModuleDrawing>(pool, o);
    },
    [](const std::string& path, double fps, int width, int height) -> std::unique_ptr<Video> {
      return std::make_unique<ModuleVideo>(path, fps, width, height);
    },
    [](const Image& image) { return EncodePng(MatOf(image)); },
};

}  // namespace
}  // namespace tacksim::render

extern "C" const tacksim::render::Module* tacksim_render_module() { return &tacksim::render::kModule; }
