#pragma once
// Bullet's world, with shortcuts that leave every bit as Bullet computes it.
//
// Predictive contacts: before the collision pass Bullet integrates every body's transform once
// more only to see whether the body moves far enough for continuous collision detection (4% of an
// episode). Without a body that asks for it (a CCD motion threshold) this does what Bullet then
// does: drops last step's predictive contacts and resets the hit fraction.
//
// Kinematic state and motion states: Bullet loops over every collision object for them; the
// loops here go over the bodies that can have one.
//
// Free steps: while the boat is farther from every wall and obstacle than any of its parts can
// reach (Episode::Step decides, `free_step`), a step can have no contact, and Bullet's step of one
// body without contacts, constraints or actions comes down to a few lines. This repeats them in
// Bullet's order and with its expressions (btDiscreteDynamicsWorld::internalSingleStepSimulation,
// btSequentialImpulseConstraintSolver::initSolverBody, convertBodies and writeBackBodies):
//   - predictUnconstraintMotion: damping multiplies the velocities by pow(1 - 0, dt) = 1 (no
//     change, so left out: damping is zero, checked), and the transform it predicts is read only
//     by the collision pass (the broadphase's swept box) and CCD, neither of which runs;
//   - the collision pass and the islands: no manifold exists (checked) and none can be made (no
//     part of the boat within reach of a static's box), so the solver would see none;
//   - the solver: v += F·(1/m)·dt and ω += (τ·I⁻¹_world)·dt + the implicit gyroscopic impulse
//     (Bullet's own function), through its zero deltas;
//   - integrateTransforms: Bullet's own integration and transform update for the one body (its
//     CCD branch needs a motion threshold, which is zero); updateActions has none to update and
//     updateActivationState leaves a body that never sleeps as it is (DISABLE_DEACTIVATION).
// The broadphase is not told where the boat went during free steps; when the boat comes back
// within reach the next full step's collision pass moves its box there (Bullet's "teleport"),
// finds the overlapping pairs and makes the manifolds, as it would have.

#include <btBulletDynamicsCommon.h>

namespace tacksim {

class BulletWorld : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  bool free_step = false;  ///< set before each step by Episode::Step
  long free_steps_taken = 0;

  /// Whether a free step would repeat Bullet's: one dynamic body that never sleeps, with Bullet's
  /// default gyroscopic term, no damping and no CCD; no manifold left, no constraint, action or
  /// tick callback.
  bool CanStepFree();

 protected:
  void saveKinematicState(btScalar dt) override;
  void synchronizeMotionStates() override;
  void createPredictiveContacts(btScalar dt) override;
  void internalSingleStepSimulation(btScalar dt) override;
};

}  // namespace tacksim
