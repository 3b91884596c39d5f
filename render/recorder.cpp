#include "render/recorder.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/temps.h"

namespace tacksim::render {
namespace {

namespace fs = std::filesystem;

struct Size {
  int w = 0, h = 0;
};

Size ParseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, tail = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &tail) != 3 || (x != 'x' && x != 'X'))
    throw InputError("--size " + s + ": expected WIDTHxHEIGHT (for example 1280x720) or auto");
  if (w < 16 || h < 16 || w > 8192 || h > 8192 || w % 2 || h % 2)
    throw InputError("--size " + s + ": width and height must be even and between 16 and 8192");
  return {w, h};
}

// a path's extension in lower case: ".mp4".
std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// OpenCV's FFmpeg writer puts H.264 or MPEG-4 into whatever the name says; only these hold them.
bool VideoContainer(const std::string& ext) { return ext == ".mp4" || ext == ".m4v" || ext == ".mov"; }

std::string FramePath(const std::string& dir, long i) {
  char b[32];
  std::snprintf(b, sizeof b, "/frame_%06ld.png", i);
  return dir + b;
}

// --size auto: the oblique camera 1280x720; the top camera the pool's own shape (with its
// blowers' margin) and room for the HUD, 1280 pixels on its long side.
Size AutoSize(Camera camera, const PoolView& pool) {
  if (camera != Camera::kTop) return {1280, 720};
  const auto even = [](double v) { return std::max(16, 2 * static_cast<int>(std::lround(0.5 * v))); };
  const double box_w = pool.width_m + 0.9, box_h = pool.length_m + 1.2;
  if (box_w <= box_h) {
    // the HUD's band above the pool, scaled with the width: H = box_h·s + band·(box_w·s)/720.
    const double s = 1280.0 / (box_h + kHudBandPx * box_w / 720.0);
    return {even(box_w * s), 1280};
  }
  const double s = (1280.0 - kHudColumnPx) / box_w;  // the HUD's column beside the pool
  return {1280, even(box_h * s)};
}

}  // namespace

bool LooksLikeVideo(const std::string& path) {
  const std::string ext = LowerExtension(path);
  return VideoContainer(ext) || ext == ".avi" || ext == ".mkv" || ext == ".webm";
}

RenderOptions RenderOptionsOf(const PictureOptions& a, const PoolView& pool) {
  RenderOptions o;
  try {
    o.camera = ParseCamera(a.camera);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--camera: ") + e.what());
  }
  const Size sz = a.size == "auto" ? AutoSize(o.camera, pool) : ParseSize(a.size);
  o.width = sz.w;
  o.height = sz.h;
  if (a.hud != "on" && a.hud != "off") throw InputError("--hud " + a.hud + ": expected on or off");
  o.hud = a.hud == "on";
  if (a.aa < 1 || a.aa > 4) throw InputError("--aa " + std::to_string(a.aa) + ": expected 1 (off) to 4");
  o.supersample = a.aa;
  o.grid = !a.no_grid;
  return o;
}

namespace {

// what makes a finished MP4 file incomplete, or "": its top-level boxes must cover the file
// exactly and hold ftyp, mdat and moov (which the encoder writes last: a disk that fills while
// it encodes leaves it out or cut).
std::string Mp4Problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  bool ftyp = false, mdat = false, moov = false;
  std::streamoff at = 0;
  while (in && at < size) {
    unsigned char h[16];
    if (size - at < 8 || !in.read(reinterpret_cast<char*>(h), 8)) return "a box header is cut short";
    uint64_t box = (uint64_t{h[0]} << 24) | (uint64_t{h[1]} << 16) | (uint64_t{h[2]} << 8) | h[3];
    const std::string type(reinterpret_cast<const char*>(h + 4), 4);
    if (box == 1) {
      if (size - at < 16 || !in.read(reinterpret_cast<char*>(h + 8), 8)) return "a box header is cut short";
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    } else if (box == 0) {
      box = static_cast<uint64_t>(size - at);
    }
    if (box < 8 || box > static_cast<uint64_t>(size - at)) return "the " + type + " box runs past the end of the file";
    ftyp |= type == "ftyp", mdat |= type == "mdat", moov |= type == "moov";
    at += static_cast<std::streamoff>(box);
    in.seekg(at);
  }
  if (!ftyp || !mdat || !moov) return "no index (moov box): the encoder stopped before the end";
  return "";
}

// why a file of a megabyte cannot be written beside `target` (errno's text), or "".
std::string SpaceProblem(const std::string& target) {
  const std::string probe = TempPathFor(target + ".space");
  std::string why;
  try {
    const int fd = CreateTempFile(probe, target);
    try {
      WriteAll(fd, std::string(size_t{1} << 20, '\0'), target);
      CloseChecked(fd, target);
    } catch (...) {
      ::close(fd);
      throw;
    }
  } catch (const InputError& e) {
    why = e.what();
  }
  DiscardTemp(probe);
  return why;
}

}  // namespace

