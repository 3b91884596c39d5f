#include "cli/flags.h"

#include <cmath>
#include <cstdlib>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "sim/scene_io.h"

namespace tacksim {

void RequireFinite(const char* flag, double v, bool positive) {
  if (!std::isfinite(v) || (positive && !(v > 0.0)))
    throw InputError(std::string(flag) + ": must be " + (positive ? "a finite number > 0" : "finite"));
}

void AddNoPlotFlag(CLI::App* c, bool* plot, const std::string& what) {
  c->add_flag_callback("--no-plot", [plot] { *plot = false; }, what);
}

void AddSetOption(CLI::App* c, std::vector<std::string>* sets) {
  c->add_option("--set", *sets, "override a scene value, KEY.PATH=VALUE (repeatable)");
}

Scene LoadSceneWithSets(const std::string& path, const std::vector<std::string>& sets) {
  return LoadScene(path, ParseOverrides(sets));
}

void AddPictureOptions(CLI::App* c, render::PictureOptions& p, bool with_outputs) {
  if (with_outputs) {
    c->add_option("--video", p.video, "also write the run as a video (H.264 .mp4; MPEG-4 when H.264 is missing)");
    c->add_option("--frames", p.frames, "also write the run as PNG frames into this new directory");
  }
  c->add_option("--fps", p.fps, "frames per second of sim time (must divide physics.rate_hz)")->capture_default_str();
  c->add_option("--size", p.size,
                "image size WIDTHxHEIGHT, or auto: the top camera the pool's shape, 1280 px on its long side; the "
                "oblique camera 1280x720")
      ->capture_default_str();
  c->add_option("--hud", p.hud, "on or off: time, speed, headings, mode and outcome, the wind's colour key and a 1 m "
                                "scale bar (the top camera keeps them beside the pool, never over it)")
      ->capture_default_str();
  c->add_option("--camera", p.camera,
                "top (orthographic, like the motion capture), oblique (perspective, the whole pool from behind and "
                "above) or follow (perspective, close behind the boat)")
      ->capture_default_str();
  c->add_option("--aa", p.aa, "anti-aliasing: draw at this many times the size and average down (1-4)")
      ->capture_default_str();
  c->add_flag("--no-grid", p.no_grid, "leave out the maze's cells");
}

void AddFlagRanges(CLI::App* app) {
  struct FlagRange {
    const char* flag;
    double lo, hi;
  };
  static constexpr double kMaxSeed = 9007199254740992.0;  // 2^53: every seed is exact in a double and in JSON
  static constexpr FlagRange kRanges[] = {
      {"--seed", 0, kMaxSeed},        {"--first-seed", 0, kMaxSeed},     {"--seeds", 1, 1e9},
      {"--jobs", 0, 1024},            {"--duration-s", 0, 36000},        {"--heading-deg", -360, 360},
      {"--episodes", 1, 1e8},         {"--wind-speed", 0.01, 30},        {"--step-deg", 0.1, 180},
      {"--start-speed", 0, 5},        {"--commands-offset-s", -1e7, 1e7}, {"--window-s", 0, 3600},
      {"--fit-span-s", 0, 60},        {"--budget-s", 1, 86400},          {"--max-evals", 1, 1e6},
      {"--cv-max-evals", 0, 1e6},     {"--profile-points", 0, 100},      {"--stats-window-s", 0, 3600},
      {"--distance-weight", 0, 100},  {"--shoot-s", 0.5, 60},  {"--max-gap-s", 0, 3600},          {"--max-speed-mps", 0.01, 100},
      {"--max-shift-s", 0, 3600},     {"--fps", 1, 1000},                {"--aa", 1, 4},
      {"--speed", 0.01, 100},         {"--silence-s", 0.01, 3600},       {"--failsafe-rudder-deg", -90, 90}};
  for (const FlagRange& r : kRanges) {
    CLI::Option* o = app->get_option_no_throw(r.flag);
    if (!o) continue;
    const std::string text = "must be a number in [" + FormatDouble(r.lo) + ", " + FormatDouble(r.hi) + "]";
    o->check(CLI::Validator(
        [r, text](std::string& in) {
          char* end = nullptr;
          const double v = std::strtod(in.c_str(), &end);
          const bool ok = !in.empty() && end && *end == '\0' && std::isfinite(v) && v >= r.lo && v <= r.hi;
          return ok ? std::string() : text + ", not " + in;
        },
        "", "range"));
  }
  // every output flag: never empty, never the root directory (files landed in / before anything
  // checked).
  for (const char* flag : {"--out", "--log", "--fitted", "--export-csv", "--video", "--frames"}) {
    if (CLI::Option* o = app->get_option_no_throw(flag))
      o->check(CLI::Validator([](std::string& in) { return OutputPathProblem(in); }, "", "output path"));
  }
}

void AddSearchPathOption(CLI::App* app, std::vector<std::string>* dirs) {
  if (app->get_name() == "merge" || app->get_name() == "keys") return;  // they read no scene
  app->add_option("--search-path", *dirs,
                  "a folder besides the scene's own that its extends: and boat.file may name (repeatable)");
}

CompareOptions CaptureFlags::Options(const Scene* scene) const {
  CompareOptions o;
  o.reading.format = format;
  o.reading.capture = ResolveCapture(scene, transform, body);
  o.reading.cleaning.max_gap_s = max_gap_s;
  o.reading.cleaning.max_speed_mps = max_speed_mps;
  o.reading.cleaning.offsets = !no_offsets;
  if (scene) o.reading.cleaning.upwind_rad = scene->control.upwind_rad;
  o.max_shift_s = max_shift_s;
  return o;
}

void AddCaptureOptions(CLI::App* app, CaptureFlags* c) {
  app->add_option("--format", c->format, "auto, motive, vicon or plain")->capture_default_str();
  app->add_option("--transform", c->transform,
                  "capture-to-pool YAML (the keys of a scene's capture: section; default: the scene's)");
  app->add_option("--body", c->body, "the Motive rigid body or Vicon object to read, by name (default: the first)");
  app->add_option("--max-gap-s", c->max_gap_s,
                  "a longer gap in the log splits it (0: max(0.5 s, 5 median sample intervals))")
      ->capture_default_str();
  app->add_option("--max-speed-mps", c->max_speed_mps,
                  "the fastest the tracked body may move: a sample farther from its neighbours' median (or a run "
                  "between steps) than this allows is a tracking jump")
      ->capture_default_str();
  app->add_option("--max-shift-s", c->max_shift_s, "a time shift is searched within this (0: none)")->capture_default_str();
  app->add_flag("--no-offsets", c->no_offsets,
                "keep a plain log's compass and heel as they are (by default each one's offset is estimated from "
                "both tacks and removed: the course over ground on fast straight stretches, the heel on reaches)");
}

}  // namespace tacksim
