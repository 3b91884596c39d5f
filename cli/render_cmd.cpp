#include "cli/render_cmd.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>

#include "models/wind.h"
#include "render/module.h"
#include "sim/csv.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

struct Size {
  int w = 0, h = 0;
};

Size ParseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, tail = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &tail) != 3 || (x != 'x' && x != 'X'))
    throw InputError("--size " + s + ": expected WIDTHxHEIGHT, for example 1280x720");
  if (w < 16 || h < 16 || w > 8192 || h > 8192 || w % 2 || h % 2)
    throw InputError("--size " + s + ": width and height must be even and between 16 and 8192");
  return {w, h};
}

std::string FramePath(const std::string& dir, long i) {
  char b[32];
  std::snprintf(b, sizeof b, "/frame_%06ld.png", i);
  return dir + b;
}

// a temporary directory beside `dir`, renamed onto it at the end.
std::string TempDir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) throw InputError(dir + ": exists; --frames needs a new directory");
  const fs::path p(dir);
  const std::string tmp = (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
  fs::remove_all(tmp, ec);
  if (!fs::create_directories(tmp, ec) || ec) throw InputError(dir + ": cannot create directory: " + ec.message());
  return tmp;
}

}  // namespace

render::PoolView MakePoolView(const Scene& s, const Maze* maze) {
  render::PoolView v;
  v.name = s.name;
  v.width_m = s.pool.width_m;
  v.length_m = s.pool.length_m;
  v.walls = s.pool.walls;
  v.wall_height_m = s.pool.wall_height_m;
  v.wall_thickness_m = s.pool.wall_thickness_m;
  for (const BlowerParams& b : s.wind.blowers) v.blowers.push_back({b.p_world, b.direction_rad, b.diameter_m});
  for (const ObstacleParams& o : s.obstacles) {
    render::ObstacleView ov;
    ov.box = o.shape == "box";
    ov.center_m = o.center_m;
    ov.size_m = ov.box ? o.size_m : Eigen::Vector2d(2 * o.radius_m, 2 * o.radius_m);
    ov.yaw_rad = o.yaw_rad;
    v.obstacles.push_back(ov);
  }
  v.goal_m = s.goal.position_m;
  v.goal_radius_m = s.goal.radius_m;
  // the arrows sample the physics' own wind field at the sail's height, gusts calm.
  const WindField field(s.wind);
  const GustState calm;
  for (double y = 0.5; y < s.pool.length_m; y += 1.0)
    for (double x = 0.5; x < s.pool.width_m; x += 1.0) {
      const Eigen::Vector3d w = field.Velocity(calm, {x, y, 0.3});
      v.wind.push_back({{x, y}, w.head<2>()});
    }
  if (maze) {
    render::GridView& g = v.grid;
    g.present = true;
    g.cols = maze->coarse.cols;
    g.rows = maze->coarse.rows;
    g.border_cols = maze->spec.maze.border_cols;
    g.has_block = maze->has_block;
    g.block_col = maze->block_origin.col;
    g.block_row = maze->block_origin.row;
    g.block_cols = maze->block_cols;
    g.block_rows = maze->block_rows;
    g.fine_cols = maze->fine.cols;
    g.fine_rows = maze->fine.rows;
  }
  // the boat, from the CoG: hull outline, deck and keel line, a triangular sail of the rig's
  // span (√(AR·A)) with its foot three times the centre of effort's distance aft, the rudder.
  const BoatParams& b = s.boat;
  const Eigen::Vector3d cog = ComputeMassProperties(b).cog_hull;
  render::BoatShape& bs = v.boat;
  bs.outline = HullOutline(b.hull, cog);
  bs.deck_z_m = b.hull.depth_m - cog.z();
  bs.keel_z_m = -cog.z();
  bs.mast_foot = b.mast_m - cog;
  bs.mast_height_m = std::sqrt(b.sail.aspect_ratio * b.sail.area_m2);
  bs.boom_length_m = 3.0 * b.sail_ce_aft_m;
  bs.rudder_pivot = b.rudder_cp_m - cog;
  bs.rudder_chord_m = std::sqrt(b.rudder.area_m2 / b.rudder.aspect_ratio);
  bs.rudder_span_m = b.rudder.aspect_ratio * bs.rudder_chord_m;
  return v;
}

