// tacksim hold: one heading held by the PID, recorded.

#include <cstdio>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "cli/commands.h"
#include "cli/flags.h"
#include "sim/episode.h"
#include "sim/output.h"
#include "tacksim_version.h"

namespace tacksim {
namespace {

struct HoldArgs {
  std::string scene, out;
  double heading_deg = kInf;
  double duration_s = 20.0;
  uint64_t seed = 0;
  std::vector<std::string> sets;
};

int RunHold(const HoldArgs& a) {
  RequireFinite("--heading-deg", a.heading_deg, false);
  RequireFinite("--duration-s", a.duration_s, true);
  const OutputDir out_dir(a.out);
  Scene scene = LoadSceneWithSets(a.scene, a.sets);
  if (a.duration_s < 1.0 / scene.physics.rate_hz)
    throw InputError("--duration-s " + FormatDouble(a.duration_s) + ": must be at least one physics step (" +
                     FormatDouble(1.0 / scene.physics.rate_hz) + " s at physics.rate_hz " +
                     FormatDouble(scene.physics.rate_hz) + ")");
  scene.episode.timeout_s = a.duration_s;
  const double heading = WrapAngle(a.heading_deg * kDegToRad);
  scene.start.heading_rad = heading;  // start on the held heading
  Episode e(scene, a.seed, std::make_unique<HoldHeading>(heading));
  e.Run();
  nlohmann::ordered_json summary = EpisodeSummary(e, a.seed, TACKSIM_VERSION);
  summary["heading_set_deg"] = a.heading_deg;
  OutputSet out;
  out.Add(a.out + "/trajectory.csv", TrajectoryCsv(e));
  out.Add(a.out + "/summary.json", summary.dump(2) + "\n");
  out.Commit();
  std::fprintf(stderr, "hold %.1f deg: %s after %.2f s, heading RMS %.2f deg after 5 s, path %.2f m\n",
               a.heading_deg, OutcomeName(e.outcome()), e.time_s(), e.stats().HeadingRms() * kRadToDeg,
               e.stats().path_length_m);
  std::printf("%s/trajectory.csv\n%s/summary.json\n", a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace

Command AddHoldCommand(CLI::App& app) {
  auto a = std::make_shared<HoldArgs>();
  CLI::App* h = app.add_subcommand("hold", "hold one heading with the PID and record the run");
  h->add_option("scene", a->scene, "scene YAML file")->required();
  h->add_option("--heading-deg", a->heading_deg, "heading to hold, degrees CCW from pool +x (90 = toward the blowers)")
      ->required();
  h->add_option("--duration-s", a->duration_s, "length of the run, s")->capture_default_str();
  h->add_option("--seed", a->seed, "seed of gusts and sensor noise")->capture_default_str();
  AddSetOption(h, &a->sets);
  h->add_option("--out", a->out, "output directory (trajectory.csv, summary.json)")->required();
  return {h, [a](const MpiContext&) { return RunHold(*a); }};
}

}  // namespace tacksim
