#include "sim/mocap_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "sim/compare.h"
#include "sim/episode.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

// a Motive CSV export (format 1.23, Y up) of poses (pool x, y, yaw), one rigid body.
std::string Motive(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& pose, const std::string& rot,
                   const std::string& units, double scale, const std::vector<bool>& occluded = {}) {
  std::string s = "Format Version,1.23,Take Name,pool_run,Capture Frame Rate,120.000000,Export Frame Rate,40.000000,"
                  "Rotation Type," + rot + ",Length Units," + units + ",Coordinate Space,Global\n\n";
  const bool q = rot == "Quaternion";
  const int nr = q ? 4 : 3;
  s += ",,";
  for (int i = 0; i < nr + 3; ++i) s += std::string(i ? "," : "") + "Rigid Body";
  s += "\n,,";
  for (int i = 0; i < nr + 3; ++i) s += std::string(i ? "," : "") + "boat";
  s += "\n,,";
  for (int i = 0; i < nr + 3; ++i) s += std::string(i ? "," : "") + "1";
  s += "\n,,";
  for (int i = 0; i < nr + 3; ++i) s += std::string(i ? "," : "") + (i < nr ? "Rotation" : "Position");
  s += q ? "\nFrame,Time (Seconds),X,Y,Z,W,X,Y,Z\n" : "\nFrame,Time (Seconds),X,Y,Z,X,Y,Z\n";
  char b[256];
  for (size_t i = 0; i < t.size(); ++i) {
    std::snprintf(b, sizeof b, "%zu,%.6f,", i, t[i]);
    s += b;
    if (!occluded.empty() && occluded[i]) {
      s += q ? ",,,,,,\n" : ",,,,,\n";
      continue;
    }
    // pool (x, y) = capture (X, −Z); yaw about capture +Y.
    const double X = pose[i].x() / scale, Z = -pose[i].y() / scale, yaw = pose[i].z();
    if (q) {
      const Eigen::Quaterniond qq(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
      std::snprintf(b, sizeof b, "%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", qq.x(), qq.y(), qq.z(), qq.w(), X, 0.1 / scale, Z);
    } else {
      std::snprintf(b, sizeof b, "%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", 0.0, yaw * 180 / M_PI, 0.0, X, 0.1 / scale, Z);
    }
    s += b;
  }
  return s;
}

TEST(MocapLogTest, ASimRunWrittenAsMotiveComesBackWithItsShiftAndNoise) {
  // 20 s of scenario 3 from the simulator, logged at 40 Hz.
  Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml");
  s.episode.timeout_s = 20.0;
  Episode e(s, 0, std::make_unique<HoldHeading>(s.start.heading_rad));
  e.Run();
  std::vector<double> st;
  std::vector<Eigen::Vector2d> sp;
  std::vector<double> syaw;
  for (const TrajectoryRow& r : e.trajectory()) {
    st.push_back(r.t);
    sp.emplace_back(r.x, r.y);
    syaw.push_back(r.yaw);
  }
  // the "real" log started 14 samples (0.35 s) before the sim's clock, with 5 mm of noise on each axis.
  const int lag = 14;
  const double sigma = 0.005;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, sigma);
  std::vector<double> rt;
  std::vector<Eigen::Vector3d> rp;
  for (size_t i = 0; i < st.size(); ++i) {
    const size_t k = i >= static_cast<size_t>(lag) ? i - lag : 0;
    rt.push_back(0.025 * static_cast<double>(i));
    rp.emplace_back(sp[k].x() + n(rng), sp[k].y() + n(rng), syaw[k]);
  }
  for (const std::string rot : {"Quaternion", "XYZ"}) {
    std::string text = Motive(rt, rp, rot, "Millimeters", 0.001);
    if (rot == "XYZ") {  // as Windows tools write it: a byte-order mark and CRLF line ends
      std::string crlf = "\xEF\xBB\xBF";
      for (char ch : text) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
      text = crlf;
    }
    const RealLog log = ImportLog(text, "run.csv", "auto", CaptureFrame{}, CleaningOptions{});
    EXPECT_EQ(log.report.format, "motive");
    ASSERT_EQ(log.segments.size(), 1u);
    EXPECT_EQ(log.report.kept, static_cast<long>(rt.size()));  // nothing to remove in a clean log
    Track2 sim = Resample(st, sp, syaw, 0.025), real;
    real.dt_s = 0.025;
    for (const LogSample& q : log.segments[0].samples) {
      real.p_m.push_back(q.p_m);
      real.yaw_rad.push_back(q.yaw_rad);
    }
    const TrackComparison c = Compare(sim, real, 2.0);
    EXPECT_LE(std::abs(c.shift_samples - lag), 1) << rot << ": shift " << c.shift_samples;
    const double expect = sigma * std::sqrt(2.0);  // per-axis σ on both axes
    std::printf("round trip (%s): shift %d samples (injected %d), RMSE %.5f m (injected %.5f m)\n", rot.c_str(),
                c.shift_samples, lag, c.position_rmse_m, expect);
    EXPECT_NEAR(c.position_rmse_m, expect, 0.1 * expect) << rot;
    EXPECT_LT(c.heading_rmse_rad, 1e-6) << rot;
  }
}

