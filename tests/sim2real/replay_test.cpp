// replay as a library: the one resolved scene serves the replay and its comparison.

#include "sim2real/replay.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "base/files.h"
#include "sim/episode.h"
#include "sim/output.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / "tacksim_replay_test";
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

}  // namespace
}  // namespace tacksim
