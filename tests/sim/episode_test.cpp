#include "sim/episode.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "sim/output.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

using ::testing::HasSubstr;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

Scene Testbed(const std::vector<std::string>& sets = {}) {
  std::vector<SceneOverride> o;
  for (const std::string& s : sets) o.push_back(ParseOverride(s));
  return LoadScene(kScenes + "/testbed.yaml", o);
}

// calm water, no wind, no noise: only gravity and the water act.
Scene Calm() {
  Scene s = Testbed({"wind.gusts.enabled=false", "sensors.mocap.noise_m=0", "sensors.mocap.yaw_noise_deg=0"});
  s.wind.blowers.clear();
  s.start.speed_mps = 0.0;
  return s;
}

std::unique_ptr<Guidance> Hold(double heading_rad) { return std::make_unique<HoldHeading>(heading_rad); }

// FNV-1a over the bits of the final state, printed when determinism breaks.
uint64_t StateHash(const Episode& e) {
  uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](double d) {
    uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    for (int i = 0; i < 8; ++i) h = (h ^ ((bits >> (8 * i)) & 0xff)) * 1099511628211ULL;
  };
  const BoatState& s = e.state();
  for (int i = 0; i < 3; ++i) mix(s.p_world[i]), mix(s.v_world[i]), mix(s.w_world[i]);
  for (int i = 0; i < 9; ++i) mix(s.R_world_body(i / 3, i % 3));
  return h;
}

TEST(EpisodeTest, ReplayedActuatorsStartWhereTheSourcePutsThemThroughTheirLinkage) {
  Scene s = Calm();
  s.control.rudder.gain = 0.5;
  s.control.sail.gain = 0.8;
  s.control.sail.offset_rad = -0.1;
  Episode e(s, 0, Hold(0.0));
  EXPECT_NEAR(e.rudder_rad(), 0.0, 1e-15);
  // a replay starts mid-run: the servos are already where the log's commands have them.
  e.set_actuator_source([](double, double* rudder, double* sheet) {
    *rudder = 0.6;
    *sheet = 1.0;
    return true;
  });
  EXPECT_NEAR(e.rudder_rad(), 0.3, 1e-15);
  const size_t rows = e.trajectory().size();
  while (e.trajectory().size() == rows) e.Step();
  EXPECT_NEAR(e.rudder_rad(), 0.3, 1e-15);
  EXPECT_NEAR(e.trajectory().back().sheet, 0.7, 1e-12);
}

TEST(EpisodeTest, AddedMassDividesTheSurgeSwayAndYawAccelerationsByOneAndItsFraction) {
  // no wind, under way, turning: hull and fins decelerate the boat. Upright and level, the water's
  // weight and buoyancy have no horizontal part nor yaw moment, so the first step's changes of
  // the horizontal velocity along the body's axes and of the yaw rate are the rigid body's times
  // m/(m + m_a) and I/(I + I_a) exactly (as far as one step's rounding goes).
  const auto first_step = [](double surge, double sway, double yaw) {
    Scene s = LoadScene(kScenes + "/open_water.yaml", {{"wind.ambient_mps[1]", "0"}});
    s.start.speed_mps = 0.5;
    s.start.sway_mps = 0.1;
    s.start.yaw_rate_rps = 0.3;
    s.boat.added_mass_surge = surge;
    s.boat.added_mass_sway = sway;
    s.boat.added_inertia_yaw = yaw;
    Episode e(s, 0, std::make_unique<HoldHeading>(s.start.heading_rad));
    const BoatState before = e.state();
    e.Step();
    const BoatState& after = e.state();
    const Eigen::Vector3d dv = before.R_world_body.transpose() * (after.v_world - before.v_world);
    return Eigen::Vector3d(dv.x(), dv.y(), after.w_world.z() - before.w_world.z());
  };
  const Eigen::Vector3d rigid = first_step(0.0, 0.0, 0.0), added = first_step(0.25, 1.0, 0.5);
  ASSERT_GT(std::abs(rigid.x()), 1e-5);
  ASSERT_GT(std::abs(rigid.y()), 1e-5);
  ASSERT_GT(std::abs(rigid.z()), 1e-5);
  constexpr double kRel = 1e-6;  // one step's rounding, relative
  EXPECT_NEAR(added.x() / rigid.x(), 1.0 / 1.25, kRel);
  EXPECT_NEAR(added.y() / rigid.y(), 1.0 / 2.0, kRel);
  EXPECT_NEAR(added.z() / rigid.z(), 1.0 / 1.5, kRel);
}

