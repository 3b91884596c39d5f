#include "models/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tacksim {
namespace {

BlowerParams Blower() {
  BlowerParams b;
  b.p_world = Eigen::Vector3d(4.0, 10.0, 0.3);
  b.direction_rad = -0.5 * kPi;
  b.speed_mps = 5.0;
  b.diameter_m = 0.5;
  return b;
}

// a point `x` downstream of the nozzle and `r` to the side of the axis.
Eigen::Vector3d Downstream(const BlowerParams& b, double x, double r = 0.0) {
  return b.p_world + Eigen::Vector3d(r, -x, 0.0);
}

TEST(WindTest, JetKeepsExitSpeedInThePotentialCore) {
  const BlowerParams b = Blower();
  const double x_core = b.core_diameters * b.diameter_m;
  for (double x : {0.1, 1.0, x_core}) {
    EXPECT_NEAR(JetVelocity(b, 1.0, Downstream(b, x)).y(), -b.speed_mps, 1e-12) << x;
  }
}

TEST(WindTest, JetCentrelineDecaysAsOneOverDistancePastTheCore) {
  const BlowerParams b = Blower();
  const double x_core = b.core_diameters * b.diameter_m;
  for (double x = 1.01 * x_core; x < 20.0; x *= 1.3) {
    const double u1 = JetVelocity(b, 1.0, Downstream(b, x)).norm();
    const double u2 = JetVelocity(b, 1.0, Downstream(b, 2.0 * x)).norm();
    EXPECT_NEAR(u1 * x, u2 * 2.0 * x, 1e-12) << x;
    EXPECT_NEAR(u1 * x, b.speed_mps * x_core, 1e-12) << x;
  }
}

TEST(WindTest, CrossProfileIsGaussianWithLinearSpread) {
  const BlowerParams b = Blower();
  for (double x : {4.0, 6.0, 9.0}) {
    const double r_half = b.spread_rate * x;
    const double uc = JetVelocity(b, 1.0, Downstream(b, x)).norm();
    EXPECT_NEAR(JetVelocity(b, 1.0, Downstream(b, x, r_half)).norm(), 0.5 * uc, 1e-12);
    EXPECT_NEAR(JetVelocity(b, 1.0, Downstream(b, x, 2.0 * r_half)).norm(), uc / 16.0, 1e-12);
  }
}

TEST(WindTest, NothingBehindTheNozzleAndJetsSuperpose) {
  const BlowerParams b = Blower();
  EXPECT_TRUE(JetVelocity(b, 1.0, b.p_world + Eigen::Vector3d(0, 0.5, 0)).isZero());
  WindFieldParams w;
  w.blowers = {b, b};
  w.blowers[1].p_world.x() = 5.0;
  w.ambient_mps = Eigen::Vector3d(0.2, 0.0, 0.0);
  const Eigen::Vector3d p(4.6, 4.0, 0.3);
  const GustState calm{0.0, 0.0, {1.0, 1.0}};
  const Eigen::Vector3d sum = JetVelocity(w.blowers[0], 1.0, p) + JetVelocity(w.blowers[1], 1.0, p) + w.ambient_mps;
  EXPECT_NEAR((WindVelocity(w, calm, p) - sum).norm(), 0.0, 1e-14);
  // blower jitter scales each jet.
  const GustState jitter{0.0, 0.0, {1.1, 0.9}};
  const Eigen::Vector3d scaled = 1.1 * JetVelocity(w.blowers[0], 1.0, p) + 0.9 * JetVelocity(w.blowers[1], 1.0, p) + w.ambient_mps;
  EXPECT_NEAR((WindVelocity(w, jitter, p) - scaled).norm(), 0.0, 1e-14);
}

TEST(WindTest, GustAddsSpeedAlongTheWindAndTurnsIt) {
  WindFieldParams w;
  w.ambient_mps = Eigen::Vector3d(0.0, -3.0, 0.0);
  const Eigen::Vector3d p(1, 1, 0.3);
  const GustState g{0.5, 10.0 * kDegToRad, {}};
  const Eigen::Vector3d v = WindVelocity(w, g, p);
  EXPECT_NEAR(v.norm(), 3.5, 1e-12);
  EXPECT_NEAR(std::atan2(v.y(), v.x()), -0.5 * kPi + 10.0 * kDegToRad, 1e-12);
  // a lull never reverses the wind.
  EXPECT_NEAR(WindVelocity(w, GustState{-5.0, 0.0, {}}, p).norm(), 0.0, 1e-12);
}

TEST(WindTest, OrnsteinUhlenbeckExactUpdateHasTheStationaryVarianceAndCorrelation) {
  const OuParams p{0.3, 2.0};
  // deterministic part: the mean reverts as e^(−dt/τ).
  EXPECT_NEAR(OuStep(p, 1.0, 2.0, 0.5, 0.0), 1.0 + std::exp(-0.25), 1e-15);
  std::mt19937_64 gen(7);
  std::normal_distribution<double> n01;
  const double dt = 0.1;
  const int kSteps = 400000;
  const int lag = static_cast<int>(p.tau_s / dt);
  std::vector<double> xs(kSteps);
  double x = 0.0, sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    x = OuStep(p, 0.0, x, dt, n01(gen));
    xs[i] = x;
    sum += x;
    sum2 += x * x;
  }
  const double var = sum2 / kSteps - (sum / kSteps) * (sum / kSteps);
  // the sample variance of a process with correlation time τ has about kSteps·dt/(2τ) = 10,000
  // independent samples: relative standard error √(2/10,000) ≈ 1.4%; allow 5%.
  EXPECT_NEAR(var / (p.sigma * p.sigma), 1.0, 0.05);
  double cov = 0.0;
  for (int i = 0; i + lag < kSteps; ++i) cov += xs[i] * xs[i + lag];
  cov /= (kSteps - lag);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.05);  // same sampling error, absolute
}

