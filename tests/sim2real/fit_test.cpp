// calibration: a parameter the logs were made with comes back from the fit.

#include "sim2real/fit.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "base/error.h"
#include "base/files.h"
#include "sim/episode.h"
#include "sim/output.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml";

TEST(FitParameterTest, KeysAndBoundsAreReadAndBadOnesNamed) {
  const FitParameter p = ParseFitParameter("wind.blowers[*].speed_mps=1.5:4");
  EXPECT_EQ(p.key, "wind.blowers[*].speed_mps");
  EXPECT_EQ(p.low, 1.5);
  EXPECT_EQ(p.high, 4.0);
  for (const char* bad : {"wind.x", "=1:2", "k=2:1", "k=a:2", "k=1:2x", "k=1:inf"})
    EXPECT_THROW(ParseFitParameter(bad), InputError) << bad;
}

TEST(FitTest, TheBlowerSpeedTheLogsWereMadeWithComesBack) {
  const fs::path dir = fs::temp_directory_path() / "tacksim_fit_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // two "real" logs: the sim's own runs in blowers of 3.2 m/s (the scene has 2.5), gusts off.
  const double truth = 3.2;
  FitOptions o;
  o.scene = kScene;
  for (const double heading : {60.0, 120.0}) {
    Scene s = LoadScene(kScene, {{"wind.gusts.enabled", "false"}});
    for (BlowerParams& b : s.wind.blowers) b.speed_mps = truth;
    s.episode.timeout_s = 20.0;
    s.start.heading_rad = heading * kDegToRad;
    Episode e(s, 1, std::make_unique<HoldHeading>(s.start.heading_rad));
    e.Run();
    const std::string log = (dir / ("log" + std::to_string(static_cast<int>(heading)) + ".csv")).string();
    WriteFileAtomically(log, TrajectoryCsv(e.trajectory()));
    o.logs.push_back(log);
  }
  o.params = {ParseFitParameter("wind.blowers[*].speed_mps=1.5:4")};
  o.sets = {{"pool.wall_height_m", "0.35"}};  // set, not fitted: fitted.yaml carries it too
  o.replay.window_s = 4.0;
  o.max_evals = 40;
  o.budget_s = 60.0;
  o.profile_points = 3;
  int calls = 0;
  const nlohmann::ordered_json fit = Fit(o, [&](int, const std::string&, double) { ++calls; });
  const double fitted = fit["parameters"][0]["fitted"].get<double>();
  EXPECT_NEAR(fit["parameters"][0]["start"].get<double>(), 2.5, 1e-12);  // the scene's value
  EXPECT_NEAR(fitted, truth, 0.1);
  EXPECT_EQ(fit["parameters"][0]["sets"].size(), 8u);  // every blower
  EXPECT_LT(fit["after"]["objective"].get<double>(), 0.5 * fit["before"]["objective"].get<double>());
  ASSERT_EQ(fit["cross_validation"].size(), 2u);
  for (const auto& fold : fit["cross_validation"])
    EXPECT_LT(fold["held_out_after"]["objective"].get<double>(), fold["held_out_before"]["objective"].get<double>());
  EXPECT_EQ(fit["profiles"][0]["points"].size(), 3u);
  // the medians over the folds of the held-out logs' figures: fitted below base.
  const auto& summary = fit["held_out_summary"];
  EXPECT_EQ(summary["folds"].get<int>(), 2);
  EXPECT_LT(summary["end_position_error_m_median"]["sim_after"].get<double>(),
            summary["end_position_error_m_median"]["sim_before"].get<double>());
  // the pictures' data: a window of each log, real and sim, alike in length.
  ASSERT_EQ(fit["motion"]["real"]["examples"].size(), fit["motion"]["sim_after"]["examples"].size());
  EXPECT_FALSE(fit["motion"]["real"]["examples"].empty());
  EXPECT_GE(calls, 3);
  // fitted.yaml extends the scene and sets the blowers, which load with the fitted speed.
  const fs::path out = dir / "out";
  fs::create_directories(out);
  WriteFileAtomically((out / "fitted.yaml").string(), FittedYaml(o, fit, out.string()));
  // it extends a scene in another folder: the search path allows that folder (as --search-path).
  SetSceneSearchPath({std::string(TACKSIM_SOURCE_DIR) + "/scenes"});
  const Scene back = LoadScene((out / "fitted.yaml").string());
  SetSceneSearchPath({});
  ASSERT_EQ(back.wind.blowers.size(), 8u);
  for (const BlowerParams& b : back.wind.blowers) EXPECT_NEAR(b.speed_mps, fitted, 1e-9);
  EXPECT_EQ(back.obstacles.size(), LoadScene(kScene).obstacles.size());  // the rest is the base scene's
  EXPECT_NEAR(back.pool.wall_height_m, 0.35, 1e-12);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tacksim
