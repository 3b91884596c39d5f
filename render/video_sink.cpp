#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "render/renderer.h"

// PNG and video encoding (OpenCV).
namespace tacksim::render {

std::string EncodePng(const cv::Mat& image) {
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(".png", image, bytes);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("cannot encode a PNG image");
  return std::string(bytes.begin(), bytes.end());
}

// encoding runs on its own thread behind a short queue, so that drawing the next frame and
// encoding the last one overlap (on two cores about 1.4x the frames per second of doing both in
// turn; BENCHMARKS.md).
struct VideoSink::Impl {
  cv::VideoWriter writer;
  std::thread thread;
  std::mutex mu;
  std::condition_variable cv;
  std::deque<cv::Mat> queue;
  bool closing = false;

  void Start() {
    thread = std::thread([this] {
      for (;;) {
        cv::Mat f;
        {
          std::unique_lock<std::mutex> lock(mu);
          cv.wait(lock, [&] { return closing || !queue.empty(); });
          if (queue.empty()) return;
          f = std::move(queue.front());
          queue.pop_front();
        }
        cv.notify_all();
        writer.write(f);
      }
    });
  }
  void Push(cv::Mat f) {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return queue.size() < 4; });
    queue.push_back(std::move(f));
    cv.notify_all();
  }
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mu);
      closing = true;
    }
    cv.notify_all();
    if (thread.joinable()) thread.join();
    writer.release();
  }
};

VideoSink::VideoSink(const std::string& path, double fps, int width, int height)
    : impl_(std::make_unique<Impl>()), path_(path), width_(width), height_(height) {
  // TACKSIM_VIDEO_NO_H264=1 takes the fallback on purpose (its test; builds whose FFmpeg lacks x264).
  const char* no_h264 = std::getenv("TACKSIM_VIDEO_NO_H264");
  const bool try_h264 = !(no_h264 && std::string(no_h264) == "1");
  if (try_h264 && impl_->writer.open(path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, {width, height})) {
    codec_ = "h264";
  } else {
    if (!impl_->writer.open(path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, {width, height}))
      throw std::runtime_error(path_ + ": cannot open a video writer (H.264 or MPEG-4)");
    std::fprintf(stderr, "warning: H.264 (avc1) is not available to OpenCV here; writing MPEG-4 (mp4v)\n");
    codec_ = "mpeg4";
  }
  impl_->Start();
}

VideoSink::~VideoSink() { impl_->Stop(); }

void VideoSink::Write(const cv::Mat& frame) {
  if (frame.cols != width_ || frame.rows != height_ || frame.type() != CV_8UC3)
    throw std::runtime_error(path_ + ": frame of " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                             " for a " + std::to_string(width_) + "x" + std::to_string(height_) + " video");
  impl_->Push(frame.clone());
  ++frames_;
}

void VideoSink::Close() { impl_->Stop(); }

}  // namespace tacksim::render
