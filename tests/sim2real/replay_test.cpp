// replay as a library: the one resolved scene serves the replay and its comparison.

#include "sim2real/replay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <tuple>
#include <vector>

#include "base/angles.h"
#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "sim/episode.h"
#include "sim/fleet.h"
#include "sim/output.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // one folder per test: ctest runs the tests of one program in parallel.
    dir_ = fs::temp_directory_path() /
           ("tacksim_replay_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // a log of the sim's own: 20 s holding 60°, with its rudder and sheet columns.
    Scene s = LoadScene(kScenes + "/scenario3_c2f.yaml");
    s.episode.timeout_s = 20.0;
    s.start.heading_rad = 60.0 * kDegToRad;
    Episode e(s, 3, std::make_unique<HoldHeading>(s.start.heading_rad));
    e.Run();
    log_ = (dir_ / "log.csv").string();
    WriteFileAtomically(log_, TrajectoryCsv(e.trajectory()));
  }
  void TearDown() override { fs::remove_all(dir_); }

  ReplayResult Replay(const Scene& scene, const std::string& name) {
    ReplayOptions o;
    o.seed = 3;  // the log's own gusts
    o.compare.reading.capture = scene.capture;
    return ReplayToDir(log_, scene, o, (dir_ / name).string());
  }
  nlohmann::json Summary(const std::string& name) {
    return nlohmann::json::parse(ReadTextFile((dir_ / name / "sim/summary.json").string()));
  }

  fs::path dir_;
  std::string log_;
};

TEST_F(ReplayTest, TheComparisonMeasuresClearanceAgainstTheObstacleWhereTheOverridePutIt) {
  const Scene here = LoadScene(kScenes + "/scenario3_c2f.yaml");
  const Scene moved = LoadScene(kScenes + "/scenario3_c2f.yaml", {ParseOverride("obstacles[0].center_m[0]=7")});
  const ReplayResult a = Replay(here, "here"), b = Replay(moved, "moved");
  const double report_here = a.report["metrics"]["min_clearance_m"]["sim"].get<double>();
  const double report_moved = b.report["metrics"]["min_clearance_m"]["sim"].get<double>();
  const double summary_moved = Summary("moved")["min_clearance_m"].get<double>();
  // the report measures from the logged reference point, the summary from the hull's outline:
  // the point lies inside the outline, at most its reach (half the hull and a little) farther.
  const double reach_m = 0.5 * here.boat.hull.length_m + 0.05;
  EXPECT_GE(report_moved, summary_moved - 0.03) << "summary " << summary_moved;  // the 40 Hz track misses a little of the 240 Hz minimum
  EXPECT_LE(report_moved, summary_moved + reach_m);
  // and the obstacle left where it was would give another figure altogether.
  EXPECT_GT(std::abs(report_moved - report_here), 0.3) << report_here << " and " << report_moved;
}

TEST_F(ReplayTest, AWholeReplayRunsOnTheLogsClockWithNoShiftSearch) {
  const Scene scene = LoadScene(kScenes + "/scenario3_c2f.yaml");
  const ReplayResult r = Replay(scene, "whole");
  EXPECT_EQ(r.report["metrics"]["time_shift_s"].get<double>(), 0.0);  // no search unless asked
  EXPECT_LT(r.report["metrics"]["position_rmse_m"].get<double>(), 0.03);
  EXPECT_NEAR(r.report["sim_covers_fraction"].get<double>(), 1.0, 1e-6);
  EXPECT_TRUE(r.report["warnings"].empty());
}

TEST_F(ReplayTest, ACompareOfTooLittleOfTheLogIsRefusedAndWritesNothing) {
  const Scene scene = LoadScene(kScenes + "/scenario3_c2f.yaml");
  ReplayOptions o;
  o.compare.min_overlap = 0.5;
  // the sim's track covers only the log's first 5 s of 20: 25%.
  std::string text = ReadTextFile(log_), head = text.substr(0, text.find('\n') + 1), cut = head;
  size_t pos = head.size();
  for (int i = 0; i < 200; ++i) {
    const size_t nl = text.find('\n', pos);
    cut += text.substr(pos, nl + 1 - pos);
    pos = nl + 1;
  }
  const std::string sim = (dir_ / "short.csv").string();
  WriteFileAtomically(sim, cut);
  const std::string out = (dir_ / "refused").string();
  try {
    CompareToDir(log_, sim, &scene, o.compare, out);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a comparison needs at least 20 samples over 50% of the log"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  // and a log of fewer than 20 samples cannot be replayed at all.
  const std::string tiny = (dir_ / "tiny.csv").string();
  WriteFileAtomically(tiny, cut.substr(0, cut.find('\n', cut.find('\n', cut.find('\n') + 1) * 1) + 1));
  o.compare.reading.capture = scene.capture;
  EXPECT_THROW(ReplayToDir(tiny, scene, o, (dir_ / "tiny").string()), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "tiny"));
}

