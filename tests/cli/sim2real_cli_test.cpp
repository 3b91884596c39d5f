// compare, replay and validate end to end, on logs made from sim runs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "tests/cli/cli_fixture.h"

namespace {

using namespace tacksim_cli_test;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

TEST_F(CliTest, CompareRecoversTheShiftAndNoiseOfARotatedScaledCopyOfASimRun) {
  ASSERT_EQ(Tacksim("run " + kScenes + "/scenario3_c2f.yaml --set episode.timeout_s=20 --out " + (dir_ / "run").string()).status, 0);
  // the "real" log: the run 0.35 s late (14 samples at 40 Hz), 5 mm of noise a side, in a capture
  // frame turned −30° about z, shifted by (1, 2) m and in millimetres.
  std::vector<std::array<double, 3>> rows;
  for (const auto& f : DataRows(dir_ / "run/trajectory.csv")) rows.push_back({std::stod(f[1]), std::stod(f[2]), std::stod(f[6])});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.005);
  {
    std::ofstream real(dir_ / "real.csv");
    real << "t,x,y,yaw\n";
    const double c = std::cos(-M_PI / 6), s = std::sin(-M_PI / 6);
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto& q = rows[i >= 14 ? i - 14 : 0];
      const double x = q[0] + n(rng) - 1.0, y = q[1] + n(rng) - 2.0;
      real << 0.025 * i << "," << 1000 * (c * x - s * y) << "," << 1000 * (s * x + c * y) << "," << q[2] - M_PI / 6 << "\n";
    }
    std::ofstream(dir_ / "tf.yaml") << "scale: 0.001\nrotation_deg: 30\noffset_m: [1.0, 2.0]\n";
  }
  const Result r = Tacksim("compare --real " + (dir_ / "real.csv").string() + " --sim " + (dir_ / "run/trajectory.csv").string() +
                           " --transform " + (dir_ / "tf.yaml").string() + " --no-offsets --no-plot --out " +
                           (dir_ / "cmp").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir_ / "cmp/report.json"))["metrics"];
  EXPECT_NEAR(m["time_shift_s"].get<double>(), 0.35, 0.025 + 1e-9);
  const double injected = 0.005 * std::sqrt(2.0);
  EXPECT_NEAR(m["position_rmse_m"].get<double>(), injected, 0.1 * injected);
  EXPECT_LT(m["heading_rmse_deg"].get<double>(), 0.01);
  EXPECT_TRUE(fs::exists(dir_ / "cmp/error.csv"));
  // a transform file with a misspelt key is named with its line.
  std::ofstream(dir_ / "bad.yaml") << "scale: 0.001\nrotaton_deg: 30\n";
  ExpectBadInput(Tacksim("compare --real " + (dir_ / "real.csv").string() + " --sim " + (dir_ / "run/trajectory.csv").string() +
                         " --transform " + (dir_ / "bad.yaml").string() + " --out " + (dir_ / "bad").string()),
                 "bad.yaml:2:1: rotaton_deg: unknown key", dir_ / "bad");
}

TEST_F(CliTest, CompareFindsTheGoalWhenTheRunSaysItReachedIt) {
  // issue 19: compare reported time_to_goal_s.sim = null for a run whose summary said goal.
  const fs::path run = dir_ / "run";
  ASSERT_EQ(Tacksim("run " + kScenes + "/scenario3_c2f.yaml --seed 0 --out " + run.string()).status, 0);
  const nlohmann::json summary = nlohmann::json::parse(Slurp(run / "summary.json"));
  ASSERT_EQ(summary["outcome"], "goal");
  const Result c = Tacksim("compare --real " + (run / "trajectory.csv").string() + " --sim " +
                           (run / "trajectory.csv").string() + " --scene " + kScenes + "/scenario3_c2f.yaml --no-plot --out " +
                           (dir_ / "c").string());
  ASSERT_EQ(c.status, 0) << c.out;
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir_ / "c/report.json"))["metrics"]["time_to_goal_s"];
  ASSERT_TRUE(m["sim"].is_number()) << m;
  EXPECT_NEAR(m["sim"].get<double>(), summary["time_s"].get<double>(), 1e-9);  // its last row is where it ended
}

