// the dependency rule of DESIGN.md §1 (table in docs/design-notes.md): every #include of every
// source file is checked against what its folder may include. A folder may include its own
// headers, those of the folders it depends on and, through them, of theirs (sim's interfaces
// carry models' and policy's types); an outside library only where the table names it.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::set<std::string>> kDependsOn = {
    {"base", {}},
    {"models", {"base"}},
    {"policy", {"base"}},
    {"sim", {"base", "models", "policy"}},
    {"batch", {"base", "sim"}},
    {"sim2real", {"base", "models", "sim", "batch"}},
    {"render", {"base"}},  // and sim/snapshot.h alone, below
    {"live", {"base", "sim"}},
    {"python", {"sim", "batch", "sim2real", "render"}},
    {"fuzz", {"base", "policy", "sim", "batch", "sim2real", "live", "cli"}},
    {"cli", {"base", "models", "policy", "sim", "batch", "sim2real", "render", "live"}},
};

// outside libraries, by the include's first path part or name.
const std::map<std::string, std::set<std::string>> kLibraries = {
    {"base", {}},
    {"models", {"eigen"}},
    {"policy", {"yaml-cpp"}},
    {"sim", {"bullet", "eigen", "yaml-cpp", "json", "openssl"}},
    {"batch", {"eigen", "json", "mpi"}},
    {"sim2real", {"eigen", "json", "yaml-cpp", "nlopt"}},
    {"render", {"eigen", "osmesa", "opencv"}},
    {"live", {"eigen", "json", "zmq"}},
    {"python", {"eigen", "json", "pybind11", "openmp"}},
    {"fuzz", {"eigen", "json"}},
    {"cli", {"eigen", "json", "cli11", "mpi", "generated"}},
};

// the outside library an angle-bracket include belongs to; empty for the standard library and
// the system's C headers.
std::string LibraryOf(const std::string& header) {
  static const std::vector<std::pair<std::string, std::string>> kPrefixes = {
      {"Eigen/", "eigen"},      {"yaml-cpp/", "yaml-cpp"}, {"nlohmann/", "json"},   {"btBullet", "bullet"},
      {"BulletCollision/", "bullet"}, {"BulletDynamics/", "bullet"}, {"LinearMath/", "bullet"},
      {"GL/", "osmesa"},        {"opencv2/", "opencv"},    {"CLI/", "cli11"},       {"mpi.h", "mpi"},
      {"openssl/", "openssl"},  {"pybind11/", "pybind11"}, {"nlopt", "nlopt"}, {"omp.h", "openmp"},
      {"zmq", "zmq"}};
  for (const auto& [prefix, lib] : kPrefixes)
    if (header.rfind(prefix, 0) == 0) return lib;
  return "";
}

// the folders `folder` may include: itself, what it depends on, and theirs in turn.
std::set<std::string> Reachable(const std::string& folder) {
  std::set<std::string> out{folder};
  std::vector<std::string> todo{folder};
  while (!todo.empty()) {
    const std::string f = todo.back();
    todo.pop_back();
    const auto it = kDependsOn.find(f);
    if (it == kDependsOn.end()) continue;
    for (const std::string& d : it->second)
      if (out.insert(d).second) todo.push_back(d);
  }
  return out;
}

// the header an #include line names and its bracket ('<' or '"'); false for any other line.
// (Parsed by hand: std::regex trips g++ 12's -Wmaybe-uninitialized under the sanitizers.)
bool ParseInclude(const std::string& line, char* bracket, std::string* header) {
  size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos || line[i] != '#') return false;
  i = line.find_first_not_of(" \t", i + 1);
  if (i == std::string::npos || line.compare(i, 7, "include") != 0) return false;
  i = line.find_first_not_of(" \t", i + 7);
  if (i == std::string::npos || (line[i] != '<' && line[i] != '"')) return false;
  const size_t end = line.find(line[i] == '<' ? '>' : '"', i + 1);
  if (end == std::string::npos) return false;
  *bracket = line[i];
  *header = line.substr(i + 1, end - i - 1);
  return true;
}

