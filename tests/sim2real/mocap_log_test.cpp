#include "sim2real/mocap_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "base/csv.h"
#include "base/format.h"
#include "sim2real/compare.h"
#include "sim2real/metrics.h"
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
    const RealLog log = ImportLog(text, "run.csv", "auto", CaptureParams{}, CleaningOptions{});
    EXPECT_EQ(log.report.format, "motive");
    ASSERT_EQ(log.segments.size(), 1u);
    EXPECT_EQ(log.report.kept, static_cast<long>(rt.size()));  // nothing to remove in a clean log
    Track sim;
    sim.t_s = st;
    sim.p_m = sp;
    sim.yaw_rad = syaw;
    const TrackComparison c = Compare(sim, TrackOf(log.Samples()), 2.0);
    EXPECT_NEAR(c.shift_s, 0.025 * lag, 0.025) << rot;
    const double expect = sigma * std::sqrt(2.0);  // per-axis σ on both axes
    std::printf("round trip (%s): shift %.4f s (injected %.3f s), RMSE %.5f m (injected %.5f m)\n", rot.c_str(),
                c.shift_s, 0.025 * lag, c.position_rmse_m, expect);
    EXPECT_NEAR(c.position_rmse_m, expect, 0.1 * expect) << rot;
    EXPECT_LT(c.heading_rmse_rad, 1e-3) << rot;  // the shift is found to a fraction of a sample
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
  const RealLog log = ImportLog(text, "gaps.csv", "motive", CaptureParams{}, CleaningOptions{});
  const CleaningReport& r = log.report;
  EXPECT_EQ(r.rows, 401);
  EXPECT_EQ(r.occluded, 42);
  EXPECT_EQ(r.jumps, 1);
  EXPECT_EQ(r.repeated, 1);
  EXPECT_EQ(r.gaps_bridged, 2);  // the 75 ms occlusion and the jump's hole
  EXPECT_EQ(r.gaps_split, 1);    // the 1 s occlusion, over the rule's 0.5 s
  EXPECT_NEAR(r.max_gap_s, 0.5, 1e-12);
  ASSERT_EQ(log.segments.size(), 2u);
  EXPECT_NEAR(log.segments[0].t1_s, 0.025 * 199, 1e-9);
  EXPECT_NEAR(log.segments[1].t0_s, 0.025 * 240, 1e-9);
  // nothing is made up inside a gap: the samples are the log's own, at its own times.
  EXPECT_NEAR(log.segments[0].samples[100].t_s, 0.025 * 102, 1e-9);
  EXPECT_NEAR(log.segments[0].samples[100].p_m.x(), 1.0 + 0.01 * 102, 1e-9);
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
  const RealLog log = ImportLog(text, "v.csv", "auto", CaptureParams{}, CleaningOptions{});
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
  const RealLog log = ImportLog(text, "p.csv", "auto", CaptureParams{}, CleaningOptions{});
  EXPECT_EQ(log.report.format, "plain");
  EXPECT_EQ(log.report.rows, 4);
  EXPECT_EQ(log.report.occluded, 1);
  EXPECT_EQ(log.segments.size(), 1u);
  const auto err = [](const std::string& t, const std::string& fmt) {
    try {
      ImportLog(t, "bad.csv", fmt, CaptureParams{}, CleaningOptions{});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err("t,x,y,yaw\n0,1,2,0.1\n0.1,abc,2,0.1\n", "auto"), "bad.csv:3: x: not a number: 'abc'");
  EXPECT_EQ(err("time,x,y\n", "plain"), "bad.csv:1: no column 't' (capture.columns and capture.yaw name them)");
  EXPECT_EQ(err("hello\n", "auto").rfind("bad.csv:1: not a log", 0), 0u);
  EXPECT_EQ(err("Format Version,1.23,Rotation Type,Quaternion,Length Units,Meters\n\nno header\n", "auto"),
            "bad.csv: no 'Frame,Time (Seconds),...' header row");
}