TEST_F(CliTest, PlainCopiesOfARunAtRealRatesComeBackWithTheirDelayAndNoiseWithDefaultOptions) {
  // the acceptance: scenario 3, seed 0, logged by a "tracker" at 10, 5 and 120 Hz, 0.5 s
  // late, σ = 2 cm per axis, its clock rounded as the lab's is; compared with no option at all.
  ASSERT_EQ(Tacksim("run " + kScenes + "/scenario3_c2f.yaml --seed 0 --out " + (dir_ / "run").string()).status, 0);
  std::vector<std::array<double, 4>> sim;  // t, x, y, yaw at 40 Hz
  for (const auto& f : DataRows(dir_ / "run/trajectory.csv"))
    sim.push_back({std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[6])});
  for (const double rate : {10.0, 5.0, 120.0}) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n(0.0, 0.02);
    const fs::path real = dir_ / ("real" + std::to_string(static_cast<int>(rate)) + ".csv");
    {
      std::ofstream f(real);
      f << "t,x,y,yaw\n";
      char b[160];
      size_t j = 0;
      for (long k = 0; k / rate <= sim.back()[0]; ++k) {
        const double t = k / rate;
        while (j + 2 < sim.size() && sim[j + 1][0] <= t) ++j;
        const double a = std::clamp((t - sim[j][0]) / (sim[j + 1][0] - sim[j][0]), 0.0, 1.0);
        const double x = sim[j][1] + a * (sim[j + 1][1] - sim[j][1]), y = sim[j][2] + a * (sim[j + 1][2] - sim[j][2]);
        const double yaw = sim[j][3] + a * std::remainder(sim[j + 1][3] - sim[j][3], 2 * M_PI);
        std::snprintf(b, sizeof b, "%.7f,%.6f,%.6f,%.6f\n", t + 0.5 + (k % 3 - 1) * 1e-7, x + n(rng), y + n(rng), yaw);
        f << b;
      }
    }
    const fs::path out = dir_ / ("cmp" + std::to_string(static_cast<int>(rate)));
    const Result r = Tacksim("compare --real " + real.string() + " --sim " + (dir_ / "run/trajectory.csv").string() +
                             " --no-plot --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.out;
    const nlohmann::json rep = nlohmann::json::parse(Slurp(out / "report.json"));
    const nlohmann::json& m = rep["metrics"];
    const double injected = 0.02 * std::sqrt(2.0);
    std::printf("%g Hz: shift %.4f s, RMSE %.5f m (injected 0.5 s, %.5f m), %ld jumps\n", rate,
                m["time_shift_s"].get<double>(), m["position_rmse_m"].get<double>(), injected,
                rep["real"]["cleaning"]["removed"]["jumps"].get<long>());
    EXPECT_NEAR(m["time_shift_s"].get<double>(), 0.5, 0.05) << rate;
    EXPECT_NEAR(m["position_rmse_m"].get<double>(), injected, 0.1 * injected) << rate;
    EXPECT_EQ(rep["real"]["cleaning"]["gaps_split"], 0) << rate;
    EXPECT_TRUE(rep["warnings"].empty()) << rate;
    EXPECT_GT(rep["compared"]["fraction_of_log"].get<double>(), 0.95) << rate;
  }
}

