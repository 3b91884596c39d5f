// live/session: what a controller's requests do to the pool, without sockets. The commands of
// tacksim hold and tacksim run, sent one step at a time, sail their runs to the bit; servo
// commands come through the link's latency; the fail-safe and the blowers act as stated.

#include "live/session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "base/angles.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim::live {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes/";

SessionOptions Options(const std::string& scene, std::vector<SceneOverride> sets = {}) {
  SessionOptions o;
  o.load = [path = kScenes + scene, sets](const std::vector<SceneOverride>& more) {
    std::vector<SceneOverride> all = sets;
    all.insert(all.end(), more.begin(), more.end());
    return LoadScene(path, all);
  };
  o.version = "test";
  o.mode = "lockstep";
  return o;
}

Request ResetTo(uint64_t seed, std::vector<SceneOverride> overrides = {},
                Control c = Control::kHeading) {
  Request r;
  r.type = Request::Type::kReset;
  r.seed = seed;
  r.overrides = std::move(overrides);
  r.control = c;
  return r;
}

BoatCommand Heading(double rad) {
  BoatCommand c;
  c.kind = BoatCommand::Kind::kHeading;
  c.heading_rad = rad;
  return c;
}

BoatCommand Servos(double rudder, double sheet) {
  BoatCommand c;
  c.kind = BoatCommand::Kind::kServos;
  c.rudder_rad = rudder;
  c.sheet_rad = sheet;
  return c;
}

void ExpectSameState(const Episode& a, const Episode& b) {
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.outcome(), b.outcome());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.state().p_world[i], b.state().p_world[i]) << i;
  EXPECT_EQ(a.state().roll_rad, b.state().roll_rad);
  EXPECT_EQ(a.state().pitch_rad, b.state().pitch_rad);
  EXPECT_EQ(a.state().yaw_rad, b.state().yaw_rad);
}

TEST(SessionTest, HeadingSetPointsStepByStepSailTacksimHoldsRunToTheBit) {
  // tacksim hold --heading-deg 45 --duration-s 60: the start on the heading, the timeout at 60 s.
  Session s(Options("testbed.yaml"));
  s.Reset(ResetTo(0, {{"start.heading_deg", "45"}, {"episode.timeout_s", "60"}}));
  const long steps = s.StepsOf(0.025);
  EXPECT_EQ(steps, 6);
  while (!s.episode().done()) {
    s.Command(Heading(45 * kDegToRad), 0.0);
    s.Step(steps);
  }
  Scene scene = LoadScene(kScenes + "testbed.yaml");
  scene.episode.timeout_s = 60;
  scene.start.heading_rad = 45 * kDegToRad;
  Episode hold(scene, 0, std::make_unique<HoldHeading>(45 * kDegToRad));
  hold.Run();
  ExpectSameState(s.episode(), hold);
  EXPECT_EQ(s.episode().trajectory().size(), hold.trajectory().size());
}

TEST(SessionTest, AFrameShowsAMovingObstacleWhereItWasWhenTheSampleWasTaken) {
  Session s(Options("moving_obstacle.yaml"));
  s.Reset(ResetTo(0));
  const Scene scene = LoadScene(kScenes + "moving_obstacle.yaml");
  for (int k = 0; k < 5; ++k) {
    s.Command(Heading(0.8), 0.0);
    s.Step(s.StepsOf(1.0));
    const nlohmann::ordered_json f = s.Frame();
    const nlohmann::ordered_json& obstacle = f["bodies"][1];
    ASSERT_EQ(obstacle["name"], "obstacle");
    const Eigen::Vector2d at = ObstacleAt(scene.obstacles[0], f["t"].get<double>()).center;
    EXPECT_EQ(obstacle["x"].get<double>(), at.x()) << "t=" << f["t"];
    EXPECT_EQ(obstacle["y"].get<double>(), at.y());
    EXPECT_GT(at.x(), 4.0 + 0.2 * k);  // moving toward +x at 0.25 m/s
  }
}