TEST(MocapLogTest, OcclusionGapsFillOrSplitJumpsAndZerosAreRemovedAndCounted) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  std::vector<bool> occ;
  for (int i = 0; i < 400; ++i) {
    t.push_back(0.025 * i);
    p.emplace_back(1.0 + 0.01 * i, 2.0, 0.5);
    occ.push_back((i >= 100 && i < 102) || (i >= 200 && i < 240));  // 75 ms (filled) and 1 s (split)
  }
  p[300] = Eigen::Vector3d(6.0, 2.0, 0.5);  // a 3 m tracking jump
  std::string text = Motive(t, p, "Quaternion", "Meters", 1.0, occ);
  // a frozen tracker: row 50 repeated exactly.
  const size_t at = text.find("\n50,");
  const size_t end = text.find('\n', at + 1);
  std::string row = text.substr(at + 1, end - at);
  row.replace(0, row.find(','), "50");
  text.insert(end + 1, row.substr(0, row.find(',') + 1) + row.substr(row.find(',') + 1));
  const RealLog log = ImportLog(text, "gaps.csv", "motive", CaptureFrame{}, CleaningOptions{});
  const CleaningReport& r = log.report;
  EXPECT_EQ(r.rows, 401);
  EXPECT_EQ(r.occluded, 42);
  EXPECT_EQ(r.jumps, 1);
  EXPECT_EQ(r.repeated, 1);
  EXPECT_EQ(r.gaps_filled, 2);  // the 75 ms occlusion and the jump's hole
  EXPECT_EQ(r.gaps_split, 1);
  ASSERT_EQ(log.segments.size(), 2u);
  EXPECT_NEAR(log.segments[0].t1_s, 0.025 * 199, 1e-9);
  EXPECT_NEAR(log.segments[1].t0_s, 0.025 * 240, 1e-9);
  // inside a filled gap the position is interpolated, not held.
  EXPECT_NEAR(log.segments[0].samples[101].p_m.x(), 1.0 + 0.01 * 101, 1e-9);
}

TEST(MocapLogTest, ViconExportsReadInMillimetresZUpWithOcclusions) {
  std::string text = "Objects\r\n100\r\n,boat:boat,,,,,\r\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\r\n,,deg,deg,deg,mm,mm,mm\r\n";
  for (int i = 1; i <= 200; ++i) {
    char b[160];
    if (i == 50) {
      std::snprintf(b, sizeof b, "%d,0,,,,,,\r\n", i);  // occluded
    } else {
      std::snprintf(b, sizeof b, "%d,0,0,0,30,%.3f,%.3f,120\r\n", i, 1000.0 + 5.0 * i, 2000.0);
    }
    text += b;
  }
  const RealLog log = ImportLog(text, "v.csv", "auto", CaptureFrame{}, CleaningOptions{});
  EXPECT_EQ(log.report.format, "vicon");
  EXPECT_EQ(log.report.rows, 200);
  EXPECT_EQ(log.report.occluded, 1);
  EXPECT_DOUBLE_EQ(log.report.source_rate_hz, 100.0);
  ASSERT_EQ(log.segments.size(), 1u);
  const LogSample& s0 = log.segments[0].samples[0];
  EXPECT_NEAR(s0.p_m.x(), 1.005, 1e-9);  // frame 1: 1005 mm
  EXPECT_NEAR(s0.p_m.y(), 2.0, 1e-9);
  EXPECT_NEAR(s0.yaw_rad, 30.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(log.segments[0].t1_s - log.segments[0].t0_s, 1.99, 1e-9);
}

TEST(MocapLogTest, PlainCsvWithBomAndCrlfAndMalformedFilesNamedByLine) {
  const std::string text = "\xEF\xBB\xBFt,x,y,yaw\r\n0,1,2,0.1\r\n0.025,1.01,2,0.1\r\n0.05,,2,0.1\r\n0.075,1.03,2,0.1\r\n";
  const RealLog log = ImportLog(text, "p.csv", "auto", CaptureFrame{}, CleaningOptions{});
  EXPECT_EQ(log.report.format, "plain");
  EXPECT_EQ(log.report.rows, 4);
  EXPECT_EQ(log.report.occluded, 1);
  EXPECT_EQ(log.segments.size(), 1u);
  const auto err = [](const std::string& t, const std::string& fmt) {
    try {
      ImportLog(t, "bad.csv", fmt, CaptureFrame{}, CleaningOptions{});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err("t,x,y,yaw\n0,1,2,0.1\n0.1,abc,2,0.1\n", "auto"), "bad.csv:3: x: not a number: 'abc'");
  EXPECT_EQ(err("time,x,y\n", "plain"), "bad.csv:1: no column 't' (a plain log needs t,x,y,yaw)");
  EXPECT_EQ(err("hello\n", "auto").rfind("bad.csv:1: not a log", 0), 0u);
  EXPECT_EQ(err("Format Version,1.23,Rotation Type,Quaternion,Length Units,Meters\n\nno header\n", "auto"),
            "bad.csv: no 'Frame,Time (Seconds),...' header row");
}

}  // namespace
}  // namespace tacksim