TEST(EpisodeTest, FloatsAtTheDraftArchimedesGivesAndRightsItself) {
  Scene s = Calm();
  s.start.heave_m = 0.02;              // dropped from 2 cm above equilibrium
  s.start.heel_rad = 25.0 * kDegToRad;  // and heeled 25°
  s.episode.timeout_s = 15.0;
  Episode e(s, 0, Hold(s.start.heading_rad));
  e.Run();
  // upright draft from Archimedes on the continuous planform: (m/ρ − V_appendages)/((2/3)·L·B).
  const BoatParams& b = s.boat;
  const double draft = (e.mass().mass_kg / s.physics.water_density_kgm3 - b.appendage_volume_m3) /
                       b.hull.WaterplaneArea();
  EXPECT_NEAR(e.Draft(), draft, 0.02 * draft);  // the 2%
  EXPECT_LT(std::abs(e.state().roll_rad), 0.5 * kDegToRad);
  // the horizontal drift left by the heel decays only quadratically (cross-flow drag).
  EXPECT_LT(e.state().v_world.norm(), 0.02);
  // and at rest the buoyancy carries the weight.
  const Wrench& hydro = e.forces()[kHydrostatics];
  EXPECT_STREQ(ForceBreakdown::kNames[kHydrostatics], "hydrostatics");
  EXPECT_NEAR((e.state().R_world_body * hydro.force).z(), e.mass().mass_kg * s.physics.gravity_mps2, 1e-2);
}

TEST(EpisodeTest, SameSeedGivesIdenticalBitsAndOtherSeedsDiffer) {
  Scene s = Testbed();
  s.episode.timeout_s = 20.0;
  const auto run = [&](uint64_t seed) {
    Episode e(s, seed, Hold(45.0 * kDegToRad));
    e.Run();
    return std::make_pair(StateHash(e), TrajectoryCsv(e.trajectory()));
  };
  const auto a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a.first, b.first) << "state hash " << std::hex << a.first << " != " << b.first;
  EXPECT_TRUE(a.second == b.second) << "trajectory.csv differs between identical runs";
  EXPECT_NE(a.first, c.first);
  EXPECT_NE(a.second, c.second);
}

TEST(EpisodeTest, HalvingTheTimestepMovesTheBoatLessThan5cmIn20s) {
  Scene s = LoadScene(kScenes + "/open_water.yaml",
                      {ParseOverride("sensors.mocap.noise_m=0"), ParseOverride("sensors.mocap.yaw_noise_deg=0")});
  s.episode.timeout_s = 20.0;
  s.start.heading_rad = 0.0;  // a beam reach: the boat covers ground fast
  const auto end = [&](double rate_hz) {
    Scene t = s;
    t.physics.rate_hz = rate_hz;
    Episode e(t, 0, Hold(0.0));
    e.Run();
    return e.state().p_world;
  };
  const Eigen::Vector3d p240 = end(240.0), p480 = end(480.0);
  EXPECT_GT((p240 - Eigen::Vector3d(100, 100, 0)).head<2>().norm(), 5.0);  // it did sail
  EXPECT_LT((p240 - p480).head<2>().norm(), 0.05);
}

TEST(EpisodeTest, HoldsFortyFiveDegreesOffTheWindInTheTestbed) {
  for (uint64_t seed : {0, 1, 2}) {
    Scene s = Testbed();
    s.episode.timeout_s = 15.0;  // before the close-hauled board reaches the side wall
    s.start.heading_rad = 45.0 * kDegToRad;
    Episode e(s, seed, Hold(45.0 * kDegToRad));
    e.Run();
    EXPECT_EQ(e.outcome(), Outcome::kTimeout) << seed;
    EXPECT_LT(e.stats().HeadingRms(), 5.0 * kDegToRad) << seed;
    EXPECT_GT(e.stats().path_length_m, 2.0) << seed;  // sailing, not drifting
  }
}

/// Close-hauled on starboard, then at t = 10 s the set heading goes through the wind to port.
class TackAtTen : public Guidance {
 public:
  GuidanceCommand Update(const SensedPose&, double t_s) override {
    GuidanceCommand c;
    c.heading_rad = (t_s < 10.0 ? 45.0 : 135.0) * kDegToRad;
    return c;
  }
};

