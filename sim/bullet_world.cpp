#include "sim/bullet_world.h"

namespace tacksim {

bool BulletWorld::CanStepFree() {
  if (m_nonStaticRigidBodies.size() != 1 || m_constraints.size() != 0 || m_actions.size() != 0 ||
      m_internalPreTickCallback != nullptr || m_internalTickCallback != nullptr ||
      getDispatcher()->getNumManifolds() != 0 || m_predictiveManifolds.size() != 0)
    return false;
  const btRigidBody* b = m_nonStaticRigidBodies[0];
  return b->getFlags() == BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY && b->getLinearDamping() == 0 &&
         b->getAngularDamping() == 0 && b->getActivationState() == DISABLE_DEACTIVATION &&
         !b->isStaticOrKinematicObject() && b->getInvMass() != 0 && b->getCcdSquareMotionThreshold() == 0 &&
         getSolverInfo().m_splitImpulse && !m_applySpeculativeContactRestitution;
}

// Bullet's two loops over every collision object, each doing nothing for a static object or
// a dynamic body without a motion state: the same work over the bodies that can need it.
void BulletWorld::saveKinematicState(btScalar dt) {
  for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
    btRigidBody* b = m_nonStaticRigidBodies[i];
    if (b->getActivationState() != ISLAND_SLEEPING && b->isKinematicObject()) b->saveKinematicState(dt);
  }
}

void BulletWorld::synchronizeMotionStates() {
  for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
    if (m_nonStaticRigidBodies[i]->getMotionState() != nullptr) {
      btDiscreteDynamicsWorld::synchronizeMotionStates();
      return;
    }
  }
}

void BulletWorld::createPredictiveContacts(btScalar dt) {
  for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
    if (m_nonStaticRigidBodies[i]->getCcdSquareMotionThreshold() != 0) {
      btDiscreteDynamicsWorld::createPredictiveContacts(dt);
      return;
    }
  }
  releasePredictiveContacts();
  for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) m_nonStaticRigidBodies[i]->setHitFraction(1);
}

void BulletWorld::internalSingleStepSimulation(btScalar dt) {
  if (!free_step || !CanStepFree()) {
    btDiscreteDynamicsWorld::internalSingleStepSimulation(dt);
    return;
  }
  ++free_steps_taken;
  btDispatcherInfo& info = getDispatchInfo();
  info.m_timeStep = dt;
  info.m_stepCount = 0;
  info.m_debugDraw = getDebugDrawer();
  createPredictiveContacts(dt);
  getSolverInfo().m_timeStep = dt;
  btRigidBody* b = m_nonStaticRigidBodies[0];
  // initSolverBody: the velocities, the external impulses.
  btVector3 v = b->getLinearVelocity(), w = b->getAngularVelocity();
  const btVector3 impulse = b->getTotalForce() * b->getInvMass() * dt;
  btVector3 angular_impulse = b->getTotalTorque() * b->getInvInertiaTensorWorld() * dt;
  // convertBodies: the implicit gyroscopic term in the body frame.
  angular_impulse += b->computeGyroscopicImpulseImplicit_Body(dt);
  // writebackVelocityAndTransform: the solver's deltas are zero (and may turn a -0 into +0);
  // no push or turn, so the transform stays.
  v += btVector3(0, 0, 0);
  w += btVector3(0, 0, 0);
  b->setLinearVelocity(v + impulse);
  b->setAngularVelocity(w + angular_impulse);
  b->setCompanionId(-1);
  b->setHitFraction(1);
  btTransform predicted;
  b->predictIntegratedTransform(dt, predicted);
  b->proceedToTransform(predicted);
}

}  // namespace tacksim
