// hostile input (issue 15): every reproducer the review found, as the command line meets it.
// Each must exit 2 with one line naming the file, line and key (or the flag), leave nothing
// behind, and neither crash nor hang.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>
#include <vector>

#include "tests/cli/cli_fixture.h"

namespace {

using namespace tacksim_cli_test;

struct Case {
  const char* what;     // the reproducer, as the issue has it
  std::string yaml;     // the scene's own keys, after `extends: scenario3_c2f.yaml`
  std::string command;  // the subcommand and its flags, SCENE and OUT filled in
  std::string message;  // what the one line must say
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
  return s;
}

TEST_F(CliTest, EveryHostileSceneAndFlagExits2WithOneLineAndLeavesNothing) {
  const std::string train = "train SCENE --out OUT/p.yaml --log OUT/log.csv";
  const std::string hold = "hold SCENE --heading-deg 45 --duration-s 1 --out OUT";
  const std::string run = "run SCENE --duration-s 1 --out OUT";
  const std::string batch = "batch SCENE --seeds 2 --out OUT";
  std::string keys(2 << 20, ' ');  // 2 MiB of unknown keys
  for (size_t i = 0; i + 12 < keys.size(); i += 12) keys.replace(i, 12, "k" + std::to_string(100000 + i % 900000) + ": 1\n");
  std::string obstacles = "obstacles:\n";
  for (int i = 0; i < 300; ++i) obstacles += "  - {center_m: [4, 5], size_m: [0.1, 0.1]}\n";
  ASSERT_EQ(::mkfifo((dir_ / "fifo.yaml").c_str(), 0600), 0);
  const std::vector<Case> cases = {
      // crashes
      {"-1e308 reward: segfault", "policy: {maze: {goal_rewards: [-1.0e308, 0.2, 0.5, 1.0, 0.5, 0.2, 0.1]}}\n", train,
       "bad.yaml:2:32: policy.maze.goal_rewards: must be in [-100, 100]"},
      {"1e300 m pool: heap overflow", "pool: {width_m: 1.0e300, length_m: 1.0e300}\n", train,
       "bad.yaml:2:17: pool.width_m: must be in [1, 1000]"},
      {"1e-300 Hz capture: SIGFPE", "sensors: {mocap: {rate_hz: 1.0e-300}}\n", hold,
       "bad.yaml:2:28: sensors.mocap.rate_hz: must be in [1, 1000]"},
      // hangs and unbounded inputs
      {"extends a device", "", Replace(hold, "SCENE", "DIR/dev.yaml"), "is not a regular file"},
      {"a boat file that is a FIFO", "boat: {file: fifo.yaml}\n", hold, "bad.yaml:2:14: boat.file: 'DIR/fifo.yaml' is not a regular file"},
      {"--policy /dev/zero", "", batch + " --policy /dev/zero", "/dev/zero: '/dev/zero' is not a regular file"},
      {"megabytes of unknown keys", keys, hold, "bytes; the limit is 1048576"},
      {"thousands of obstacles", obstacles, hold, "bad.yaml:3:3: obstacles: has 300 elements; the limit is 256"},
      // accepted though invalid
      {"goal inside the obstacle", "goal: {position_m: [4.0, 5.0]}\n", hold,
       "goal.position_m: the goal's circle must lie clear of obstacles[0]"},
      {"start inside the obstacle", "start: {position_m: [4.0, 5.0]}\n", hold,
       "start.position_m: must lie at least half a hull (0.233 m) clear of obstacles[0]"},
      {"start on the goal", "start: {position_m: [4.0, 9.5]}\n", hold, "goal.position_m: must lie farther from the start"},
      {"goal radius 100 m", "goal: {radius_m: 100}\n", hold, "goal.radius_m: must be in [0.01, 10]"},
      {"a box over the whole pool", "obstacles: [{center_m: [4, 5], size_m: [8, 10]}]\n", hold,
       "start.position_m: must lie at least half a hull (0.233 m) clear of obstacles[0]"},
      {"a box through the wall", "obstacles: [{center_m: [7.5, 5], size_m: [2, 1]}]\n", hold,
       "obstacles[0].size_m: must fit within the pool's walls"},
      {"a 1e-300 m obstacle", "obstacles: [{center_m: [4, 5], size_m: [1.0e-300, 1.0e-300]}]\n", hold,
       "obstacles[0].size_m: must be at least 0.01 m a side"},
      {"a blower 1e-300 m wide", "", hold + " --set wind.blowers[0].diameter_m=1e-300",
       "wind.blowers[0].diameter_m: must be in [0.01, 5]"},
      {"a blower on the boat", "", hold + " --set wind.blowers[0].position_m[0]=1.8 --set wind.blowers[0].position_m[1]=0.8",
       "wind.blowers[0].position_m: must not stand on the boat's start"},
      {"a 0.3 m pool", "", hold + " --set pool.width_m=0.3", "pool.width_m: must be in [1, 1000]"},
      {"a pool smaller than twice the hull", "", hold + " --set boat.hull.length_m=4.5 --set boat.hull.beam_m=0.5",
       "pool.width_m: the pool must be at least twice the hull's length (9 m)"},
      {"a 100 m hull", "", hold + " --set boat.hull.length_m=100", "boat.hull.length_m: must be in [0.1, 5]"},
      {"a start in a cell that ends an episode (fuzzing: training left the grid)",
       "pool: {width_m: 200, length_m: 200, walls: false}\n", train,
       "start.position_m: lies in the obstacle's cell of the maze (coarse cell column 0, row 0)"},
      {"a start in a border column", "start: {position_m: [0.5, 0.8]}\n", train,
       "bad.yaml:2:21: start.position_m: lies in a border column of the maze (coarse cell column 0, row 0)"},
      {"a goal below the maze's goal row", "goal: {position_m: [6.0, 6.0]}\n", train,
       "goal.position_m: must lie in the maze's goal row, its top one (row 10; it is in row 6)"},
      {"gravity 1e-300", "", hold + " --set physics.gravity_mps2=1e-300", "physics.gravity_mps2: must be in [1, 30]"},
      {"max speed 1e-300", "", hold + " --set physics.max_speed_mps=1e-300", "physics.max_speed_mps: must be in [0.1, 1000]"},
      {"inertia 1e-300", "", hold + " --set boat.inertia_scale=1e-300", "boat.inertia_scale: must be in [0.01, 100]"},
      {"timeout 0", "episode: {timeout_s: 0}\n", run, "bad.yaml:2:22: episode.timeout_s: must be in (0, 36000]"},
      {"1e308 pool", "", hold + " --set pool.width_m=1e308", "pool.width_m: must be in [1, 1000]"},
      {"1e308 gain", "", hold + " --set control.pid.kp=1e308", "control.pid.kp: must be in [0, 100]"},
      {"a quoted number", "goal: {radius_m: \"0.2\"}\n", hold, "bad.yaml:2:18: goal.radius_m: must be a number, not a quoted string"},
      {"yes as a bool", "pool: {walls: yes}\n", hold, "bad.yaml:2:15: pool.walls: must be true or false"},
      {"3.0 as an integer", "policy: {episodes: 3.0}\n", train, "bad.yaml:2:20: policy.episodes: must be an integer"},
      {"a second document", "name: a\n---\nname: b\n", hold, "bad.yaml:3:1: a second YAML document"},
      // flags
      {"--seed -1", "", run + " --seed -1", "--seed: must be a number in [0, 9007199254740992], not -1"},
      {"--first-seed -1", "", batch + " --first-seed -1", "--first-seed: must be a number in"},
      {"--duration-s 36001", "", "hold SCENE --heading-deg 45 --duration-s 36001 --out OUT", "--duration-s: must be a number in [0, 36000]"},
      {"--duration-s 1e12", "", "hold SCENE --heading-deg 45 --duration-s 1e12 --out OUT", "--duration-s: must be a number in [0, 36000]"},
      {"--heading-deg 1e308", "", "hold SCENE --heading-deg 1e308 --out OUT", "--heading-deg: must be a number in [-360, 360]"},
      {"--jobs 2147483647", "", batch + " --jobs 2147483647", "--jobs: must be a number in [0, 1024]"},
      {"--shard 1/99999999999", "", batch + " --shard 1/99999999999", "--shard 1/99999999999: expected K/N"},
      {"an index past any list", "", hold + " --set wind.blowers[99999999999999999999999].speed_mps=1",
       "wind.blowers[99999999999999999999999]: no such element (the list has 8)"},
      // exit 1 where bad input must give 2
      {"a mapping as a key", "? {a: 1}\n: 2\n", hold, "bad.yaml:2:3: a key must be a plain name"},
      {"a Latin-1 byte in the name", "name: caf\xe9\n", hold, "bad.yaml:2:1: not UTF-8 text"},
  };
  std::ofstream(dir_ / "dev.yaml") << "extends: /dev/zero\n";
  for (const Case& c : cases) {
    std::ofstream(dir_ / "bad.yaml") << "extends: " << kScenes << "/scenario3_c2f.yaml\n" << c.yaml;
    const fs::path out = dir_ / "out";
    std::string cmd = Replace(Replace(Replace(c.command, "SCENE", (dir_ / "bad.yaml").string()), "OUT", out.string()),
                              "DIR", dir_.string());
    cmd += " --search-path " + kScenes + (c.command.find("DIR/dev.yaml") != std::string::npos ? " --search-path /dev" : "");
    SCOPED_TRACE(c.what);
    ExpectBadInput(Shell("timeout 60 " + kBin + " " + cmd), Replace(c.message, "DIR", dir_.string()), out);
    fs::remove_all(out);
  }
}

TEST_F(CliTest, AnEmptyOrRootOutIsRefusedBeforeAnythingIsWritten) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  for (const std::string& command : {"batch " + scene + " --seeds 2", "run " + scene + " --duration-s 1",
                                     "hold " + scene + " --heading-deg 45 --duration-s 1", "train " + scene}) {
    const Result empty = Tacksim(command + " --out ''");
    EXPECT_EQ(empty.status, 2) << command << "\n" << empty.out;
    EXPECT_THAT(empty.out, HasSubstr("--out: an empty path")) << command;
    const Result root = Tacksim(command + " --out /");
    EXPECT_EQ(root.status, 2) << command << "\n" << root.out;
    EXPECT_THAT(root.out, HasSubstr("the root directory")) << command;
  }
  for (const char* f : {"/runs.csv", "/batch.json", "/summary.json", "/trajectory.csv"}) EXPECT_FALSE(fs::exists(f)) << f;
  // a missing policy is found before the batch's files are begun: the next correct run may use the --out.
  const std::string out = (dir_ / "b").string();
  ExpectBadInput(Tacksim("batch " + scene + " --seeds 2 --policy /nope.yaml --out " + out), "/nope.yaml", out);
  EXPECT_EQ(Tacksim("batch " + scene + " --seeds 2 --out " + out).status, 0);
}

