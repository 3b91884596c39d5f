#include "sim/control.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tacksim {
namespace {

TEST(HeadingPidTest, ErrorIsWrappedTheShortWayRound) {
  PidParams p{1.0, 0.0, 0.0, 0.5};
  HeadingPid pid(p, 1.0);
  // set 179°, measured −179°: the error is −2°, not 358°.
  EXPECT_NEAR(pid.Update(179.0 * kDegToRad, -179.0 * kDegToRad, 0.1), -2.0 * kDegToRad, 1e-12);
}

TEST(HeadingPidTest, StepResponseSettlesWithoutSteadyStateError) {
  // a boat-like yaw plant ψ'' = −ψ'/T + K·δ + d with a constant disturbance moment d (weather
  // helm), PID at 10 Hz; the integral must remove the offset that d would leave.
  const PidParams p{0.5, 0.2, 0.1, 0.5};
  HeadingPid pid(p, 45.0 * kDegToRad);
  const double T = 0.3, K = 3.0, d = 0.4, dt = 0.001;
  double psi = 0.0, r = 0.0, delta = 0.0;
  const double set = 30.0 * kDegToRad;
  for (int i = 0; i < 60000; ++i) {
    if (i % 100 == 0) delta = pid.Update(set, psi, 0.1);
    r += dt * (-r / T + K * delta / T + d);
    psi += dt * r;
  }
  constexpr double kSettled = 1e-6;  // 60 s is many closed-loop time constants (~2 s)
  EXPECT_NEAR(psi, set, kSettled);
  EXPECT_NEAR(r, 0.0, kSettled);
  // the integral holds the rudder that cancels d: K·δ = −d·T.
  EXPECT_NEAR(delta, -d * T / K, 1e-5);
}

TEST(HeadingPidTest, OutputSaturatesAndTheIntegralDoesNotWindUp) {
  const PidParams p{0.5, 0.2, 0.0, 10.0};
  const double limit = 0.3;
  HeadingPid pid(p, limit);
  // a large error held for a long time: output at the limit, integral frozen near where the
  // limit was first reached.
  for (int i = 0; i < 1000; ++i) EXPECT_LE(std::abs(pid.Update(1.0, 0.0, 0.1)), limit);
  EXPECT_LT(pid.integral(), 0.2);
  // when the error reverses, the output leaves saturation at once instead of unwinding 100 s.
  EXPECT_LT(pid.Update(-0.1, 0.0, 0.1), 0.0);
}

TEST(HeadingPidTest, DerivativeActsOnTheMeasurementSoASetpointJumpDoesNotKick) {
  const PidParams p{0.0, 0.0, 1.0, 0.0};
  HeadingPid pid(p, 10.0);
  pid.Update(0.0, 0.0, 0.1);
  EXPECT_EQ(pid.Update(1.0, 0.0, 0.1), 0.0);       // setpoint jump: no kick
  EXPECT_NEAR(pid.Update(1.0, 0.1, 0.1), -1.0, 1e-12);  // measured rate 1 rad/s
}

TEST(DelayLineTest, DeliversEachValueAfterItsDelay) {
  DelayLine<int> line(0.25);
  int out = -1;
  line.Push(0.0, 1);
  line.Push(0.1, 2);
  EXPECT_FALSE(line.Pop(0.2, &out));
  EXPECT_TRUE(line.Pop(0.25, &out));
  EXPECT_EQ(out, 1);
  EXPECT_TRUE(line.Pop(1.0, &out));
  EXPECT_EQ(out, 2);
}

TEST(ServoTest, SlewsAtItsRateAndStopsAtItsLimit) {
  const ServoParams p{0.5, 2.0};
  Servo s(p);
  s.SetTarget(1.0);
  EXPECT_NEAR(s.Step(0.1), 0.2, 1e-15);
  for (int i = 0; i < 10; ++i) s.Step(0.1);
  EXPECT_NEAR(s.angle(), 0.5, 1e-15);
  s.SetTarget(-0.5);
  EXPECT_NEAR(s.Step(0.1), 0.3, 1e-15);
}

TEST(ServoTest, ItsLinkageScalesAndShiftsTheCommandBeforeTheLimits) {
  ServoParams p{0.5, 100.0};
  p.gain = 0.6;
  p.offset_rad = 0.05;
  EXPECT_NEAR(p.Linkage(0.5), 0.35, 1e-15);
  // starts at rest where its first command drives it, and drives gain · command + offset.
  Servo s(p, 0.5);
  EXPECT_NEAR(s.angle(), 0.35, 1e-15);
  s.SetTarget(-0.25);
  EXPECT_NEAR(s.Step(1.0), -0.1, 1e-15);
  // the limit holds the driven angle, not the command: 0.6 · 1.2 + 0.05 = 0.77 stops at 0.5.
  s.SetTarget(1.2);
  EXPECT_NEAR(s.Step(1.0), 0.5, 1e-15);
}

/// An estimator fed 120 Hz fixes of a boat moving at `speed` along `course`, heading `yaw`.
SurgeEstimator Moving(double speed, double course_rad, double yaw_rad, double duration_s = 1.0) {
  SurgeEstimator e(0.3);
  for (int i = 0; i <= static_cast<int>(duration_s * 120); ++i) {
    const double t = i / 120.0;
    e.Add(t, Eigen::Vector2d(1.0, 2.0) + speed * t * Eigen::Vector2d(std::cos(course_rad), std::sin(course_rad)), yaw_rad);
  }
  return e;
}

TEST(SurgeEstimatorTest, SurgeIsTheSpeedAlongTheHeadingOnceTheWindowIsSpanned) {
  SurgeEstimator e(0.3);
  e.Add(0.0, Eigen::Vector2d::Zero(), 0.0);
  e.Add(0.2, Eigen::Vector2d(0.1, 0.0), 0.0);
  EXPECT_FALSE(e.valid());  // 0.2 s of fixes: not yet
  EXPECT_NEAR(Moving(0.4, 0.5, 0.5).surge_mps(), 0.4, 1e-12);
  EXPECT_NEAR(Moving(0.4, 0.5 + kPi, 0.5).surge_mps(), -0.4, 1e-12);    // sternway
  EXPECT_NEAR(Moving(0.4, 0.5 + 0.5 * kPi, 0.5).surge_mps(), 0.0, 1e-12);  // sliding sideways
  EXPECT_TRUE(Moving(0.4, 0.5, 0.5).valid());
}

class HelmTest : public ::testing::Test {
 protected:
  static constexpr double kUp = 0.5 * kPi;          // the wind comes from +y
  static constexpr double kNoGo = 45.0 * kDegToRad;
  static double Deg(double d) { return d * kDegToRad; }
  TackParams p_;
};

TEST_F(HelmTest, DisabledItPassesTheSetHeadingThrough) {
  p_.enabled = false;
  Helm h(p_, kUp, kNoGo);
  const Helm::Order o = h.Update(Deg(135), Deg(80), Moving(0.2, Deg(260), Deg(80)), 0.0);
  EXPECT_EQ(o.heading_rad, Deg(135));
  EXPECT_EQ(o.rudder_sign, 1.0);
  EXPECT_FALSE(o.bearing_away);
  EXPECT_FALSE(o.ease_sheet);
}

TEST_F(HelmTest, AfterATackItBearsAwayPastTheNewHeadingUntilTheBoatHasWayOn) {
  Helm h(p_, kUp, kNoGo);
  EXPECT_FALSE(h.Update(Deg(45), Deg(45), Moving(0.4, Deg(45), Deg(45)), 0.0).bearing_away);
  // the set heading goes through the wind to port tack: overshoot by bear_away, away from the wind.
  Helm::Order o = h.Update(Deg(135), Deg(50), Moving(0.35, Deg(50), Deg(50)), 0.1);
  EXPECT_TRUE(o.bearing_away);
  EXPECT_NEAR(o.heading_rad, Deg(135) + p_.bear_away_rad, 1e-12);
  // through the wind but slow: still bearing away.
  o = h.Update(Deg(135), Deg(150), Moving(0.1, Deg(150), Deg(150)), 3.0);
  EXPECT_TRUE(o.bearing_away);
  // out of the no-go zone on the new side with way on: back to the set heading.
  o = h.Update(Deg(135), Deg(150), Moving(p_.fill_speed_mps + 0.05, Deg(150), Deg(150)), 4.0);
  EXPECT_FALSE(o.bearing_away);
  EXPECT_NEAR(o.heading_rad, Deg(135), 1e-12);
}

TEST_F(HelmTest, TheOvershootEndsAfterMaxSecondsAndGuidanceMayForbidIt) {
  Helm h(p_, kUp, kNoGo);
  h.Update(Deg(45), Deg(45), Moving(0.4, Deg(45), Deg(45)), 0.0);
  EXPECT_TRUE(h.Update(Deg(135), Deg(60), Moving(0.1, Deg(60), Deg(60)), 0.1).bearing_away);
  EXPECT_TRUE(h.Update(Deg(135), Deg(150), Moving(0.1, Deg(150), Deg(150)), 0.1 + p_.max_s - 0.1).bearing_away);
  EXPECT_FALSE(h.Update(Deg(135), Deg(150), Moving(0.1, Deg(150), Deg(150)), 0.1 + p_.max_s).bearing_away);
  Helm g(p_, kUp, kNoGo);
  g.Update(Deg(45), Deg(45), Moving(0.4, Deg(45), Deg(45)), 0.0);
  EXPECT_NEAR(g.Update(Deg(135), Deg(60), Moving(0.1, Deg(60), Deg(60)), 0.1, 0.0).heading_rad, Deg(135), 1e-12);
}

TEST_F(HelmTest, InIronsItBearsAwayAndInSternwayItReversesTheRudderAndLetsTheSheetGo) {
  Helm h(p_, kUp, kNoGo);
  // set close-hauled on starboard, the bow 10° off the wind with no way on: in irons.
  Helm::Order o = h.Update(Deg(45), Deg(80), Moving(0.0, Deg(80), Deg(80)), 0.0);
  EXPECT_TRUE(o.bearing_away);
  EXPECT_NEAR(o.heading_rad, Deg(45) - p_.bear_away_rad, 1e-12);
  EXPECT_EQ(o.rudder_sign, 1.0);
  // falling back: the rudder works the other way and the sail is let go.
  o = h.Update(Deg(45), Deg(80), Moving(0.1, Deg(260), Deg(80)), 0.1);
  EXPECT_EQ(o.rudder_sign, -1.0);
  EXPECT_TRUE(o.ease_sheet);
  // the bow out of the no-go zone, still making sternway: rudder reversed, the sheet trimmed.
  o = h.Update(Deg(45), Deg(30), Moving(0.02, Deg(210), Deg(30)), 0.2);  // above −sternway: hysteresis
  EXPECT_EQ(o.rudder_sign, -1.0);
  EXPECT_FALSE(o.ease_sheet);
  // way on again.
  o = h.Update(Deg(45), Deg(30), Moving(0.05, Deg(30), Deg(30)), 0.3);
  EXPECT_EQ(o.rudder_sign, 1.0);
}

}  // namespace
}  // namespace tacksim