TEST_F(CliTest, ValidateRunsACampaignWithATableAggregatesAndPictures) {
  // two "real" logs: the sim's own runs, written as plain logs with a known lag.
  std::string manifest = "defaults: {scene: " + kScenes + "/scenario3_c2f.yaml}\nruns:\n";
  for (int k = 0; k < 2; ++k) {
    const std::string run = (dir_ / ("sim" + std::to_string(k))).string();
    ASSERT_EQ(Tacksim("run " + kScenes + "/scenario3_c2f.yaml --seed " + std::to_string(k) +
                      " --set episode.timeout_s=10 --out " + run).status, 0);
    std::ofstream real(dir_ / ("real" + std::to_string(k) + ".csv"));
    real << "t,x,y,yaw\n";
    const auto rows = DataRows(run + "/trajectory.csv");
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto& f = rows[i >= 4 ? i - 4 : 0];
      real << 0.025 * i << "," << f[1] << "," << f[2] << "," << f[6] << "\n";
    }
    manifest += "  - {name: take" + std::to_string(k) + ", real: real" + std::to_string(k) + ".csv, sim: sim" +
                std::to_string(k) + "/trajectory.csv}\n";
  }
  // a run without a sim trajectory is replayed in the scene from the log's own commands, or from a
  // servo log beside a pose-only log (on a clock 50 s behind).
  manifest += "  - {name: replayed, real: sim1/trajectory.csv, seed: 1}\n";
  {
    std::ofstream pose(dir_ / "pose1.csv"), servo(dir_ / "servo1.csv");
    pose << "t,x,y,yaw\n";
    servo.precision(10);
    servo << "t,rudder,sheet\n";
    for (const auto& f : DataRows(dir_ / "sim1/trajectory.csv")) {
      pose << f[0] << "," << f[1] << "," << f[2] << "," << f[6] << "\n";
      servo << std::stod(f[0]) - 50.0 << "," << f[10] << "," << f[16] << "\n";
    }
  }
  manifest += "  - {name: servo, real: pose1.csv, commands: servo1.csv, commands_offset_s: 50, seed: 1}\n";
  std::ofstream(dir_ / "manifest.yaml") << manifest;
  const Result r = Tacksim("validate " + (dir_ / "manifest.yaml").string() + " --out " + (dir_ / "v").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string table = Slurp(dir_ / "v/validation.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5);
  EXPECT_THAT(table, HasSubstr("take1,"));
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir_ / "v/summary.json"));
  EXPECT_EQ(j["runs"], 4);
  // the two compared logs are 4 samples (0.1 s) late, the replayed ones on time.
  EXPECT_NEAR(j["metrics"]["time_shift_s"]["mean"].get<double>(), 0.2 / 4, 1e-9);
  EXPECT_LT(j["metrics"]["position_rmse_m"]["worst"].get<double>(), 0.02);  // the replays' few mm
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir_ / "v/runs/servo/report.json"))["commands"]["file"],
            (dir_ / "servo1.csv").lexically_normal().string());
  EXPECT_TRUE(fs::exists(dir_ / "v/runs/replayed/sim/trajectory.csv"));
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
    for (const char* f : {"v/campaign.png", "v/runs/take0/overlay.png", "v/runs/take0/error.png"})
      EXPECT_EQ(Slurp(dir_ / f).substr(1, 3), "PNG") << f;
  }
  // a misspelt key in the manifest is named; nothing is written.
  std::ofstream(dir_ / "bad.yaml") << "runs:\n  - {name: a, real: real0.csv, simm: x.csv}\n";
  ExpectBadInput(Tacksim("validate " + (dir_ / "bad.yaml").string() + " --out " + (dir_ / "bad").string()),
                 "bad.yaml:2:", dir_ / "bad");
}

TEST_F(CliTest, ReplayOfTheSimsOwnLogFromItsOwnCommandsReproducesIt) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  ASSERT_EQ(Tacksim("run " + scene + " --seed 3 --set episode.timeout_s=15 --out " + (dir_ / "src").string()).status, 0);
  const Result r = Tacksim("replay " + (dir_ / "src/trajectory.csv").string() + " --scene " + scene +
                           " --seed 3 --no-plot --out " + (dir_ / "rp").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("open loop"));
  const nlohmann::json m = nlohmann::json::parse(Slurp(dir_ / "rp/report.json"))["metrics"];
  EXPECT_LT(m["position_rmse_m"].get<double>(), 0.02);  // 15 s of sailing, the same gusts
  EXPECT_NEAR(m["time_shift_s"].get<double>(), 0.0, 0.025 + 1e-9);
  EXPECT_TRUE(fs::exists(dir_ / "rp/sim/trajectory.csv"));
  // without rudder and sheet columns it sails the scene's policy from the log's start instead.
  {
    std::ofstream pose(dir_ / "pose.csv");
    pose << "t,x,y,yaw\n";
    for (const auto& f : DataRows(dir_ / "src/trajectory.csv")) {
      pose << f[0] << "," << f[1] << "," << f[2] << "," << f[6] << "\n";
    }
  }
  const Result c = Tacksim("replay " + (dir_ / "pose.csv").string() + " --scene " + scene + " --no-plot --out " +
                           (dir_ / "cl").string());
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_THAT(c.out, HasSubstr("closed loop"));
}

