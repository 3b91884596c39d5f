#pragma once
// flags that several subcommands share, and their checks.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "render/recorder.h"
#include "sim/scene.h"
#include "sim2real/compare.h"

namespace tacksim {

/// InputError "FLAG: must be ..." unless `v` is finite (and > 0 when `positive`).
void RequireFinite(const char* flag, double v, bool positive);

/// --no-plot: sets `*plot` false (help shows it as a plain flag, not CLI11's "{false}").
void AddNoPlotFlag(CLI::App* c, bool* plot, const std::string& what);

/// --set KEY.PATH=VALUE (repeatable).
void AddSetOption(CLI::App* c, std::vector<std::string>* sets);
/// The scene file with its --set overrides applied, validated.
Scene LoadSceneWithSets(const std::string& path, const std::vector<std::string>& sets);

/// --fps, --size, --camera, --aa, --no-grid, and with `with_outputs` --video and --frames.
void AddPictureOptions(CLI::App* c, render::PictureOptions& p, bool with_outputs);

/// How compare and replay read a log: format, transform, body and cleaning flags.
struct CaptureFlags {
  std::string format = "auto", transform, body;
  double max_gap_s = 0.0, max_speed_mps = 3.0, max_shift_s = 5.0;
  bool no_offsets = false;
  /// The comparison's options, the capture resolved against `scene` (may be null); the library
  /// checks the cleaning values.
  CompareOptions Options(const Scene* scene) const;
};
void AddCaptureOptions(CLI::App* app, CaptureFlags* c);

/// Every number a flag of `app` takes checked against its range, as strictly as a scene file's
/// keys are (a seed of -1 wrapped to 2^64 - 1; --jobs 2147483647 and --duration-s 1e12 ran out of
/// memory): one table for every subcommand, a flag out of range exits 2 naming it.
void AddFlagRanges(CLI::App* app);

/// --search-path DIR (repeatable) on a subcommand that reads scenes: folders besides the scene's
/// own that its extends: and boat.file may name (main passes them to SetSceneSearchPath).
void AddSearchPathOption(CLI::App* app, std::vector<std::string>* dirs);

}  // namespace tacksim