TEST(FitStartTest, AParabolaThroughTheSamplesRecoversTheStateOfATurningBoat) {
  // a boat on a circle of 1 m radius at 0.5 m/s (0.5 rad/s), sampled at 40 Hz.
  std::vector<LogSample> s;
  const double w = 0.5, r = 1.0;
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.025 * i, a = w * t;
    s.push_back({t, Eigen::Vector2d(r * std::cos(a), r * std::sin(a)), WrapAngle(a + 0.5 * kPi)});
  }
  // in the middle (samples on both sides, 0.25 rad of turn) and at the start (samples after it
  // only, 0.5 rad of turn, where a parabola misses the circle's cubic term: looser).
  for (const auto& [t, span, tol] : {std::tuple<double, double, double>{0.5, 1.0, 4.0}, {0.0, 2.0, 10.0}}) {
    const FittedStart f = FitStart(s, t, span);
    ASSERT_TRUE(f.ok) << f.why;
    const double a = w * t;
    EXPECT_NEAR(f.p_m.x(), r * std::cos(a), 1e-4 * tol) << t;
    EXPECT_NEAR(f.p_m.y(), r * std::sin(a), 1e-4 * tol) << t;
    EXPECT_NEAR(WrapAngle(f.heading_rad - (a + 0.5 * kPi)), 0.0, 1e-9) << t;
    EXPECT_NEAR(f.surge_mps, w * r, 1.5e-3 * tol) << t;
    EXPECT_NEAR(f.sway_mps, 0.0, 1.5e-3 * tol) << t;
    EXPECT_NEAR(f.yaw_rate_rps, w, 1e-9) << t;
  }
  EXPECT_FALSE(FitStart(s, 5.0, 1.0).ok);  // no samples there
}

TEST_F(ReplayTest, WindowsStartFromTheLogAndGiveTheSameResultOnAnyNumberOfThreads) {
  // a log without gusts: every window's sim meets the same wind the log's boat met.
  Scene scene = LoadScene(kScenes + "/scenario3_c2f.yaml");
  scene.wind.gusts.enabled = false;
  Scene src = scene;
  src.episode.timeout_s = 20.0;
  src.start.heading_rad = 60.0 * kDegToRad;
  Episode e(src, 3, std::make_unique<HoldHeading>(src.start.heading_rad));
  e.Run();
  const std::string calm = (dir_ / "calm.csv").string();
  WriteFileAtomically(calm, TrajectoryCsv(e.trajectory()));
  ReplayOptions o;
  o.compare.reading.capture = scene.capture;
  o.window_s = 4.0;
  const LoadedLog log = LoadLog(calm, o);
  o.jobs = 1;
  const std::vector<WindowResult> one = ReplayWindows(log, scene, o);
  o.jobs = 2;
  const std::vector<WindowResult> two = ReplayWindows(log, scene, o);
  ASSERT_EQ(one.size(), 5u);  // 20 s in windows of 4 s
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].status, "ok");
    EXPECT_EQ(one[i].end_position_error_m, two[i].end_position_error_m) << i;
    EXPECT_EQ(one[i].heading_rmse_rad, two[i].heading_rmse_rad) << i;
    // the sim's own log, replayed in the same gusts from its own state: close at every window's end.
    EXPECT_LT(one[i].end_position_error_m, 0.05) << i;
    EXPECT_NEAR(one[i].t0_s, 4.0 * static_cast<double>(i), 1e-9);
    // and it sails the distance the log's boat sailed (its own: a held heading, at some 0.25 m/s).
    EXPECT_GT(one[i].real_distance_m, 0.5) << i;
    EXPECT_NEAR(one[i].sim_distance_m, one[i].real_distance_m, 0.05) << i;
  }
}

