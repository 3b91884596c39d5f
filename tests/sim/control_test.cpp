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

}  // namespace
}  // namespace tacksim
