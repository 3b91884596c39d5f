// tacksim compare: a real motion-capture log against a simulated trajectory.

#include <cstdio>
#include <memory>
#include <optional>

#include "base/files.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/plot.h"
#include "sim/scene_io.h"
#include "sim2real/compare.h"

namespace tacksim {
namespace {

struct CompareArgs {
  std::string real, sim, out, scene;
  CaptureFlags capture;
  bool plot = true;
};

int RunCompareCmd(const CompareArgs& a) {
  const OutputDir out_dir(a.out);
  std::optional<Scene> scene;
  if (!a.scene.empty()) scene = LoadScene(a.scene);
  const Scene* s = scene ? &*scene : nullptr;
  const nlohmann::ordered_json rep = CompareToDir(a.real, a.sim, s, a.capture.Options(s), a.out);
  if (a.plot) DrawComparison(a.out, a.sim, s);
  const auto& m = rep["metrics"];
  std::fprintf(stderr, "compare: shift %.3f s, position RMSE %.4f m, Frechet %.4f m, DTW %.4f m over %.1f s\n",
               m["time_shift_s"].get<double>(), m["position_rmse_m"].get<double>(), m["frechet_m"].get<double>(),
               m["dtw_mean_m"].get<double>(), m["overlap_s"].get<double>());
  std::printf("%s/report.json\n", a.out.c_str());
  if (a.plot) std::printf("%s/error.png\n", a.out.c_str());
  if (a.plot && s) std::printf("%s/overlay.png\n", a.out.c_str());
  return 0;
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cp = app.add_subcommand("compare", "a real motion-capture log against a simulated trajectory");
  cp->add_option("--real", a->real, "the real log: OptiTrack Motive or Vicon CSV export, or plain CSV with t,x,y,yaw")
      ->required();
  cp->add_option("--sim", a->sim, "the simulated trajectory.csv (tacksim run)")->required();
  AddCaptureOptions(cp, &a->capture);
  cp->add_option("--scene", a->scene,
                 "scene YAML: its capture: section (unless --transform), time-to-goal and clearance differences, "
                 "and the overlay picture");
  AddNoPlotFlag(cp, &a->plot, "leave out error.png and overlay.png");
  cp->add_option("--out", a->out, "output directory (report.json, real_aligned.csv, error.csv, pictures)")->required();
  return {cp, [a](const MpiContext&) { return RunCompareCmd(*a); }};
}

}  // namespace tacksim
