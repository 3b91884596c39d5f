// outputs that never clobber: what the one writer refuses to replace, the lock on an output
// directory, write errors named with the system's reason, temporaries that a signal removes and
// that a killed run's successor recognises and removes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/files.h"
#include "base/temps.h"

namespace tacksim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class OutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tacksim_outputs_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // the names in a directory, sorted.
  std::vector<std::string> Entries(const std::string& d = "") const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d.empty() ? dir_.string() : d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

// the id of a process that has ended (a child, waited for).
pid_t DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

// the message of the InputError that `f` throws ("" when it throws none).
template <class F>
std::string InputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(OutputsTest, AFifoASymlinkAndADirectoryAreNeverReplacedAndNothingIsWritten) {
  ASSERT_EQ(mkfifo(Path("fifo").c_str(), 0600), 0);
  std::ofstream(Path("real.txt")) << "keep";
  fs::create_symlink(Path("real.txt"), Path("link"));
  fs::create_directory(Path("dir"));
  for (const auto& [name, what] : std::vector<std::pair<std::string, std::string>>{
           {"fifo", "is a FIFO"}, {"link", "is a symbolic link"}, {"dir", "is a directory"}}) {
    OutputSet o;
    o.Add(Path("new.txt"), "1");  // a good file beside it is not written either
    o.Add(Path(name), "x");
    const std::string e = InputErrorOf([&] { o.Commit(); });
    EXPECT_THAT(e, HasSubstr(Path(name) + ": " + what)) << name;
    EXPECT_THAT(e, HasSubstr("only regular files"));
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 0) << e;
  }
  EXPECT_EQ(Entries(), (std::vector<std::string>{"dir", "fifo", "link", "real.txt"}));
  EXPECT_TRUE(fs::is_fifo(Path("fifo")));
  EXPECT_TRUE(fs::is_symlink(Path("link")));
  EXPECT_EQ(ReadTextFile(Path("real.txt")), "keep");
  // a regular file is replaced, and nothing is left beside it.
  WriteFileAtomically(Path("real.txt"), "new");
  EXPECT_EQ(ReadTextFile(Path("real.txt")), "new");
  EXPECT_EQ(Entries(), (std::vector<std::string>{"dir", "fifo", "link", "real.txt"}));
}

