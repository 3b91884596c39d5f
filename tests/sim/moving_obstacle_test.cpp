// obstacles that move: kinematic Bullet bodies on their paths, struck as the standing ones are,
// measured against where they are, logged, and refused where they could not go.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "policy/moving.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"
#include "sim/pool_view.h"
#include "sim/scene_io.h"
#include "base/angles.h"

namespace tacksim {
namespace {

using ::testing::HasSubstr;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

// the testbed with a buoy crossing the boat's place from the right at 0.6 m/s, 0.35 m ahead of
// the start: the boat, head to wind and drifting, is struck about 2 s in. Standing where it
// starts, 1.5 m off, the buoy is never touched.
Scene Crossing(const std::string& kind) {
  return LoadSceneFromString(
      "extends: testbed.yaml\n"
      "obstacles:\n"
      "  - shape: cylinder\n"
      "    center_m: [3.3, 1.15]\n"
      "    radius_m: 0.15\n"
      "    motion: {kind: " + kind + ", speed_mps: 0.6, waypoints_m: [0.5, 1.15], repeat: once}\n",
      "crossing.yaml", kScenes);
}

Episode Hold(const Scene& s) { return Episode(s, 0, std::make_unique<HoldHeading>(0.5 * kPi)); }

TEST(MovingObstacleTest, AnObstacleThatMovesStrikesABoatAStandingOneMisses) {
  Episode moving = Hold(Crossing("path"));
  EXPECT_EQ(moving.Run(), Outcome::kCollision);
  EXPECT_GT(moving.time_s(), 1.0);
  EXPECT_LT(moving.time_s(), 3.5);
  // struck where the buoy is then, not where it started
  const ObstaclePose at = moving.obstacle(0);
  EXPECT_LT(at.center.x(), 2.3);
  EXPECT_NEAR(at.velocity.x(), -0.6, 1e-12);
  Episode standing = Hold(Crossing("none"));
  EXPECT_NE(standing.Run(), Outcome::kCollision);
  EXPECT_GT(standing.stats().min_clearance_m, 0.5);
}

TEST(MovingObstacleTest, ClearanceIsMeasuredAgainstTheMovingShapeAndTheTrajectoryLogsWhereItIs) {
  const Scene s = Crossing("path");
  Episode e = Hold(s);
  e.Run();
  const std::vector<TrajectoryRow>& rows = e.trajectory();
  const std::vector<double>& log = e.obstacle_log();
  ASSERT_EQ(log.size(), 4 * rows.size());
  const auto outline = HullOutline(s.boat.hull, MakeSceneModel(s)->mass.cog_hull);
  double lowest = kInf;
  for (size_t k = 0; k < rows.size(); ++k) {
    const TrajectoryRow& r = rows[k];
    const ObstaclePose p = ObstacleAt(s.obstacles[0], r.t);
    EXPECT_EQ(log[4 * k], p.center.x()) << "t=" << r.t;
    EXPECT_EQ(log[4 * k + 2], p.velocity.x()) << "t=" << r.t;
    const double c = Clearance({Footprint(PlacedAt(s.obstacles[0], r.t))}, outline, {r.x, r.y}, r.yaw);
    EXPECT_NEAR(r.clearance, c, 1e-12) << "t=" << r.t;
    lowest = std::min(lowest, c);
  }
  EXPECT_LT(lowest, 0.05);  // it came up to the hull
  // trajectory.csv: the obstacle's four columns after the others, one value each a row.
  std::istringstream csv(TrajectoryCsv(e));
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_THAT(header, HasSubstr(",cell_row,obstacle0_x,obstacle0_y,obstacle0_vx,obstacle0_vy"));
  EXPECT_THAT(first, ::testing::EndsWith(",3.3,1.15,-0.6,0"));
  // a scene whose obstacles stand still writes the columns it always wrote.
  Episode still = Hold(Crossing("none"));
  still.Run();
  EXPECT_EQ(TrajectoryCsv(still), TrajectoryCsv(still.trajectory()));
}

TEST(MovingObstacleTest, PicturesPlaceItWhereTheEpisodeAndItsTrajectoryHaveIt) {
  const Scene s = Crossing("path");
  const render::PoolView pool = MakePoolView(s, nullptr);
  ASSERT_EQ(pool.obstacles.size(), 1u);
  EXPECT_TRUE(pool.obstacles[0].moves);
  EXPECT_EQ(pool.obstacles[0].route_m, (std::vector<Eigen::Vector2d>{{3.3, 1.15}, {0.5, 1.15}}));
  EXPECT_FALSE(pool.obstacles[0].route_closed);  // once: it stops at the end
  Episode e = Hold(s);
  render::Trails live;
  AddToTrails(e, &live);
  for (int k = 0; k < 240 && !e.done(); ++k) {  // 1 s
    e.Step();
    AddToTrails(e, &live);
  }
  const render::BoatFrame now = FrameOf(e);
  ASSERT_EQ(now.obstacles_m.size(), 1u);
  EXPECT_EQ(now.obstacles_m[0], e.obstacle(0).center);
  EXPECT_EQ(live.obstacles[0].back(), e.obstacle(0).center);
  EXPECT_EQ(live.obstacles[0].size(), live.boat.size());
  EXPECT_NEAR(live.obstacles[0].back().x(), 3.3 - 0.6, 1e-9);  // 1 s at 0.6 m/s
  // read back from trajectory.csv: at a row, where the row has it; between rows, on its line.
  e.Run();
  const RecordedTrack track = RecordedTrackFromCsv(TrajectoryCsv(e), "trajectory.csv");
  const std::vector<TrajectoryRow>& rows = e.trajectory();
  ASSERT_GT(rows.size(), 10u);
  const double t_mid = 0.5 * (rows[4].t + rows[5].t);
  const render::BoatFrame at_row = FrameAt(track, rows[4].t, 0.0), between = FrameAt(track, t_mid, 0.0);
  ASSERT_EQ(at_row.obstacles_m.size(), 1u);
  EXPECT_NEAR(at_row.obstacles_m[0].x(), ObstacleAt(s.obstacles[0], rows[4].t).center.x(), 1e-9);
  EXPECT_NEAR(between.obstacles_m[0].x(), ObstacleAt(s.obstacles[0], t_mid).center.x(), 1e-9);
  EXPECT_NEAR(between.obstacles_m[0].y(), 1.15, 1e-12);
  const render::Trails whole = TrailsOf(track);
  ASSERT_EQ(whole.obstacles.size(), 1u);
  EXPECT_EQ(whole.obstacles[0].size(), rows.size());
  EXPECT_NEAR(whole.obstacles[0].back().x(), ObstacleAt(s.obstacles[0], rows.back().t).center.x(), 1e-9);
  // a standing scene's pictures carry no obstacle places or tracks
  Episode still = Hold(Crossing("none"));
  still.Step();
  EXPECT_TRUE(FrameOf(still).obstacles_m.empty());
  EXPECT_TRUE(TrailsOf(RecordedTrackFromCsv(TrajectoryCsv(still), "t.csv")).obstacles.empty());
  // a circle's route: a closed ring about its centre, the obstacle drawn where it starts on it
  const Scene ring = LoadSceneFromString(
      "extends: testbed.yaml\nobstacles:\n  - {shape: cylinder, center_m: [4.0, 5.0], radius_m: 0.2, "
      "motion: {kind: circle, radius_m: 1.5, phase_deg: 90}}\n",
      "ring.yaml", kScenes);
  const render::PoolView ring_pool = MakePoolView(ring, nullptr);
  const render::ObstacleView& o = ring_pool.obstacles[0];
  EXPECT_TRUE(o.route_closed);
  ASSERT_GE(o.route_m.size(), 36u);
  for (const Eigen::Vector2d& q : o.route_m) EXPECT_NEAR((q - Eigen::Vector2d(4.0, 5.0)).norm(), 1.5, 1e-12);
  EXPECT_NEAR(o.center_m.x(), 4.0, 1e-12);
  EXPECT_NEAR(o.center_m.y(), 6.5, 1e-12);
}

TEST(MovingObstacleTest, AStandingObstaclesSceneKeepsItsHashAndAMovingOneHasAnother) {
  const Scene plain = LoadScene(kScenes + "/testbed.yaml");
  EXPECT_EQ(SceneToJson(plain).find("\"motion\"") != std::string::npos, true);  // the key is shown
  EXPECT_NE(SceneSha256(Crossing("path")), SceneSha256(Crossing("none")));
}

TEST(MovingObstacleTest, PolicyModeMovingGivesTheGameTheAgentsTrackAsItsMotionHasIt) {
  // the crossing buoy, back and forth 4 → 6.5 → 1.5 m and back at 0.25 m/s: 15 m, a 60 s period
  const Scene s = LoadScene(kScenes + "/moving_obstacle.yaml", {ParseOverride("policy.mode=moving")});
  EXPECT_DOUBLE_EQ(MotionSpan(s.obstacles[0]), 60.0);
  const MazeSpec spec = MazeSpecFromScene(s);
  ASSERT_EQ(spec.movers.size(), 1u);
  EXPECT_TRUE(spec.obstacles.empty()) << "an agent is not a standing obstacle of the game";
  const MovingTrack& t = spec.movers[0];
  EXPECT_TRUE(t.periodic);
  EXPECT_NEAR(t.span_s(), 60.0, 1e-9);
  for (double at : {0.0, 7.3, 10.0, 29.95, 45.0, 59.9, 75.0}) {
    const ObstaclePose p = ObstacleAt(s.obstacles[0], at);
    EXPECT_NEAR(t.CentreAt(at).x, p.center.x(), 1e-9) << at;
    EXPECT_NEAR(t.CentreAt(at).y, p.center.y(), 1e-9) << at;
  }
  EXPECT_EQ(t.VelocityAt(12.0).x, ObstacleAt(s.obstacles[0], 12.0).velocity.x());
  // the same scene in mode c2f plans for the buoy standing where it starts, as before
  const MazeSpec c2f = MazeSpecFromScene(LoadScene(kScenes + "/moving_obstacle.yaml"));
  EXPECT_TRUE(c2f.movers.empty());
  ASSERT_EQ(c2f.obstacles.size(), 1u);
  EXPECT_EQ(c2f.Canonical().find("agent"), std::string::npos);
  // a path sailed once stops at its end; a circle repeats after its circumference
  Scene once = s;
  once.obstacles[0].motion.repeat = PathRepeat::kOnce;
  const MovingTrack o = MazeSpecFromScene(once).movers[0];
  EXPECT_FALSE(o.periodic);
  EXPECT_NEAR(o.span_s(), 30.0, 1e-9);
  EXPECT_NEAR(o.CentreAt(100.0).x, 1.5, 1e-12);
  Scene circle = s;
  circle.obstacles[0].motion.kind = MotionKind::kCircle;
  circle.obstacles[0].motion.radius_m = 1.0;
  EXPECT_NEAR(MazeSpecFromScene(circle).movers[0].span_s(), 2.0 * kPi / 0.25, 1e-9);
}

TEST(MovingObstacleTest, TheMovingTablesExecutorSeesTheAgentWhereItIsAndSailsOtherwiseThanTheStandingTable) {
  const Scene mv = LoadScene(kScenes + "/moving_obstacle.yaml",
                             {ParseOverride("policy.mode=moving"), ParseOverride("policy.episodes=20000")});
  const Scene c2f = LoadScene(kScenes + "/moving_obstacle.yaml");
  const auto moving = LoadOrTrainPolicy(mv, "");
  const auto standing = LoadOrTrainPolicy(c2f, "");
  ASSERT_EQ(moving->coarse.obstacles(), kObstacleStates);
  const auto sail = [](const Scene& s, const std::shared_ptr<const Policy>& p, uint64_t seed) {
    Episode e(s, seed, std::make_unique<PolicyExecutor>(p, s));
    e.Run();
    return TrajectoryCsv(e);
  };
  const std::string a = sail(mv, moving, 3);
  EXPECT_EQ(a, sail(mv, moving, 3)) << "deterministic";
  EXPECT_NE(a, sail(c2f, standing, 3));
  // with a table of mode moving the executor's state holds the agent's feature: near the agent
  // (within two cells) at some tick of the run, never without agents.
  int near = 0;
  {
    auto ex = std::make_unique<PolicyExecutor>(moving, mv);
    PolicyExecutor* x = ex.get();
    Episode e(mv, 3, std::move(ex));
    while (!e.done()) {
      e.Step();
      int dx, dy;
      if (x->started() && FeatureOffset(x->observed().obstacle, &dx, &dy)) ++near;
    }
  }
  EXPECT_GT(near, 0);
  auto ex = std::make_unique<PolicyExecutor>(standing, c2f);
  PolicyExecutor* x = ex.get();
  Episode e(c2f, 3, std::move(ex));
  while (!e.done()) {
    e.Step();
    EXPECT_EQ(x->observed().obstacle, 0);
  }
}

std::string ErrorOf(const std::string& motion, const std::string& shape = "cylinder") {
  try {
    LoadSceneFromString("extends: testbed.yaml\nobstacles:\n  - {shape: " + shape +
                            ", center_m: [4.0, 5.0], radius_m: 0.2, motion: " + motion + "}\n",
                        "t.yaml", kScenes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MovingObstacleTest, HostileGameTimesAndModesAreRefusedNamingTheKeyAndFileLine) {
  const auto error = [](const std::string& policy) {
    try {
      LoadSceneFromString("extends: moving_obstacle.yaml\npolicy:\n  " + policy + "\n", "t.yaml", kScenes);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  for (const char* bad : {"cell_time_s: 0", "cell_time_s: -2", "cell_time_s: .nan", "cell_time_s: 61",
                          "cell_time_s: fast"}) {
    EXPECT_THAT(error(bad), HasSubstr("t.yaml:3:")) << bad;
    EXPECT_THAT(error(bad), HasSubstr("policy.cell_time_s")) << bad;
  }
  for (const char* bad : {"cell_time_spread: 1", "cell_time_spread: -0.1", "cell_time_spread: .inf"})
    EXPECT_THAT(error(bad), HasSubstr("policy.cell_time_spread")) << bad;
  EXPECT_THAT(error("mode: agents"), HasSubstr("one of coarse, c2f, moving"));
  EXPECT_EQ(error("cell_time_s: 0.1"), "(no error)");
  EXPECT_EQ(error("cell_time_spread: 0.95"), "(no error)");
}

TEST(MovingObstacleTest, HostileMotionsAreRefusedNamingTheKey) {
  EXPECT_THAT(ErrorOf("{kind: path, speed_mps: -1, waypoints_m: [5, 5]}"), HasSubstr("obstacles[0].motion.speed_mps"));
  EXPECT_THAT(ErrorOf("{kind: path, speed_mps: .nan, waypoints_m: [5, 5]}"), HasSubstr("motion.speed_mps"));
  EXPECT_THAT(ErrorOf("{kind: path, speed_mps: 50, waypoints_m: [5, 5]}"), HasSubstr("motion.speed_mps"));
  EXPECT_THAT(ErrorOf("{kind: path, waypoints_m: [5]}"), HasSubstr("x, y pairs"));
  EXPECT_THAT(ErrorOf("{kind: path}"), HasSubstr("x, y pairs"));
  EXPECT_THAT(ErrorOf("{kind: path, waypoints_m: [5, 50]}"), HasSubstr("stay within the pool's walls"));
  EXPECT_THAT(ErrorOf("{kind: path, waypoints_m: [7.9, 5]}"), HasSubstr("motion.waypoints_m"));
  EXPECT_THAT(ErrorOf("{kind: path, waypoints_m: [5, .inf]}"), HasSubstr("motion.waypoints_m"));
  EXPECT_THAT(ErrorOf("{kind: circle, radius_m: 4.5}"), HasSubstr("motion.radius_m"));
  EXPECT_THAT(ErrorOf("{kind: circle, radius_m: 0}"), HasSubstr("motion.radius_m"));
  EXPECT_THAT(ErrorOf("{kind: orbit}"), HasSubstr("motion.kind"));
  EXPECT_THAT(ErrorOf("{kind: path, waypoints_m: [5, 5], repeat: forever}"), HasSubstr("motion.repeat"));
  EXPECT_THAT(ErrorOf("{kind: path, waypoints_m: [5, 5], speed: 1}"), HasSubstr("motion.speed"));
  // a circle that would begin on the boat's start: where it is at t = 0 is checked, not its centre
  try {
    LoadSceneFromString(
        "extends: testbed.yaml\nobstacles:\n  - {shape: cylinder, center_m: [1.8, 1.8], radius_m: 0.2, "
        "motion: {kind: circle, radius_m: 1.0, phase_deg: -90}}\n",
        "t.yaml", kScenes);
    ADD_FAILURE() << "a circle through the start was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("start.position_m"));
  }
}

}  // namespace
}  // namespace tacksim
