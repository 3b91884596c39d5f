// the tacksim command end to end: outputs, exit codes, one-line errors, no partial output.

#include <sys/stat.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>

#include "tests/cli/cli_fixture.h"

#include <opencv2/videoio.hpp>

namespace {

using namespace tacksim_cli_test;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;


TEST_F(CliTest, VersionAndHelp) {
  const Result v = Tacksim("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_THAT(v.out, HasSubstr("tacksim 0."));
  for (const char* cmd : {"--help", "hold --help", "polar --help", "train --help", "run --help"}) {
    const Result h = Tacksim(cmd);
    EXPECT_EQ(h.status, 0) << cmd;
    EXPECT_THAT(h.out, HasSubstr("Usage")) << cmd;
  }
}

TEST_F(CliTest, HoldWritesTrajectoryAndSummary) {
  const fs::path out = dir_ / "hold";
  const Result r = Tacksim("hold " + kScenes + "/testbed.yaml --heading-deg 45 --duration-s 6 --seed 3 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = Slurp(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("t,x,y,z,roll,pitch,yaw,u,v,r,rudder,sail,heading_set,mode,action,clearance", 0), 0u);
  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "summary.json"));
  for (const char* k : {"outcome", "seed", "time_s", "min_clearance_m", "path_length_m", "tacksim_version", "scene_sha256"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["outcome"], "timeout");
  EXPECT_NEAR(j["time_s"].get<double>(), 6.0, 1e-9);
}

TEST_F(CliTest, SameSeedGivesIdenticalTrajectoryFiles) {
  const std::string base = "hold " + kScenes + "/testbed.yaml --heading-deg 45 --duration-s 8 --out ";
  ASSERT_EQ(Tacksim(base + (dir_ / "a").string()).status, 0);
  ASSERT_EQ(Tacksim(base + (dir_ / "b").string()).status, 0);
  EXPECT_TRUE(Slurp(dir_ / "a/trajectory.csv") == Slurp(dir_ / "b/trajectory.csv"));
  EXPECT_TRUE(Slurp(dir_ / "a/summary.json") == Slurp(dir_ / "b/summary.json"));
}

TEST_F(CliTest, TrainWritesTheTableItsLogAndCsvAndShowsThePath) {
  const fs::path table = dir_ / "p.yaml", log = dir_ / "train.csv", q = dir_ / "q.csv";
  const Result r = Tacksim("train " + kScenes + "/scenario3_c2f.yaml --episodes 300 --seed 2 --out " + table.string() +
                           " --log " + log.string() + " --export-csv " + q.string() + " --show");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("scenario 3 (coarse-to-fine): 300 episodes"));
  EXPECT_THAT(r.out, HasSubstr("fine block (6 x 6"));
  EXPECT_THAT(Slurp(table), HasSubstr("format: tacksim-qtable"));
  const std::string csv = Slurp(log);
  EXPECT_EQ(csv.rfind("episode,steps,outcome,return,collision_rate,goal_rate\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 301);
  // no rate before its 50-episode window is full; the outcomes in the physics' words.
  EXPECT_THAT(csv, testing::ContainsRegex("\n0,[0-9]+,[a-z_]+,[-0-9.e]+,,\n"));
  EXPECT_THAT(csv, testing::ContainsRegex("\n49,[0-9]+,[a-z_]+,[-0-9.e]+,[0-9.]+,[0-9.]+\n"));
  EXPECT_THAT(csv, HasSubstr(",wall,"));
  EXPECT_THAT(csv, testing::Not(HasSubstr("boundary")));
  EXPECT_EQ(Slurp(q).rfind("stage,col,row,counter,action,q\n", 0), 0u);
  // the same seed writes the same bytes.
  const fs::path again = dir_ / "p2.yaml";
  ASSERT_EQ(Tacksim("train " + kScenes + "/scenario3_c2f.yaml --episodes 300 --seed 2 --out " + again.string()).status, 0);
  EXPECT_TRUE(Slurp(table) == Slurp(again));
  {  // bad input writes nothing
    const fs::path bad = dir_ / "bad.yaml";
    const Result b = Tacksim("train " + kScenes + "/testbed.yaml --episodes 0 --out " + bad.string());
    EXPECT_EQ(b.status, 2);
    EXPECT_FALSE(fs::exists(bad));
    const Result c = Tacksim("train " + kScenes + "/testbed.yaml --set policy.mode=fine --out " + bad.string());
    EXPECT_EQ(c.status, 2);
    EXPECT_THAT(c.out, HasSubstr("policy.mode: must be one of coarse, c2f"));
    EXPECT_FALSE(fs::exists(bad));
  }
}

TEST_F(CliTest, RunSailsTheTableAndRefusesOneForAnotherScene) {
  const fs::path table = dir_ / "p.yaml";
  ASSERT_EQ(Tacksim("train " + kScenes + "/scenario3_c2f.yaml --out " + table.string()).status, 0);
  const std::string run = "run " + kScenes + "/scenario3_c2f.yaml --policy " + table.string() + " --seed 1 --out ";
  const Result r = Tacksim(run + (dir_ / "a").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir_ / "a/summary.json"));
  for (const char* k : {"outcome", "tacks", "fine_entries", "fine_time_s", "maze_hash", "scene_sha256"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_THAT(Slurp(dir_ / "a/trajectory.csv"), HasSubstr(",cell_col,cell_row\n"));
  // the same seed twice: the same files.
  ASSERT_EQ(Tacksim(run + (dir_ / "b").string()).status, 0);
  EXPECT_TRUE(Slurp(dir_ / "a/trajectory.csv") == Slurp(dir_ / "b/trajectory.csv"));
  // without --policy it trains on the fly and says so.
  EXPECT_THAT(Tacksim("run " + kScenes + "/scenario3_c2f.yaml --out " + (dir_ / "c").string()).out,
              HasSubstr("no --policy: training the scene's policy"));
  // a table trained for scenario 3 does not fit scenario 2's coarse maze.
  const fs::path out = dir_ / "stale";
  ExpectBadInput(Tacksim("run " + kScenes + "/scenario2_coarse.yaml --policy " + table.string() + " --out " + out.string()),
                 "trained for another scene", out);
}

TEST_F(CliTest, PolarWritesOneRowPerAngle) {
  const fs::path out = dir_ / "polar.csv";
  ASSERT_EQ(Tacksim("polar " + kScenes + "/open_water.yaml --step-deg 45 --out " + out.string()).status, 0);
  const std::string csv = Slurp(out);
  EXPECT_EQ(csv.rfind("twa_deg,speed_mps,heel_deg,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);  // header + 0, 45, 90, 135, 180
}


TEST_F(CliTest, BadSceneFilesExit2WithFileLineKeyAndNoOutput) {
  const fs::path out = dir_ / "run";
  const struct {
    const char* yaml;
    const char* message;
  } cases[] = {
      {"extends: SCENES/testbed.yaml\npool: {width_m: [8\n", "bad.yaml:3:1: syntax error"},
      {"extends: SCENES/testbed.yaml\nwind:\n  gusts: {sigma: 1}\n", "bad.yaml:3:11: wind.gusts.sigma: unknown key"},
      {"extends: SCENES/testbed.yaml\ngoal: {radius_m: 1}\ngoal: {radius_m: 2}\n", "bad.yaml:3:1: goal: duplicate key"},
      {"extends: SCENES/testbed.yaml\nepisode: {timeout_s: soon}\n", "bad.yaml:2:22: episode.timeout_s: must be a number"},
      {"extends: SCENES/testbed.yaml\nboat: {inertia_scale: .nan}\n", "bad.yaml:2:23: boat.inertia_scale: must be finite"},
      {"extends: SCENES/testbed.yaml\nwind:\n  blowers:\n    - {speed_mps: 3}\n    - {speed_mps: 0}\n",
       "bad.yaml:5:19: wind.blowers[1].speed_mps: must be in (0, 30]"},
  };
  for (const auto& c : cases) {
    std::string yaml = c.yaml;
    yaml.replace(yaml.find("SCENES"), 6, kScenes);
    std::ofstream(dir_ / "bad.yaml") << yaml;
    ExpectBadInput(Tacksim("hold " + (dir_ / "bad.yaml").string() + " --search-path " + kScenes + " --heading-deg 45 --out " +
                           out.string()),
                   c.message, out);
  }
}

TEST_F(CliTest, BadFlagsExit2AndLeaveNoOutput) {
  const fs::path out = dir_ / "run";
  const std::string scene = kScenes + "/testbed.yaml";
  ExpectBadInput(Tacksim("hold " + scene + " --heading-deg abc --out " + out.string()), "--heading-deg", out);
  ExpectBadInput(Tacksim("hold " + scene + " --heading-deg 45 --duration-s -1 --out " + out.string()), "--duration-s: must be", out);
  ExpectBadInput(Tacksim("hold " + scene + " --heading-deg 45 --set boat.mass=1 --out " + out.string()),
                 "--set boat.mass=1: boat.mass: unknown key", out);
  ExpectBadInput(Tacksim("hold " + scene + " --heading-deg 45 --set control.latency_s=-1 --out " + out.string()),
                 "control.latency_s: must be in [0, 5]", out);
  ExpectBadInput(Tacksim("hold /no/such/scene.yaml --heading-deg 45 --out " + out.string()), "cannot read file", out);
  ExpectBadInput(Tacksim("polar " + scene + " --step-deg 0 --out " + (dir_ / "p.csv").string()), "--step-deg", dir_ / "p.csv");
  ExpectBadInput(Tacksim("frobnicate"), "frobnicate", out);
}

TEST_F(CliTest, UnwritableOutputExits2AndLeavesNothing) {
  fs::create_directories(dir_ / "ro");
  std::ofstream(dir_ / "ro/file") << "x";  // a file where a directory is needed
  const fs::path out = dir_ / "ro/file/run";
  const Result r = Tacksim("hold " + kScenes + "/testbed.yaml --heading-deg 45 --duration-s 1 --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("cannot"));
  EXPECT_EQ(Slurp(dir_ / "ro/file"), "x");
}

// batches: a short scenario-3 run per seed (timeout 20 s) keeps these quick.
const std::string kShort = " --set episode.timeout_s=20";

TEST_F(CliTest, BatchGivesTheSameFilesOnOneOrTwoThreadsAndSummarisesWithIntervals) {
  const std::string batch = "batch " + kScenes + "/scenario3_c2f.yaml --seeds 12" + kShort;
  const Result one = Tacksim(batch + " --jobs 1 --out " + (dir_ / "j1").string());
  ASSERT_EQ(one.status, 0) << one.out;
  ASSERT_EQ(Tacksim(batch + " --jobs 2 --out " + (dir_ / "j2").string()).status, 0);
  EXPECT_EQ(Slurp(dir_ / "j1/runs.csv"), Slurp(dir_ / "j2/runs.csv"));
  EXPECT_EQ(Slurp(dir_ / "j1/summary.json"), Slurp(dir_ / "j2/summary.json"));
  const std::string runs = Slurp(dir_ / "j1/runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 13);  // header + 12
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir_ / "j1/summary.json"));
  EXPECT_EQ(j["episodes"], 12);
  EXPECT_EQ(j["rates"]["collision_free"]["n"], 12);
  const double lo = j["rates"]["goal_or_adjacent"]["ci95"][0], hi = j["rates"]["goal_or_adjacent"]["ci95"][1];
  EXPECT_LE(lo, j["rates"]["goal_or_adjacent"]["rate"].get<double>());
  EXPECT_GE(hi, j["rates"]["goal_or_adjacent"]["rate"].get<double>());
  EXPECT_TRUE(j.contains("scene_sha256"));
  EXPECT_THAT(one.out, HasSubstr("95% CI"));
  // an existing batch is not overwritten by accident.
  ExpectBadInput(Tacksim(batch + " --out " + (dir_ / "j1").string()), "--resume", dir_ / "none");
}

TEST_F(CliTest, ADivergedEpisodeIsRecordedAndTheBatchGoesOn) {
  // a speed limit below the release speed: every episode diverges at once, with its reason.
  const Result r = Tacksim("batch " + kScenes + "/scenario3_c2f.yaml --seeds 3 --set physics.max_speed_mps=0.1 --out " +
                           (dir_ / "d").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string runs = Slurp(dir_ / "d/runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 4);
  EXPECT_THAT(runs, HasSubstr("\n2,diverged,"));
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir_ / "d/summary.json"));
  EXPECT_EQ(j["outcomes"]["diverged"], 3);
}

TEST_F(CliTest, ProgressIsDrawnOnATerminalOnly) {
  const std::string batch = "batch " + kScenes + "/scenario3_c2f.yaml --seeds 4" + kShort + " --out ";
  EXPECT_THAT(Tacksim(batch + (dir_ / "plain").string()).out, Not(HasSubstr("ep/s")));
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1) for a pseudo-terminal";
  const std::string out = Shell("script -qec \"" + kBin + " " + batch + (dir_ / "tty").string() + "\" /dev/null").out;
  EXPECT_THAT(out, HasSubstr("4/4"));
  EXPECT_THAT(out, HasSubstr("ep/s"));
  // a long render counts its frames too (issue 19: a video's 50 s went by in silence); a run that
  // ends before its timeout ends the line there.
  const std::string run = "run " + kScenes + "/scenario3_c2f.yaml --duration-s 6 --size 640x480 --fps 30 --frames ";
  const std::string frames = Shell("script -qec \"" + kBin + " " + run + (dir_ / "f").string() + " --out " +
                                   (dir_ / "r").string() + "\" /dev/null").out;
  EXPECT_THAT(frames, HasSubstr("frames/s"));
  EXPECT_THAT(frames, HasSubstr("/181"));  // at most 6 s at 30 frames a second, both ends
}

TEST_F(CliTest, AKilledBatchResumedEqualsAnUninterruptedOne) {
  const std::string batch = "batch " + kScenes + "/scenario3_c2f.yaml --seeds 60 --jobs 1";
  ASSERT_EQ(Tacksim(batch + " --out " + (dir_ / "whole").string()).status, 0);
  // SIGKILL part-way: whole rows (and maybe a torn one) in runs.csv, no summary.json. Killed once
  // ten rows are there (a fixed time would depend on the machine's speed).
  const fs::path cut = dir_ / "cut";
  const std::string runs = (cut / "runs.csv").string();
  std::system(("(" + kBin + " " + batch + " --out " + cut.string() + " >/dev/null 2>&1 & p=$!; " +
               "while kill -0 $p 2>/dev/null && [ \"$(cat " + runs + " 2>/dev/null | wc -l)\" -lt 11 ]; do sleep 0.005; done; " +
               "kill -KILL $p 2>/dev/null; wait $p) >/dev/null 2>&1")
                  .c_str());
  ASSERT_TRUE(fs::exists(cut / "runs.csv"));
  EXPECT_FALSE(fs::exists(cut / "summary.json"));
  const std::string partial = Slurp(cut / "runs.csv");
  EXPECT_LT(std::count(partial.begin(), partial.end(), '\n'), 61) << "killed too late to test anything";
  const Result r = Tacksim(batch + " --resume --out " + cut.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(Slurp(cut / "runs.csv"), Slurp(dir_ / "whole/runs.csv"));
  EXPECT_EQ(Slurp(cut / "summary.json"), Slurp(dir_ / "whole/summary.json"));
  // resuming a different batch is refused.
  ExpectBadInput(Tacksim("batch " + kScenes + "/scenario3_c2f.yaml --seeds 61 --jobs 1 --resume --out " + cut.string()),
                 "another batch", dir_ / "none");
}

// a runs.csv whose rows are not the batch's leading seeds (edited, or another batch's rows under
// this batch.json) is refused, naming the row, and left as it was.
TEST_F(CliTest, AResumeOfRowsOfOtherSeedsIsRefusedNamingTheRow) {
  const std::string batch = "batch " + kScenes + "/scenario3_c2f.yaml --seeds 6 --jobs 1" + kShort;
  const fs::path out = dir_ / "b";
  ASSERT_EQ(Tacksim(batch + " --out " + out.string()).status, 0);
  std::string runs = Slurp(out / "runs.csv");
  // the third row's seed 2 becomes 5: a gap no resume can fill.
  const size_t row3 = runs.find("\n2,");
  ASSERT_NE(row3, std::string::npos);
  runs.replace(row3 + 1, 1, "5");
  std::ofstream(out / "runs.csv") << runs;
  fs::remove(out / "summary.json");
  const Result r = Tacksim(batch + " --resume --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("runs.csv:4: seed 5 where 2 belongs"));
  EXPECT_EQ(Slurp(out / "runs.csv"), runs);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST_F(CliTest, ShardsMergedEqualTheWholeBatch) {
  const std::string batch = "batch " + kScenes + "/scenario3_c2f.yaml --seeds 10" + kShort;
  ASSERT_EQ(Tacksim(batch + " --out " + (dir_ / "whole").string()).status, 0);
  std::string dirs;
  for (int k = 1; k <= 3; ++k) {
    const std::string d = (dir_ / ("s" + std::to_string(k))).string();
    ASSERT_EQ(Tacksim(batch + " --shard " + std::to_string(k) + "/3 --out " + d).status, 0);
    dirs += " " + d;
  }
  const Result m = Tacksim("merge" + dirs + " --out " + (dir_ / "merged").string());
  ASSERT_EQ(m.status, 0) << m.out;
  for (const char* f : {"runs.csv", "summary.json", "batch.json"})
    EXPECT_EQ(Slurp(dir_ / "merged" / f), Slurp(dir_ / "whole" / f)) << f;
  // a missing shard is named.
  ExpectBadInput(Tacksim("merge " + (dir_ / "s1").string() + " " + (dir_ / "s3").string() + " --out " +
                         (dir_ / "m2").string()),
                 "2 of 3 shards", dir_ / "m2");
}

TEST_F(CliTest, MpiRanksWriteTheSameFilesAsOneProcess) {
#ifndef TACKSIM_WITH_MPI
  GTEST_SKIP() << "built without MPI";
#else
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const std::string batch = " batch " + kScenes + "/scenario3_c2f.yaml --seeds 10 --jobs 1" + kShort;
  ASSERT_EQ(Tacksim(batch.substr(1) + " --out " + (dir_ / "one").string()).status, 0);
  // sanitizer builds: Open MPI's own allocations are not ours to report.
  const Result r = Shell("ASAN_OPTIONS=detect_leaks=0 mpirun --oversubscribe --allow-run-as-root -n 2 " + kBin + batch +
                         " --out " + (dir_ / "mpi").string());
  const std::string& out = r.out;
  ASSERT_EQ(r.status, 0) << out;
  EXPECT_EQ(Slurp(dir_ / "mpi/runs.csv"), Slurp(dir_ / "one/runs.csv"));
  EXPECT_EQ(Slurp(dir_ / "mpi/summary.json"), Slurp(dir_ / "one/summary.json"));
  EXPECT_THAT(out, HasSubstr("2 ranks"));
#endif
}

TEST_F(CliTest, FleetWritesEachBoatsRunsAndRatesAndReplaysARecordedBoatsLog) {
  const Result r = Tacksim("fleet " + kScenes + "/two_boats.yaml --seeds 3 --first-seed 5 --keep-trajectories 2 --out " +
                           (dir_ / "two").string());
  ASSERT_EQ(r.status, 0) << r.out;
  // each boat's trajectory of the first two seeds, ending when its run ended
  for (const char* seed : {"5", "6"})
    for (const char* boat : {"0", "1"})
      EXPECT_TRUE(fs::exists(dir_ / "two/trajectories" / (std::string("seed_") + seed + "_boat_" + boat + ".csv"))) << seed << boat;
  EXPECT_FALSE(fs::exists(dir_ / "two/trajectories/seed_7_boat_0.csv"));
  const auto rows = DataRows(dir_ / "two/runs.csv");
  ASSERT_EQ(rows.size(), 6u);  // a row per seed and boat
  EXPECT_EQ(rows[0][0], "5");
  EXPECT_EQ(rows[5][0] + "," + rows[5][1], "7,1");
  EXPECT_THAT(r.out, HasSubstr("\n1,3,"));  // the summary: boat 1's 3 runs
  EXPECT_THAT(Slurp(dir_ / "two/summary.csv"), HasSubstr("\n0,3,"));
  for (size_t k = 0; k < 4; ++k) {  // runs.csv's first rows: seeds 5 and 6, boats 0 and 1
    const auto traj = DataRows(dir_ / "two/trajectories" / ("seed_" + rows[k][0] + "_boat_" + rows[k][1] + ".csv"));
    ASSERT_GT(traj.size(), 10u);
    EXPECT_NEAR(std::stod(traj.back()[0]), std::stod(rows[k][3]), 0.1) << "the last row at the run's end, " << k;
  }
  const Result pic = Tacksim("plot trajectories " + (dir_ / "two/trajectories/seed_5_boat_0.csv").string() + " " +
                             (dir_ / "two/trajectories/seed_5_boat_1.csv").string() + " --scene " + kScenes +
                             "/two_boats.yaml --out " + (dir_ / "two.png").string());
  EXPECT_EQ(pic.status, 0) << pic.out;
  EXPECT_TRUE(fs::exists(dir_ / "two.png"));
  ExpectBadInput(Tacksim("fleet " + kScenes + "/two_boats.yaml --seeds 3 --keep-trajectories 1001 --out " + (dir_ / "many").string()),
                 "--keep-trajectories: must be in [0, 1000]", dir_ / "many");
  ExpectBadInput(Tacksim("fleet " + kScenes + "/scenario3_c2f.yaml --seeds 2 --out " + (dir_ / "one").string()),
                 "the scene has one boat", dir_ / "one");
  // a boat replaying the rudder and sheet a hold run recorded (a trajectory.csv of tacksim's own)
  const Result h = Tacksim("hold " + kScenes + "/scenario3_c2f.yaml --heading-deg 60 --duration-s 8 --out " + (dir_ / "pool/h").string());
  ASSERT_EQ(h.status, 0) << h.out;
  const auto pool = [&](const std::string& name, const std::string& boat) {
    std::ofstream(dir_ / "pool" / name) << "extends: " << kScenes << "/scenario3_c2f.yaml\nboats:\n"
                                        << "  - start: {position_m: [6.2, 0.8], heading_deg: 60, speed_mps: 0.3}\n" << boat;
    return (dir_ / "pool" / name).string() + " --search-path " + kScenes;
  };
  const Result rec = Tacksim("fleet " + pool("rec.yaml", "    controller: recorded\n    commands: h/trajectory.csv\n") +
                             " --seeds 2 --out " + (dir_ / "rec").string());
  ASSERT_EQ(rec.status, 0) << rec.out;
  const Result held = Tacksim("fleet " + pool("held.yaml", "    controller: hold_heading\n") + " --seeds 2 --out " + (dir_ / "held").string());
  ASSERT_EQ(held.status, 0) << held.out;
  const auto a = DataRows(dir_ / "rec/runs.csv"), b = DataRows(dir_ / "held/runs.csv");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0], b[0]) << "boat 0 sails as it sails beside the other either way";
  EXPECT_NE(a[1][6], b[1][6]) << "boat 1's path: the log's servos, not its own PID";
  // a commands file without rudder and sheet is named before anything is written
  std::ofstream(dir_ / "pool/bare.csv") << "t,x,y\n0,1,1\n0.1,1,1\n";
  ExpectBadInput(Tacksim("fleet " + pool("bare.yaml", "    controller: recorded\n    commands: bare.csv\n") + " --seeds 2 --out " +
                         (dir_ / "bare").string()),
                 "bare.csv:1: boats[0].commands: expected the columns", dir_ / "bare");
  ExpectBadInput(Tacksim("fleet " + pool("none.yaml", "    controller: recorded\n    commands: none.csv\n") + " --seeds 2 --out " +
                         (dir_ / "none").string()),
                 "none.yaml:5:15: boats[0].commands: cannot read file", dir_ / "none");
}

TEST_F(CliTest, SuiteSailsEverySceneOfItsFolderWithEachPolicy) {
  const Result r = Tacksim("suite " + kScenes + "/suite --seeds 2 --policies executor,c2f --no-plot --out " +
                           (dir_ / "su").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = Slurp(dir_ / "su/suite.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 7 * 2) << csv;  // the suite's seven scenes
  EXPECT_THAT(csv, HasSubstr("/suite/7_second_boat.yaml,c2f,2,"));  // a pool: its first boat's runs
  EXPECT_THAT(csv, HasSubstr("\nsuite_scenario3,"));
  EXPECT_THAT(csv, HasSubstr("/suite/5_crossing.yaml,c2f,2,"));
  EXPECT_THAT(Slurp(dir_ / "su/suite.md"), HasSubstr("| suite_channel | c2f | "));
  EXPECT_FALSE(fs::exists(dir_ / "su/suite.png"));
  // each cell's runs are tacksim batch's: the scene's own (coarse-to-fine) table trained, the same bytes
  const Result b = Tacksim("batch " + kScenes + "/suite/1_scenario3.yaml --search-path " + kScenes + " --seeds 2 --out " +
                           (dir_ / "b").string());
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_EQ(Slurp(dir_ / "su/runs/1_scenario3.c2f.csv"), Slurp(dir_ / "b/runs.csv"));
  EXPECT_NE(Slurp(dir_ / "su/runs/1_scenario3.executor.csv"), Slurp(dir_ / "b/runs.csv"));
  ExpectBadInput(Tacksim("suite " + kScenes + "/suite --seeds 2 --policies executor,deep --out " + (dir_ / "bad").string()),
                 "--policies executor,deep: 'deep'", dir_ / "bad");
  // a scene of the folder that does not load is named before anything runs or is written
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine/1.yaml") << "extends: scenario3_c2f.yaml\n";  // the folder above has none
  ExpectBadInput(Tacksim("suite " + (dir_ / "mine").string() + " --seeds 2 --out " + (dir_ / "bad").string()),
                 "1.yaml", dir_ / "bad");
  ExpectBadInput(Tacksim("suite " + (dir_ / "none").string() + " --seeds 2 --out " + (dir_ / "bad").string()),
                 "not a directory", dir_ / "bad");
  fs::create_directories(dir_ / "fifo");
  ASSERT_EQ(mkfifo((dir_ / "fifo/1.yaml").c_str(), 0644), 0);
  ExpectBadInput(Tacksim("suite " + (dir_ / "fifo").string() + " --seeds 2 --out " + (dir_ / "bad").string()),
                 "1.yaml: not a regular file", dir_ / "bad");
  // an output that cannot take the runs is refused before they run, and nothing is written
  fs::create_directories(dir_ / "o");
  ASSERT_EQ(mkfifo((dir_ / "o/runs").c_str(), 0644), 0);
  const Result f = Tacksim("suite " + kScenes + "/suite --seeds 2 --no-plot --out " + (dir_ / "o").string());
  EXPECT_EQ(f.status, 2) << f.out;
  EXPECT_THAT(f.out, HasSubstr("/o/runs: exists and is not a directory"));
  EXPECT_FALSE(fs::exists(dir_ / "o/suite.csv"));
}

TEST_F(CliTest, SweepRunsEveryCombinationAndNamesABadKey) {
  // every --set is an axis; a single value (the short timeout here) is a column that never varies.
  const std::string sweep = "sweep " + kScenes + "/scenario3_c2f.yaml --seeds 3";
  const Result r = Tacksim(sweep + " --set boat.inertia_scale=0.5,1,2 --set control.latency_s=0,0.2" + kShort +
                           " --out " + (dir_ / "sw").string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::istringstream csv(Slurp(dir_ / "sw/sweep.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("boat.inertia_scale,control.latency_s,episode.timeout_s,episodes,goal_rate,", 0), 0u) << line;
  std::vector<std::string> combos;
  while (std::getline(csv, line)) combos.push_back(line.substr(0, line.find(',', line.find(',') + 1)));
  EXPECT_EQ(combos, (std::vector<std::string>{"0.5,0", "0.5,0.2", "1,0", "1,0.2", "2,0", "2,0.2"}));
  ExpectBadInput(Tacksim(sweep + " --set boat.inertia_scael=1,2 --out " + (dir_ / "bad").string()), "boat.inertia_scael",
                 dir_ / "bad");
  ExpectBadInput(Tacksim(sweep + " --set boat.inertia_scale=1,x --out " + (dir_ / "bad").string()),
                 "boat.inertia_scale", dir_ / "bad");
  ExpectBadInput(Tacksim("batch " + kScenes + "/scenario3_c2f.yaml --seeds 2 --set control.latency_s=-1 --out " +
                         (dir_ / "bad").string()),
                 "control.latency_s", dir_ / "bad");
}

TEST_F(CliTest, PlotDrawsPngsAndRefusesMissingInput) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no matplotlib";
  ASSERT_EQ(Tacksim("train " + kScenes + "/scenario3_c2f.yaml --out " + (dir_ / "p.yaml").string() + " --log " +
                    (dir_ / "train.csv").string())
                .status,
            0);
  const Result l = Tacksim("plot learning " + (dir_ / "train.csv").string() + " --out " + (dir_ / "l.png").string());
  ASSERT_EQ(l.status, 0) << l.out;
  EXPECT_EQ(Slurp(dir_ / "l.png").substr(1, 3), "PNG");
  // the script is spawned with an argument vector: a quote or a space in a path or label is just text
  // (with the shell and hand-added quotes this failed with "Unterminated quoted string").
  fs::create_directories(dir_ / "it's a test");
  const fs::path quoted = dir_ / "it's a test" / "l 2.png";
  const Result q = Tacksim("plot learning " + (dir_ / "train.csv").string() + " --title \"Bob's run\" --out \"" +
                           quoted.string() + "\"");
  ASSERT_EQ(q.status, 0) << q.out;
  EXPECT_EQ(Slurp(quoted).substr(1, 3), "PNG");
  ASSERT_EQ(Tacksim("run " + kScenes + "/scenario3_c2f.yaml --policy " + (dir_ / "p.yaml").string() + kShort +
                    " --out " + (dir_ / "r").string())
                .status,
            0);
  const Result t = Tacksim("plot trajectories " + (dir_ / "r/trajectory.csv").string() + " --scene " + kScenes +
                           "/scenario3_c2f.yaml --out " + (dir_ / "t.png").string());
  ASSERT_EQ(t.status, 0) << t.out;
  EXPECT_EQ(Slurp(dir_ / "t.png").substr(1, 3), "PNG");
  // a moving obstacle's run: the plot and the still draw where it went from the trajectory's
  // obstacle columns (the same file without them draws otherwise)
  ASSERT_EQ(Tacksim("run " + kScenes + "/moving_obstacle.yaml --out " + (dir_ / "m").string()).status, 0);
  std::istringstream rows(Slurp(dir_ / "m/trajectory.csv"));
  std::string row, stripped;
  for (long keep = -1; std::getline(rows, row);) {  // the cells before obstacle0_x
    if (keep < 0) keep = std::count(row.begin(), row.begin() + static_cast<long>(row.find(",obstacle0_x")), ',') + 1;
    size_t end = 0;
    for (long k = 0; k < keep; ++k) end = row.find(',', end + 1);
    stripped += row.substr(0, end) + "\n";
  }
  ASSERT_EQ(stripped.find("obstacle"), std::string::npos);
  std::ofstream(dir_ / "m/stripped.csv") << stripped;
  for (const char* kind : {"plot trajectories", "render"})
    for (const char* csv : {"trajectory", "stripped"}) {
      const Result m = Tacksim(std::string(kind) + " " + (dir_ / "m" / csv).string() + ".csv --scene " + kScenes +
                               "/moving_obstacle.yaml --out " + (dir_ / "m" / csv).string() + kind[0] + ".png");
      ASSERT_EQ(m.status, 0) << m.out;
    }
  EXPECT_NE(Slurp(dir_ / "m/trajectoryp.png"), Slurp(dir_ / "m/strippedp.png"));
  EXPECT_NE(Slurp(dir_ / "m/trajectoryr.png"), Slurp(dir_ / "m/strippedr.png"));
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().string().find(".json"), std::string::npos);
  ExpectBadInput(Tacksim("plot polar " + (dir_ / "missing.csv").string() + " --out " + (dir_ / "x.png").string()),
                 "missing.csv", dir_ / "x.png");
  // a mistyped metric is bad input: exit 2, one line that lists the columns there are.
  std::ofstream(dir_ / "sweep.csv") << (
                      "boat.inertia_scale,control.latency_s,episodes,collision_rate,collision_ci_lo,collision_ci_hi\n"
                      "1,0,200,0.005,0.001,0.028\n2,0,200,0.025,0.011,0.057\n1,0.1,200,0,0,0.019\n2,0.1,200,0.975,0.943,0.989\n");
  const Result bad = Tacksim("plot heatmap " + (dir_ / "sweep.csv").string() + " --metric collison_rate --out " +
                             (dir_ / "h.png").string());
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_THAT(bad.out, HasSubstr("no column 'collison_rate'; its columns: boat.inertia_scale, control.latency_s"));
  EXPECT_EQ(bad.out.find("python3"), std::string::npos) << bad.out;  // not the command line
  EXPECT_FALSE(fs::exists(dir_ / "h.png"));
  const Result h = Tacksim("plot heatmap " + (dir_ / "sweep.csv").string() + " --metric collision_rate --out " +
                           (dir_ / "h.png").string());
  ASSERT_EQ(h.status, 0) << h.out;
  EXPECT_EQ(Slurp(dir_ / "h.png").substr(1, 3), "PNG");
  ASSERT_EQ(Tacksim("plot heatmap " + (dir_ / "sweep.csv").string() + " --metric collision_rate --vmin 90 --out " +
                    (dir_ / "h90.png").string()).status, 0);
  EXPECT_NE(Slurp(dir_ / "h90.png"), Slurp(dir_ / "h.png"));  // the scale is the picture's
  ExpectBadInput(Tacksim("plot heatmap " + (dir_ / "sweep.csv").string() + " --vmin 50 --vmax 40 --out " +
                         (dir_ / "hb.png").string()), "needs vmin < vmax", dir_ / "hb.png");
  ExpectBadInput(Tacksim("plot learning " + (dir_ / "sweep.csv").string() + " --vmin 50 --out " +
                         (dir_ / "hb.png").string()), "--vmin/--vmax: for plot heatmap only", dir_ / "hb.png");
}

// issue 32: render and plot trajectories drew a real log raw (a line from the near-zero first row,
// a spike at every jump); they now clean it as compare does, mark what went, and --raw draws it
// as read.
TEST_F(CliTest, ALogIsDrawnCleanedWithItsRemovedSamplesMarkedAndRawOnlyWhenAsked) {
  std::string log = "t,x,y,yaw\n0.9,1.4e-05,-3.2e-05,0.0\n";  // the lab's near-zero first row
  for (int i = 0; i < 60; ++i)  // 10 Hz, with a five-sample jump at 2 s
    log += std::to_string(1.0 + 0.1 * i) + "," + std::to_string((i >= 20 && i < 25 ? 6.0 : 2.0) + 0.01 * i) + ",3,0.1\n";
  std::ofstream(dir_ / "lab.csv") << log;
  const std::string scene = kScenes + "/lab2019.yaml";
  const Result r = Tacksim("render " + (dir_ / "lab.csv").string() + " --scene " + scene + " --out " +
                           (dir_ / "clean.png").string());
  ASSERT_EQ(r.status, 0) << r.out;
  // the first row, the five and the two beside them (a run as long as the voters: the exact Hampel case)
  EXPECT_THAT(r.out, HasSubstr("lab.csv: a plain log, 53 of 61 samples kept by the cleaning; 8 jumps"));
  const Result raw = Tacksim("render " + (dir_ / "lab.csv").string() + " --scene " + scene + " --raw --out " +
                             (dir_ / "raw.png").string());
  ASSERT_EQ(raw.status, 0) << raw.out;
  EXPECT_THAT(raw.out, HasSubstr("lab.csv: drawn as read (--raw), not cleaned"));
  EXPECT_NE(Slurp(dir_ / "clean.png"), Slurp(dir_ / "raw.png"));
  // tacksim's own trajectory is drawn as it is, with no note.
  ASSERT_EQ(Tacksim("run " + kScenes + "/scenario3_c2f.yaml --duration-s 3 --out " + (dir_ / "run").string()).status, 0);
  const Result own = Tacksim("render " + (dir_ / "run/trajectory.csv").string() + " --scene " + scene + " --out " +
                             (dir_ / "own.png").string());
  ASSERT_EQ(own.status, 0) << own.out;
  EXPECT_EQ(own.out.find("cleaning"), std::string::npos) << own.out;
  // plot trajectories likewise, through temporaries it leaves nowhere.
  const Result p = Tacksim("plot trajectories " + (dir_ / "lab.csv").string() + " " + (dir_ / "run/trajectory.csv").string() +
                           " --label 'real, lab' --label 'sim, seed 0' --scene " + scene + " --out " +
                           (dir_ / "t.png").string());
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_THAT(p.out, HasSubstr("53 of 61 samples kept by the cleaning"));
  EXPECT_EQ(Slurp(dir_ / "t.png").substr(1, 3), "PNG");
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  ExpectBadInput(Tacksim("plot learning " + (dir_ / "lab.csv").string() + " --raw --out " + (dir_ / "x.png").string()),
                 "--raw/--transform: for plot trajectories only", dir_ / "x.png");
  // --raw draws the file as it is, whatever the order of its columns: the same log with its
  // columns turned round gives the same picture.
  {
    std::ifstream in(dir_ / "lab.csv");
    std::ofstream turned(dir_ / "turned.csv");
    turned << "yaw,y,x,t\n";
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::vector<std::string> c;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
      turned << c[3] << "," << c[2] << "," << c[1] << "," << c[0] << "\n";
    }
  }
  for (const char* name : {"lab", "turned"})
    ASSERT_EQ(Tacksim("plot trajectories " + (dir_ / (std::string(name) + ".csv")).string() + " --raw --label log --scene " +
                      scene + " --out " + (dir_ / (std::string(name) + "_raw.png")).string())
                  .status,
              0);
  EXPECT_TRUE(Slurp(dir_ / "lab_raw.png") == Slurp(dir_ / "turned_raw.png"));
}

// issue 32: a batch kept no trajectories to overlay. --keep-trajectories N keeps the first N
// seeds' trajectory.csv, byte for byte what tacksim run writes for the seed, whatever --jobs is.
TEST_F(CliTest, ABatchKeepsItsFirstSeedsTrajectoriesAsRunWritesThem) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  ASSERT_EQ(Tacksim("batch " + scene + " --seeds 4 --keep-trajectories 3 --jobs 2 --out " + (dir_ / "b").string()).status, 0);
  ASSERT_EQ(Tacksim("batch " + scene + " --seeds 4 --keep-trajectories 3 --jobs 1 --out " + (dir_ / "b1").string()).status, 0);
  for (int seed = 0; seed < 3; ++seed) {
    const std::string name = "trajectories/seed_" + std::to_string(seed) + ".csv";
    ASSERT_TRUE(fs::exists(dir_ / "b" / name)) << name;
    EXPECT_TRUE(Slurp(dir_ / "b" / name) == Slurp(dir_ / "b1" / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "b/trajectories/seed_3.csv"));
  ASSERT_EQ(Tacksim("run " + scene + " --seed 2 --out " + (dir_ / "r2").string()).status, 0);
  EXPECT_TRUE(Slurp(dir_ / "b/trajectories/seed_2.csv") == Slurp(dir_ / "r2/trajectory.csv"));
  EXPECT_EQ(Slurp(dir_ / "b/runs.csv"), Slurp(dir_ / "b1/runs.csv"));
  const Result p = Tacksim("plot trajectories " + (dir_ / "b/trajectories/seed_0.csv").string() + " " +
                           (dir_ / "b/trajectories/seed_1.csv").string() + " --scene " + scene + " --out " +
                           (dir_ / "t.png").string());
  ASSERT_EQ(p.status, 0) << p.out;
  ExpectBadInput(Tacksim("batch " + scene + " --seeds 4 --keep-trajectories 5 --out " + (dir_ / "b5").string()),
                 "--keep-trajectories: must be in [0, 4]", dir_ / "b5");
}

TEST_F(CliTest, PlotRatesDrawsBatchesSideBySideAndRefusesAFolderThatIsNone) {
  for (const char* s : {"scenario2_coarse", "scenario3_c2f"})
    ASSERT_EQ(Tacksim("batch " + kScenes + "/" + s + ".yaml --seeds 6 --jobs 2 --out " + (dir_ / s).string()).status, 0);
  const Result r = Tacksim("plot rates " + (dir_ / "scenario2_coarse").string() + " " +
                           (dir_ / "scenario3_c2f/summary.json").string() +
                           " --label 'scenario 2' --label 'scenario 3' --out " + (dir_ / "rates.png").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(Slurp(dir_ / "rates.png").substr(1, 3), "PNG");
  fs::create_directories(dir_ / "empty");
  ExpectBadInput(Tacksim("plot rates " + (dir_ / "empty").string() + " --out " + (dir_ / "r2.png").string()),
                 "summary.json", dir_ / "r2.png");
  ExpectBadInput(Tacksim("plot rates " + (dir_ / "scenario2_coarse/runs.csv").string() + " --out " +
                         (dir_ / "r2.png").string()), "not a batch's summary.json", dir_ / "r2.png");
}

TEST(PlotLabelTest, RatesAreLabelledExactlyAndANonZeroRateNeverReadsZero) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no matplotlib";
  const Result r = Shell("cd " + std::string(TACKSIM_SOURCE_DIR) +
                         "/tools && /usr/bin/python3 -c 'import tacksim_plot as t; print(t.percent(0.005), t.percent(0.025), "
                         "t.percent(0.0), t.percent(0.92), t.percent(1.0), t.percent(0.9749999), t.axis_name(\"control.latency_s\"), "
                         "t.axis_name(\"boat.inertia_scale\"))'");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("0.5% 2.5% 0% 92% 100% 97.5% control latency (s) boat inertia (×)"));
}

TEST(PlotScaleTest, ARatesColoursSpanZeroToAHundredPercentUnlessAsked) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no matplotlib";
  // issue 32: a sweep of 97-100% was coloured across the whole scale. A rate's scale is 0-100%
  // whatever its data, unless asked (in percent); another metric's spans its data.
  const Result span = Shell("cd " + std::string(TACKSIM_SOURCE_DIR) +
                            "/tools && /usr/bin/python3 -c 'import tacksim_plot as t; print(t.colour_span([0.97, 1.0], True), "
                            "t.colour_span([0.97, 1.0], True, 90), t.colour_span([0.97, 1.0], True, None, 50), "
                            "t.colour_span([2.0, 5.0], False), t.colour_span([2.0, 5.0], False, 0, 10))'");
  ASSERT_EQ(span.status, 0) << span.out;
  EXPECT_THAT(span.out, HasSubstr("(0.0, 1.0) (0.9, 1.0) (0.0, 0.5) (2.0, 5.0) (0.0, 10.0)"));
}

TEST_F(CliTest, MistypedFlagsAndKeysGetASuggestionAndRunTakesADuration) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  const Result f = Tacksim("run " + scene + " --sede 3 --out " + (dir_ / "r").string());
  EXPECT_EQ(f.status, 2);
  EXPECT_THAT(f.out, HasSubstr("did you mean --seed for --sede?"));
  EXPECT_THAT(f.out, HasSubstr("(see tacksim run --help)"));
  const Result k = Tacksim("run " + scene + " --set boat.sail.luff_dge=3 --out " + (dir_ / "r").string());
  EXPECT_EQ(k.status, 2);
  EXPECT_THAT(k.out, HasSubstr("boat.sail.luff_dge: unknown key (did you mean luff_deg?)"));
  const Result far = Tacksim("run " + scene + " --set boat.nothing_like_it=3 --out " + (dir_ / "r").string());
  EXPECT_THAT(far.out, HasSubstr("unknown key"));
  EXPECT_EQ(far.out.find("did you mean"), std::string::npos) << far.out;
  // tacksim keys lists what --set takes; a prefix that matches nothing is bad input, with a guess.
  const Result keys = Tacksim("keys boat.sail.lu");
  ASSERT_EQ(keys.status, 0) << keys.out;
  EXPECT_THAT(keys.out, HasSubstr("boat.sail.luff_deg"));
  EXPECT_THAT(keys.out, HasSubstr("in [0, 45)"));
  const Result nokey = Tacksim("keys bot.sail");
  EXPECT_EQ(nokey.status, 2);
  EXPECT_THAT(nokey.out, HasSubstr("(did you mean boat.sail?)"));
  // --help shows --no-plot as a plain flag.
  EXPECT_EQ(Tacksim("replay --help").out.find("{false}"), std::string::npos);
  // run --duration-s ends the run then; a video must be named for its container.
  const Result d = Tacksim("run " + scene + " --duration-s 3 --out " + (dir_ / "d").string());
  ASSERT_EQ(d.status, 0) << d.out;
  const nlohmann::json sum = nlohmann::json::parse(Slurp(dir_ / "d/summary.json"));
  EXPECT_EQ(sum["outcome"], "timeout");
  EXPECT_NEAR(sum["time_s"].get<double>(), 3.0, 0.01);
  ExpectBadInput(Tacksim("run " + scene + " --duration-s 3 --video " + (dir_ / "v.avi").string() + " --out " +
                         (dir_ / "v").string()),
                 "name the file .mp4", dir_ / "v");
}

// frames and sizes of a video as read back, frame by frame.
struct VideoInfo {
  long frames = 0;
  int width = 0, height = 0;
};
VideoInfo ReadVideo(const fs::path& p) {
  cv::VideoCapture cap(p.string(), cv::CAP_FFMPEG);
  VideoInfo v;
  cv::Mat f;
  while (cap.read(f)) {
    ++v.frames;
    v.width = f.cols;
    v.height = f.rows;
  }
  return v;
}

TEST_F(CliTest, RunVideoHasExactlyOneFramePerFrameIntervalOfSimTime) {
  // 3 s at 20 fps: 60 frames, every 12th of the 240 Hz physics steps.
  const Result r = Tacksim("run " + kScenes + "/scenario3_c2f.yaml --set episode.timeout_s=3 --fps 20 --size 320x240 --video " +
                           (dir_ / "v.mp4").string() + " --frames " + (dir_ / "f").string() + " --out " +
                           (dir_ / "r").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const VideoInfo v = ReadVideo(dir_ / "v.mp4");
  EXPECT_EQ(v.frames, 60);
  EXPECT_EQ(v.width, 320);
  EXPECT_EQ(v.height, 240);
  long pngs = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "f")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 60);
  EXPECT_TRUE(fs::exists(dir_ / "f/frame_000059.png"));
  EXPECT_THAT(r.out, HasSubstr("60 frames 320x240 at 20 fps"));
  // nothing temporary left beside the outputs.
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
}

TEST_F(CliTest, WithoutH264TheVideoFallsBackToMpeg4WithAWarning) {
  const Result r = Tacksim("run " + kScenes + "/scenario3_c2f.yaml --set episode.timeout_s=1 --fps 10 --size 160x120 --video " +
                           (dir_ / "v.mp4").string() + " --out " + (dir_ / "r").string());
  ASSERT_EQ(r.status, 0);
  EXPECT_THAT(r.out, HasSubstr("(h264)"));
  const Result m = Tacksim("run " + kScenes + "/scenario3_c2f.yaml --set episode.timeout_s=1 --fps 10 --size 160x120 --video " +
                           (dir_ / "m.mp4").string() + " --out " + (dir_ / "r2").string(), "TACKSIM_VIDEO_NO_H264=1 ");
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_THAT(m.out, HasSubstr("warning"));
  EXPECT_THAT(m.out, HasSubstr("(mpeg4)"));
  EXPECT_EQ(ReadVideo(dir_ / "m.mp4").frames, 10);
}

TEST_F(CliTest, RenderDrawsATrajectoryFromOutsideTheSim) {
  // a hand-made log with only the four columns a tracker gives: t,x,y,yaw.
  {
    std::ofstream csv(dir_ / "log.csv");
    csv << "t,x,y,yaw\n";
    for (int i = 0; i <= 40; ++i) csv << i * 0.05 << "," << 2 + 0.02 * i << "," << 1 + 0.03 * i << ",0.9\n";
  }
  const std::string scene = " --scene " + kScenes + "/testbed.yaml";
  Result r = Tacksim("render " + (dir_ / "log.csv").string() + scene + " --size 320x240 --out " + (dir_ / "still.png").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(Slurp(dir_ / "still.png").substr(1, 3), "PNG");
  r = Tacksim("render " + (dir_ / "log.csv").string() + scene + " --size 320x240 --fps 10 --camera oblique --out " +
              (dir_ / "log.mp4").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(ReadVideo(dir_ / "log.mp4").frames, 20);  // 2 s at 10 fps
  r = Tacksim("render " + (dir_ / "log.csv").string() + scene + " --size 320x240 --fps 5 --out " + (dir_ / "frames").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "frames/frame_000009.png"));
  EXPECT_FALSE(fs::exists(dir_ / "frames/frame_000010.png"));
  // a log without yaw is refused, naming the column.
  {
    std::ofstream csv(dir_ / "bad.csv");
    csv << "t,x,y\n0,1,1\n";
  }
  ExpectBadInput(Tacksim("render " + (dir_ / "bad.csv").string() + scene + " --out " + (dir_ / "bad.png").string()),
                 "bad.csv:1: no column 'yaw'", dir_ / "bad.png");
}

TEST_F(CliTest, BadPictureFlagsExit2AndLeaveNoFile) {
  const std::string run = "run " + kScenes + "/scenario3_c2f.yaml --set episode.timeout_s=1 --out " + (dir_ / "r").string();
  ExpectBadInput(Tacksim(run + " --size 640by480 --video " + (dir_ / "v.mp4").string()), "--size 640by480", dir_ / "v.mp4");
  EXPECT_FALSE(fs::exists(dir_ / "r"));
  ExpectBadInput(Tacksim(run + " --size 641x480 --video " + (dir_ / "v.mp4").string()), "even", dir_ / "v.mp4");
  ExpectBadInput(Tacksim(run + " --fps 7 --video " + (dir_ / "v.mp4").string()), "physics.rate_hz", dir_ / "v.mp4");
  ExpectBadInput(Tacksim(run + " --camera side --video " + (dir_ / "v.mp4").string()), "--camera", dir_ / "v.mp4");
  ExpectBadInput(Tacksim(run + " --video " + (dir_ / "missing/v.mp4").string()), "no such directory", dir_ / "missing");
  EXPECT_FALSE(fs::exists(dir_ / "r"));
  for (const auto& e : fs::directory_iterator(dir_)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST_F(CliTest, OnlyPicturesNeedTheRenderModule) {
  // the executable does not link OSMesa or OpenCV; it loads libtacksim_render.so for pictures.
  const std::string missing = "TACKSIM_RENDER_MODULE=" + (dir_ / "nowhere.so").string() + " ";
  const std::string run = "run " + kScenes + "/scenario3_c2f.yaml --set episode.timeout_s=1 --out ";
  EXPECT_EQ(Tacksim(run + (dir_ / "plain").string(), missing).status, 0);
  const Result r = Tacksim(run + (dir_ / "pic").string() + " --video " + (dir_ / "v.mp4").string(), missing);
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.out, HasSubstr("libtacksim_render.so"));
  EXPECT_THAT(r.out, HasSubstr("nowhere.so: no such file"));
  EXPECT_FALSE(fs::exists(dir_ / "pic"));
  EXPECT_FALSE(fs::exists(dir_ / "v.mp4"));
  const Result ldd = Shell("ldd " + kBin);
  EXPECT_THAT(ldd.out, Not(HasSubstr("OSMesa")));
  EXPECT_THAT(ldd.out, Not(HasSubstr("opencv")));
}


TEST_F(CliTest, TheInstalledTreeFindsItsOwnPlotScriptAndRenderModuleFromAnywhere) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no matplotlib";
  // cmake --install of this build into a fresh prefix.
  const fs::path build = fs::path(kBin).parent_path().parent_path(), prefix = dir_ / "prefix";
  const Result inst = Shell("cmake --install " + build.string() + " --prefix " + prefix.string() + " >/dev/null");
  ASSERT_EQ(inst.status, 0) << inst.out;
  const fs::path share = prefix / "share" / "tacksim";
  ASSERT_TRUE(fs::exists(share / "tacksim_plot.py"));
  ASSERT_TRUE(fs::exists(prefix / "lib" / "libtacksim_render.so"));
  // the installed script, wrapped so that using it leaves a mark (the source tree's copy would not).
  fs::rename(share / "tacksim_plot.py", share / "real.py");
  std::ofstream(share / "tacksim_plot.py") << "import os, runpy, sys\n"
                                              "here = os.path.dirname(os.path.abspath(__file__))\n"
                                              "open(os.path.join(here, 'used'), 'w').close()\n"
                                              "sys.argv[0] = os.path.join(here, 'real.py')\n"
                                              "runpy.run_path(sys.argv[0], run_name='__main__')\n";
  const std::string bin = (prefix / "bin" / "tacksim").string(), scene = kScenes + "/scenario3_c2f.yaml";
  const std::string in_root = "cd / && env -u TACKSIM_PLOT -u TACKSIM_RENDER_MODULE " + bin;
  ASSERT_EQ(Shell(in_root + " train " + scene + " --out " + (dir_ / "p.yaml").string() + " --log " +
                  (dir_ / "train.csv").string()).status, 0);
  const Result plot = Shell(in_root + " plot learning " + (dir_ / "train.csv").string() + " --out " + (dir_ / "l.png").string());
  ASSERT_EQ(plot.status, 0) << plot.out;
  EXPECT_EQ(Slurp(dir_ / "l.png").substr(1, 3), "PNG");
  EXPECT_TRUE(fs::exists(share / "used")) << "the installed tacksim did not use its own plot script";
  const Result run = Shell(in_root + " run " + scene + " --policy " + (dir_ / "p.yaml").string() +
                           " --duration-s 2 --size 320x240 --frames " + (dir_ / "frames").string() + " --out " +
                           (dir_ / "r").string());
  ASSERT_EQ(run.status, 0) << run.out;
  EXPECT_TRUE(fs::exists(dir_ / "frames/frame_000000.png"));
}

}  // namespace