TEST_F(CliTest, AMotiveTakeIsReadThroughTheScenesCaptureSectionAndReplayedFromASideCommandsFile) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  ASSERT_EQ(Tacksim("run " + scene + " --seed 3 --set episode.timeout_s=15 --out " + (dir_ / "src").string()).status, 0);
  // the take as Motive exports it: a calibration wand first, then the boat; Y up, millimetres. The
  // boat's servo log, on its own clock (100 s behind the capture's), is a separate file.
  std::ofstream take(dir_ / "take.csv"), cmds(dir_ / "servo.csv");
  take << "Format Version,1.23,Export Frame Rate,40,Rotation Type,Quaternion,Length Units,Millimeters\n\n"
       << ",Type";
  for (int k = 0; k < 14; ++k) take << ",Rigid Body";
  take << "\n,Name";
  for (int k = 0; k < 14; ++k) take << (k < 7 ? ",wand" : ",boat");
  take << "\n,ID";
  for (int k = 0; k < 14; ++k) take << (k < 7 ? ",1" : ",2");
  take << "\n,";
  for (int k = 0; k < 14; ++k) take << (k % 7 < 4 ? ",Rotation" : ",Position");
  take << "\nFrame,Time (Seconds),X,Y,Z,W,X,Y,Z,X,Y,Z,W,X,Y,Z\n";
  take.precision(10);
  cmds.precision(10);
  cmds << "t,rudder,sheet\n";
  int i = 0;
  for (const auto& f : DataRows(dir_ / "src/trajectory.csv")) {
    const double t = std::stod(f[0]), x = std::stod(f[1]), y = std::stod(f[2]), yaw = std::stod(f[6]);
    take << i++ << "," << t << ",0,0,0,1,500,100,-500," << 0.0 << "," << std::sin(yaw / 2) << ",0," << std::cos(yaw / 2) << ","
         << 1000 * x << ",100," << -1000 * y << "\n";
    cmds << t - 100.0 << "," << f[10] << "," << f[16] << "\n";
  }
  take.close();
  cmds.close();
  std::ofstream(dir_ / "pool.yaml") << "extends: " << scene << "\ncapture: {up: y, body: boat}\n";
  // pool.yaml extends a scene in another folder: --search-path allows that folder.
  const std::string pool = (dir_ / "pool.yaml").string() + " --search-path " + kScenes;
  // render draws the take itself, read through the scene's capture section (issue 19: it refused one).
  const Result still = Tacksim("render " + (dir_ / "take.csv").string() + " --scene " + pool + " --size 320x240 --out " +
                               (dir_ / "take.png").string());
  ASSERT_EQ(still.status, 0) << still.out;
  EXPECT_THAT(still.out, HasSubstr("a motive take"));
  EXPECT_EQ(Slurp(dir_ / "take.png").substr(1, 3), "PNG");
  // compare takes the transform from the scene: the boat, not the wand, comes back as the sim run.
  const Result c = Tacksim("compare --real " + (dir_ / "take.csv").string() + " --sim " +
                           (dir_ / "src/trajectory.csv").string() + " --scene " + pool + " --no-plot --out " +
                           (dir_ / "cmp").string());
  ASSERT_EQ(c.status, 0) << c.out;
  const nlohmann::json cr = nlohmann::json::parse(Slurp(dir_ / "cmp/report.json"));
  EXPECT_EQ(cr["real"]["cleaning"]["body"], "boat");
  EXPECT_LT(cr["metrics"]["position_rmse_m"].get<double>(), 1e-4);
  // replay: the pose from the take, the rudder and sheet from the servo log put on the take's clock.
  const Result r = Tacksim("replay " + (dir_ / "take.csv").string() + " --scene " + pool + " --seed 3 --commands " +
                           (dir_ / "servo.csv").string() + " --commands-offset-s 100 --no-plot --out " +
                           (dir_ / "rp").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("open loop"));
  const nlohmann::json rr = nlohmann::json::parse(Slurp(dir_ / "rp/report.json"));
  EXPECT_LT(rr["metrics"]["position_rmse_m"].get<double>(), 0.02);
  EXPECT_EQ(rr["commands"]["skipped"], 0);
  EXPECT_GT(rr["commands"]["used"].get<int>(), 500);
  // a servo log with a cell that is not a number is named with its line; nothing is written.
  std::ofstream(dir_ / "bad.csv") << "t,rudder,sheet\n0,0.1,0.5\n0.1,left,0.5\n";
  ExpectBadInput(Tacksim("replay " + (dir_ / "take.csv").string() + " --scene " + pool + " --commands " +
                         (dir_ / "bad.csv").string() + " --out " + (dir_ / "bad").string()),
                 "bad.csv:3: rudder: not a number: 'left'", dir_ / "bad");
}

}  // namespace