TEST(SessionTest, MazeMovesChosenOutsideSailTacksimRunsRunToTheBit) {
  const Scene scene = LoadScene(kScenes + "scenario3_c2f.yaml");
  const std::shared_ptr<const Policy> policy = LoadOrTrainPolicy(scene, "");
  for (const uint64_t seed : {0u, 3u}) {
    Session s(Options("scenario3_c2f.yaml"));
    s.Reset(ResetTo(seed, {}, Control::kMaze));
    int moves = 0;
    nlohmann::ordered_json st = s.State();
    while (!s.episode().done()) {
      const auto& m = st["maze"];
      tacksim::State state;
      state.fine = m["fine"].get<bool>();
      state.cell = {m["col"].get<int>(), m["row"].get<int>()};
      state.counter = m["counter"].get<int>();
      BoatCommand c;
      c.kind = BoatCommand::Kind::kMove;
      c.move = policy->Greedy(state);
      s.Command(c, 0.0);
      s.StepToDecision();
      st = s.State();
      ++moves;
    }
    Episode run(scene, seed, std::make_unique<PolicyExecutor>(policy, scene));
    run.Run();
    ExpectSameState(s.episode(), run);
    EXPECT_GT(moves, 5);
  }
}

TEST(SessionTest, ServoCommandsReachTheServosAfterTheLinkLatency) {
  Session s(Options("testbed.yaml"));
  const double latency = s.episode().scene().control.latency_s;
  const double rate = s.episode().scene().physics.rate_hz;
  ASSERT_GT(latency, 0.0);
  s.Step(3);
  const double sent_at = s.episode().time_s();
  s.Command(Servos(0.3, 0.2), 0.0);
  // each step's control runs at the step's start: the commands are due at the first step that
  // starts at or after sent_at + latency.
  while (s.episode().time_s() < sent_at + latency - 1e-9) {
    s.Step(1);
    EXPECT_NE(s.episode().rudder_servo().target(), 0.3) << "t=" << s.episode().time_s();
  }
  s.Step(1);
  EXPECT_EQ(s.episode().rudder_servo().target(), 0.3);
  EXPECT_EQ(s.episode().sheet_servo().target(), 0.2);
  // they hold there (the PID's commands are overruled) until a heading comes through the link.
  s.Step(static_cast<long>(rate));
  EXPECT_EQ(s.episode().rudder_servo().target(), 0.3);
  s.Command(Heading(kPi / 2), 0.0);
  s.Step(static_cast<long>(std::ceil(latency * rate)) + 30);
  EXPECT_NE(s.episode().rudder_servo().target(), 0.3);
}

TEST(SessionTest, TheFailSafeActsAtOnceAndTheNextCommandEndsIt) {
  Session s(Options("testbed.yaml"));
  s.Command(Servos(0.3, 0.2), 0.0);
  s.Step(60);
  s.set_failsafe({0.0, true});
  s.FailSafeNow(1.0);
  s.Step(1);
  EXPECT_EQ(s.episode().rudder_servo().target(), 0.0);
  EXPECT_EQ(s.episode().sheet_servo().target(), s.episode().scene().control.trim.sheet_max_rad);
  EXPECT_TRUE(s.failing_safe());
  s.Command(Servos(-0.2, 0.1), 2.0);
  EXPECT_FALSE(s.failing_safe());
  const nlohmann::ordered_json st = s.State();
  ASSERT_EQ(st["events"].size(), 2u);
  EXPECT_EQ(st["events"][0]["event"], "failsafe");
  EXPECT_EQ(st["events"][1]["event"], "resumed");
  EXPECT_TRUE(s.State()["events"].empty());  // each event is reported once
}

