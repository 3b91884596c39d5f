// tacksim render: a recorded trajectory (tacksim's, or a log cleaned as compare cleans it) drawn in the scene's
// pool as a still, a video or PNG frames.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/progress.h"
#include "cli/commands.h"
#include "cli/drawn_track.h"
#include "cli/flags.h"
#include "render/recorder.h"
#include "sim/policy_bridge.h"
#include "sim/pool_view.h"
#include "sim/scene_io.h"
#include "sim2real/compare.h"
#include "sim2real/mocap_log.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string trajectory, scene, out, transform, body;
  bool raw = false;
  render::PictureOptions pictures;
};

// the outcome in the summary.json that tacksim writes beside a trajectory, if there is one.
std::string OutcomeBeside(const std::string& trajectory) {
  const fs::path summary = fs::path(trajectory).parent_path() / "summary.json";
  std::error_code ec;
  if (!fs::exists(summary, ec)) return "";
  const std::string text = ReadTextFile(summary.string(), "", kMaxSceneFileBytes);
  const size_t k = text.find("\"outcome\": \"");
  if (k == std::string::npos) return "";
  const size_t b = k + 12, e = text.find('"', b);
  return e == std::string::npos ? "" : text.substr(b, e - b);
}

bool EndsWith(const std::string& s, const char* suffix) {
  const std::string x(suffix);
  return s.size() >= x.size() && std::equal(x.rbegin(), x.rend(), s.rbegin(),
                                            [](char p, char q) { return std::tolower(p) == std::tolower(q); });
}

// one still: the whole run's trail, the boat where the run ended.
void DrawStill(const RenderArgs& a, const render::PoolView& pool, const RecordedTrack& track, double t_end) {
  const render::RenderOptions o = render::RenderOptionsOf(a.pictures, pool);
  const std::unique_ptr<render::Drawing> r = render::LoadModule().drawing(pool, o);
  const render::Trails trails = TrailsOf(track);
  render::BoatFrame f = FrameAt(track, t_end, 0.0);
  f.fine = false;
  f.outcome = OutcomeBeside(a.trajectory);
  WriteFileAtomically(a.out, render::LoadModule().encode_png(r->Draw(f, trails)));
}

// a video or PNG frames at --fps over the track's time.
std::string DrawFrames(const RenderArgs& a, const render::PoolView& pool, const RecordedTrack& track, double t_begin,
                       double t_end) {
  render::PictureOptions p = a.pictures;
  if (render::LooksLikeVideo(a.out)) p.video = a.out;
  else p.frames = a.out;
  const render::RenderOptions o = render::RenderOptionsOf(p, pool);
  const std::unique_ptr<render::Drawing> r = render::LoadModule().drawing(pool, o);
  render::FrameSink sink(p, o);
  render::Trails trails;
  const long n = static_cast<long>(std::ceil((t_end - t_begin) * p.fps - 1e-9));
  Progress progress(std::max(1L, n), "frames", "frames");
  for (long i = 0; i < std::max(1L, n); ++i) {
    const render::BoatFrame f = FrameAt(track, t_begin + i / p.fps, 0.0);
    trails.Add(f);
    sink.Write(r->Draw(f, trails));
    progress.Tick(i + 1);
  }
  return sink.Finish();
}

int RunRenderCmd(const RenderArgs& a) {
  const Scene scene = LoadScene(a.scene);
  const DrawnTrack drawn = ReadTrackToDraw(a.trajectory, scene, a.transform, a.body, a.raw);
  if (!drawn.note.empty()) std::fprintf(stderr, "%s\n", drawn.note.c_str());
  const RecordedTrack& track = drawn.track;
  const Maze maze = BuildMaze(MazeSpecFromScene(scene));
  render::PoolView pool = MakePoolView(scene, &maze);
  // a log's samples the cleaning removed are marked where they were
  for (const RemovedSample& r : drawn.removed) pool.marks_m.push_back(r.p_m);
  if (!pool.marks_m.empty()) pool.marks_label = "removed by cleaning (" + std::to_string(pool.marks_m.size()) + ")";
  const double t_begin = track.Num(0, "t"), t_end = track.Num(track.rows.size() - 1, "t");
  if (EndsWith(a.out, ".png")) DrawStill(a, pool, track, t_end);
  else std::fprintf(stderr, "%s", DrawFrames(a, pool, track, t_begin, t_end).c_str());
  std::printf("%s\n", a.out.c_str());
  return 0;
}

}  // namespace

Command AddRenderCommand(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* rd = app.add_subcommand("render", "draw a recorded trajectory (tacksim's, any t,x,y,yaw CSV, or a Motive or Vicon take)");
  rd->add_option("trajectory", a->trajectory,
                 "trajectory CSV: t,x,y,yaw at least, other columns as tacksim writes them; or a Motive or Vicon take, "
                 "read through --transform or the scene's capture section")
      ->required();
  rd->add_option("--scene", a->scene, "scene YAML file: the pool to draw it in (and its capture section for takes)")
      ->required();
  rd->add_option("--transform", a->transform,
                 "a take's capture-to-pool YAML (the keys of a scene's capture: section; default: the scene's)");
  rd->add_option("--body", a->body, "the Motive rigid body or Vicon object to draw, by name (default: the first)");
  rd->add_flag("--raw", a->raw,
               "draw a plain log as read (by default a log is cleaned as compare and replay clean it, and the "
               "samples removed are marked)");
  rd->add_option("--out", a->out, "FILE.mp4 (video), FILE.png (one still with the whole trail) or a new DIR (PNG frames)")
      ->required();
  AddPictureOptions(rd, a->pictures, false);
  return {rd, [a](const MpiContext&) { return RunRenderCmd(*a); }};
}

}  // namespace tacksim
