#pragma once
// what the CLI tests share: running the built command, reading its files, a fresh directory
// per test, and the check of a bad-input exit.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace tacksim_cli_test {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

inline const std::string kBin = TACKSIM_BINARY;
inline const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

struct Result {
  int status;
  std::string out;  // stdout and stderr
};

// a shell command's exit status and its stdout and stderr.
inline Result Shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

inline Result Tacksim(const std::string& args, const std::string& env = "") { return Shell(env + kBin + " " + args); }

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the data rows of a CSV file (its header left out), each split into its cells.
inline std::vector<std::vector<std::string>> DataRows(const fs::path& p) {
  std::istringstream in(Slurp(p));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string c;
    rows.emplace_back();
    while (std::getline(ls, c, ',')) rows.back().push_back(c);
  }
  return rows;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tacksim_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// bad input: exit 2, one line naming the culprit, and no output left behind.
inline void ExpectBadInput(const Result& r, const std::string& message, const fs::path& out) {
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr(message));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(out)) << out;
}

}  // namespace tacksim_cli_test
