// tacksim polar: steady speed against true wind angle in a uniform wind.

#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "cli/plot.h"
#include "sim/polar.h"

namespace tacksim {
namespace {

struct PolarArgs {
  std::string scene, out;
  bool plot = false;
  double wind_speed = 3.0;
  double step_deg = 10.0;
  double start_speed = 0.5;
  uint64_t seed = 0;
  std::vector<std::string> sets;
};

int RunPolarCmd(const PolarArgs& a) {
  const Scene scene = LoadSceneWithSets(a.scene, a.sets);
  PolarOptions o;
  o.wind_speed_mps = a.wind_speed;
  o.step_rad = a.step_deg * kDegToRad;
  o.seed = a.seed;
  o.start_speed_mps = a.start_speed;
  const std::vector<PolarPoint> pts = RunPolar(scene, o);
  WriteFileAtomically(a.out, PolarCsv(pts));
  double best = 0.0, best_twa = 0.0;
  for (const PolarPoint& p : pts) {
    if (p.speed_mps > best) best = p.speed_mps, best_twa = p.twa_rad * kRadToDeg;
  }
  std::fprintf(stderr, "polar in %.2f m/s wind: %zu headings, fastest %.2f m/s at %.0f deg true wind angle\n",
               a.wind_speed, pts.size(), best, best_twa);
  std::printf("%s\n", a.out.c_str());
  if (a.plot) PlotBeside("polar", a.out);
  return 0;
}

}  // namespace

Command AddPolarCommand(CLI::App& app) {
  auto a = std::make_shared<PolarArgs>();
  CLI::App* p = app.add_subcommand("polar", "steady speed against true wind angle in a uniform wind");
  p->add_option("scene", a->scene, "scene YAML file (its boat and control; wind replaced)")->required();
  p->add_option("--wind-speed", a->wind_speed, "uniform true wind speed, m/s")->capture_default_str();
  p->add_option("--step-deg", a->step_deg, "true wind angle step, degrees")->capture_default_str();
  p->add_option("--start-speed", a->start_speed, "surge speed each heading starts with, m/s")->capture_default_str();
  p->add_option("--seed", a->seed, "seed of sensor noise")->capture_default_str();
  AddSetOption(p, &a->sets);
  p->add_option("--out", a->out, "output CSV file")->required();
  p->add_flag("--plot", a->plot, "also draw the polar diagram (the same name, .png)");
  return {p, [a](const MpiContext&) { return RunPolarCmd(*a); }};
}

}  // namespace tacksim
