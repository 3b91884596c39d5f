// frames per second of drawing a pool frame (OSMesa, llvmpipe) and of drawing plus encoding it
// (OpenCV's FFmpeg VideoWriter, H.264), at 1280x720 and 640x480, top camera, the default scene.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <unistd.h>

#include "sim/pool_view.h"
#include "render/renderer.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

render::BoatFrame Frame(int i) {
  render::BoatFrame f;
  f.t_s = i / 30.0;
  f.p_world = {2.0 + 0.01 * (i % 300), 1.0 + 0.01 * (i % 300), 0.0};
  f.yaw_rad = 0.8;
  f.rudder_rad = 0.1;
  f.boom_rad = 0.4;
  f.speed_mps = 0.4;
  f.heading_set_rad = 0.785;
  f.mode = "coarse";
  f.action = "up";
  return f;
}

void BM_Render(benchmark::State& state, bool encode) {
  const Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml");
  const Maze maze = BuildMaze(MazeSpecFromScene(s));
  render::RenderOptions o;
  o.width = static_cast<int>(state.range(0));
  o.height = static_cast<int>(state.range(1));
  render::Renderer r(MakePoolView(s, &maze), o);
  const std::string path = (std::filesystem::temp_directory_path() / ("bench_render" + std::to_string(::getpid()) + ".mp4")).string();
  std::unique_ptr<render::VideoSink> video;
  if (encode) video = std::make_unique<render::VideoSink>(path, 30.0, o.width, o.height);
  render::Trails trail;
  int i = 0;
  for (auto _ : state) {
    const render::BoatFrame f = Frame(i++);
    trail.Add(f);
    const cv::Mat img = r.Draw(f, trail);
    if (video) video->Write(img);
    benchmark::DoNotOptimize(img.data);
  }
  if (video) video->Close();
  std::filesystem::remove(path);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Render, draw, false)->Args({1280, 720})->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Render, draw_and_h264, true)->Args({1280, 720})->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace tacksim

BENCHMARK_MAIN();
