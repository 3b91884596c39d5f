#include "cli/plot.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "base/files.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

std::string PlotScript() {
  if (const char* env = std::getenv("TACKSIM_PLOT")) return env;
  return std::string(TACKSIM_SOURCE_DIR) + "/tools/tacksim_plot.py";
}

}  // namespace

void RunPlot(const std::vector<std::string>& args) {
  std::string cmd = "/usr/bin/python3 '" + PlotScript() + "'";
  for (const std::string& s : args) cmd += " '" + s + "'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plotting failed: " + cmd);
}

void RunPlotOnPool(const Scene& scene, std::vector<std::string> args, const std::string& out_png) {
  // the script draws the pool from the resolved scene as JSON, in a file beside the picture.
  const std::string json = out_png + ".scene" + std::to_string(::getpid()) + ".json";
  WriteFileAtomically(json, SceneToJson(scene));
  args.insert(args.end(), {"--scene-json", json, "--out", out_png});
  try {
    RunPlot(args);
  } catch (...) {
    std::remove(json.c_str());
    throw;
  }
  std::remove(json.c_str());
}

void DrawComparison(const std::string& dir, const std::string& sim_trajectory, const Scene* scene) {
  RunPlot({"error", dir + "/error.csv", "--out", dir + "/error.png"});
  if (scene) {
    RunPlotOnPool(*scene,
                  {"trajectories", sim_trajectory, dir + "/real_aligned.csv", "--labels", "sim", "real", "--title",
                   "real against sim"},
                  dir + "/overlay.png");
  }
}

void PlotBeside(const char* kind, const std::string& data) {
  const std::string png = std::filesystem::path(data).replace_extension(".png").string();
  RunPlot({kind, data, "--out", png});
  std::printf("%s\n", png.c_str());
}

}  // namespace tacksim