// a full disk (here a file-size limit, which fails writes as a full disk does): runs.csv keeps
// whole rows only, and --resume finishes the batch with the same bytes as one uninterrupted run.
TEST_F(CliTest, ABatchOnAFullDiskLeavesWholeRowsThatResumeContinues) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  ASSERT_EQ(Tacksim("batch " + scene + " --seeds 60 --jobs 2 --out " + (dir_ / "whole").string()).status, 0);
  const std::string cut = (dir_ / "cut").string();
  const Result full = Shell("bash -c 'ulimit -f 4; trap \"\" XFSZ; exec " + kBin + " batch " + scene +
                            " --seeds 60 --jobs 2 --out " + cut + "'");
  EXPECT_NE(full.status, 0) << full.out;
  EXPECT_THAT(full.out, HasSubstr("the rows before it are kept"));
  const std::string runs = Slurp(dir_ / "cut/runs.csv");
  ASSERT_FALSE(runs.empty());
  EXPECT_EQ(runs.back(), '\n');
  const std::string whole = Slurp(dir_ / "whole/runs.csv");
  EXPECT_LT(runs.size(), whole.size());
  EXPECT_EQ(whole.compare(0, runs.size(), runs), 0) << "the cut file is the whole file's first rows";
  EXPECT_FALSE(fs::exists(dir_ / "cut/summary.json"));
  ASSERT_EQ(Tacksim("batch " + scene + " --seeds 60 --jobs 2 --resume --out " + cut).status, 0);
  EXPECT_EQ(Slurp(dir_ / "cut/runs.csv"), whole);
}

}  // namespace