// the testbed without its obstacle, the boat released close-hauled from (1.5, 1) m: room to tack.
Scene TackScene(double timeout_s) {
  Scene s = Testbed();
  s.obstacles.clear();
  s.start.position_m = Eigen::Vector2d(1.5, 1.0);
  s.episode.timeout_s = timeout_s;
  return s;
}

TEST(EpisodeTest, TheHelmTacksTheBoatWhereThePidAloneLeavesItInIrons) {
  // 20 s after the set heading went through the wind, count the seeds whose boat is through it
  // (on port tack, its bow port of the wind's axis).
  const auto through = [](bool helm) {
    Scene s = TackScene(30.0);
    s.control.tack.enabled = helm;
    int n = 0;
    for (uint64_t seed = 0; seed < 8; ++seed) {
      Episode e(s, seed, std::make_unique<TackAtTen>());
      e.Run();
      n += WrapAngle(e.state().yaw_rad - s.control.upwind_rad) > 0.0;
    }
    return n;
  };
  // the PID alone: the turn dies short of head to wind in almost every gust pattern.
  EXPECT_LE(through(false), 2);
  EXPECT_EQ(through(true), 8);
}

TEST(EpisodeTest, EasingTheSheetWhileBearingAwayLuffsTheSailAndSlowsTheTack) {
  // the trim law sheets for a 15° angle of attack; easing 15° beyond it leaves none, so the sail
  // luffs through the bear-away and the boat fills later on the new tack.
  const auto mean_fill_s = [](double ease_deg) {
    Scene s = TackScene(40.0);
    s.control.tack.ease_rad = ease_deg * kDegToRad;
    double sum = 0.0;
    for (uint64_t seed = 0; seed < 8; ++seed) {
      Episode e(s, seed, std::make_unique<TackAtTen>());
      e.Run();
      double filled = s.episode.timeout_s;  // out of the no-go zone on port, 0.3 m/s ahead
      for (const TrajectoryRow& row : e.trajectory()) {
        if (row.t > 10.0 && WrapAngle(row.yaw - s.control.upwind_rad) >= s.control.no_go_rad && row.u >= 0.3) {
          filled = row.t;
          break;
        }
      }
      sum += filled - 10.0;
    }
    return sum / 8.0;
  };
  const double eased = mean_fill_s(15.0), drawing = mean_fill_s(0.0);
  EXPECT_LT(drawing, 0.8 * eased) << "eased " << eased << " s, drawing " << drawing << " s";
}

TEST(EpisodeTest, WindOnTheBeamDrivesTheBoatAheadAndHeelsItToLeeward) {
  Scene s = LoadScene(kScenes + "/open_water.yaml");  // wind toward −y
  s.start.heading_rad = 0.0;                             // beam reach, wind from port
  s.episode.timeout_s = 10.0;
  Episode e(s, 0, Hold(0.0));
  e.Run();
  EXPECT_GT(e.state().v_body.x(), 0.5);
  EXPECT_GT(e.state().roll_rad, 2.0 * kDegToRad);  // roll about +x: port side up
  const Wrench& sail = e.forces()[kSail];
  EXPECT_GT(sail.force.x(), 0.0);
  EXPECT_LT(sail.force.y(), 0.0);  // pushed to starboard
}

TEST(EpisodeTest, HittingAWallEndsTheRunAsWall) {
  Scene s = Calm();
  s.obstacles.clear();
  s.start.position_m = Eigen::Vector2d(0.8, 3.0);
  s.start.heading_rad = kPi;  // toward x = 0
  s.start.speed_mps = 0.8;
  Episode e(s, 0, Hold(kPi));
  EXPECT_EQ(e.Run(), Outcome::kWall);
  EXPECT_LT(e.time_s(), 2.0);
  EXPECT_LT(e.state().p_world.x(), 0.4);
}

TEST(EpisodeTest, HittingTheObstacleEndsTheRunAsCollision) {
  Scene s = Calm();
  s.start.position_m = Eigen::Vector2d(4.0, 4.2);  // 0.6 m below the obstacle's centre
  s.start.heading_rad = 0.5 * kPi;
  s.start.speed_mps = 0.8;
  Episode e(s, 0, Hold(0.5 * kPi));
  EXPECT_EQ(e.Run(), Outcome::kCollision);
  EXPECT_LT(e.stats().min_clearance_m, 0.01);
  EXPECT_GT(e.stats().min_clearance_m, -0.05);  // contact is found on touching, not deep inside
}