render::BoatFrame FrameOf(const Episode& e) {
  render::BoatFrame f;
  const BoatState& st = e.state();
  f.t_s = e.time_s();
  f.p_world = st.p_world;
  f.roll_rad = st.roll_rad;
  f.pitch_rad = st.pitch_rad;
  f.yaw_rad = st.yaw_rad;
  f.rudder_rad = e.rudder_rad();
  f.boom_rad = e.boom_rad();
  f.speed_mps = st.v_body.head<2>().norm();
  f.heading_set_rad = e.command().heading_rad;
  f.mode = e.command().mode;
  f.action = e.command().action;
  f.fine = f.mode == "fine";
  if (e.done()) f.outcome = OutcomeName(e.outcome());
  return f;
}

render::RenderOptions RenderOptionsOf(const PictureArgs& a) {
  render::RenderOptions o;
  const Size sz = ParseSize(a.size);
  o.width = sz.w;
  o.height = sz.h;
  try {
    o.camera = render::ParseCamera(a.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--camera: ") + e.what());
  }
  if (a.aa < 1 || a.aa > 4) throw InputError("--aa " + std::to_string(a.aa) + ": expected 1 (off) to 4");
  o.supersample = a.aa;
  o.grid = !a.no_grid;
  return o;
}

namespace {

/// Where frames go: a video and/or a new directory of PNGs, both under temporary names until
/// Finish(); dropped unfinished, nothing is left behind.
class FrameSink {
 public:
  FrameSink(const PictureArgs& a, const render::RenderOptions& o) : fps_(a.fps), width_(o.width), height_(o.height) {
    if (!a.frames.empty()) {
      dir_ = a.frames;
      tmp_ = TempDir(a.frames);
    }
    try {
      if (!a.video.empty()) {
        std::error_code ec;
        const fs::path dir = fs::path(a.video).parent_path();
        if (!dir.empty() && !fs::is_directory(dir, ec)) throw InputError(a.video + ": no such directory " + dir.string());
        video_path_ = a.video;
        video_ = render::LoadModule().video(a.video, a.fps, o.width, o.height);
      }
    } catch (...) {
      Discard();
      throw;
    }
  }
  ~FrameSink() { Discard(); }
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  void Write(const render::Image& img) {
    if (video_) video_->Write(img);
    if (!tmp_.empty()) render::LoadModule().write_png(FramePath(tmp_, frames_), img);
    ++frames_;
  }

  /// Commits the files; returns a line for each.
  std::string Finish() {
    std::string msg;
    const std::string dims = std::to_string(width_) + "x" + std::to_string(height_);
    if (video_) {
      video_->Close();
      msg += "video " + video_path_ + ": " + std::to_string(frames_) + " frames " + dims + " at " + FormatDouble(fps_) +
             " fps (" + video_->codec() + ")\n";
    }
    if (!tmp_.empty()) {
      std::error_code ec;
      fs::rename(tmp_, dir_, ec);
      if (ec) throw std::runtime_error(dir_ + ": cannot write frames: " + ec.message());
      tmp_.clear();
      msg += "frames " + dir_ + "/: " + std::to_string(frames_) + " PNGs " + dims + "\n";
    }
    return msg;
  }

 private:
  void Discard() {
    std::error_code ec;
    if (!tmp_.empty()) fs::remove_all(tmp_, ec);
  }

  double fps_;
  int width_, height_;
  std::string video_path_, dir_, tmp_;
  std::unique_ptr<render::Video> video_;
  long frames_ = 0;
};

}  // namespace

struct RunRecorder::Impl {
  std::unique_ptr<render::Drawing> renderer;
  std::unique_ptr<FrameSink> sink;
  long every = 1;
  std::vector<Eigen::Vector2d> trail;
};

RunRecorder::RunRecorder(const Scene& scene, const Maze* maze, const PictureArgs& a) : impl_(std::make_unique<Impl>()) {
  if (!(a.fps > 0.0) || !std::isfinite(a.fps)) throw InputError("--fps: must be > 0");
  const double k = scene.physics.rate_hz / a.fps;
  if (std::abs(k - std::round(k)) > 1e-9 || std::round(k) < 1)
    throw InputError("--fps " + FormatDouble(a.fps) + ": must divide physics.rate_hz (" +
                     FormatDouble(scene.physics.rate_hz) + "), so that frames fall on physics steps");
  impl_->every = std::lround(k);
  const render::RenderOptions o = RenderOptionsOf(a);
  impl_->renderer = render::LoadModule().drawing(MakePoolView(scene, maze), o);
  impl_->sink = std::make_unique<FrameSink>(a, o);
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::BeforeStep(const Episode& e) {
  if (e.steps() % impl_->every != 0) return;
  const render::BoatFrame f = FrameOf(e);
  impl_->trail.emplace_back(f.p_world.x(), f.p_world.y());
  impl_->sink->Write(impl_->renderer->Draw(f, impl_->trail));
}

std::string RunRecorder::Finish() { return impl_->sink->Finish(); }

namespace {

// a trajectory CSV from the sim or from elsewhere: t,x,y,yaw at least.
struct Track {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, int> col;
  bool Has(const char* n) const { return col.count(n) > 0; }
};

Track ReadTrack(const std::string& path) {
  const std::vector<std::string> lines = CsvLines(ReadTextFile(path));
  Track t;
  int line_no = 0;
  for (const std::string& line : lines) {
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> f = CsvCells(line);
    if (t.names.empty()) {
      t.names = f;
      for (size_t i = 0; i < f.size(); ++i) t.col[f[i]] = static_cast<int>(i);
      for (const char* need : {"t", "x", "y", "yaw"})
        if (!t.Has(need)) throw InputError(path + ":1: no column '" + need + "' (need at least t,x,y,yaw)");
      continue;
    }
    if (f.size() < t.names.size()) f.resize(t.names.size());
    for (const char* need : {"t", "x", "y", "yaw"}) {
      const std::string& v = f[static_cast<size_t>(t.col[need])];
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0')
        throw InputError(path + ":" + std::to_string(line_no) + ": " + need + ": not a number: '" + v + "'");
    }
    t.rows.push_back(std::move(f));
  }
  if (t.rows.size() < 1) throw InputError(path + ": no rows");
  return t;
}

double Num(const Track& t, size_t row, const char* name) {
  const auto it = t.col.find(name);
  if (it == t.col.end()) return render::kUnknown;
  const std::string& v = t.rows[row][static_cast<size_t>(it->second)];
  if (v.empty()) return render::kUnknown;
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  return *end == '\0' ? d : render::kUnknown;
}

std::string Str(const Track& t, size_t row, const char* name) {
  const auto it = t.col.find(name);
  return it == t.col.end() ? std::string() : t.rows[row][static_cast<size_t>(it->second)];
}

// the boat at time `time`, interpolated between rows (angles the short way round).
render::BoatFrame FrameAt(const Track& t, double time, double z_default) {
  size_t i = 0;
  while (i + 1 < t.rows.size() && Num(t, i + 1, "t") <= time) ++i;
  const size_t j = std::min(i + 1, t.rows.size() - 1);
  const double t0 = Num(t, i, "t"), t1 = Num(t, j, "t");
  const double a = (j == i || t1 <= t0) ? 0.0 : std::clamp((time - t0) / (t1 - t0), 0.0, 1.0);
  const auto lerp = [&](const char* n) {
    const double u = Num(t, i, n), v = Num(t, j, n);
    return std::isfinite(v) ? u + a * (v - u) : u;
  };
  const auto angle = [&](const char* n) {
    const double u = Num(t, i, n), v = Num(t, j, n);
    return std::isfinite(v) ? u + a * WrapAngle(v - u) : u;
  };
  render::BoatFrame f;
  f.t_s = time;
  const double z = lerp("z");
  f.p_world = {lerp("x"), lerp("y"), std::isfinite(z) ? z : z_default};
  const double roll = angle("roll"), pitch = angle("pitch");
  f.roll_rad = std::isfinite(roll) ? roll : 0.0;
  f.pitch_rad = std::isfinite(pitch) ? pitch : 0.0;
  f.yaw_rad = angle("yaw");
  f.rudder_rad = angle("rudder");
  f.boom_rad = angle("sail");
  f.heading_set_rad = angle("heading_set");
  const double u = lerp("u"), v = lerp("v");
  if (std::isfinite(u)) f.speed_mps = std::hypot(u, std::isfinite(v) ? v : 0.0);
  f.mode = Str(t, i, "mode");
  f.action = Str(t, i, "action");
  f.fine = f.mode == "fine";
  return f;
}

// the outcome in the summary.json that tacksim writes beside a trajectory, if there is one.
std::string OutcomeBeside(const std::string& trajectory) {
  const fs::path summary = fs::path(trajectory).parent_path() / "summary.json";
  std::error_code ec;
  if (!fs::exists(summary, ec)) return "";
  const std::string text = ReadTextFile(summary.string());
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

}  // namespace

int RunRenderCmd(const RenderArgs& a) {
  const Scene scene = LoadScene(a.scene);
  const Track track = ReadTrack(a.trajectory);
  const Maze maze = BuildMaze(MazeSpecFromScene(scene));
  // drawn at the CoG height the boat floats at when the file has no z.
  const double z_default = 0.0;
  const double t_begin = Num(track, 0, "t"), t_end = Num(track, track.rows.size() - 1, "t");
  if (EndsWith(a.out, ".png")) {
    // one still: the whole run's trail, the boat where the run ended.
    render::RenderOptions o = RenderOptionsOf(a.pictures);
    const std::unique_ptr<render::Drawing> r = render::LoadModule().drawing(MakePoolView(scene, &maze), o);
    std::vector<Eigen::Vector2d> trail;
    for (size_t i = 0; i < track.rows.size(); ++i) trail.emplace_back(Num(track, i, "x"), Num(track, i, "y"));
    render::BoatFrame f = FrameAt(track, t_end, z_default);
    f.fine = false;
    f.outcome = OutcomeBeside(a.trajectory);
    render::LoadModule().write_png(a.out, r->Draw(f, trail));
    std::printf("%s\n", a.out.c_str());
    return 0;
  }
  PictureArgs p = a.pictures;
  if (EndsWith(a.out, ".mp4") || EndsWith(a.out, ".avi") || EndsWith(a.out, ".mkv")) p.video = a.out;
  else p.frames = a.out;
  if (!(p.fps > 0.0) || !std::isfinite(p.fps)) throw InputError("--fps: must be > 0");
  const render::RenderOptions o = RenderOptionsOf(p);
  const std::unique_ptr<render::Drawing> r = render::LoadModule().drawing(MakePoolView(scene, &maze), o);
  FrameSink sink(p, o);
  std::vector<Eigen::Vector2d> trail;
  const long n = static_cast<long>(std::ceil((t_end - t_begin) * p.fps - 1e-9));
  for (long i = 0; i < std::max(1L, n); ++i) {
    const render::BoatFrame f = FrameAt(track, t_begin + i / p.fps, z_default);
    trail.emplace_back(f.p_world.x(), f.p_world.y());
    sink.Write(r->Draw(f, trail));
  }
  std::fprintf(stderr, "%s", sink.Finish().c_str());
  std::printf("%s\n", a.out.c_str());
  return 0;
}

}  // namespace tacksim