struct FrameSink::Impl {
  double fps;
  int width, height;
  std::string video_path, video_temp;
  std::unique_ptr<StagedDir> frames;
  std::unique_ptr<Video> video;
  long count = 0;
};

FrameSink::FrameSink(const PictureOptions& a, const RenderOptions& o) : impl_(std::make_unique<Impl>()) {
  impl_->fps = a.fps;
  impl_->width = o.width;
  impl_->height = o.height;
  if (!a.video.empty()) {
    std::error_code ec;
    const fs::path dir = fs::path(a.video).parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec)) throw InputError(a.video + ": no such directory " + dir.string());
    if (!VideoContainer(LowerExtension(a.video)))
      throw InputError(a.video + ": videos are H.264 (or MPEG-4) in an MP4 container; name the file .mp4 (or .m4v, .mov)");
    if (const std::string what = NotARegularFile(a.video); !what.empty())
      throw InputError(a.video + ": is " + what + ", not a regular file; tacksim replaces only regular files");
    RemoveStaleTemps(a.video);
    impl_->video_path = a.video;
    impl_->video_temp = TempPathFor(a.video);
    // the temporary made here (registered, so that a signal removes it) and a megabyte written to
    // it: a full disk is named now, with its reason, not as an encoder that cannot open.
    const int fd = CreateTempFile(impl_->video_temp, a.video);
    try {
      WriteAll(fd, std::string(size_t{1} << 20, '\0'), a.video);
      if (::ftruncate(fd, 0) != 0) throw InputError(a.video + ": cannot write file: " + std::strerror(errno));
      CloseChecked(fd, a.video);
      impl_->video = LoadModule().video(impl_->video_temp, a.fps, o.width, o.height);
    } catch (...) {
      ::close(fd);  // EBADF when already closed
      DiscardTemp(impl_->video_temp);
      throw;
    }
  }
  if (!a.frames.empty()) impl_->frames = std::make_unique<StagedDir>(a.frames, "--frames needs a new directory");
}

FrameSink::~FrameSink() {
  if (impl_->video) {
    impl_->video.reset();  // the encoder's thread stopped before its file goes
    DiscardTemp(impl_->video_temp);
  }
}

void FrameSink::Write(const Image& img) {
  if (impl_->video) impl_->video->Write(img);
  if (impl_->frames) WriteNewFile(FramePath(impl_->frames->path(), impl_->count), LoadModule().encode_png(img));
  ++impl_->count;
}

std::string FrameSink::Finish() {
  std::string msg;
  const std::string dims = std::to_string(impl_->width) + "x" + std::to_string(impl_->height);
  if (impl_->video) {
    impl_->video->Close();
    if (const std::string problem = Mp4Problem(impl_->video_temp); !problem.empty()) {
      const std::string space = SpaceProblem(impl_->video_path);
      throw InputError(space.empty() ? impl_->video_path + ": the video was not written whole: " + problem : space);
    }
    const std::string codec = impl_->video->codec();
    impl_->video.reset();
    CommitTempFile(impl_->video_temp, impl_->video_path);
    msg += "video " + impl_->video_path + ": " + std::to_string(impl_->count) + " frames " + dims + " at " +
           FormatDouble(impl_->fps) + " fps (" + codec + ")\n";
  }
  if (impl_->frames) {
    impl_->frames->Commit();
    msg += "frames " + impl_->frames->target() + "/: " + std::to_string(impl_->count) + " PNGs " + dims + "\n";
  }
  return msg;
}

Recorder::Recorder(const PoolView& pool, const PictureOptions& a, double physics_rate_hz, double max_duration_s) {
  if (!(a.fps > 0.0) || !std::isfinite(a.fps)) throw InputError("--fps: must be > 0");
  const double k = physics_rate_hz / a.fps;
  if (std::abs(k - std::round(k)) > 1e-9 || std::round(k) < 1)
    throw InputError("--fps " + FormatDouble(a.fps) + ": must divide physics.rate_hz (" +
                     FormatDouble(physics_rate_hz) + "), so that frames fall on physics steps");
  every_ = std::lround(k);
  const RenderOptions o = RenderOptionsOf(a, pool);
  drawing_ = LoadModule().drawing(pool, o);
  sink_ = std::make_unique<FrameSink>(a, o);
  progress_ = std::make_unique<Progress>(static_cast<long>(std::floor(max_duration_s * a.fps + 1e-9)) + 1, "frames", "frames");
}

Recorder::~Recorder() = default;

void Recorder::Add(const BoatFrame& f) {
  trails_.Add(f);
  sink_->Write(drawing_->Draw(f, trails_));
  progress_->Tick(++frames_);
}

std::string Recorder::Finish() {
  progress_->Finish();
  return sink_->Finish();
}

}  // namespace tacksim::render