namespace {

using namespace tacksim_cli_test;
namespace fs = std::filesystem;

// the testbed's own 10 Hz logs (../shared/real-logs, read in place, never copied in).
const fs::path kRealLogs = fs::path(TACKSIM_SOURCE_DIR) / ".." / "shared" / "real-logs";

TEST_F(CliTest, EveryRealLogReplaysWholeInTheLabsSceneWithNoOtherFlagAndInWindows) {
  if (!fs::is_directory(kRealLogs)) GTEST_SKIP() << kRealLogs << " is not here (a bare clone)";
  std::vector<fs::path> logs;
  for (const auto& e : fs::directory_iterator(kRealLogs))
    if (e.path().extension() == ".csv") logs.push_back(e.path());
  std::sort(logs.begin(), logs.end());
  ASSERT_GE(logs.size(), 7u);
  const std::string scene = kScenes + "/lab2019.yaml";
  for (size_t i = 0; i < logs.size(); ++i) {
    const std::string name = logs[i].stem().string();
    // the first exactly as the issue says (pictures and all); the rest without the pictures' time.
    const fs::path out = dir_ / name;
    const Result r = Tacksim("replay " + logs[i].string() + " --scene " + scene + (i ? " --no-plot" : "") +
                             " --out " + out.string());
    ASSERT_EQ(r.status, 0) << name << "\n" << r.out;
    const nlohmann::json rep = nlohmann::json::parse(Slurp(out / "report.json"));
    EXPECT_GE(rep["sim_covers_fraction"].get<double>(), 0.95) << name;
    EXPECT_GE(rep["compared"]["fraction_of_log"].get<double>(), 0.95) << name;
    const nlohmann::json& cl = rep["real"]["cleaning"];
    long removed = 0;
    for (const auto& kv : cl["removed"].items()) removed += kv.value().get<long>();
    EXPECT_EQ(removed + cl["kept"].get<long>(), cl["rows"].get<long>()) << name;  // every row accounted for
    EXPECT_EQ(rep["commands"]["used"].get<long>() + rep["commands"]["skipped"].get<long>(),
              rep["commands"]["rows"].get<long>()) << name;
    if (i == 0 && std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) {
      EXPECT_EQ(Slurp(out / "overlay.png").substr(1, 3), "PNG");
    }
    // in windows of 5 s: a row for every window, errors for every window that has samples.
    const fs::path win = dir_ / (name + "_w");
    const Result w = Tacksim("replay " + logs[i].string() + " --scene " + scene + " --window-s 5 --out " + win.string());
    ASSERT_EQ(w.status, 0) << name << "\n" << w.out;
    const nlohmann::json wr = nlohmann::json::parse(Slurp(win / "report.json"))["windows"];
    const auto rows = DataRows(win / "windows.csv");
    const double span = cl["segments"].back()["t1_s"].get<double>() - cl["segments"][0]["t0_s"].get<double>();
    EXPECT_EQ(rows.size(), static_cast<size_t>(std::floor(span / 5.0 + 1e-9))) << name;
    long ok = 0;
    for (const auto& f : rows) {
      if (f[5] != "ok") continue;
      ++ok;
      EXPECT_FALSE(f[7].empty()) << name << " window " << f[0];
      EXPECT_GE(std::stod(f[7]), 0.0);
    }
    EXPECT_EQ(ok, wr["ok"].get<long>()) << name;
    EXPECT_GT(ok, static_cast<long>(rows.size()) * 3 / 4) << name;
  }
}

TEST_F(CliTest, FitFitsAParameterOfTheSimsOwnLogAndRefusesBadParameters) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  std::string blowers;  // all eight at 3 m/s (the scene has 2.5)
  for (int i = 0; i < 8; ++i) blowers += " --set 'wind.blowers[" + std::to_string(i) + "].speed_mps=3'";
  ASSERT_EQ(Tacksim("run " + scene + " --seed 2 --set episode.timeout_s=12 --set wind.gusts.enabled=false" + blowers +
                    " --out " + (dir_ / "src").string())
                .status,
            0);
  const std::string log = (dir_ / "src/trajectory.csv").string();
  const Result r = Tacksim("fit " + log + " --scene " + scene + " --param 'wind.blowers[*].speed_mps=1.5:4' "
                           "--window-s 4 --max-evals 30 --profile-points 2 --out " + (dir_ / "fit").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json fit = nlohmann::json::parse(Slurp(dir_ / "fit/fit.json"));
  EXPECT_NEAR(fit["parameters"][0]["fitted"].get<double>(), 3.0, 0.15);
  EXPECT_TRUE(fit["cross_validation"].empty());  // one log: no folds
  EXPECT_THAT(Slurp(dir_ / "fit/fitted.yaml"), HasSubstr("extends: "));
  ExpectBadInput(Tacksim("fit " + log + " --scene " + scene + " --param wind.nothing=1:2 --out " + (dir_ / "b1").string()),
                 "--param wind.nothing: not a numeric key of the scene", dir_ / "b1");
  ExpectBadInput(Tacksim("fit " + log + " --scene " + scene + " --param 'wind.blowers[*].speed_mps=4:1' --out " +
                         (dir_ / "b2").string()),
                 "needs LOW < HIGH", dir_ / "b2");
}

}  // namespace