// one messy track written by each importer's format: occlusion gaps (one filled, one split), a
// tracking jump, an all-zero row, a byte-order mark and CRLF line ends. Every importer must clean
// it the same way and give the same track.
std::string Messy(const std::string& format) {
  const std::string nl = "\r\n";
  std::string s = "\xEF\xBB\xBF";
  if (format == "motive_quaternion" || format == "motive_euler") {
    const bool q = format == "motive_quaternion";
    const int nr = q ? 4 : 3;
    s += "Format Version,1.23,Export Frame Rate,40,Rotation Type," + std::string(q ? "Quaternion" : "XYZ") +
         ",Length Units,Millimeters" + nl + nl + ",Type";
    for (int i = 0; i < nr + 3; ++i) s += ",Rigid Body";
    s += nl + ",Name";
    for (int i = 0; i < nr + 3; ++i) s += ",boat";
    s += nl + ",";
    for (int i = 0; i < nr + 3; ++i) s += i < nr ? ",Rotation" : ",Position";
    s += nl + (q ? "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z" : "Frame,Time (Seconds),X,Y,Z,X,Y,Z") + nl;
  } else if (format == "vicon") {
    s += "Objects" + nl + "40" + nl + ",,boat:boat,,,,," + nl + "Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ" + nl +
         ",,deg,deg,deg,mm,mm,mm" + nl;
  } else {
    s += "t,x,y,yaw" + nl;
  }
  char b[256];
  for (int i = 0; i < 300; ++i) {
    const double t = 0.025 * i, yaw = 0.3 + 0.002 * i;
    double x = 1.0 + 0.0125 * i * std::cos(0.3), y = 2.0 + 0.0125 * i * std::sin(0.3);
    if (i == 150) x += 3.0;  // a tracking jump
    const bool occluded = (i >= 100 && i < 102) || (i >= 200 && i < 230), zero = i == 250;
    if (format == "motive_quaternion") {
      const Eigen::Quaterniond r(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
      if (occluded) std::snprintf(b, sizeof b, "%d,%.3f,,,,,,,", i, t);
      else if (zero) std::snprintf(b, sizeof b, "%d,%.3f,0,0,0,0,0,0,0", i, t);
      else std::snprintf(b, sizeof b, "%d,%.3f,%.12f,%.12f,%.12f,%.12f,%.6f,100,%.6f", i, t, r.x(), r.y(), r.z(), r.w(), 1000 * x, -1000 * y);
    } else if (format == "motive_euler") {
      if (occluded) std::snprintf(b, sizeof b, "%d,%.3f,,,,,,", i, t);
      else if (zero) std::snprintf(b, sizeof b, "%d,%.3f,0,0,0,0,0,0", i, t);
      else std::snprintf(b, sizeof b, "%d,%.3f,0,%.12f,0,%.6f,100,%.6f", i, t, yaw * 180 / M_PI, 1000 * x, -1000 * y);
    } else if (format == "vicon") {
      if (occluded) std::snprintf(b, sizeof b, "%d,0,,,,,,", i + 1);
      else if (zero) std::snprintf(b, sizeof b, "%d,0,0,0,0,0,0,0", i + 1);
      else std::snprintf(b, sizeof b, "%d,0,0,0,%.12f,%.6f,%.6f,100", i + 1, yaw * 180 / M_PI, 1000 * x, 1000 * y);
    } else {
      if (occluded) std::snprintf(b, sizeof b, "%.3f,,%.9f,%.9f", t, y, yaw);  // one empty cell is enough
      else if (zero) std::snprintf(b, sizeof b, "%.3f,0,0,0", t);
      else std::snprintf(b, sizeof b, "%.3f,%.9f,%.9f,%.12f", t, x, y, yaw);
    }
    s += b + nl;
  }
  return s;
}

TEST(MocapLogTest, EveryImporterCleansTheSameMessyTrackTheSameWay) {
  const RealLog ref = ImportLog(Messy("plain"), "plain.csv", "auto", CaptureParams{}, CleaningOptions{});
  EXPECT_EQ(ref.report.rows, 300);
  EXPECT_EQ(ref.report.occluded, 32);
  EXPECT_EQ(ref.report.zero, 1);
  EXPECT_EQ(ref.report.jumps, 1);
  EXPECT_EQ(ref.report.gaps_bridged, 3);  // the 75 ms occlusion, and the holes the jump and the zero row leave
  EXPECT_EQ(ref.report.gaps_split, 1);   // the 0.775 s occlusion
  ASSERT_EQ(ref.segments.size(), 2u);
  for (const char* f : {"motive_quaternion", "motive_euler", "vicon"}) {
    const std::string text = Messy(f);
    const RealLog log = ImportLog(text, "log.csv", "auto", CaptureParams{}, CleaningOptions{});
    const std::string expect_format = std::string(f).substr(0, 5) == "vicon" ? "vicon" : "motive";
    EXPECT_EQ(log.report.format, expect_format) << f;
    EXPECT_EQ(log.report.rows, ref.report.rows) << f;
    EXPECT_EQ(log.report.occluded, ref.report.occluded) << f;
    EXPECT_EQ(log.report.zero, ref.report.zero) << f;
    EXPECT_EQ(log.report.jumps, ref.report.jumps) << f;
    EXPECT_EQ(log.report.repeated, 0) << f;
    EXPECT_EQ(log.report.gaps_bridged, ref.report.gaps_bridged) << f;
    EXPECT_EQ(log.report.gaps_split, ref.report.gaps_split) << f;
    ASSERT_EQ(log.segments.size(), ref.segments.size()) << f;
    for (size_t k = 0; k < ref.segments.size(); ++k) {
      ASSERT_EQ(log.segments[k].samples.size(), ref.segments[k].samples.size()) << f;
      for (size_t i = 0; i < ref.segments[k].samples.size(); ++i) {
        const LogSample &a = log.segments[k].samples[i], &r = ref.segments[k].samples[i];
        ASSERT_NEAR(a.t_s, r.t_s, 1e-9) << f << " " << i;
        ASSERT_NEAR((a.p_m - r.p_m).norm(), 0.0, 1e-6) << f << " " << i;
        ASSERT_NEAR(WrapAngle(a.yaw_rad - r.yaw_rad), 0.0, 1e-9) << f << " " << i;
      }
    }
  }
}

// a Motive export with two rigid bodies, each with a labelled Type / Name / ID row as Motive writes
// them: "wand" first at (0.5, 0.5), then "boat" moving along x.
std::string TwoBodyMotive() {
  std::string s = "Format Version,1.23,Export Frame Rate,100,Rotation Type,Quaternion,Length Units,Meters\n\n";
  s += ",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,"
       "Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body\n";
  s += ",Name,wand,wand,wand,wand,wand,wand,wand,boat,boat,boat,boat,boat,boat,boat\n";
  s += ",ID,1,1,1,1,1,1,1,2,2,2,2,2,2,2\n";
  s += ",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,"
       "Rotation,Rotation,Rotation,Rotation,Position,Position,Position\n";
  s += "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,X,Y,Z,W,X,Y,Z\n";
  char b[200];
  for (int i = 0; i < 100; ++i) {
    std::snprintf(b, sizeof b, "%d,%.3f,0,0,0,1,0.5,0.1,-0.5,0,0,0,1,%.4f,0.1,-3\n", i, 0.01 * i, 1.0 + 0.005 * i);
    s += b;
  }
  return s;
}

TEST(MocapLogTest, AMotiveRigidBodyIsReadByNameAndTheFirstByDefault) {
  const std::string text = TwoBodyMotive();
  const RealLog first = ImportLog(text, "m.csv", "auto", CaptureParams{}, CleaningOptions{});
  EXPECT_EQ(first.report.body, "wand");
  EXPECT_EQ(first.report.bodies, (std::vector<std::string>{"wand", "boat"}));
  EXPECT_NEAR(first.segments[0].samples[0].p_m.x(), 0.5, 1e-9);
  EXPECT_NEAR(first.segments[0].samples[0].p_m.y(), 0.5, 1e-9);
  CaptureParams c;
  c.body = "boat";
  const RealLog boat = ImportLog(text, "m.csv", "auto", c, CleaningOptions{});
  EXPECT_EQ(boat.report.body, "boat");
  EXPECT_NEAR(boat.segments[0].samples[0].p_m.x(), 1.0, 1e-9);
  EXPECT_NEAR(boat.segments[0].samples[0].p_m.y(), 3.0, 1e-9);
  const LogSample& last = boat.segments[0].samples.back();  // 0.5 m/s along x
  EXPECT_NEAR(last.p_m.x(), 1.0 + 0.5 * last.t_s, 1e-9);
  c.body = "ghost";
  try {
    ImportLog(text, "m.csv", "auto", c, CleaningOptions{});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.csv:4: body 'ghost' not in the file (it has 'wand', 'boat')");
  }
}

TEST(MocapLogTest, AViconObjectIsChosenBySubjectName) {
  std::string text = "Objects\n100\n,,buoy:buoy,,,,,,boat:hull,,,,,\n"
                     "Frame,Sub Frame,RX,RY,RZ,TX,TY,TZ,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm,deg,deg,deg,mm,mm,mm\n";
  for (int i = 1; i <= 50; ++i) text += std::to_string(i) + ",0,0,0,0,4000,5000,0,0,0,90," + std::to_string(1000 + 10 * i) + ",2000,100\n";
  CaptureParams c;
  c.body = "boat";  // the subject's name; "boat:hull" and "hull" select it too
  const RealLog log = ImportLog(text, "v.csv", "auto", c, CleaningOptions{});
  EXPECT_EQ(log.report.body, "boat:hull");
  EXPECT_NEAR(log.segments[0].samples[0].p_m.x(), 1.01, 1e-9);
  EXPECT_NEAR(log.segments[0].samples[0].p_m.y(), 2.0, 1e-9);
  EXPECT_NEAR(log.segments[0].samples[0].yaw_rad, M_PI / 2, 1e-9);
  const RealLog buoy = ImportLog(text, "v.csv", "auto", CaptureParams{}, CleaningOptions{});
  EXPECT_EQ(buoy.report.body, "buoy:buoy");
  EXPECT_NEAR(buoy.segments[0].samples[0].p_m.x(), 4.0, 1e-9);
}

TEST(MocapLogTest, AnAxisMappingAndABowAxisPlaceAQuarterTurnedCapture) {
  // a Z-up capture whose X runs along the pool's y and whose Y runs along the pool's −x, with the
  // rigid body defined bow along its own +Y: pool (x, y) = (−Y, X), and the bow axis at RZ = yaw + 180°.
  const std::vector<Eigen::Vector3d> pool = {{1.0, 2.0, 0.3}, {1.5, 2.5, -1.2}, {3.0, 7.0, 2.9}};
  std::string text = "Objects\n100\n,,boat:boat,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,m,m,m\n";
  for (size_t i = 0; i < pool.size(); ++i) {
    char b[160];
    std::snprintf(b, sizeof b, "%zu,0,0,0,%.9f,%.9f,%.9f,0.05\n", i + 1, (pool[i].z() + M_PI) * 180 / M_PI, pool[i].y(),
                  -pool[i].x());
    text += b;
  }
  CaptureParams c;
  c.pool_x = "-y";
  c.pool_y = "x";
  c.forward = "y";
  CleaningOptions o;
  o.max_speed_mps = 1000.0;  // three far-apart poses: no jumps here
  o.max_yaw_rate_dps = 1e6;
  const RealLog log = ImportLog(text, "v.csv", "vicon", c, o);
  ASSERT_EQ(log.segments[0].samples.size(), pool.size());
  for (size_t i = 0; i < pool.size(); ++i) {
    const LogSample& q = log.segments[0].samples[i];
    EXPECT_NEAR(q.p_m.x(), pool[i].x(), 1e-9) << i;
    EXPECT_NEAR(q.p_m.y(), pool[i].y(), 1e-9) << i;
    EXPECT_NEAR(q.yaw_rad, pool[i].z(), 1e-9) << i;
  }
  // a plain log has no z to map, and no body to choose.
  c.forward = "x";
  c.pool_x = "z";
  c.pool_y = "x";
  EXPECT_THROW(ImportLog("t,x,y,yaw\n0,1,2,0\n", "p.csv", "plain", c, o), InputError);
}

TEST(MocapLogTest, AnInconsistentCaptureSectionIsNamedWithItsLine) {
  const auto err = [](const std::string& capture) {
    try {
      LoadSceneFromString("name: s\ncapture:\n" + capture, "s.yaml", ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err("  pool_x: x\n"), "s.yaml:3:11: capture.pool_x: pool_x and pool_y are given together, or both auto");
  EXPECT_EQ(err("  pool_x: x\n  pool_y: -x\n"), "s.yaml:4:11: capture.pool_y: must be another capture axis than pool_x (x)");
  EXPECT_EQ(err("  up: y\n  pool_x: x\n  pool_y: y\n"),
            "s.yaml:3:7: capture.up: the capture's up axis is z when pool_x is x and pool_y y");
  EXPECT_EQ(err("  pool_x: w\n").rfind("s.yaml:3:11: capture.pool_x: must be one of", 0), 0u);
  EXPECT_EQ(err("  up: z\n  pool_x: -y\n  pool_y: x\n  forward: y\n  body: boat\n"), "no error");
}

}  // namespace
}  // namespace tacksim

namespace tacksim {
namespace {

// a plain 10 Hz log of a boat at 0.4 m/s along x, its clock as the lab's logs write it: rounded to
// 0.1 s, so that intervals read 0.0999999 and 0.1000001, with one sample lost here and there.
std::string TenHz(int n, double rate_hz = 10.0) {
  std::string s = "t,x,y,yaw\n";
  char b[128];
  for (int i = 0; i < n; ++i) {
    if (i % 37 == 20) continue;  // a lost sample: a 0.2 s interval
    const double t = 1.0 + i / rate_hz + (i % 3 - 1) * 1e-7;
    std::snprintf(b, sizeof b, "%.7f,%.6f,%.6f,0.0\n", t, 1.0 + 0.4 * i / rate_hz, 3.0);
    s += b;
  }
  return s;
}

TEST(RealLogTest, TenHertzStampsThatExceedATenthOfASecondDoNotSplitTheLog) {
  const RealLog log = ImportLog(TenHz(1000), "lab.csv", "auto", CaptureParams{}, CleaningOptions{});
  EXPECT_EQ(log.report.gaps_split, 0);
  EXPECT_EQ(log.segments.size(), 1u);
  EXPECT_NEAR(log.report.median_interval_s, 0.1, 1e-6);
  EXPECT_NEAR(log.report.max_gap_s, 0.5, 1e-6);  // the rule: max(0.5 s, 5 median intervals)
  EXPECT_GT(log.report.gaps_bridged, 20);        // the lost samples, within the limit
  EXPECT_EQ(log.report.kept, log.report.rows);
}

TEST(RealLogTest, SlowLogsKeepTheirSamplesInOneSegment) {
  // at 5 Hz and 1 Hz the rule's limit is 5 median intervals: 1 s and 5 s.
  for (const double rate : {5.0, 1.0}) {
    const RealLog log = ImportLog(TenHz(300, rate), "slow.csv", "auto", CaptureParams{}, CleaningOptions{});
    EXPECT_EQ(log.segments.size(), 1u) << rate;
    EXPECT_NEAR(log.report.max_gap_s, std::max(0.5, 5.0 / rate), 1e-6) << rate;
    EXPECT_EQ(log.report.kept, log.report.rows) << rate;
  }
}

TEST(RealLogTest, ANearZeroPoseBeforeTrackingStartsAndAJumpRunAreOutvoted) {
  std::string text = TenHz(200);
  // the lab's first row: a pose of order 1e-5 m before tracking starts, then a 1 s detour of the
  // tracker to another place, bounded by jumps no boat could make.
  text.insert(text.find('\n') + 1, "0.9,1.4e-05,-3.2e-05,0.0\n0.95,0.00077,-0.00133,0.08\n");
  std::string out;
  int row = 0;
  for (const CsvRow& r : ReadCsv(text, "x")) {
    std::string line;
    for (size_t i = 0; i < r.cells.size(); ++i) line += (i ? "," : "") + r.cells[i];
    if (row >= 100 && row < 110) line = r.cells[0] + "," + std::to_string(2.0 + 0.01 * row) + ",8.0,0.0";  // ten elsewhere
    out += line + "\n";
    ++row;
  }
  const RealLog log = ImportLog(out, "lab.csv", "auto", CaptureParams{}, CleaningOptions{});
  // the 12 bad rows go, and of the good ones at most two at each end of the detour (the run is
  // longer than the neighbours that vote, so good samples next to it see a split vote).
  EXPECT_GE(log.report.jumps + log.report.jump_runs, 12);
  EXPECT_LE(log.report.jumps + log.report.jump_runs, 16);
  EXPECT_EQ(log.report.repeated, 0);
  const std::vector<LogSample> s = log.Samples();
  EXPECT_NEAR(s.front().p_m.x(), 1.0, 1e-9);  // the first real pose, not the pool's corner
  for (const LogSample& q : s) EXPECT_LT(q.p_m.y(), 7.0) << q.t_s;
  EXPECT_EQ(log.report.steps, 0);
}

// the Hampel vote counted by hand: a boat creeping 1 mm a sample at 10 Hz (never a repeated pose),
// and five samples (as many as the neighbours on each side that vote) 4 m away. A sample is held
// to the upper middle of its ten neighbours' positions: those whose ten hold five of the run
// (samples 9 and 15, beside it) are outvoted with the run itself; those with four (8 and 16)
// keep their place.
TEST(RealLogTest, TheHampelVoteOfTenNeighboursRemovesTheRunAndTheTwoSamplesBesideItExactly) {
  std::string text = "t,x,y,yaw\n";
  for (int i = 0; i < 30; ++i)
    text += FormatDouble(0.1 * i) + "," + FormatDouble((i >= 10 && i <= 14 ? 5.0 : 1.0) + 0.001 * i) + ",1,0\n";
  const RealLog log = ImportLog(text, "h.csv", "plain", CaptureParams{}, CleaningOptions{});
  EXPECT_EQ(log.report.jumps, 7);
  EXPECT_EQ(log.report.jump_runs, 0);
  std::vector<int> kept;
  for (const LogSample& q : log.Samples()) kept.push_back(static_cast<int>(std::lround(q.t_s * 10.0)));
  std::vector<int> want;
  for (int i = 0; i < 30; ++i)
    if (i < 9 || i > 15) want.push_back(i);
  EXPECT_EQ(kept, want);
  // what a picture marks: the seven removed, each where and when it was, in time order.
  ASSERT_EQ(log.removed.size(), 7u);
  for (size_t k = 0; k < 7; ++k) {
    const int i = 9 + static_cast<int>(k);
    EXPECT_NEAR(log.removed[k].t_s, 0.1 * i, 1e-12);
    EXPECT_NEAR(log.removed[k].p_m.x(), (i >= 10 && i <= 14 ? 5.0 : 1.0) + 0.001 * i, 1e-12);
    EXPECT_STREQ(log.removed[k].reason, "jump");
  }
}

// a run longer than the voters (so the vote keeps it) between two steps no boat could make goes
// as a short run, and is marked so, sample by sample.
TEST(RealLogTest, AShortRunBetweenTwoImpossibleStepsIsMarkedSampleBySample) {
  std::string text = "t,x,y,yaw\n";
  for (int i = 0; i < 60; ++i)
    text += FormatDouble(0.1 * i) + "," + FormatDouble((i >= 20 && i < 32 ? 6.0 : 1.0) + 0.001 * i) + ",1,0\n";
  CleaningOptions o;
  o.min_run_s = 2.0;
  const RealLog log = ImportLog(text, "r.csv", "plain", CaptureParams{}, o);
  EXPECT_EQ(log.report.jump_runs + log.report.jumps, static_cast<long>(log.removed.size()));
  long runs = 0;
  for (const RemovedSample& r : log.removed) {
    if (std::string(r.reason) != "short run") continue;
    ++runs;
    EXPECT_GT(r.p_m.x(), 5.0) << r.t_s;
  }
  EXPECT_EQ(runs, log.report.jump_runs);
  EXPECT_GT(runs, 0);
  for (size_t k = 1; k < log.removed.size(); ++k) EXPECT_LT(log.removed[k - 1].t_s, log.removed[k].t_s);
  for (const LogSample& q : log.Samples()) EXPECT_LT(q.p_m.x(), 2.0) << q.t_s;
}

// a compass 5° off and a heel sensor 2° off, on two tacks (the wind from +y) with 3° of leeway
// and 5° of heel to leeward: both offsets come back from the two tacks' means, and are removed.
TEST(RealLogTest, TheCompassAndHeelOffsetsAreTheTwoTacksMeansAndAreRemoved) {
  const double b = 5.0, leeway = 3.0, heel = 5.0, r0 = 2.0, v = 0.4;
  std::string text = "t,x,y,yaw,roll\n";
  Eigen::Vector2d p(2.0, 1.0);
  for (int i = 0; i < 600; ++i) {
    // 30 s on starboard tack (heading 135°: the wind over the starboard side, heeling to port),
    // then 30 s on port tack (45°); the leeway is to leeward, the heel too.
    const bool starboard = i < 300;
    const double heading = starboard ? 135.0 : 45.0, course = heading + (starboard ? leeway : -leeway);
    const double roll = (starboard ? -heel : heel) + r0;
    p += 0.1 * v * Eigen::Vector2d(std::cos(course * kDegToRad), std::sin(course * kDegToRad));
    text += FormatDouble(0.1 * i) + "," + FormatDouble(p.x()) + "," + FormatDouble(p.y()) + "," +
            FormatDouble((heading - b) * kDegToRad) + "," + FormatDouble(roll * kDegToRad) + "\n";
  }
  const RealLog log = ImportLog(text, "tacks.csv", "plain", CaptureParams{}, CleaningOptions{});
  constexpr double kTol = 1e-9;  // exact headings and heels: the means are the construction's
  EXPECT_NEAR(log.report.compass_offset_rad * kRadToDeg, b, kTol);
  EXPECT_NEAR(log.report.roll_offset_rad * kRadToDeg, r0, kTol);
  const std::vector<LogSample> s = log.Samples();
  EXPECT_NEAR(s[100].yaw_rad * kRadToDeg, 135.0, kTol);
  EXPECT_NEAR(s[500].yaw_rad * kRadToDeg, 45.0, kTol);
  EXPECT_NEAR(s[100].roll_rad * kRadToDeg, -heel, kTol);
  EXPECT_NEAR(s[500].roll_rad * kRadToDeg, heel, kTol);
  // switched off, or with one tack only, nothing is estimated or removed.
  CleaningOptions off;
  off.offsets = false;
  EXPECT_NEAR(ImportLog(text, "tacks.csv", "plain", CaptureParams{}, off).Samples()[100].yaw_rad * kRadToDeg, 130.0, kTol);
  const std::string one_tack = text.substr(0, text.find("\n30,") + 1);
  const RealLog half = ImportLog(one_tack, "half.csv", "plain", CaptureParams{}, CleaningOptions{});
  EXPECT_TRUE(std::isnan(half.report.compass_offset_rad));
  EXPECT_NE(half.report.compass_why.find("too few samples on the port tack"), std::string::npos) << half.report.compass_why;
}

TEST(RealLogTest, AMotiveTakeWithAQuotedCommaInItsNotesIsReadWhole) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 400; ++i) {
    t.push_back(0.025 * i);
    p.emplace_back(1.0 + 0.01 * i, 2.0, 0.5);
  }
  std::string text = Motive(t, p, "Quaternion", "Meters", 1.0);
  text.insert(text.find('\n'), ",Take Notes,\"pool test, blowers at 2.5 m/s\"");
  const RealLog log = ImportLog(text, "take.csv", "auto", CaptureParams{}, CleaningOptions{});
  EXPECT_EQ(log.report.kept, 400);
  EXPECT_EQ(log.report.jumps, 0);
  EXPECT_NEAR(log.Samples().back().p_m.x(), 4.99, 1e-9);
}

TEST(RealLogTest, TheCaptureSectionMapsAPlainLogsColumnsClockAndCommands) {
  // the lab's layout under other names: time in milliseconds, a rudder whose positive turns
  // clockwise, the sheet in a column called sail, and a heading offset by 90°.
  const std::string text =
      "ms,px,py,hdg,rud,sail\n"
      "1000,1.0,2.0,0.0,0.3,1.2\n"
      "1100,1.04,2.0,0.0,-0.2,1.0\n"
      "1200,1.08,2.0,0.0,,1.0\n";
  CaptureParams c;
  c.columns = {"ms", "px", "py"};
  c.time_scale = 0.001;
  c.yaw = {"hdg", 1.0, 1.0, 0.5 * kPi};
  c.rudder = {"rud", -1.0, 1.0, 0.0};
  c.sheet = {"sail", 1.0, 1.0, 0.0};
  CleaningOptions o;
  const RealLog log = ImportLog(text, "m.csv", "auto", c, o);
  EXPECT_EQ(log.report.format, "plain");
  const std::vector<LogSample> s = log.Samples();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[1].t_s, 1.1, 1e-12);
  EXPECT_NEAR(s[1].yaw_rad, 0.5 * kPi, 1e-12);
  EXPECT_EQ(log.commands.t_s, (std::vector<double>{1.0, 1.1}));
  EXPECT_EQ(log.commands.rudder_rad, (std::vector<double>{-0.3, 0.2}));
  EXPECT_EQ(log.commands.sheet_rad, (std::vector<double>{1.2, 1.0}));
  EXPECT_EQ(log.commands.skipped, 1);  // the row with an empty rudder cell
  // and the capture section says so in a scene, checked like every key.
  const Scene sc = LoadSceneFromString("name: s\ncapture: {rudder: {column: rud, sign: -1}, sheet: {column: sail}}\n",
                                       "s.yaml", ".");
  EXPECT_EQ(sc.capture.rudder.sign, -1.0);
  EXPECT_EQ(sc.capture.sheet.column, "sail");
  try {
    LoadSceneFromString("name: s\ncapture:\n  rudder: {sign: 0.5}\n", "s.yaml", ".");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("capture.rudder.sign: must be 1 or -1"), std::string::npos) << e.what();
  }
}

TEST(RealLogTest, AHeadingFromTheCourseIsTheDirectionOfTravel) {
  // no yaw column: the heading is taken from the track, here a boat going 0.4 m/s at 30°.
  std::string text = "t,x,y\n";
  for (int i = 0; i < 100; ++i)
    text += std::to_string(0.1 * i) + "," + std::to_string(1.0 + 0.04 * i * std::cos(kPi / 6)) + "," +
            std::to_string(2.0 + 0.04 * i * std::sin(kPi / 6)) + "\n";
  CaptureParams c;
  c.heading = "course";
  const RealLog log = ImportLog(text, "c.csv", "auto", c, CleaningOptions{});
  EXPECT_EQ(log.report.heading, "course");
  for (const LogSample& q : log.Samples()) EXPECT_NEAR(q.yaw_rad, kPi / 6, 1e-4) << q.t_s;
  // with heading: pose the yaw column is required, and named.
  EXPECT_THROW(ImportLog(text, "c.csv", "auto", CaptureParams{}, CleaningOptions{}), InputError);
}

}  // namespace
}  // namespace tacksim
