// determinism pinned as Box2D pins it: a golden hash of the final state of scenario 3, seed 0,
// and the same bits from a model shared between episodes as from each episode's own.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

// FNV-1a over the bits of the final pose, velocities and attitude, and the step count.
uint64_t FinalStateHash(const Episode& e) {
  uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](const void* p, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  const BoatState& s = e.state();
  mix(s.p_world.data(), 3 * sizeof(double));
  mix(s.v_world.data(), 3 * sizeof(double));
  mix(s.w_world.data(), 3 * sizeof(double));
  mix(s.R_world_body.data(), 9 * sizeof(double));
  const long steps = e.steps();
  mix(&steps, sizeof steps);
  return h;
}

std::string Hex(uint64_t h) {
  char b[32];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(h));
  return b;
}

Scene Scenario3() { return LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/scenario3_c2f.yaml"); }

uint64_t RunScenario3(const std::shared_ptr<const SceneModel>& model, const std::shared_ptr<const Policy>& policy,
                      uint64_t seed) {
  Episode e(model, seed, std::make_unique<PolicyExecutor>(policy, model->scene));
  e.set_logging(false);
  e.Run();
  return FinalStateHash(e);
}

// the pinned figure: a change to any physics, control, policy or training code that moves a bit
// of scenario 3's seed-0 run changes it. When such a change is meant, the new value is printed.
constexpr uint64_t kScenario3Seed0Hash = 0x778b4369896daba1ULL;

TEST(DeterminismTest, Scenario3Seed0EndsInThePinnedState) {
  const Scene s = Scenario3();
  const auto policy = LoadOrTrainPolicy(s, "");
  const uint64_t h = RunScenario3(MakeSceneModel(s), policy, 0);
  EXPECT_EQ(h, kScenario3Seed0Hash) << "final state hash " << Hex(h) << ", pinned " << Hex(kScenario3Seed0Hash);
}

TEST(DeterminismTest, ASharedModelGivesTheBitsOfAnEpisodesOwn) {
  const Scene s = Scenario3();
  const auto policy = LoadOrTrainPolicy(s, "");
  const auto shared = MakeSceneModel(s);
  for (const uint64_t seed : {1u, 2u}) {
    const uint64_t own = RunScenario3(MakeSceneModel(s), policy, seed);
    EXPECT_EQ(RunScenario3(shared, policy, seed), own) << "seed " << seed;
    EXPECT_EQ(RunScenario3(shared, policy, seed), own) << "seed " << seed << ", the model used again";
  }
}

// the same for a scene whose obstacle moves (a kinematic Bullet body, moved every step).
constexpr uint64_t kMovingObstacleSeed0Hash = 0x02382ff34206f4ddULL;

TEST(DeterminismTest, AMovingObstacleScenesSeed0EndsInThePinnedState) {
  const Scene s = LoadScene(std::string(TACKSIM_SOURCE_DIR) + "/scenes/moving_obstacle.yaml");
  ASSERT_TRUE(s.obstacles[0].moving());
  const auto policy = LoadOrTrainPolicy(s, "");
  const uint64_t h = RunScenario3(MakeSceneModel(s), policy, 0);
  EXPECT_EQ(h, kMovingObstacleSeed0Hash) << "final state hash " << Hex(h) << ", pinned " << Hex(kMovingObstacleSeed0Hash);
  EXPECT_EQ(RunScenario3(MakeSceneModel(s), policy, 0), h);
}

// Python's maze mode senses ahead of a control tick to see the executor's next state, and feeds
// the executor its moves through a chooser: neither may move a bit of the run.
TEST(DeterminismTest, SensingAheadAndAChooserLeaveTheRunAsItWas) {
  Scene s = Scenario3();
  s.control.lookahead_moves = 1;  // a chooser's look-ahead stops at the first move
  const auto policy = LoadOrTrainPolicy(s, "");
  const auto model = MakeSceneModel(s);
  const uint64_t plain = RunScenario3(model, policy, 4);
  auto chooser = [&](const State& st) { return policy->Greedy(st); };
  auto executor = std::make_unique<PolicyExecutor>(policy, s, chooser);
  const PolicyExecutor* ex = executor.get();
  Episode e(model, 4, std::move(executor));
  e.set_logging(false);
  int changes = 0;
  while (!e.done()) {
    bool tick = false;
    State next;
    if (e.ControlDue()) {
      e.SenseAhead();
      e.SenseAhead();  // idempotent
      if (e.sensed().valid) {
        tick = true;
        next = ex->NextState(e.sensed());
      }
    }
    const State before = ex->state();
    e.Step();
    if (tick) {
      EXPECT_TRUE(ex->state() == next) << "at t=" << e.time_s();
      changes += !(before == next);
    }
  }
  EXPECT_EQ(FinalStateHash(e), plain);
  EXPECT_GT(changes, 5);
}

}  // namespace
}  // namespace tacksim