TEST(EpisodeTest, ReachingTheGoalCircleEndsTheRunAsGoal) {
  Scene s = Calm();
  s.start.position_m = s.goal.position_m - Eigen::Vector2d(0.0, 0.5);
  s.start.heading_rad = 0.5 * kPi;
  s.start.speed_mps = 0.8;
  Episode e(s, 0, Hold(0.5 * kPi));
  EXPECT_EQ(e.Run(), Outcome::kGoal);
}

TEST(EpisodeTest, NoWindTimesOut) {
  Scene s = Calm();
  s.episode.timeout_s = 3.0;
  Episode e(s, 0, Hold(s.start.heading_rad));
  EXPECT_EQ(e.Run(), Outcome::kTimeout);
  EXPECT_NEAR(e.time_s(), 3.0, 1e-9);
  EXPECT_EQ(e.steps(), 720);
  EXPECT_LT(e.stats().path_length_m, 1e-3);
}

TEST(EpisodeTest, GustsAreExactOrnsteinUhlenbeckStepsAtTheirRateHeldInBetween) {
  Scene s = Calm();
  s.wind.gusts.enabled = true;
  s.episode.timeout_s = 600.0;
  const GustParams& g = s.wind.gusts;
  const int every = s.StepsPer(g.update_hz);
  ASSERT_EQ(every, 10);  // 24 Hz of the 240 Hz steps
  Episode e(s, 3, Hold(s.start.heading_rad));
  std::vector<double> speed, direction;  // one sample per update
  double last = e.gusts().speed_mps;
  while (!e.done()) {
    const long n = e.steps();
    e.Step();
    const double now = e.gusts().speed_mps;
    if (n % every == 0) {
      speed.push_back(now);
      direction.push_back(e.gusts().direction_rad);
    } else {
      ASSERT_EQ(now, last) << "changed between updates, step " << n;
    }
    last = now;
  }
  ASSERT_EQ(speed.size(), 600u * 24u);
  // stationary variance σ² and one-update correlation e^(−Δ/τ), Δ = 1/24 s: 300 and 200
  // correlation times give the variances to about ±10%.
  const auto moments = [](const std::vector<double>& x, double* var, double* rho) {
    double m = 0.0;
    for (double v : x) m += v;
    m /= x.size();
    double c0 = 0.0, c1 = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
      c0 += (x[i] - m) * (x[i] - m);
      if (i > 0) c1 += (x[i] - m) * (x[i - 1] - m);
    }
    *var = c0 / x.size();
    *rho = c1 / c0;
  };
  double var, rho;
  moments(speed, &var, &rho);
  EXPECT_NEAR(std::sqrt(var) / g.speed_sigma_mps, 1.0, 0.15);
  EXPECT_NEAR(rho, std::exp(-1.0 / (g.update_hz * g.speed_tau_s)), 0.005);
  moments(direction, &var, &rho);
  EXPECT_NEAR(std::sqrt(var) / g.direction_sigma_rad, 1.0, 0.2);
  EXPECT_NEAR(rho, std::exp(-1.0 / (g.update_hz * g.direction_tau_s)), 0.005);
}

TEST(EpisodeTest, RunawayStateEndsAsDivergedAndSaysWhy) {
  Scene s = Testbed({"physics.max_speed_mps=0.1"});
  Episode e(s, 0, Hold(s.start.heading_rad));
  EXPECT_EQ(e.Run(), Outcome::kDiverged);
  EXPECT_THAT(e.diverged_reason(), HasSubstr("exceeds physics.max_speed_mps at t="));
  EXPECT_EQ(std::string(OutcomeName(e.outcome())), "diverged");
}

TEST(EpisodeTest, LogsAtTheLogRateAndSensesThroughTheMotionCapture) {
  Scene s = Testbed();
  s.episode.timeout_s = 2.0;
  Episode e(s, 0, Hold(s.start.heading_rad));
  e.Run();
  // 40 rows a second plus the row at t = 0.
  ASSERT_EQ(e.trajectory().size(), 81u);
  EXPECT_NEAR(e.trajectory()[40].t, 1.0, 1e-12);
  // the motion-capture sample lags the truth by its latency and carries noise of its size.
  const TrajectoryRow& r = e.trajectory().back();
  EXPECT_LT(std::hypot(r.mocap_x - r.x, r.mocap_y - r.y), 0.05);
  EXPECT_TRUE(std::isinf(e.trajectory().front().mocap_x));  // nothing delivered yet at t = 0
}

}  // namespace
}  // namespace tacksim