// what the file `path` (in `folder`) includes that the table forbids, one line each.
std::vector<std::string> Violations(const std::string& folder, const std::string& path, const std::string& text) {
  std::vector<std::string> out;
  const std::set<std::string> reach = Reachable(folder);
  const std::set<std::string>& libs = kLibraries.at(folder);
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    char bracket = 0;
    std::string header;
    if (!ParseInclude(line, &bracket, &header)) continue;
    const std::string where = path + ":" + std::to_string(n) + ": " + header;
    if (bracket == '<') {
      const std::string lib = LibraryOf(header);
      if (!lib.empty() && !libs.count(lib)) out.push_back(where + " (" + lib + " is not for " + folder + "/)");
      continue;
    }
    const size_t slash = header.find('/');
    if (slash == std::string::npos) {  // the generated version header
      if (!libs.count("generated")) out.push_back(where + " (a generated header outside cli/)");
      continue;
    }
    const std::string to = header.substr(0, slash);
    if (folder == "render" && header == "sim/snapshot.h") continue;
    if (!reach.count(to)) out.push_back(where + " (" + folder + "/ may not include " + to + "/)");
  }
  return out;
}

// every file under the table's folders whose name ends in one of `exts`: fn(folder, path
// relative to root, its text).
void ForEachSource(const fs::path& root, const std::set<std::string>& exts,
                   const std::function<void(const std::string&, const std::string&, const std::string&)>& fn) {
  for (const auto& [folder, deps] : kDependsOn) {
    if (!fs::exists(root / folder)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
      if (!exts.count(e.path().extension().string())) continue;
      std::ifstream in(e.path());
      std::ostringstream s;
      s << in.rdbuf();
      fn(folder, fs::relative(e.path(), root).string(), s.str());
    }
  }
}

TEST(IncludeRuleTest, EverySourceFileIncludesOnlyWhatItsFolderMay) {
  long files = 0;
  std::vector<std::string> bad;
  ForEachSource(TACKSIM_SOURCE_DIR, {".h", ".cpp", ".in"},
                [&](const std::string& folder, const std::string& path, const std::string& text) {
                  for (const std::string& v : Violations(folder, path, text)) bad.push_back(v);
                  ++files;
                });
  EXPECT_GT(files, 60);  // the whole tree was read
  std::string all;
  for (const std::string& v : bad) all += "  " + v + "\n";
  EXPECT_TRUE(bad.empty()) << "forbidden includes:\n" << all;
}

TEST(IncludeRuleTest, TheRuleCatchesAPlantedForbiddenInclude) {
  // the check itself: each of these must be refused.
  EXPECT_EQ(Violations("render", "render/x.cpp", "#include \"sim/episode.h\"\n").size(), 1u);
  EXPECT_EQ(Violations("policy", "policy/x.cpp", "#include \"sim/scene.h\"\n").size(), 1u);
  EXPECT_EQ(Violations("batch", "batch/x.cpp", "#include <btBulletDynamicsCommon.h>\n").size(), 1u);
  EXPECT_EQ(Violations("sim", "sim/x.h", "  #  include \"batch/runs.h\"\n").size(), 1u);
  EXPECT_EQ(Violations("base", "base/x.h", "#include <Eigen/Core>\n").size(), 1u);
  EXPECT_EQ(Violations("models", "models/x.h", "#include \"cli/flags.h\"\n").size(), 1u);
  // and these allowed: own folder, a dependency's dependency, the standard library, the snapshot.
  EXPECT_TRUE(Violations("batch", "batch/x.cpp", "#include \"policy/qlearning.h\"\n#include <vector>\n").empty());
  EXPECT_TRUE(Violations("render", "render/x.h", "#include \"sim/snapshot.h\"\n#include <GL/osmesa.h>\n").empty());
}

// docs/design-notes.md "## Files": a source file over 600 lines is split along its seams.
constexpr long kMaxLines = 600;

std::vector<std::string> LongFiles(const fs::path& root) {
  std::vector<std::string> out;
  ForEachSource(root, {".h", ".cpp", ".py"}, [&](const std::string&, const std::string& path, const std::string& text) {
    const long lines = std::count(text.begin(), text.end(), '\n');
    if (lines > kMaxLines) out.push_back(path + " (" + std::to_string(lines) + ")");
  });
  return out;
}

TEST(FileLengthTest, NoSourceFileIsLongerThanSixHundredLines) {
  std::string all;
  for (const std::string& f : LongFiles(TACKSIM_SOURCE_DIR)) all += "  " + f + "\n";
  EXPECT_TRUE(all.empty()) << "over " << kMaxLines << " lines:\n" << all;
  // the check itself: a planted 601-line file is found.
  const fs::path planted = fs::temp_directory_path() / ("tacksim_layout_" + std::to_string(::getpid()));
  fs::create_directories(planted / "sim");
  {
    std::ofstream f(planted / "sim" / "long.cpp");
    for (long i = 0; i <= kMaxLines; ++i) f << "//\n";
  }
  const std::vector<std::string> found = LongFiles(planted);
  fs::remove_all(planted);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], "sim/long.cpp (601)");
}

}  // namespace
