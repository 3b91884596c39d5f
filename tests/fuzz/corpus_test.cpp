// every file of the fuzz corpora (fuzz/corpus/, and the seeds scripts/fuzz.sh starts from:
// scenes/ and examples/data/) through the harnesses' bodies in the ordinary build: bad input is an
// InputError, never anything else, so that every crash a fuzz run once found stays fixed.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "fuzz/harnesses.h"

namespace {

namespace fs = std::filesystem;

struct Harness {
  const char* name;
  void (*body)(const uint8_t*, size_t);
  std::vector<std::string> seeds;  // more folders of inputs, relative to the source tree
};

// what the body did with the file: "ok", "refused" (an InputError) or what else escaped.
std::string Feed(const Harness& h, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  try {
    h.body(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  } catch (const tacksim::InputError&) {
    return "refused";
  } catch (const std::exception& e) {
    return std::string("escaped: ") + e.what();
  }
  return "ok";
}

TEST(FuzzCorpusTest, EveryCorpusFileIsReadOrRefusedAsBadInputAndTheSeedsAreRead) {
  const fs::path root(TACKSIM_SOURCE_DIR);
  const std::vector<Harness> harnesses = {{"scene", tacksim::fuzz::Scene, {"scenes"}},
                                          {"log", tacksim::fuzz::Log, {}},
                                          {"qtable", tacksim::fuzz::QTable, {}},
                                          {"runs_csv", tacksim::fuzz::RunsCsv, {}},
                                          {"manifest", tacksim::fuzz::Manifest, {}},
                                          {"command_line", tacksim::fuzz::CommandLine, {}},
                                          {"live_message", tacksim::fuzz::LiveMessage, {}}};
  for (const Harness& h : harnesses) {
    std::vector<std::string> dirs = h.seeds;
    dirs.push_back("fuzz/corpus/" + std::string(h.name));
    long files = 0, ok = 0;
    for (const std::string& d : dirs) {
      for (const auto& e : fs::recursive_directory_iterator(root / d)) {
        if (!e.is_regular_file()) continue;
        const std::string what = Feed(h, e.path());
        EXPECT_TRUE(what == "ok" || what == "refused") << h.name << ": " << e.path() << ": " << what;
        ++files;
        ok += what == "ok";
      }
    }
    EXPECT_GE(files, 1) << h.name;
    EXPECT_GE(ok, 1) << h.name << ": no corpus file is read: the harness refuses everything";
  }
}

}  // namespace