namespace {

using namespace tacksim_cli_test;

// logs that cannot be compared are refused with the file and the row, not reported as an RMSE.
TEST_F(CliTest, LogsThatCannotBeComparedExit2NamingTheFileAndRow) {
  const std::string scene = kScenes + "/scenario3_c2f.yaml";
  ASSERT_EQ(Tacksim("run " + scene + " --duration-s 20 --out " + (dir_ / "sim").string()).status, 0);
  const auto rows = DataRows(dir_ / "sim/trajectory.csv");
  const auto write = [&](const std::string& name, auto&& row) {
    std::ofstream f(dir_ / name);
    f << "t,x,y,yaw\n";
    for (size_t i = 0; i < rows.size(); ++i) f << row(i, rows[i]) << "\n";
  };
  write("reversed.csv", [&](size_t i, const auto& r) { return std::to_string(20.0 - 0.025 * i) + "," + r[1] + "," + r[2] + "," + r[6]; });
  write("same_time.csv", [&](size_t, const auto& r) { return "5," + r[1] + "," + r[2] + "," + r[6]; });
  write("huge_x.csv", [&](size_t, const auto& r) { return r[0] + ",1e300," + r[2] + "," + r[6]; });
  write("far_future.csv", [&](size_t i, const auto& r) { return std::to_string(1e300 + 1e290 * i) + "," + r[1] + "," + r[2] + "," + r[6]; });
  std::ofstream(dir_ / "one_row.csv") << "t,x,y,yaw\n0,1.8,0.8,0.78\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"reversed.csv", "time goes back at line 3"},
      {"same_time.csv", "repeated or back in time"},
      {"huge_x.csv", "huge_x.csv: no usable rows (801 read; 801 absurd (a time over 1e9 s or a position over 100 km, not finite), the first at line 2)"},
      {"far_future.csv", "801 absurd"},
      {"one_row.csv", "one_row.csv: only 1 of its 1 samples"},
  };
  for (const auto& [file, message] : cases) {
    const fs::path out = dir_ / "cmp";
    ExpectBadInput(Shell("timeout 60 " + kBin + " compare --real " + (dir_ / file).string() + " --sim " +
                         (dir_ / "sim/trajectory.csv").string() + " --out " + out.string()),
                   message, out);
    ExpectBadInput(Shell("timeout 60 " + kBin + " replay " + (dir_ / file).string() + " --scene " + scene + " --out " +
                         out.string()),
                   file, out);
  }
  // a log over the size limit is refused before it is read (a sparse file: no disk used).
  ASSERT_EQ(std::system(("truncate -s 200M " + (dir_ / "big.csv").string()).c_str()), 0);
  ExpectBadInput(Tacksim("compare --real " + (dir_ / "big.csv").string() + " --sim " + (dir_ / "sim/trajectory.csv").string() +
                         " --out " + (dir_ / "cmp").string()),
                 "is 209715200 bytes; the limit is 134217728", dir_ / "cmp");
}

}  // namespace
