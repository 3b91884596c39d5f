#pragma once
// pictures drawn by the plotting script (tools/tacksim_plot.py, matplotlib).

#include <string>
#include <vector>

#include "sim/scene.h"

namespace tacksim {

/// The plotting script on `args`; throws when it fails.
void RunPlot(const std::vector<std::string>& args);
/// RunPlot with the pool of `scene` passed as --scene-json, writing `out_png`.
void RunPlotOnPool(const Scene& scene, std::vector<std::string> args, const std::string& out_png);
/// `text` in a new temporary file named for `target` + `suffix` beside it (registered, so that a
/// signal removes it; a dead run's one removed first); its path, for the caller to DiscardTemp.
std::string WriteTempBeside(const std::string& target, const std::string& suffix, const std::string& text);
/// A comparison's pictures: error.png from `dir`/error.csv; with a scene, overlay.png of
/// `sim_trajectory` and `dir`/real_aligned.csv on its pool.
void DrawComparison(const std::string& dir, const std::string& sim_trajectory, const Scene* scene);
/// `tacksim plot KIND DATA` into the PNG beside DATA (its extension replaced); prints its path.
void PlotBeside(const char* kind, const std::string& data);

}  // namespace tacksim
