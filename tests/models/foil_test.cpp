#include "models/foil.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tacksim {
namespace {

constexpr double kTol = 1e-12;  // closed form, rounding only

FoilParams Keel() { return FoilParams{0.02, 2.0, 14.0 * kDegToRad, 3.0 * kDegToRad, 0.02, 1.2, 0.9}; }

TEST(FoilTest, ALuffingSailFlogsWithItsLuffDragInFullAndADrawingOneNotAtAll) {
  FoilParams sail{0.2, 2.2, 28.0 * kDegToRad, 6.0 * kDegToRad, 0.05, 1.3, 0.6};
  sail.luff_rad = 12.0 * kDegToRad;
  FoilParams flogging = sail;
  flogging.luff_cd = 0.15;
  constexpr double kSumTol = 1e-15;  // the same sums, one term added
  // head to wind the sail luffs wholly (no attached lift): the flag's drag adds in full, weighed
  // by the attached-flow share the stall blend leaves (1 - sigma).
  const double sigma0 = 1.0 / (1.0 + std::exp(sail.stall_rad / sail.stall_width_rad));
  EXPECT_NEAR(FoilCoeffs(flogging, 0.0).cd - FoilCoeffs(sail, 0.0).cd, (1.0 - sigma0) * 0.15, kSumTol);
  EXPECT_EQ(FoilCoeffs(flogging, 0.0).cl, FoilCoeffs(sail, 0.0).cl);
  // half way into the luffing angle, the smoothstep's luff is 1/2: half of it.
  const double a = 6.0 * kDegToRad, sigma = 1.0 / (1.0 + std::exp(-(a - sail.stall_rad) / sail.stall_width_rad));
  EXPECT_NEAR(FoilCoeffs(flogging, a).cd - FoilCoeffs(sail, a).cd, (1.0 - sigma) * 0.5 * 0.15, kSumTol);
  // past the luffing angle a drawing sail is the same foil.
  for (const double deg : {12.0, 20.0, 60.0, 150.0}) EXPECT_EQ(FoilCoeffs(flogging, deg * kDegToRad).cd, FoilCoeffs(sail, deg * kDegToRad).cd);
}

TEST(FoilTest, LiftSlopeMatchesLiftingLineAtSmallAngles) {
  const FoilParams p = Keel();
  const double alpha = 0.5 * kDegToRad;
  // sin·cos differs from α by O(α³) and the stall blend adds e^(−14/3) ≈ 1%·(cd90−a)/a at most;
  // at 0.5° the blend weight is e^(−(14−0.5)/3) ≈ 1.1e-2, so allow 2%.
  EXPECT_NEAR(FoilCoeffs(p, alpha).cl / alpha, 2.0 * kPi * 2.0 / 4.0, 0.02 * p.LiftSlope());
  EXPECT_NEAR(p.LiftSlope(), kPi, kTol);  // AR = 2: 2π·2/4
}

TEST(FoilTest, LiftIsOddAndDragIsEvenOverTheFullCircle) {
  const FoilParams p = Keel();
  for (double deg = -180.0; deg <= 180.0; deg += 7.5) {
    const FoilCoefficients a = FoilCoeffs(p, deg * kDegToRad), b = FoilCoeffs(p, -deg * kDegToRad);
    EXPECT_NEAR(a.cl, -b.cl, kTol) << deg;
    EXPECT_NEAR(a.cd, b.cd, kTol) << deg;
    EXPECT_GT(a.cd, 0.0) << deg;
  }
}

TEST(FoilTest, ReverseFlowMirrorsForwardFlow) {
  // a thin symmetric section works trailing edge first: CL(π − α) = −CL(α), CD(π − α) = CD(α).
  const FoilParams p = Keel();
  for (double deg = 0.0; deg <= 90.0; deg += 5.0) {
    const FoilCoefficients f = FoilCoeffs(p, deg * kDegToRad), r = FoilCoeffs(p, kPi - deg * kDegToRad);
    EXPECT_NEAR(f.cl, -r.cl, 1e-9) << deg;
    EXPECT_NEAR(f.cd, r.cd, 1e-9) << deg;
  }
}

TEST(FoilTest, StallCapsLiftAndBlendsSmoothlyToFlatPlate) {
  const FoilParams p = Keel();
  // attached lift peaks near the stall angle and falls past it (a low-aspect-ratio plate's lift
  // climbs back toward 45°, to cd90/2, as real fins do).
  double best = 0.0, best_deg = 0.0;
  for (double deg = 0.0; deg <= 25.0; deg += 0.25) {
    const double cl = FoilCoeffs(p, deg * kDegToRad).cl;
    if (cl > best) best = cl, best_deg = deg;
  }
  EXPECT_GT(best_deg, 8.0);
  EXPECT_LT(best_deg, 16.0);
  EXPECT_LT(FoilCoeffs(p, 22.0 * kDegToRad).cl, 0.95 * best);
  EXPECT_LT(FoilCoeffs(p, 45.0 * kDegToRad).cl, 0.5 * p.cd90 + 1e-3);
  // deep in stall: flat plate, CN = cd90·sin α split into lift and drag.
  const double a = 60.0 * kDegToRad;
  const FoilCoefficients k = FoilCoeffs(p, a);
  constexpr double kBlendTol = 1e-4;  // blend weight 1 − e^(−(60−14)/3) ≈ 1 − 2e-7, times O(1)
  EXPECT_NEAR(k.cl, p.cd90 * std::sin(a) * std::cos(a), kBlendTol);
  EXPECT_NEAR(k.cd, p.cd90 * std::sin(a) * std::sin(a), kBlendTol);
  EXPECT_NEAR(FoilCoeffs(p, 0.5 * kPi).cl, 0.0, 1e-12);
  EXPECT_NEAR(FoilCoeffs(p, 0.5 * kPi).cd, p.cd90, kBlendTol);
  // smooth: no jump between neighbouring angles anywhere.
  for (double deg = -180.0; deg < 180.0; deg += 0.1) {
    const double c0 = FoilCoeffs(p, deg * kDegToRad).cl, c1 = FoilCoeffs(p, (deg + 0.1) * kDegToRad).cl;
    EXPECT_LT(std::abs(c1 - c0), 0.02) << deg;
  }
}

TEST(FoilTest, ASoftSailLuffsBelowItsLuffingAngleAndIsARigidFoilAboveIt) {
  FoilParams rigid = Keel();
  FoilParams soft = rigid;
  soft.luff_rad = 12.0 * kDegToRad;
  EXPECT_NEAR(FoilCoeffs(soft, 0.0).cl, 0.0, 1e-15);
  // smoothstep: at half the luffing angle, half the attached lift.
  const double half = 6.0 * kDegToRad;
  EXPECT_NEAR(FoilCoeffs(soft, half).cl, 0.5 * FoilCoeffs(rigid, half).cl, 0.02 * FoilCoeffs(rigid, half).cl);
  // the same holds trailing edge first: 160° is 20° from reversed attached flow.
  for (double deg : {12.0, 20.0, 60.0, 160.0}) {
    EXPECT_NEAR(FoilCoeffs(soft, deg * kDegToRad).cl, FoilCoeffs(rigid, deg * kDegToRad).cl, 1e-15) << deg;
  }
  // still odd in α.
  EXPECT_NEAR(FoilCoeffs(soft, -half).cl, -FoilCoeffs(soft, half).cl, 1e-15);
}

TEST(FoilTest, ACamberedSailLiftsAsAFlatOneTwiceItsCamberMoreInclined) {
  // thin-aerofoil theory: a camber line of depth h/c has its zero lift at α₀ = −2h/c.
  FoilParams flat = Keel();
  flat.stall_rad = 60.0 * kDegToRad;  // keep the blend out of the way
  FoilParams cambered = flat;
  cambered.camber = 0.08;
  const double a0 = 2.0 * cambered.camber;
  for (double deg : {2.0, 5.0, 10.0, 20.0}) {
    const double a = deg * kDegToRad;
    const FoilCoefficients c = FoilCoeffs(cambered, a), f = FoilCoeffs(flat, a + a0);
    EXPECT_NEAR(c.cl, f.cl, 1e-3 * std::abs(f.cl)) << deg;
    EXPECT_GT(c.cl, FoilCoeffs(flat, a).cl) << deg;
    // the camber blows to leeward on either tack: odd in α, and so is the induced drag's source.
    EXPECT_NEAR(FoilCoeffs(cambered, -a).cl, -c.cl, 1e-12) << deg;
    EXPECT_NEAR(FoilCoeffs(cambered, -a).cd, c.cd, 1e-12) << deg;
  }
  // with a luffing angle, still no lift head to wind, and no jump across it.
  cambered.luff_rad = 3.0 * kDegToRad;
  EXPECT_NEAR(FoilCoeffs(cambered, 0.0).cl, 0.0, 1e-15);
  for (double deg = -10.0; deg < 10.0; deg += 0.05) {
    const double c0 = FoilCoeffs(cambered, deg * kDegToRad).cl, c1 = FoilCoeffs(cambered, (deg + 0.05) * kDegToRad).cl;
    EXPECT_LT(std::abs(c1 - c0), 0.05) << deg;
  }
}

TEST(FoilTest, LiftIsPerpendicularToRelativeFlow) {
  const FoilParams p = Keel();
  const double rho = 1000.0;
  const Eigen::Vector2d chord = ChordAft(0.1);
  for (double deg = -180.0; deg < 180.0; deg += 10.0) {
    const double th = deg * kDegToRad;
    const Eigen::Vector3d v(0.8 * std::cos(th), 0.8 * std::sin(th), 0.3);  // span-wise part ignored
    double alpha = 0.0;
    const Eigen::Vector3d f = FoilForce(p, rho, chord, v, &alpha);
    const Eigen::Vector3d u_hat = Eigen::Vector3d(v.x(), v.y(), 0).normalized();
    const FoilCoefficients k = FoilCoeffs(p, alpha);
    const double qa = 0.5 * rho * 0.64 * p.area_m2;
    // drag along the flow, lift across it, each with its coefficient.
    EXPECT_NEAR(f.dot(u_hat), qa * k.cd, 1e-9) << deg;
    const Eigen::Vector3d lift = f - f.dot(u_hat) * u_hat;
    EXPECT_NEAR(lift.dot(u_hat), 0.0, 1e-9) << deg;
    EXPECT_NEAR(lift.norm(), qa * std::abs(k.cl), 1e-9) << deg;
    EXPECT_EQ(f.z(), 0.0);
  }
}

TEST(FoilTest, KeelForceIsOddInLeeway) {
  // water flows aft past the keel; leeway β gives it a sideways component.
  const FoilParams p = Keel();
  for (double deg = 1.0; deg <= 30.0; deg += 1.0) {
    const double b = deg * kDegToRad;
    const Eigen::Vector3d port = FoilForce(p, 1000, ChordAft(0), Eigen::Vector3d(-std::cos(b), std::sin(b), 0));
    const Eigen::Vector3d stbd = FoilForce(p, 1000, ChordAft(0), Eigen::Vector3d(-std::cos(b), -std::sin(b), 0));
    EXPECT_NEAR(port.y(), -stbd.y(), 1e-12) << deg;
    EXPECT_NEAR(port.x(), stbd.x(), 1e-12) << deg;
    // the boat slides to starboard (water comes from starboard): the keel pushes back to port.
    EXPECT_GT(port.y(), 0.0) << deg;
  }
  EXPECT_TRUE(FoilForce(p, 1000, ChordAft(0), Eigen::Vector3d(0, 0, 1)).isZero());
}

TEST(FoilTest, RudderTrailingEdgeToPortPushesSternToStarboard) {
  // rudder angle δ > 0 puts the trailing edge to port (chord ChordAft(−δ)); with the boat moving
  // ahead the force on the rudder points to starboard, so the stern goes to starboard and the
  // bow turns to port.
  const FoilParams p = Keel();
  const Eigen::Vector3d f = FoilForce(p, 1000, ChordAft(-10.0 * kDegToRad), Eigen::Vector3d(-1, 0, 0));
  EXPECT_LT(f.y(), 0.0);
  const Wrench w = ForceAt(f, Eigen::Vector3d(-0.2, 0, 0));
  EXPECT_GT(w.torque.z(), 0.0);
}

TEST(FoilTest, BluffDragIsAlongTheFlowWithHalfRhoCdAUSquared) {
  const Eigen::Vector3d v(3.0, -4.0, 0.0);
  const Eigen::Vector3d f = BluffDrag(0.01, 1.2, v);
  EXPECT_NEAR(f.norm(), 0.5 * 1.2 * 0.01 * 25.0, kTol);
  EXPECT_NEAR(f.normalized().dot(v.normalized()), 1.0, kTol);
}

}  // namespace
}  // namespace tacksim