TEST(RunToTimeoutTest, AReplayedBoatThatHitsTheWallGoesOnAndTheContactIsRecorded) {
  Scene s = LoadScene(kScenes + "/scenario1_open.yaml");
  s.start.position_m = {0.6, 5.0};
  s.start.heading_rad = kPi;  // straight at the wall behind it, with way on
  s.start.speed_mps = 0.5;
  s.episode.timeout_s = 10.0;
  Episode stops(s, 0, std::make_unique<HoldHeading>(kPi));
  EXPECT_EQ(stops.Run(), Outcome::kWall);
  const double hit = stops.time_s();
  Episode goes_on(s, 0, std::make_unique<HoldHeading>(kPi));
  goes_on.set_run_to_timeout(true);
  EXPECT_EQ(goes_on.Run(), Outcome::kTimeout);
  EXPECT_NEAR(goes_on.time_s(), 10.0, 1e-9);
  ASSERT_FALSE(goes_on.contacts().empty());
  EXPECT_EQ(goes_on.contacts()[0].kind, Outcome::kWall);
  EXPECT_NEAR(goes_on.contacts()[0].t_s, hit, 1e-9);
}

// a boat of a pool driven by recorded commands sails as the same boat replaying them alone; a pool
// names what is missing or wrong about them.
TEST_F(ReplayTest, ARecordedBoatOfAPoolReplaysItsCommandsAsAnEpisodeDrivenByThemAlone) {
  SetSceneSearchPath({dir_.string()});
  const auto pool = [&](const std::string& boat) {
    // the recorded boat where the log's started (it replays its own 20 s at 60°), the pool's own
    // boat far above it
    return LoadSceneFromString(
        "extends: scenario3_c2f.yaml\nstart: {position_m: [6.0, 7.5], heading_deg: 135}\nfleet: {wake: {enabled: false}}\n"
        "boats:\n  - start: {position_m: [1.8, 0.8], heading_deg: 60, speed_mps: 0.3}\n" + boat,
        "pool.yaml", kScenes);
  };
  const Scene s = pool("    controller: recorded\n    commands: " + log_ + "\n");
  ASSERT_EQ(s.boats[0].commands, log_);
  std::vector<LogCommands> keep;
  const std::vector<Episode::ActuatorSource> sources = RecordedBoatSources(s, &keep);
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_FALSE(sources[0]);
  ASSERT_TRUE(sources[1]);
  ASSERT_GT(keep[1].t_s.size(), 100u);
  const std::vector<std::shared_ptr<const Policy>> policies = FleetPolicies(s);
  EXPECT_EQ(policies[1], nullptr) << "a recorded boat trains no table";
  const std::vector<FleetBoatResult> r = RunFleet(s, 4, policies, sources);
  ASSERT_EQ(r.size(), 2u);
  Episode alone(s.AsBoat(1), 4, std::make_unique<HoldHeading>(60.0 * kDegToRad));
  alone.set_logging(false);
  alone.set_actuator_source(CommandPlayback(keep[1], keep[1].t_s.front()));
  alone.Run();
  EXPECT_EQ(r[1].outcome, alone.outcome());
  EXPECT_EQ(r[1].time_s, alone.time_s());
  EXPECT_EQ(r[1].path_length_m, alone.stats().path_length_m);
  EXPECT_EQ(r[1].struck_boat, -1);
  EXPECT_GT(r[1].path_length_m, 8.0) << OutcomeName(r[1].outcome) << " after " << r[1].time_s << " s";
  // the same commands logged 7 s later on their clock: replayed from their first row all the same
  std::istringstream in(ReadTextFile(log_));
  std::string line, later;
  std::getline(in, line);
  later = line + "\n";
  while (std::getline(in, line)) {
    const size_t comma = line.find(',');
    later += FormatDouble(std::stod(line.substr(0, comma)) + 7.0) + line.substr(comma) + "\n";
  }
  const std::string late = (dir_ / "late.csv").string();
  WriteFileAtomically(late, later);
  const Scene ls = pool("    controller: recorded\n    commands: " + late + "\n");
  std::vector<LogCommands> keep_late;
  const std::vector<Episode::ActuatorSource> late_sources = RecordedBoatSources(ls, &keep_late);
  EXPECT_EQ(keep_late[1].t_s.front(), keep[1].t_s.front() + 7.0);
  EXPECT_NEAR(RunFleet(ls, 4, policies, late_sources)[1].path_length_m, r[1].path_length_m, 1e-6)
      << "the times written back rounded to 1e-15 relative";
  // holding its heading instead, the same boat sails otherwise
  const Scene held = pool("    controller: hold_heading\n");
  EXPECT_NE(RunFleet(held, 4, FleetPolicies(held))[1].path_length_m, r[1].path_length_m);
  // what is missing or wrong
  const auto error = [&](const std::string& boat) {
    try {
      pool(boat);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error("    controller: recorded\n"), HasSubstr("boats[0].commands: the recorded controller needs its commands file"));
  EXPECT_THAT(error("    commands: " + log_ + "\n"), HasSubstr("boats[0].commands: only the recorded controller reads commands"));
  EXPECT_THAT(error("    controller: recorded\n    commands: " + (dir_ / "none.csv").string() + "\n"),
              HasSubstr("pool.yaml:7:15: boats[0].commands: cannot read file"));
  const std::string outside = dir_.string() + "_outside.csv";  // beside the search path's folder, not in it
  WriteFileAtomically(outside, ReadTextFile(log_));
  EXPECT_THAT(error("    controller: recorded\n    commands: " + outside + "\n"), HasSubstr("outside the scene's folder"));
  fs::remove(outside);
  EXPECT_THROW(RunFleet(s, 4, policies), InputError) << "a recorded boat without its source";
  const std::string bare = (dir_ / "bare.csv").string();
  WriteFileAtomically(bare, "t,x,y\n0,1,1\n0.1,1,1\n");
  try {
    RecordedBoatSources(pool("    controller: recorded\n    commands: " + bare + "\n"), &keep);
    FAIL() << "a commands file without rudder and sheet";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bare.csv:1: boats[0].commands: expected the columns"));
  }
  SetSceneSearchPath({});
}

}  // namespace
}  // namespace tacksim