TEST(WindTest, CurrentIsUniformPlusWindDrift) {
  CurrentParams c;
  c.uniform_mps = Eigen::Vector3d(0.05, 0.0, 0.3);
  c.wind_drift_factor = 0.03;
  const Eigen::Vector3d v = CurrentVelocity(c, Eigen::Vector3d(0.0, -2.0, 0.5));
  EXPECT_NEAR((v - Eigen::Vector3d(0.05, -0.06, 0.0)).norm(), 0.0, 1e-15);
}

// Jensen's top-hat wake: the deficit on the axis is (1 − √(1 − C_T))·(r0/(r0 + k·x))², the same
// across the wake's width r0 + k·x and nothing past it, upstream, or from a sail without force;
// two shadows add as the root of their squares (Katić et al.), never past a standstill.
TEST(WakeTest, JensensTopHatDeficitOnTheAxisNoneUpstreamOrBesideAndShadowsAddInQuadrature) {
  SailWake w;
  w.p_world = {2.0, 6.0};
  w.apparent_mps = {0.0, -2.0};  // the air goes past the sail toward −y: the shadow lies below it
  w.thrust_coefficient = 0.75;   // 1 − √0.25 = 0.5
  w.radius_m = 0.25;
  const double k = 0.1;
  for (const double x : {0.5, 1.0, 2.0, 4.0}) {
    const double r = 0.25 / (0.25 + k * x);
    EXPECT_NEAR(WakeDeficit(w, k, {2.0, 6.0 - x}), 0.5 * r * r, 1e-12) << x;
    const double half = 0.25 + k * x;
    EXPECT_NEAR(WakeDeficit(w, k, {2.0 + 0.99 * half, 6.0 - x}), 0.5 * r * r, 1e-12) << "top hat, " << x;
    EXPECT_EQ(WakeDeficit(w, k, {2.0 - 1.01 * half, 6.0 - x}), 0.0) << "beside, " << x;
    EXPECT_EQ(WakeDeficit(w, k, {2.0, 6.0 + x}), 0.0) << "upstream, " << x;
  }
  // weaker downstream, and a wider wake spreads it thinner
  EXPECT_GT(WakeDeficit(w, 0.1, {2.0, 5.0}), WakeDeficit(w, 0.1, {2.0, 4.0}));
  EXPECT_GT(WakeDeficit(w, 0.05, {2.0, 4.0}), WakeDeficit(w, 0.1, {2.0, 4.0}));
  // the axis follows the apparent wind, not the pool's
  SailWake turned = w;
  turned.apparent_mps = {-2.0, -2.0};
  EXPECT_EQ(WakeDeficit(turned, k, {2.0, 4.0}), 0.0);
  EXPECT_NEAR(WakeDeficit(turned, k, {2.0 - std::sqrt(2.0), 6.0 - std::sqrt(2.0)}), WakeDeficit(w, k, {2.0, 4.0}), 1e-12);
  // a sail that holds all the wind (C_T ≥ 1) stops it just behind; one with no force, or no wind, casts none
  SailWake full = w;
  full.thrust_coefficient = 1.3;
  EXPECT_NEAR(WakeDeficit(full, k, {2.0, 6.0 - 1e-9}), 1.0, 1e-6);
  SailWake none = w;
  none.thrust_coefficient = 0.0;
  EXPECT_EQ(WakeDeficit(none, k, {2.0, 5.0}), 0.0);
  none = w;
  none.apparent_mps = {0.0, 0.0};
  EXPECT_EQ(WakeDeficit(none, k, {2.0, 5.0}), 0.0);
  // two shadows
  const double d = WakeDeficit(w, k, {2.0, 5.0});
  EXPECT_EQ(WakeFactor({}, k, {2.0, 5.0}), 1.0);
  EXPECT_NEAR(WakeFactor({w}, k, {2.0, 5.0}), 1.0 - d, 1e-12);
  EXPECT_NEAR(WakeFactor({w, w}, k, {2.0, 5.0}), 1.0 - std::sqrt(2.0) * d, 1e-12);
  EXPECT_EQ(WakeFactor({full, full}, k, {2.0, 6.0 - 1e-9}), 0.0) << "never a wind turned back";
}

}  // namespace
}  // namespace tacksim
