// several boats in one pool: a contact between two boats ends both runs as `collision` at the
// same step; a boat far from the others sails as it sails alone; the runs do not depend on the
// threads; the scene's boats are checked like its own boat.

#include "batch/fleet_runs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "base/error.h"
#include "batch/batch.h"
#include "batch/runs.h"
#include "batch/suite.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

using ::testing::HasSubstr;

const std::string kScenes = std::string(TACKSIM_SOURCE_DIR) + "/scenes";

// two boats on a beam reach toward each other across the pool at y = 3 m, 3 m apart.
Scene HeadOn(const std::string& second = "[5.5, 3.0]") {
  return LoadSceneFromString(
      "extends: testbed.yaml\n"
      "start: {position_m: [2.5, 3.0], heading_deg: 0}\n"
      "boats:\n"
      "  - start: {position_m: " + second + ", heading_deg: 180}\n"
      "    goal: {position_m: [4.0, 9.5]}\n"
      "    controller: hold_heading\n",
      "head_on.yaml", kScenes);
}

TEST(FleetTest, TwoBoatsThatMeetBothEndInCollisionAtTheSameStep) {
  const Scene s = HeadOn();
  const std::vector<FleetBoatResult> r = RunFleet(s, 3, {nullptr, nullptr});  // both hold their headings
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].outcome, Outcome::kCollision);
  EXPECT_EQ(r[1].outcome, Outcome::kCollision);
  EXPECT_EQ(r[0].steps, r[1].steps);
  EXPECT_EQ(r[0].struck_boat, 1);
  EXPECT_EQ(r[1].struck_boat, 0);
  EXPECT_LT(r[0].time_s, 20.0);
  EXPECT_LT(r[0].min_clearance_m, 0.01) << "the clearance counts the other boat's hull";
  // they meet where the gap between the bows closes: the two paths add up to the 3 m between the
  // starts less a hull's length (each bow is half a hull ahead of its centre), within the few
  // centimetres the boats sag off the line
  EXPECT_NEAR(r[0].path_length_m + r[1].path_length_m, 3.0 - s.boat.hull.length_m, 0.1);
  // the rule that makes it so when only one world sees the contact: EndAs ends a run that goes
  // on, and leaves one that has ended as it ended
  Episode e(s.AsBoat(1), 3, std::make_unique<HoldHeading>(kPi));
  e.Step();
  e.EndAs(Outcome::kCollision);
  EXPECT_EQ(e.outcome(), Outcome::kCollision);
  e.EndAs(Outcome::kGoal);
  EXPECT_EQ(e.outcome(), Outcome::kCollision);
  // alone, neither is struck then: each sails on past that step
  for (size_t i = 0; i < 2; ++i) {
    const std::vector<FleetBoatResult> alone = RunFleet(s.AsBoat(i), 3, {nullptr});
    ASSERT_EQ(alone.size(), 1u);
    EXPECT_GT(alone[0].steps, r[i].steps) << i;
    EXPECT_EQ(alone[0].struck_boat, -1);
  }
}