TEST(SessionTest, BlowersSwitchedOffLeaveNoWindAndTheirOwnSpeedChangesNothing) {
  Session a(Options("testbed.yaml")), b(Options("testbed.yaml"));
  const int n = static_cast<int>(a.episode().scene().wind.blowers.size());
  ASSERT_GT(n, 0);
  // each blower set to the speed it has: the same bits as never touched.
  for (int i = 0; i < n; ++i)
    a.Blower({i, 1, a.episode().scene().wind.blowers[static_cast<size_t>(i)].speed_mps}, 0.0);
  a.Step(480);
  b.Step(480);
  ExpectSameState(a.episode(), b.episode());
  // all off: the air stands still (the scene has no ambient wind).
  ASSERT_EQ(a.episode().scene().wind.ambient_mps.norm(), 0.0);
  for (int i = 0; i < n; ++i) a.Blower({i, 0, -1.0}, 0.0);
  a.Step(1);
  EXPECT_EQ(a.episode().wind_at_sail().norm(), 0.0);
  // on again at a higher speed: more wind at the sail than the scene's.
  for (int i = 0; i < n; ++i) a.Blower({i, 1, 5.0}, 0.0);
  a.Step(1);
  b.Step(1);
  EXPECT_GT(a.episode().wind_at_sail().norm(), 1.5 * b.episode().wind_at_sail().norm());
  EXPECT_THAT(
      [&] {
        try {
          a.Blower({n, 1, -1.0}, 0.0);
        } catch (const ProtocolError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("index: " + std::to_string(n) + ": the scene has " + std::to_string(n) +
                " blowers"));
}

TEST(SessionTest, ADurationOfNoWholeStepsAndAWrongCommandKindAreRefused) {
  Session s(Options("testbed.yaml"));
  EXPECT_THROW(s.StepsOf(0.001), ProtocolError);
  EXPECT_THROW(s.StepsOf(0.0), ProtocolError);
  EXPECT_EQ(s.StepsOf(1.0), 240);
  BoatCommand move;
  move.kind = BoatCommand::Kind::kMove;
  EXPECT_THROW(s.Command(move, 0.0), ProtocolError);
  s.Reset(ResetTo(1, {}, Control::kMaze));
  EXPECT_THROW(s.Command(Heading(1.0), 0.0), ProtocolError);
  EXPECT_EQ(s.commands_received(), 0);
}

TEST(SessionTest, ABadOverrideOrTableLeavesThePresentEpisodeGoing) {
  SessionOptions o = Options("testbed.yaml");
  o.policy_file =
      (fs::temp_directory_path() / ("no_table_" + std::to_string(::getpid()) + ".yaml")).string();
  Session s(o);
  s.Step(24);
  EXPECT_THROW(s.Reset(ResetTo(1, {{"pool.width_m", "-3"}})), InputError);
  EXPECT_THROW(s.Reset(ResetTo(1, {}, Control::kMaze)), InputError);  // the table cannot be read
  EXPECT_EQ(s.episode().steps(), 24);
  EXPECT_EQ(s.episode_index(), 0);
  EXPECT_EQ(s.control(), Control::kHeading);
  s.Command(Heading(1.0), 0.0);  // still heading control, stepping on
  s.Step(1);
  EXPECT_EQ(s.episode().steps(), 25);
}

TEST(SessionTest, TheOutcomeIsOneEventAndEachEpisodeWritesItsFiles) {
  const fs::path out = fs::temp_directory_path() / ("live_session_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  {
    SessionOptions o = Options("testbed.yaml");
    o.out_dir = out.string();
    Session s(o);
    s.Reset(ResetTo(0, {{"start.heading_deg", "45"}}));  // episode 0 never stepped: no files
    s.Command(Heading(45 * kDegToRad), 0.5);
    s.Step(240 * 60);
    const nlohmann::ordered_json st = s.State();
    ASSERT_EQ(st["events"].size(), 1u);
    EXPECT_EQ(st["events"][0]["event"], "wall");
    EXPECT_EQ(st["events"][0]["t"], s.episode().time_s());
    EXPECT_TRUE(st["done"].get<bool>());
    s.Reset(ResetTo(2));
  }  // the session ends: episode 2 never stepped, so it has no files
  EXPECT_FALSE(fs::exists(out / "episode-000"));
  EXPECT_FALSE(fs::exists(out / "episode-002"));
  ASSERT_TRUE(fs::exists(out / "episode-001" / "trajectory.csv"));
  std::ifstream summary(out / "episode-001" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(summary);
  EXPECT_EQ(j["outcome"], "wall");
  EXPECT_EQ(j["commands_received"], 1);
  std::ifstream commands(out / "episode-001" / "commands.csv");
  std::string header, row;
  std::getline(commands, header);
  std::getline(commands, row);
  EXPECT_EQ(header, "wall_s,t,command,a,b");
  EXPECT_THAT(row, HasSubstr("0.5,0,heading,0.7853981633974483"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace tacksim::live
