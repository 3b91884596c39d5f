// issue 26's reproducers, each a test: outputs that never replace a device or a FIFO, manifest
// names that never leave --out, one writer per output directory, short echoes, signals that
// leave nothing behind, budgets kept, loose numbers refused, a full disk named as such.

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <thread>

#include "tests/cli/cli_fixture.h"

namespace {

using namespace tacksim_cli_test;

const std::string kScene3 = kScenes + "/scenario3_c2f.yaml";
const std::string kData = std::string(TACKSIM_SOURCE_DIR) + "/examples/data";

// tacksim with `args` (split at spaces) started in the background, its stdout and stderr to `log`.
pid_t Start(const std::string& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl("/bin/sh", "sh", "-c", ("exec " + kBin + " " + args).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// the exit status of `pid`, or minus the signal that killed it (an exit with 143 is not a death by SIGTERM).
int Wait(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

// whether `cond` came true within `seconds`.
bool WaitFor(const std::function<bool()>& cond, double seconds = 120.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// every path under `dir` (recursively), relative to it.
std::vector<std::string> Tree(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

// whether some entry of `dir` is a temporary name of tacksim's (".NAME.tmpPID…").
bool HasTemporary(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

TEST_F(CliTest, AnOutputThatIsADeviceOrAFifoIsRefusedAndNeverReplaced) {
  const fs::path fifo = dir_ / "fifo", full = dir_ / "full";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::vector<fs::path> targets = {fifo};
  // the full device's numbers (1, 7), made here: never /dev itself.
  if (mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) targets.push_back(full);
  const std::string log = (dir_ / "src/trajectory.csv").string();
  ASSERT_EQ(Tacksim("hold " + kScene3 + " --heading-deg 60 --duration-s 4 --out " + (dir_ / "src").string()).status, 0);
  for (const fs::path& t : targets) {
    const std::string p = t.string();
    for (const std::string& cmd :
         {"train " + kScene3 + " --out " + p, "train " + kScene3 + " --out " + (dir_ / "q.yaml").string() + " --log " + p,
          "polar " + kScenes + "/open_water.yaml --step-deg 90 --out " + p, "hold " + kScene3 + " --heading-deg 45 --out " + p,
          "run " + kScene3 + " --out " + p, "batch " + kScene3 + " --seeds 2 --out " + p,
          "run " + kScene3 + " --out " + (dir_ / "r").string() + " --video " + p,
          "render " + log + " --scene " + kScene3 + " --out " + p,
          "fit " + log + " --scene " + kScene3 + " --param control.pid.kp=0.2:1 --out " + (dir_ / "f").string() +
              " --fitted " + p}) {
      const Result r = Tacksim(cmd);
      EXPECT_EQ(r.status, 2) << cmd << "\n" << r.out;
      EXPECT_THAT(r.out, HasSubstr(p + ": is a ")) << cmd;
      EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    }
    struct stat st;
    ASSERT_EQ(lstat(t.c_str(), &st), 0);
    EXPECT_TRUE(t == fifo ? S_ISFIFO(st.st_mode) : S_ISCHR(st.st_mode)) << t << " was replaced";
  }
  for (const char* d : {"q.yaml", "r", "f"}) EXPECT_FALSE(fs::exists(dir_ / d)) << d;
}

TEST_F(CliTest, AManifestsRunNamesAreSingleFolderNamesAndItsNumbersAreChecked) {
  fs::create_directories(dir_ / "camp/sub");
  const fs::path m = dir_ / "camp/sub/m.yaml";
  const auto manifest = [&](const std::string& run) {
    std::ofstream(m) << "defaults: {scene: " << kScene3 << ", commands_offset_s: 100}\nruns:\n  - {real: " << kData
                     << "/take_007.csv, transform: " << kData << "/mocap.yaml, commands: " << kData
                     << "/servo_007.csv, " << run << "}\n";
  };
  const std::string out = (dir_ / "camp/sub/out").string();
  const std::string long_name(5000, 'n');
  for (const auto& [run, message] : std::vector<std::pair<std::string, std::string>>{
           {"name: ../../escaped", "runs[0].name: must be one folder name"},
           {"name: ..", "it is .."},
           {"name: .", "it is ."},
           {"name: ''", "it is empty"},
           {"name: a/b", "it holds a '/'"},
           {"name: \"a\\nb\"", "it holds a control character"},
           {"name: " + std::string(100, 'n'), "it has 100"},
           {"name: " + long_name, "runs[0].name: is over 4096 characters"},
           {"name: x, commands_offset_s: .nan", "runs[0].commands_offset_s: must be finite"},
           {"name: x, max_speed_mps: 1e300", "runs[0].max_speed_mps: must be in [0.01, 100]"},
           {"name: x, seed: -1", "runs[0].seed: must be a seed"},
           {"name: x, nmae: y", "runs[0].nmae: unknown key (did you mean name?)"},
           {"name: x, name: y", "runs[0].name: duplicate key"}}) {
    manifest(run);
    const Result r = Tacksim("validate " + m.string() + " --out " + out);
    EXPECT_EQ(r.status, 2) << run << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(m.string() + ":3:")) << run;  // the file and the run's line
    EXPECT_THAT(r.out, HasSubstr(message)) << run;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_LT(r.out.size(), 400u) << "the 5,000-character name is not echoed";
  }
  EXPECT_EQ(Tree(dir_ / "camp"), (std::vector<std::string>{"sub", "sub/m.yaml"})) << "nothing written anywhere";
  EXPECT_FALSE(fs::exists(dir_ / "escaped"));
  // more than 1,000 runs are refused before any is read.
  std::ofstream many(m);
  many << "runs:\n";
  for (int i = 0; i < 1001; ++i) many << "  - {name: r" << i << ", real: x.csv, sim: y.csv}\n";
  many.close();
  ExpectBadInput(Tacksim("validate " + m.string() + " --out " + out), "runs: has 1001 runs; the limit is 1000", out);
}

TEST_F(CliTest, TwoBatchesIntoOneOutTheSecondIsRefusedAtOnceAndTheFilesAreTheFirstsWhole) {
  const fs::path out = dir_ / "b";
  const pid_t first = Start("batch " + kScene3 + " --seeds 60 --jobs 1 --out " + out.string(), dir_ / "first.log");
  ASSERT_TRUE(WaitFor([&] { return fs::exists(out / ".tacksim.lock"); }));
  const Result second = Tacksim("batch " + kScene3 + " --seeds 60 --jobs 1 --set control.latency_s=0.2 --out " + out.string());
  EXPECT_EQ(second.status, 2) << second.out;
  EXPECT_THAT(second.out, HasSubstr(out.string() + ": in use by another tacksim run (process " + std::to_string(first) + ")"));
  ASSERT_EQ(Wait(first), 0) << Slurp(dir_ / "first.log");
  const auto rows = DataRows(out / "runs.csv");
  ASSERT_EQ(rows.size(), 60u);
  for (const auto& r : rows) EXPECT_EQ(r.size(), rows[0].size());
  const nlohmann::json batch = nlohmann::json::parse(Slurp(out / "batch.json"));
  const nlohmann::json summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(batch["scene_sha256"], summary["scene_sha256"]);
  EXPECT_FALSE(fs::exists(out / ".tacksim.lock"));
}

TEST_F(CliTest, AValueFromAFileIsQuotedCutShort) {
  const fs::path log = dir_ / "log.csv";
  std::ofstream(log) << "t,x,y,yaw,roll,rudder,sail\nroot:$6$saltsaltsalt$HASHHASHHASHHASHHASHHASHHASHHASHHASH:19000:0:99999:7:::,1,1,0,0,0,0.5\n";
  Result r = Tacksim("replay " + log.string() + " --scene " + kScenes + "/lab2019.yaml --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("not a number: 'root:$6$saltsaltsalt$HASHHASHHASHHASHHAS...'"));
  EXPECT_THAT(r.out, Not(HasSubstr("19000")));
  std::ofstream(log) << "t,x,y,yaw,roll,rudder,sail\n1.0," << std::string(10 << 20, '7') << "x,1,0,0,0,0.5\n";
  r = Tacksim("replay " + log.string() + " --scene " + kScenes + "/lab2019.yaml --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.out.size(), 300u) << "a 10 MB field gave a line of " << r.out.size();
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

// SIGTERM and SIGINT while each long command works: exit 143 or 130, and nothing left behind.
TEST_F(CliTest, SigtermAndSigintDuringLongWorkRemoveEveryTemporaryFile) {
  ASSERT_EQ(Tacksim("hold " + kScene3 + " --heading-deg 60 --duration-s 20 --out " + (dir_ / "src").string()).status, 0);
  const std::string log = (dir_ / "src/trajectory.csv").string();
  const fs::path work = dir_ / "work";
  struct Case {
    std::string args;
    int sig;
  };
  const std::vector<Case> cases = {
      {"run " + kScene3 + " --out " + (work / "r").string() + " --video " + (work / "v.mp4").string(), SIGTERM},
      {"render " + log + " --scene " + kScene3 + " --fps 120 --out " + (work / "v.mp4").string(), SIGINT},
      {"render " + log + " --scene " + kScene3 + " --fps 60 --out " + (work / "frames").string(), SIGTERM},
      {"fit " + log + " --scene " + kScene3 + " --param control.pid.kp=0.2:1 --window-s 2 --max-evals 500 --out " +
           (work / "fit").string() + " --fitted " + (work / "fo.yaml").string(),
       SIGINT},
      {"validate " + kData + "/campaign.yaml --out " + (work / "camp").string(), SIGTERM}};
  for (const Case& c : cases) {
    fs::create_directories(work);
    const pid_t pid = Start(c.args, dir_ / "cmd.log");
    // signalled once its temporaries exist.
    ASSERT_TRUE(WaitFor([&] { return HasTemporary(work); })) << c.args;
    kill(pid, c.sig);
    EXPECT_EQ(Wait(pid), 128 + c.sig) << c.args << "\n" << Slurp(dir_ / "cmd.log");
    EXPECT_THAT(Slurp(dir_ / "cmd.log"), HasSubstr("temporary path")) << c.args;
    EXPECT_TRUE(Tree(work).empty()) << c.args << ": left " << Tree(work)[0];
    fs::remove_all(work);
  }
}

// after kill -9 the next run into the same --out removes what the killed one left, and says so.
TEST_F(CliTest, AfterKill9TheNextRunRemovesTheTemporariesItRecognisesAsItsOwn) {
  const fs::path work = dir_ / "work";
  fs::create_directories(work);
  const std::string args = "run " + kScene3 + " --out " + (work / "r").string() + " --video " + (work / "v.mp4").string();
  const pid_t pid = Start(args, dir_ / "killed.log");
  ASSERT_TRUE(WaitFor([&] { return HasTemporary(work); }));
  kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), -SIGKILL);
  ASSERT_TRUE(HasTemporary(work)) << "kill -9 leaves the temporary video";
  const Result again = Tacksim(args + " --duration-s 2");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_THAT(again.out, HasSubstr("left by process " + std::to_string(pid) + " that did not finish"));
  EXPECT_FALSE(HasTemporary(work)) << Tree(work)[0];
  EXPECT_EQ(Tree(work), (std::vector<std::string>{"r", "r/summary.json", "r/trajectory.csv", "v.mp4"}));
}

TEST_F(CliTest, FitKeepsItsBudgetFromItsFirstReadAndItsLimits) {
  ASSERT_EQ(Tacksim("run " + kScene3 + " --seed 2 --set episode.timeout_s=12 --out " + (dir_ / "src").string()).status, 0);
  // three hours of log: the trajectory again and again, later each time (one evaluation replays
  // 2,700 windows of 4 s).
  std::istringstream in(Slurp(dir_ / "src/trajectory.csv"));
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  std::ofstream big(dir_ / "long.csv");
  big << header << "\n";
  for (int k = 0; k < 900; ++k)
    for (size_t i = 0; i < rows.size(); i += 4) {  // 10 Hz, as the lab's logs
      const size_t comma = rows[i].find(',');
      char t[32];
      std::snprintf(t, sizeof t, "%.3f", std::stod(rows[i].substr(0, comma)) + 12.0 * k);
      big << t << rows[i].substr(comma) << "\n";
    }
  big.close();
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = Tacksim("fit " + (dir_ / "long.csv").string() + " --scene " + kScene3 +
                           " --param control.pid.kp=0.2:1 --window-s 4 --budget-s 1 --out " + (dir_ / "fit").string());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("fit: --budget-s 1 ran out"));
  EXPECT_LT(wall_s, 60.0) << "an evaluation went on past the budget";  // generous: the budget is 1 s
  EXPECT_FALSE(fs::exists(dir_ / "fit"));
  const std::string log = (dir_ / "src/trajectory.csv").string(), base = "fit " + log + " --scene " + kScene3;
  std::string params;
  for (int i = 0; i < 33; ++i) params += " --param control.pid.kp=0." + std::to_string(i + 1) + ":2";
  ExpectBadInput(Tacksim(base + params + " --out " + (dir_ / "f").string()), "--param: 33 parameters; the limit is 32",
                 dir_ / "f");
}

TEST_F(CliTest, LooseNumbersAndFlagsThatWouldBeIgnoredAreRefused) {
  ASSERT_EQ(Tacksim("hold " + kScene3 + " --heading-deg 60 --duration-s 4 --out " + (dir_ / "src").string()).status, 0);
  const std::string log = (dir_ / "src/trajectory.csv").string(), fit = "fit " + log + " --scene " + kScene3;
  const fs::path out = dir_ / "out";
  fs::path nul = dir_ / "nul.csv";
  std::ofstream(nul, std::ios::binary) << "t,x,y,yaw\n0,1,1,0\n0.1,1" << '\0' << "5,1,0\n";
  for (const auto& [cmd, message] : std::vector<std::pair<std::string, std::string>>{
           {fit + " --param 'wind.blowers[99999999999999999999].speed_mps=1:2'", "not a numeric key of the scene"},
           {fit + " --param control.pid.kp=0x1p-2:1", "LOW and HIGH must be decimal numbers"},
           {fit + " --param control.pid.kp=0.1:inf", "LOW and HIGH must be decimal numbers"},
           {fit + " --param control.pid.kp=0.2:1 --param control.pid.kp=0.3:2", "--param control.pid.kp: given twice"},
           {fit + " --param control.pid.kp=0.2:1000", "1000 is no value of the scene's"},
           {"replay " + log + " --scene " + kScene3 + " --policy " + log, "they drive the replay; no policy is used"},
           {"hold " + kScene3 + " --heading-deg 45 --duration-s 1e-300", "must be at least one physics step"},
           {"hold " + kScene3 + " --heading-deg 45 --set control.rudder.rate_deg_s=1e-300", "must be in [1, 10000]"},
           {"hold " + kScene3 + " --heading-deg 45 --set goal.radius_m=0.6", "the goal's circle must lie inside the pool's walls"},
           {"render " + nul.string() + " --scene " + kScene3, "x: not a number: '1?5'"}}) {
    ExpectBadInput(Tacksim(cmd + " --out " + out.string()), message, out);
  }
}

// a full disk (a small tmpfs in a mount namespace of the command's own): one line naming the
// path and the system's reason, for the video, the still, the frames and a run's files.
TEST_F(CliTest, AFullDiskIsNamedAsSuchByEveryWriter) {
  if (Shell("unshare -m --propagation private sh -c 'mount -t tmpfs -o size=64k tmpfs " + dir_.string() + "'").status != 0)
    GTEST_SKIP() << "mounting a tmpfs needs root";
  ASSERT_EQ(Tacksim("hold " + kScene3 + " --heading-deg 60 --duration-s 20 --out " + (dir_ / "src").string()).status, 0);
  const std::string log = (dir_ / "src/trajectory.csv").string();
  fs::create_directories(dir_ / "disk");
  const std::string disk = (dir_ / "disk").string();
  for (const std::string& cmd :
       {"render " + log + " --scene " + kScene3 + " --out " + disk + "/v.mp4",
        "render " + log + " --scene " + kScene3 + " --out " + disk + "/still.png",
        "render " + log + " --scene " + kScene3 + " --out " + disk + "/frames",
        "hold " + kScene3 + " --heading-deg 60 --duration-s 20 --out " + disk + "/h",
        "train " + kScene3 + " --out " + disk + "/q.yaml"}) {
    // 16 kB: enough for the directories, not for a picture, a trajectory or a Q-table.
    const Result r = Shell("unshare -m --propagation private sh -c 'mount -t tmpfs -o size=16k tmpfs " + disk +
                           " && exec " + kBin + " " + cmd + "'");
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(disk + "/")) << cmd;
    EXPECT_THAT(r.out, HasSubstr("No space left on device")) << cmd;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << cmd << "\n" << r.out;
  }
}

}  // namespace