TEST(FleetTest, ABoatFarFromTheOthersSailsAsItSailsAloneAndTheRunsDoNotDependOnTheThreads) {
  // the second boat holds its heading in a corner, 5 m from the first boat's course
  const Scene s = HeadOn("[7.2, 1.0]");
  const auto policy = LoadOrTrainPolicy(s.AsBoat(0), "");
  const std::vector<FleetBoatResult> r = RunFleet(s, 5, {policy, nullptr});
  const RunRecord alone = RunPolicyEpisode(MakeSceneModel(s.AsBoat(0)), policy, 5, false);
  EXPECT_EQ(r[0].outcome, alone.outcome);
  EXPECT_EQ(r[0].time_s, alone.time_s);
  EXPECT_EQ(r[0].path_length_m, alone.path_length_m);
  EXPECT_EQ(r[1].struck_boat, -1);
  // the pool of two_boats.yaml over six seeds, on one thread and on two
  const Scene two = LoadScene(kScenes + "/two_boats.yaml");
  long last = 0;
  const auto one = RunFleetSeeds(two, 10, 6, 1, [&](long done) { EXPECT_EQ(done, ++last); });
  EXPECT_EQ(last, 6);
  // result k is seed 10 + k's pool
  const std::vector<FleetBoatResult> eleven = RunFleet(two, 11, FleetPolicies(two));
  for (size_t b = 0; b < 2; ++b) {
    EXPECT_EQ(one[1][b].steps, eleven[b].steps) << b;
    EXPECT_EQ(one[1][b].path_length_m, eleven[b].path_length_m) << b;
  }
  EXPECT_NE(one[0][0].path_length_m, one[1][0].path_length_m) << "seeds 10 and 11 sail differently";
  // kept trajectories change nothing of the runs, and are kept only when asked
  const std::vector<FleetBoatResult> kept = RunFleet(two, 11, FleetPolicies(two), {}, true);
  for (size_t b = 0; b < 2; ++b) {
    EXPECT_EQ(kept[b].steps, eleven[b].steps) << b;
    EXPECT_EQ(kept[b].path_length_m, eleven[b].path_length_m) << b;
    EXPECT_THAT(kept[b].trajectory_csv, HasSubstr("\n0,")) << b;
    EXPECT_TRUE(eleven[b].trajectory_csv.empty()) << b;
  }
  // RunFleetSeeds keeps them for the first seeds only
  const auto first_kept = RunFleetSeeds(two, FleetPolicies(two), 10, 2, 2, {}, {}, 1);
  EXPECT_FALSE(first_kept[0][1].trajectory_csv.empty());
  EXPECT_TRUE(first_kept[1][0].trajectory_csv.empty());
  EXPECT_EQ(first_kept[1][0].path_length_m, one[1][0].path_length_m);
  const std::string csv = FleetRunsCsv(one, 10);
  EXPECT_EQ(csv, FleetRunsCsv(RunFleetSeeds(two, 10, 6, 2), 10));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6 * 2);
  EXPECT_THAT(csv, HasSubstr("\n10,0,"));
  EXPECT_THAT(csv, HasSubstr("\n15,1,"));
  const std::string summary = FleetSummaryCsv(one);
  EXPECT_THAT(summary, HasSubstr("\n0,6,"));
  EXPECT_THAT(summary, HasSubstr("\n1,6,"));
}