TEST_F(OutputsTest, ADeviceNodeIsRefusedAsAnOutputPathAndByTheWriter) {
  // the null device's numbers (1, 3), made here: never /dev itself.
  if (mknod(Path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) GTEST_SKIP() << "mknod needs root";
  EXPECT_THAT(OutputPathProblem(Path("null")), HasSubstr("is a character device"));
  fs::create_symlink(Path("null"), Path("to_null"));
  EXPECT_THAT(OutputPathProblem(Path("to_null")), HasSubstr("is a character device"));  // behind a symlink too
  EXPECT_THAT(InputErrorOf([&] { WriteFileAtomically(Path("null"), "x"); }), HasSubstr("is a character device"));
  struct stat st;
  ASSERT_EQ(lstat(Path("null").c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device was replaced";
  EXPECT_THAT(InputErrorOf([&] { OutputDir d(Path("null")); }), HasSubstr(Path("null") + ": is a character device"));
  EXPECT_THAT(InputErrorOf([&] { StagedDir d(Path("null"), "new"); }), HasSubstr(Path("null") + ": is a character device"));
  EXPECT_EQ(Entries(), (std::vector<std::string>{"null", "to_null"}));
}

TEST_F(OutputsTest, AWriteThatFailsNamesThePathAndTheSystemsReasonAndLeavesNothing) {
  // a file-size limit fails the write as a full disk would (EFBIG for ENOSPC); restored after.
  struct rlimit before;
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto old_handler = signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  OutputSet o;
  o.Add(Path("small.txt"), "fits");
  o.Add(Path("big.txt"), std::string(10000, 'x'));
  const std::string e = InputErrorOf([&] { o.Commit(); });
  const std::string e_new = InputErrorOf([&] { WriteNewFile(Path("new.bin"), std::string(10000, 'y')); });
  setrlimit(RLIMIT_FSIZE, &before);
  signal(SIGXFSZ, old_handler);
  EXPECT_EQ(e, Path("big.txt") + ": cannot write file: File too large");
  EXPECT_EQ(e_new, Path("new.bin") + ": cannot write file: File too large");
  EXPECT_TRUE(Entries().empty()) << Entries()[0];  // neither file, no temporary
}

TEST_F(OutputsTest, AnOutputDirIsTakenOnceAndGivenBackAsItWasFound) {
  {
    OutputDir d(Path("a/b"));
    EXPECT_TRUE(fs::exists(Path("a/b/") + kLockFileName));
    EXPECT_EQ(ReadTextFile(Path("a/b/") + kLockFileName), std::to_string(getpid()) + "\n");
    const std::string e = InputErrorOf([&] { OutputDir again(Path("a/b")); });
    EXPECT_EQ(e, Path("a/b") + ": in use by another tacksim run (process " + std::to_string(getpid()) +
                     "); wait for it to finish, or choose another --out");
  }
  EXPECT_TRUE(Entries().empty()) << "the directories it made and found empty go with it";
  fs::create_directory(Path("kept"));
  {
    OutputDir d(Path("kept"));
    WriteFileAtomically(Path("kept/f.txt"), "1");
  }
  EXPECT_EQ(Entries(Path("kept")), std::vector<std::string>{"f.txt"});  // the lock file gone, the output kept
  OutputDir again(Path("kept"));  // free again
}

TEST_F(OutputsTest, TwoStagedDirsOnOneTargetTheSecondIsRefusedAtOnce) {
  StagedDir first(Path("out"), "new");
  const std::string e = InputErrorOf([&] { StagedDir second(Path("out"), "new"); });
  EXPECT_THAT(e, HasSubstr(Path("out") + ": in use by another tacksim run (process " + std::to_string(getpid()) + ")"));
  WriteNewFile(first.path() + "/f.txt", "1");
  first.Commit();
  EXPECT_EQ(Entries(Path("out")), std::vector<std::string>{"f.txt"});
}

TEST_F(OutputsTest, TemporariesAndAReservationThatADeadProcessLeftAreRemovedByTheNextWriter) {
  const std::string dead = std::to_string(DeadPid());
  std::ofstream(Path(".p.yaml.tmp" + dead + ".yaml")) << "torn";
  std::ofstream(Path(".p.yaml.tmp" + dead)) << "torn";
  fs::create_directories(Path(".out.tmp" + dead + "/runs"));
  // a live process's temporaries (this one's parent), and names that are not tacksim's, stay.
  const std::string live = std::to_string(getppid());
  std::ofstream(Path(".p.yaml.tmp" + live + ".yaml")) << "busy";
  std::ofstream(Path(".p.yaml.tmpX")) << "other";
  std::ofstream(Path(".p.yaml.tmp" + dead + ".bak")) << "other";
  WriteFileAtomically(Path("p.yaml"), "table");
  std::vector<std::string> want = {".out.tmp" + dead, ".p.yaml.tmp" + dead + ".bak", ".p.yaml.tmp" + live + ".yaml",
                                   ".p.yaml.tmpX", "p.yaml"};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(Entries(), want);
  // a killed run's reservation (the lock file alone, nobody holding it) is taken over.
  fs::create_directory(Path("out"));
  std::ofstream(Path("out/") + kLockFileName) << dead << "\n";
  StagedDir d(Path("out"), "new");
  EXPECT_FALSE(fs::exists(Path(".out.tmp" + dead))) << "the dead run's tree went";
  d.Commit();
  EXPECT_TRUE(fs::is_empty(Path("out")));
}

// a child that stages outputs, tells the parent, and waits to be signalled.
pid_t StageAndWait(const std::string& dir, int p[2]) {
  const pid_t pid = fork();
  if (pid != 0) {
    close(p[1]);  // the child's end alone: a child that fails closes it, and the parent's read ends
    return pid;
  }
  close(p[0]);
  try {
    RemoveTempsOnSignal();
    StagedDir staged(dir + "/out", "new");
    WriteNewFile(staged.path() + "/half.csv", "t,x\n");
    OutputDir taken(dir + "/taken");
    const std::string temp = TempPathFor(dir + "/video.mp4");
    const int fd = CreateTempFile(temp, dir + "/video.mp4");
    WriteAll(fd, "partial", dir + "/video.mp4");
    if (write(p[1], "r", 1) != 1) _exit(3);
    for (;;) pause();
  } catch (...) {
    _exit(4);
  }
}

TEST_F(OutputsTest, SigtermAndSigintRemoveEveryTemporaryAndExitWith128PlusTheSignal) {
  for (const int sig : {SIGTERM, SIGINT}) {
    int p[2];
    ASSERT_EQ(pipe(p), 0);
    const pid_t child = StageAndWait(dir_.string(), p);
    char c = 0;
    const ssize_t got = read(p[0], &c, 1);
    close(p[0]);
    if (got != 1) {
      kill(child, SIGKILL);
      waitpid(child, nullptr, 0);
      FAIL() << "the child could not stage its outputs";
    }
    EXPECT_FALSE(Entries().empty());  // the reservation, the taken directory, the temporaries
    kill(child, sig);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << sig;
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_TRUE(Entries().empty()) << "left behind: " << Entries()[0];
  }
}

}  // namespace
}  // namespace tacksim
