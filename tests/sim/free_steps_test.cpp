// free steps (sim/episode.cpp, World): while the boat is out of reach of every wall and obstacle a
// step leaves out Bullet's collision pass and contact solver. The claim is that it gives Bullet's
// bits: here every step of runs that strike an obstacle, hit a wall and rub along walls into a
// corner is compared, bit for bit, with the same run stepped by Bullet alone.

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes/";

bool SameBits(const BoatState& a, const BoatState& b) {
  return std::memcmp(a.p_world.data(), b.p_world.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.v_world.data(), b.v_world.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.w_world.data(), b.w_world.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.R_world_body.data(), b.R_world_body.data(), 9 * sizeof(double)) == 0;
}

// steps the two episodes side by side; returns the first step whose state differs, or -1.
long FirstDifference(Episode* free, Episode* bullet_only) {
  bullet_only->set_free_steps(false);
  while (!free->done() || !bullet_only->done()) {
    if (free->done() != bullet_only->done()) return free->steps();
    free->Step();
    bullet_only->Step();
    if (!SameBits(free->state(), bullet_only->state())) return free->steps();
  }
  return free->outcome() == bullet_only->outcome() && free->steps() == bullet_only->steps() ? -1 : free->steps();
}

struct Scenario3 {
  Scene scene = LoadScene(kScenes + "scenario3_c2f.yaml");
  std::shared_ptr<const SceneModel> model = MakeSceneModel(scene);
  std::shared_ptr<const Policy> policy = LoadOrTrainPolicy(scene, "");
  std::unique_ptr<Episode> Make(uint64_t seed) const {
    return std::make_unique<Episode>(model, seed, std::make_unique<PolicyExecutor>(policy, scene));
  }
};

TEST(FreeStepsTest, ClosedLoopRunsToTheGoalAnObstacleAndAWallGiveBulletsBits) {
  const Scenario3 s;
  // seeds of the shipped scene's 1,000-seed batch that end at the goal, on the obstacle and at a wall.
  for (const auto& [seed, outcome] : {std::pair<uint64_t, Outcome>{0, Outcome::kGoal},
                                      {420, Outcome::kCollision},
                                      {326, Outcome::kWall}}) {
    auto free = s.Make(seed), bullet_only = s.Make(seed);
    EXPECT_EQ(FirstDifference(free.get(), bullet_only.get()), -1) << "seed " << seed;
    EXPECT_EQ(free->outcome(), outcome) << "seed " << seed << ": " << OutcomeName(free->outcome());
    // most of a run is far from everything: the shortcut is taken, and not in the last steps.
    EXPECT_GT(free->free_steps_taken(), free->steps() / 2) << "seed " << seed;
    EXPECT_EQ(bullet_only->free_steps_taken(), 0);
  }
}

TEST(FreeStepsTest, RubbingAlongTheWallsIntoACornerGivesBulletsBits) {
  // run to the timeout: the boat sails into the right-hand wall and goes on pressing along it,
  // in and out of contact, and on into the corner where two walls touch it at once.
  Scene scene = LoadScene(kScenes + "testbed.yaml");
  scene.episode.timeout_s = 60.0;
  for (const double heading_deg : {0.0, 45.0, -45.0}) {
    // the last from near the bottom right-hand corner, straight into it.
    if (heading_deg < 0.0) scene.start.position_m = Eigen::Vector2d(7.3, 0.7);
    Episode free(scene, 3, std::make_unique<HoldHeading>(heading_deg * kDegToRad));
    Episode bullet_only(scene, 3, std::make_unique<HoldHeading>(heading_deg * kDegToRad));
    free.set_run_to_timeout(true);
    bullet_only.set_run_to_timeout(true);
    EXPECT_EQ(FirstDifference(&free, &bullet_only), -1) << heading_deg << " deg";
    EXPECT_FALSE(free.contacts().empty()) << heading_deg << " deg";
    if (heading_deg < 0.0) {  // ends pressed into the corner, within a hull length of both walls
      EXPECT_GT(free.state().p_world.x(), scene.pool.width_m - 0.3);
      EXPECT_LT(free.state().p_world.y(), 0.3);
    }
    EXPECT_GT(free.free_steps_taken(), 0);
    EXPECT_LT(free.free_steps_taken(), free.steps()) << "steps near the walls go through Bullet's collision pass";
  }
}

TEST(FreeStepsTest, NoFreeStepWhileAPartOfTheBoatIsWithinReachOfAWall) {
  // the boat starts a hull length from the wall: its first steps all need the collision pass.
  Scene scene = LoadScene(kScenes + "testbed.yaml");
  scene.start.position_m.x() = 0.3;
  scene.episode.timeout_s = 0.5;
  Episode e(scene, 0, std::make_unique<HoldHeading>(scene.start.heading_rad));
  e.Run();
  EXPECT_EQ(e.free_steps_taken(), 0);
  // in the open the boat is out of reach of everything from the first step.
  Scene open = LoadScene(kScenes + "testbed.yaml", {ParseOverride("pool.walls=false")});
  open.obstacles.clear();
  open.episode.timeout_s = 0.5;
  Episode o(open, 0, std::make_unique<HoldHeading>(open.start.heading_rad));
  o.Run();
  EXPECT_EQ(o.free_steps_taken(), o.steps());
}

}  // namespace
}  // namespace tacksim