namespace {

using namespace tacksim_cli_test;
namespace fs = std::filesystem;

// the median over every window of every real log of the 5 s windows' end position error.
double MedianWindowEndError(const std::string& scene, const std::vector<fs::path>& logs, const fs::path& dir) {
  std::vector<double> errors;
  for (const fs::path& log : logs) {
    const fs::path out = dir / (log.stem().string() + "_" + fs::path(scene).stem().string());
    const Result r = Tacksim("replay " + log.string() + " --scene " + scene + " --window-s 5 --out " + out.string());
    EXPECT_EQ(r.status, 0) << log << "\n" << r.out;
    for (const auto& f : DataRows(out / "windows.csv"))
      if (f[5] == "ok") errors.push_back(std::stod(f[7]));
  }
  std::sort(errors.begin(), errors.end());
  return errors.empty() ? NAN : errors[errors.size() / 2];
}

TEST_F(CliTest, TheFittedLabSceneReplaysEveryRealLogCloserAndSailsThePapersScenarios) {
  const std::string fitted = kScenes + "/lab2019_fitted.yaml";
  // the paper's scenarios on the fitted boat: trained and sailed with no other flag.
  for (const char* scenario : {"lab2019_fitted_scenario2", "lab2019_fitted_scenario3"}) {
    const Result r = Tacksim(std::string("run ") + kScenes + "/" + scenario + ".yaml --seed 1 --out " + (dir_ / scenario).string());
    ASSERT_EQ(r.status, 0) << scenario << "\n" << r.out;
    const nlohmann::json s = nlohmann::json::parse(Slurp(dir_ / scenario / "summary.json"));
    EXPECT_GT(s["path_length_m"].get<double>(), 3.0) << scenario;  // it sails, whatever the outcome
  }
  const fs::path logs_dir = fs::path(TACKSIM_SOURCE_DIR) / ".." / "shared" / "real-logs";
  if (!fs::is_directory(logs_dir)) GTEST_SKIP() << logs_dir << " is not here (a bare clone)";
  std::vector<fs::path> logs;
  for (const auto& e : fs::directory_iterator(logs_dir))
    if (e.path().extension() == ".csv") logs.push_back(e.path());
  std::sort(logs.begin(), logs.end());
  // every log replays whole with no other flag.
  for (const fs::path& log : logs) {
    const Result r = Tacksim("replay " + log.string() + " --scene " + fitted + " --no-plot --out " +
                             (dir_ / (log.stem().string() + "_whole")).string());
    EXPECT_EQ(r.status, 0) << log << "\n" << r.out;
  }
  // and ends its 5 s windows closer to the real boat than the uncalibrated boat does (docs/calibration.md).
  const double base = MedianWindowEndError(kScenes + "/lab2019.yaml", logs, dir_);
  const double after = MedianWindowEndError(fitted, logs, dir_);
  EXPECT_LT(after, 0.75 * base) << "base " << base << " m, fitted " << after << " m";
}

}  // namespace
