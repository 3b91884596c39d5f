#pragma once
// one free rigid body in an otherwise empty world, stepped as tacksim steps: the yardstick an
// episode's cost is measured against (bench_physics times it, count_instructions counts it).

#include <btBulletDynamicsCommon.h>

#include <memory>

namespace tacksim {

struct BareWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btBoxShape shape{btVector3(0.23, 0.05, 0.035)};
  std::unique_ptr<btRigidBody> body;
  BareWorld() {
    btVector3 inertia;
    shape.calculateLocalInertia(0.9, inertia);
    body = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0.9, nullptr, &shape, inertia));
    body->setActivationState(DISABLE_DEACTIVATION);
    world.setGravity(btVector3(0, 0, 0));
    world.addRigidBody(body.get());
  }
  ~BareWorld() { world.removeRigidBody(body.get()); }
  void Step() {
    body->applyCentralForce(btVector3(0.1, 0.0, 0.0));
    body->applyTorque(btVector3(0.0, 0.0, 0.001));
    world.stepSimulation(1.0 / 240.0, 0, 1.0 / 240.0);
  }
};

}  // namespace tacksim