namespace tacksim {
namespace {

TEST(CommandsAtTest, BetweenRowsTheCommandIsInterpolatedAndBeyondThemHeld) {
  LogCommands c;
  c.t_s = {0.0, 0.125, 0.25};
  c.rudder_rad = {0.0, 0.25, 0.75};
  c.sheet_rad = {1.0, 1.0, 0.5};
  size_t cursor = 0;
  double r = 0.0, sh = 0.0;
  // halfway between rows, at the rows, before and after them; in increasing time, then back.
  const std::vector<std::tuple<double, double, double>> want = {
      {-1.0, 0.0, 1.0},  {0.0, 0.0, 1.0},    {0.0625, 0.125, 1.0}, {0.125, 0.25, 1.0},
      {0.1875, 0.5, 0.75}, {0.25, 0.75, 0.5}, {10.0, 0.75, 0.5},    {0.0625, 0.125, 1.0}};
  for (const auto& [t, rudder, sheet] : want) {
    CommandsAt(c, t, &cursor, &r, &sh);
    EXPECT_EQ(r, rudder) << "t = " << t;  // exact: halves and quarters
    EXPECT_EQ(sh, sheet) << "t = " << t;
  }
}

// a log sampled at exact times k/8 s from the sim's own zigzag on a broad reach in open water (3 m/s of wind; rudder ±0.4 rad every 1.5 s,
// and walls off), with its poses between 11.2 s and 13.5 s taken out (the commands kept): window 3
// (12–16 s) has nothing to fit its start on before 13.5 s, a half period of the zigzag late.
class WindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tacksim_window_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    scene_ = LoadScene(kScenes + "/open_water.yaml", {{"wind.ambient_mps[1]", "-3"},
                                                          {"sensors.mocap.noise_m", "0"}, {"sensors.mocap.yaw_noise_deg", "0"}});
    Scene s = scene_;
    s.episode.timeout_s = 16.0;
    s.start.heading_rad = -0.6;  // a broad reach (the wind blows toward -y), under way
    s.start.speed_mps = 0.5;
    Episode e(s, 1, std::make_unique<HoldHeading>(s.start.heading_rad));
    e.set_actuator_source([](double t, double* rudder, double* sheet) {
      *rudder = static_cast<long>(std::floor(t / 1.5)) % 2 ? -0.4 : 0.4;
      *sheet = 1.2;
      return true;
    });
    e.Run();
    const std::string csv = TrajectoryCsv(e.trajectory());
    // every fifth row (40 Hz to 8 Hz), its time written exactly as k/8 s.
    std::istringstream in(csv);
    std::string line, out;
    std::getline(in, line);
    out = line + "\n";
    for (long row = 0; std::getline(in, line); ++row) {
      if (row % 5) continue;
      const double t = static_cast<double>(row / 5) / 8.0;
      std::vector<std::string> cells;
      for (size_t a = 0, b; a <= line.size(); a = b + 1) {
        b = std::min(line.find(',', a), line.size());
        cells.push_back(line.substr(a, b - a));
      }
      cells[0] = FormatDouble(t);
      // in the gap the capture lost the boat (x, y, yaw empty); the commands were still logged.
      if (t > 11.2 && t < 13.5) cells[1] = cells[2] = cells[6] = "";
      else times_.push_back(t);
      for (size_t c = 0; c < cells.size(); ++c) out += (c ? "," : "") + cells[c];
      out += "\n";
    }
    log_ = (dir_ / "log.csv").string();
    WriteFileAtomically(log_, out);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<WindowResult> Windows() {
    ReplayOptions o;
    o.seed = 1;
    o.window_s = 4.0;
    o.compare.reading.capture = scene_.capture;
    return ReplayWindows(LoadLog(log_, o), scene_, o);
  }
  // the log's samples in [a, b].
  long SamplesIn(double a, double b) const {
    return std::count_if(times_.begin(), times_.end(), [&](double t) { return t >= a && t <= b; });
  }

