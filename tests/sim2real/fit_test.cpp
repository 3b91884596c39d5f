// calibration: a parameter the logs were made with comes back from the fit.

#include "sim2real/fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <tuple>
#include <vector>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "sim/episode.h"
#include "sim/output.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml";

// the sim's own run in blowers of `speed` m/s, gusts off, holding `heading_deg` for `duration_s`:
// a "real" log.
std::string SimLog(const fs::path& dir, double speed, double heading_deg, double duration_s) {
  Scene s = LoadScene(kScene, {{"wind.gusts.enabled", "false"}});
  for (BlowerParams& b : s.wind.blowers) b.speed_mps = speed;
  s.episode.timeout_s = duration_s;
  s.start.heading_rad = heading_deg * kDegToRad;
  Episode e(s, 1, std::make_unique<HoldHeading>(s.start.heading_rad));
  e.Run();
  const std::string log = (dir / ("log_" + FormatDouble(speed) + "_" + FormatDouble(heading_deg) + ".csv")).string();
  WriteFileAtomically(log, TrajectoryCsv(e.trajectory()));
  return log;
}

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
  for (const double heading : {60.0, 120.0}) o.logs.push_back(SimLog(dir, truth, heading, 20.0));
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
  // each distribution term is its statistic's |sim - real| over its scale, the sim's at the start
  // being the "before" motion's (the same long windows).
  const auto& real = fit["motion"]["real"];
  const auto& sim0 = fit["motion"]["sim_before"];
  const auto& terms = fit["before"]["terms"];
  const std::vector<std::tuple<const char*, const char*, double>> stats = {
      {"speed_median", "speed_1s_median_mps", 0.05}, {"speed_p25", "speed_1s_p25_mps", 0.05},
      {"slow_share", "share_below_0.15mps", 0.05},   {"upwind_share", "share_within_45deg_of_upwind", 0.05},
      {"reach_heel", "reach_heel_deg", 1.0}};
  for (const auto& [term, stat, scale] : stats) {
    ASSERT_TRUE(terms[term].is_number()) << term;
    EXPECT_NEAR(terms[term].get<double>(), std::abs(sim0[stat].get<double>() - real[stat].get<double>()) / scale, 1e-9) << term;
  }
  // the stays in irons: a term where both boats have some, none where one has none.
  const auto& rd = real["irons"]["duration_median_s"], &sd = sim0["irons"]["duration_median_s"];
  if (rd.is_number() && sd.is_number())
    EXPECT_NEAR(terms["irons_duration"].get<double>(), std::abs(sd.get<double>() - rd.get<double>()), 1e-9);
  else
    EXPECT_TRUE(terms["irons_duration"].is_null());
  // the objective is the terms' weighted sum.
  double sum = 0.0;
  for (const FitTerm& t : FitTerms())
    if (terms[t.name].is_number()) sum += o.Weight(t.name) * terms[t.name].get<double>();
  EXPECT_NEAR(fit["before"]["objective"].get<double>(), sum, 1e-9);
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

TEST(FitScaleTest, TheOptimisersVariablesMapOntoTheBoundsAndAWindowsTermsAreItsErrorsOverTheirScales) {
  const std::vector<FitParameter> params = {{"a", 1.0, 3.0}, {"b", -2.0, 6.0}};
  EXPECT_EQ(ScaledToBounds({0.0, 0.0}, params), (std::vector<double>{1.0, -2.0}));  // u = 0 is low
  EXPECT_EQ(ScaledToBounds({1.0, 1.0}, params), (std::vector<double>{3.0, 6.0}));   // u = 1 is high
  EXPECT_EQ(ScaledToBounds({0.25, 0.75}, params), (std::vector<double>{1.5, 4.0}));  // exact in binary
  // a window's terms: its errors over their stated scales (1 m, 45°, 1 m, 0.05 m/s, 5 °/s, 2°).
  WindowResult w;
  w.end_position_error_m = 0.75;
  w.end_heading_error_rad = 0.125;
  w.sim_distance_m = 3.0;
  w.real_distance_m = 2.0;
  EXPECT_EQ(WindowTerms(w)[0], 0.75);
  EXPECT_EQ(WindowTerms(w)[1], 0.125 / (kPi / 4.0));
  EXPECT_EQ(WindowTerms(w)[2], 1.0);
  for (int k = 3; k < 6; ++k) EXPECT_TRUE(std::isnan(WindowTerms(w)[k])) << k;  // no shooting samples: not measured
  w.shoot.surge_mps = 0.1;
  w.shoot.yaw_rate_rps = 0.2;
  w.shoot.motion_samples = 5;
  w.shoot.heel_rad = 0.01;
  w.shoot.heel_samples = 3;
  EXPECT_DOUBLE_EQ(WindowTerms(w)[3], 2.0);
  EXPECT_DOUBLE_EQ(WindowTerms(w)[4], 0.2 / (5.0 * kDegToRad));
  EXPECT_DOUBLE_EQ(WindowTerms(w)[5], 0.01 / (2.0 * kDegToRad));
  // the weights: the defaults unless named; the distance sailed is off by default.
  FitOptions o;
  EXPECT_EQ(o.Weight("end_position"), 1.0);
  EXPECT_EQ(o.Weight("distance"), 0.0);
  o.weights["distance"] = 2.0;
  EXPECT_EQ(o.Weight("distance"), 2.0);
  EXPECT_EQ(FitTerms().size(), 14u);
}