// the wind at a sail in another's shadow is the wind it would have had, times Jensen's factor at
// its masthead; a sail casts a shadow of its force along its apparent wind.
TEST(FleetTest, ASailInAnothersShadowMeetsTheWindTimesJensensFactorAndCastsOneOfItsOwn) {
  Scene s = HeadOn();
  s.wind.gusts.enabled = false;
  const auto model = MakeSceneModel(s.AsBoat(0));
  SailWake shadow;  // a sail 1.5 m upwind of the boat, the air going past it toward −y
  shadow.p_world = {2.5, 4.5};
  shadow.apparent_mps = {-0.3, -2.0};
  shadow.thrust_coefficient = 0.9;
  shadow.radius_m = 0.25;
  BoatPlace other;
  other.p_world = {7.0, 9.0};  // its hull out of the way; only its shadow matters here
  other.wake = shadow;
  const auto first_step = [&](bool wake, bool place) {
    Scene one = s.AsBoat(0);
    one.fleet.wake.enabled = wake;
    auto e = std::make_unique<Episode>(one, 4, std::make_unique<HoldHeading>(0.0));
    e->AddOtherBoats(1);
    if (place) e->PlaceOtherBoats({other});
    e->Step();
    return e;
  };
  const auto in_shadow = first_step(true, true), without = first_step(false, true), unplaced = first_step(true, false);
  Episode fresh(s.AsBoat(0), 4, std::make_unique<HoldHeading>(0.0));
  const Eigen::Vector2d at = (fresh.state().p_world + fresh.state().R_world_body * model->r_masthead).head<2>();
  const double factor = WakeFactor({shadow}, s.fleet.wake.decay, at);
  ASSERT_LT(factor, 0.9) << "the boat is in the shadow";
  ASSERT_GT(factor, 0.0);
  EXPECT_NEAR((in_shadow->wind_at_sail() - factor * without->wind_at_sail()).norm(), 0.0, 1e-12);
  EXPECT_EQ(without->wind_at_sail(), unplaced->wind_at_sail()) << "switched off, no shadow";
  // a boat out of the water casts none
  other.in_water = false;
  EXPECT_EQ(first_step(true, true)->wind_at_sail(), unplaced->wind_at_sail());
  // the boat's own shadow after some sailing: along its apparent wind at the masthead, as strong
  // as its sail's force along that wind, as wide as the sail
  Episode e(s.AsBoat(0), 4, std::make_unique<HoldHeading>(0.0));
  e.AddOtherBoats(1);
  for (int i = 0; i < 480; ++i) e.Step();
  const SailWake& w = e.sail_wake();
  const Eigen::Vector2d apparent = e.wind_at_sail().head<2>() - e.state().v_world.head<2>();
  EXPECT_LT((w.apparent_mps - apparent).norm(), 0.05 * apparent.norm()) << "the masthead moves about as the hull";
  const Eigen::Vector3d f = e.state().R_world_body * e.forces()[kSail].force;
  const double q_area = 0.5 * s.physics.air_density_kgm3 * w.apparent_mps.squaredNorm() * s.boat.sail.area_m2;
  // (the force of the last step, turned by the pose it ended in: within a step's rotation)
  EXPECT_NEAR(w.thrust_coefficient, f.head<2>().dot(w.apparent_mps.normalized()) / q_area, 1e-3);
  EXPECT_GT(w.thrust_coefficient, 0.1);
  EXPECT_NEAR(w.radius_m, std::sqrt(s.boat.sail.area_m2 / kPi), 1e-15);
}

// two boats reaching across a uniform wind from +y, 1 m apart, the windward one 0.35 m ahead so
// that its shadow (trailing down its apparent wind, aft) falls on the leeward one: that one is
// slower with the wake on; the windward one is not in the leeward one's and sails the same bits
// either way.
TEST(FleetTest, TheLeewardBoatOfTwoReachingSideBySideIsSlowedByTheWindwardOnesShadowOnly) {
  const auto pool = [](bool wake) {
    Scene s = LoadSceneFromString(
        "extends: testbed.yaml\n"
        "wind: {blowers: [], ambient_mps: [0, -2, 0], gusts: {enabled: false}}\n"
        "start: {position_m: [1.8, 2.5], heading_deg: 0}\n"
        "boats:\n"
        "  - start: {position_m: [2.15, 3.5], heading_deg: 0}\n"
        "    controller: hold_heading\n",
        "abreast.yaml", kScenes);
    s.fleet.wake.enabled = wake;
    return RunFleet(s, 2, {nullptr, nullptr});
  };
  const auto on = pool(true), off = pool(false);
  ASSERT_EQ(on[0].outcome, Outcome::kWall);
  ASSERT_EQ(off[0].outcome, Outcome::kWall);
  ASSERT_EQ(on[1].outcome, Outcome::kWall);
  EXPECT_GT(on[0].time_s, off[0].time_s + 0.05) << "leeward, in the shadow";
  EXPECT_EQ(on[1].time_s, off[1].time_s) << "windward";
  EXPECT_EQ(on[1].path_length_m, off[1].path_length_m);
}

// a pool's executors see the other boats only with fleet.see_boats (off by default)
TEST(FleetTest, GuidanceIsShownTheOtherBoatsOnlyWithSeeBoats) {
  struct Counting : HoldHeading {
    explicit Counting(int* n) : HoldHeading(0.0), n_(n) {}
    void SeeOtherBoats(const std::vector<BoatPlace>& others) override { *n_ += static_cast<int>(others.size()); }
    int* n_;
  };
  for (const bool see : {false, true}) {
    Scene s = HeadOn().AsBoat(0);
    s.fleet.see_boats = see;
    int seen = 0;
    Episode e(s, 1, std::make_unique<Counting>(&seen));
    e.AddOtherBoats(1);
    for (int i = 0; i < 3; ++i) {
      e.PlaceOtherBoats({BoatPlace{}});
      e.Step();
    }
    EXPECT_EQ(seen, see ? 3 : 0) << see;
  }
  EXPECT_FALSE(FleetParams{}.see_boats) << "off by default";
}