  fs::path dir_;
  Scene scene_;
  std::string log_;
  std::vector<double> times_;
};

TEST_F(WindowTest, AWindowComparesEverySampleFromItsStartToItsEnd) {
  const std::vector<WindowResult> ws = Windows();
  ASSERT_GE(ws.size(), 3u);
  // window 1 starts on a sample (4 s) and ends on one (8 s): 33 samples, both ends counted.
  EXPECT_EQ(ws[1].status, "ok");
  EXPECT_EQ(ws[1].start_s, 4.0);
  EXPECT_EQ(ws[1].samples, 33);
  EXPECT_EQ(ws[1].samples, SamplesIn(4.0, 8.0));
  // window 3 starts at the first sample after the gap (the start's fit needs four within 0.625 s).
  ASSERT_EQ(ws.size(), 4u);
  EXPECT_EQ(ws[3].status, "ok");
  EXPECT_EQ(ws[3].start_s, 13.5);
  EXPECT_EQ(ws[3].samples, SamplesIn(13.5, 16.0));
}

TEST_F(WindowTest, TheFirstSecondsOfAWindowMeasureSurgeYawRateAndHeelAtTheRealSamples) {
  // the sim replaying its own zigzag (the first window, the release, aside): over the first 2 s of
  // each window the surge speed, yaw rate and heel (the window starts heeled as the log) agree to
  // within the servo's lag on the logged rudder; a window measures speed and turn at the samples
  // whose second around them lies in its first 2 s (at 8 Hz: 0.5 to 1.5 s in, 9 of them).
  for (const WindowResult& w : Windows()) {
    if (w.status != "ok" || w.index == 0) continue;
    EXPECT_EQ(w.shoot.motion_samples, 9) << w.index;
    EXPECT_EQ(w.shoot.heel_samples, 17) << w.index;  // every sample of the first 2 s, both ends
    EXPECT_LT(w.shoot.surge_mps, 0.01) << w.index;
    EXPECT_LT(w.shoot.yaw_rate_rps, 1.0 * kDegToRad) << w.index;
    EXPECT_LT(w.shoot.heel_rad, 0.2 * kDegToRad) << w.index;  // started upright, 0.5°
  }
}

TEST_F(WindowTest, AWindowNotBegunByTheDeadlineIsNotRun) {
  ReplayOptions o;
  o.window_s = 4.0;
  o.compare.reading.capture = scene_.capture;
  const LoadedLog log = LoadLog(log_, o);
  o.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);  // already passed
  for (const WindowResult& w : ReplayWindows(log, scene_, o)) {
    EXPECT_EQ(w.status, kOutOfTime) << w.index;
    EXPECT_EQ(w.samples, 0);
  }
  o.deadline = std::chrono::steady_clock::time_point::max();
  for (const WindowResult& w : ReplayWindows(log, scene_, o)) EXPECT_NE(w.status, kOutOfTime) << w.index;
}

TEST_F(WindowTest, AWindowThatStartsLateTakesItsCommandsFromItsOwnStart) {
  const std::vector<WindowResult> ws = Windows();
  ASSERT_EQ(ws.size(), 4u);
  ASSERT_EQ(ws[3].status, "ok");
  ASSERT_EQ(ws[3].start_s, 13.5);  // the gap moved the start by 1.5 s: a half period of the zigzag
  // the boat replays its own zigzag: on the right clock within 0.5° and 2 cm (the start's fit and
  // the servo's lag on the logged rudder); clocked from the window's nominal start, 1.5 s early and
  // so with the opposite rudder, it errs by 6° and 16 cm.
  constexpr double kHeadingTolRad = 2.0 * kDegToRad;
  constexpr double kPositionTolM = 0.05;
  for (int k = 1; k <= 3; k += 2) {
    EXPECT_LT(ws[k].heading_rmse_rad, kHeadingTolRad) << "window " << k;
    EXPECT_LT(ws[k].end_position_error_m, kPositionTolM) << "window " << k;
  }
}

}  // namespace
}  // namespace tacksim
