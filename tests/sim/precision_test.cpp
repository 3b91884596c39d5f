// Bullet compiled in one precision and its headers read in another link cleanly and then compute
// garbage. These tests fail in that case.

#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <memory>

namespace {

TEST(BulletPrecisionTest, HeadersAreDoublePrecision) {
  static_assert(sizeof(btScalar) == sizeof(double), "tacksim needs bullet-float64");
  EXPECT_EQ(btIsDoublePrecision(), 1);
}

TEST(BulletPrecisionTest, LibraryIntegratesAFreeFallExactly) {
  // the library's integrator, stepped by the library: semi-implicit Euler gives
  // z_n = −g·dt²·n(n+1)/2 exactly; a float library read through double headers does not.
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81));
  btSphereShape shape(0.1);
  btVector3 inertia(0, 0, 0);
  shape.calculateLocalInertia(2.0, inertia);
  btRigidBody body(btRigidBody::btRigidBodyConstructionInfo(2.0, nullptr, &shape, inertia));
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);
  const double dt = 1.0 / 240.0;
  const int n = 240;
  for (int i = 0; i < n; ++i) world.stepSimulation(dt, 0, dt);
  const double expected = -9.81 * dt * dt * n * (n + 1) / 2.0;
  constexpr double kTol = 1e-12;  // double arithmetic over 240 steps
  EXPECT_NEAR(body.getCenterOfMassPosition().z(), expected, kTol);
  EXPECT_NEAR(body.getLinearVelocity().z(), -9.81 * n * dt, kTol);
  world.removeRigidBody(&body);
}

}  // namespace