std::string ErrorOf(const std::string& boats) {
  try {
    LoadSceneFromString("extends: scenario3_c2f.yaml\nboats:\n" + boats, "b.yaml", kScenes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FleetTest, TheOtherBoatsAreCheckedLikeTheScenesOwnAndOneEpisodeRefusesAPoolOfSeveral) {
  EXPECT_THAT(ErrorOf("  - start: {position_m: [2.0, 1.0]}\n"), HasSubstr("boats[0].start.position_m: must lie at least two hull lengths"));
  EXPECT_THAT(ErrorOf("  - start: {position_m: [9.0, 1.0]}\n"), HasSubstr("boats[0].start.position_m"));
  EXPECT_THAT(ErrorOf("  - start: {position_m: [6.0, 1.0]}\n    goal: {position_m: [4.0, 12.0]}\n"),
              HasSubstr("boats[0].goal.position_m"));
  EXPECT_THAT(ErrorOf("  - start: {position_m: [6.0, .nan]}\n"), HasSubstr("boats[0].start.position_m"));
  EXPECT_THAT(ErrorOf("  - controller: drone\n"), HasSubstr("boats[0].controller"));
  EXPECT_THAT(ErrorOf("  - start: {position_m: [6.0, 1.0]}\n    helm: 3\n"), HasSubstr("boats[0].helm"));
  EXPECT_THAT(ErrorOf("  - start: {position_m: [6.0, 1.0]}\n  - start: {position_m: [6.3, 1.2]}\n"),
              HasSubstr("boats[1].start.position_m: must lie at least two hull lengths from boat 1"));
  // the pool's own keys
  const std::string one = "  - start: {position_m: [6.0, 1.0]}\nfleet: ";
  for (const char* decay : {"0", "0.6", ".nan", "-0.1", "fast"})
    EXPECT_THAT(ErrorOf(one + "{wake: {decay: " + decay + "}}\n"), HasSubstr("b.yaml:4:" )) << decay;
  EXPECT_THAT(ErrorOf(one + "{wake: {decay: 0}}\n"), HasSubstr("fleet.wake.decay"));
  EXPECT_THAT(ErrorOf(one + "{see_boats: perhaps}\n"), HasSubstr("fleet.see_boats"));
  EXPECT_THAT(ErrorOf(one + "{wake: {enabled: 2}}\n"), HasSubstr("fleet.wake.enabled"));
  EXPECT_THAT(ErrorOf(one + "{shadow: true}\n"), HasSubstr("fleet.shadow"));
  EXPECT_EQ(ErrorOf(one + "{see_boats: true, wake: {enabled: false, decay: 0.075}}\n"), "(no error)");
  const Scene two = LoadScene(kScenes + "/two_boats.yaml");
  EXPECT_EQ(two.boats.size(), 1u);
  EXPECT_NE(SceneSha256(two), SceneSha256(two.AsBoat(0)));
  // a batch or a sweep of one boat refuses the pool before it writes anything (a suite sails it
  // as a pool: SuiteTest)
  const std::string out = ::testing::TempDir() + "/fleet_refused_batch";
  BatchOptions o;
  o.seeds = 2;
  o.out = out;
  EXPECT_THROW(RunBatch(two, o, MpiContext{}, BatchHooks{}), InputError);
  EXPECT_FALSE(std::filesystem::exists(out));
  try {
    RunPolicyEpisode(MakeSceneModel(two), nullptr, 0, false);
    FAIL() << "one episode sailed a pool of two boats";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tacksim fleet"));
  }
}

}  // namespace
}  // namespace tacksim