// the objective as docs/calibration.md defines it, computed here from the windows' own errors (the
// distribution terms off): per term, the mean over the windows that measure it of the error over
// its scale — end position per metre, end heading per 45°, surge per 0.05 m/s, yaw rate per 5 °/s,
// heel per 2° (the distance sailed weighs nothing by default) — summed.
double ObjectiveOf(const FitOptions& o, const std::vector<std::string>& logs, double blower_speed) {
  std::vector<SceneOverride> sets = {{"wind.gusts.enabled", "false"}};
  for (int i = 0; i < 8; ++i) sets.push_back({"wind.blowers[" + std::to_string(i) + "].speed_mps", FormatDouble(blower_speed)});
  const Scene scene = LoadScene(kScene, sets);
  ReplayOptions r = o.replay;
  r.compare.reading.capture = scene.capture;
  double sum[5] = {0, 0, 0, 0, 0};
  long n[5] = {0, 0, 0, 0, 0};
  for (const std::string& log : logs)
    for (const WindowResult& w : ReplayWindows(LoadLog(log, r), scene, r)) {
      if (w.status != "ok") continue;
      sum[0] += w.end_position_error_m / 1.0, ++n[0];
      sum[1] += w.end_heading_error_rad / (kPi / 4.0), ++n[1];
      if (w.shoot.motion_samples) {
        sum[2] += w.shoot.surge_mps / 0.05, ++n[2];
        sum[3] += w.shoot.yaw_rate_rps / (5.0 * kDegToRad), ++n[3];
      }
      if (w.shoot.heel_samples) sum[4] += w.shoot.heel_rad / (2.0 * kDegToRad), ++n[4];
    }
  double objective = 0.0;
  for (int k = 0; k < 5; ++k)
    if (n[k]) objective += sum[k] / static_cast<double>(n[k]);
  return objective;
}

TEST(FitTest, TheFirstEvaluationIsAtTheStartAndEachFoldFitsTheOtherLogAndIsScoredOnItsOwn) {
  const fs::path dir = fs::temp_directory_path() / "tacksim_fit_folds_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // two logs of two truths: blowers at 2 m/s and at 3.5 m/s (the scene has 2.5).
  FitOptions o;
  o.scene = kScene;
  o.logs = {SimLog(dir, 2.0, 60.0, 30.0), SimLog(dir, 3.5, 120.0, 30.0)};
  o.params = {ParseFitParameter("wind.blowers[*].speed_mps=1.5:4")};
  o.replay.window_s = 4.0;
  o.max_evals = 40;
  o.budget_s = 120.0;
  o.profile_points = 0;
  o.stats_window_s = 0.0;  // no long windows: the window terms alone
  const nlohmann::ordered_json fit = Fit(o);
  // the first evaluation is at the start (the scene's 2.5), and "before" is that evaluation,
  // whose objective is the windows' mean cost over both scales.
  EXPECT_EQ(fit["history"][0]["x"][0].get<double>(), 2.5);
  EXPECT_EQ(fit["before"]["objective"].get<double>(), fit["history"][0]["objective"].get<double>());
  constexpr double kTol = 1e-12;  // the same windows summed in the same order
  EXPECT_NEAR(fit["before"]["objective"].get<double>(), ObjectiveOf(o, o.logs, 2.5), kTol);
  // "after" is the best evaluation's.
  double best = kInf;
  for (const auto& h : fit["history"]) best = std::min(best, h["objective"].get<double>());
  EXPECT_EQ(fit["after"]["objective"].get<double>(), best);
  // each fold trains on the other log alone: its fitted speed is the other log's truth, and its
  // held-out figure is its own log's, at that speed.
  ASSERT_EQ(fit["cross_validation"].size(), 2u);
  const double truth[2] = {2.0, 3.5};
  for (size_t k = 0; k < 2; ++k) {
    const auto& fold = fit["cross_validation"][k];
    EXPECT_EQ(fold["held_out"].get<std::string>(), o.logs[k]);
    const double fitted = fold["fitted"][0].get<double>();
    // within a quarter of the two truths' distance (a window's floor of replay error leaves the
    // objective flat near its optimum); a fold that also saw its own log lands between them.
    EXPECT_NEAR(fitted, truth[1 - k], 0.25 * (3.5 - 2.0)) << "fold " << k << fold.dump();
    EXPECT_EQ(fold["held_out_after"]["logs"][0]["log"].get<std::string>(), o.logs[k]);
    EXPECT_NEAR(fold["held_out_after"]["objective"].get<double>(), ObjectiveOf(o, {o.logs[k]}, fitted), kTol);
    EXPECT_NEAR(fold["held_out_before"]["objective"].get<double>(), ObjectiveOf(o, {o.logs[k]}, 2.5), kTol);
    // the other log's truth is far from this log's: worse here than the scene's 2.5.
    EXPECT_GT(fold["held_out_after"]["objective"].get<double>(), fold["held_out_before"]["objective"].get<double>());
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tacksim
