#pragma once
// inside Episode (sim/episode.cpp, sim/episode_world.cpp): its Bullet world and what the world's
// objects are. Internal to the library: no other header includes Bullet.

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "sim/bullet_world.h"
#include "sim/episode.h"

namespace tacksim {

// what a collision object is, kept in its user index.
enum Tag : int { kTagBoat = 1, kTagWall = 2, kTagObstacle = 3, kTagOtherBoat = 4 };
// Bullet's default 4 cm margin is a tenth of our hull: keep shapes exact.
constexpr double kCollisionMargin = 0.002;
// a manifold point closer than this is a touch.
constexpr double kContactDistance = 1e-4;
// obstacles and walls reach this far below the water.
constexpr double kUnderwaterDepth = 0.5;
// a free step (no collision pass) needs the boat's reach clear of every static's box by this.
constexpr double kFreeStepSlack = 0.1;

inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

// one boat touching a few objects needs small pools; the defaults (4096 manifolds and
// algorithms) cost a 7-million-instruction memset at every episode start.
inline btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 32;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 32;
  return info;
}

struct Episode::Bullet {
  btDefaultCollisionConfiguration config{SmallPools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  BulletWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btRigidBody>> kinematics;  // the moving obstacles, in their order
  std::unique_ptr<btCompoundShape> boat_shape;
  std::unique_ptr<btRigidBody> boat;
  // for free steps: each static's box as the broadphase holds it, and the farthest any point of
  // the boat's parts' world boxes (in any orientation, margins included) can lie from its CoG.
  std::vector<std::pair<btVector3, btVector3>> static_boxes;
  double boat_reach_m = 0.0;

  ~Bullet() {
    // the world touches its objects when it goes: take them out first.
    if (boat) world.removeRigidBody(boat.get());
    for (auto& k : kinematics) world.removeRigidBody(k.get());
    for (auto& o : statics) world.removeCollisionObject(o.get());
  }

  btCollisionShape* Keep(btCollisionShape* s) {
    s->setMargin(kCollisionMargin);
    shapes.emplace_back(s);
    return s;
  }

  void AddStatic(btCollisionShape* shape, const btTransform& pose, Tag tag) {
    auto o = std::make_unique<btCollisionObject>();
    o->setCollisionShape(shape);
    o->setWorldTransform(pose);
    o->setUserIndex(tag);
    // static: its bounding box never changes, so the world need not recompute it every step
    // (with setForceUpdateAllAabbs(false) below); contacts with the active boat still count.
    o->setActivationState(ISLAND_SLEEPING);
    world.addCollisionObject(o.get(), btBroadphaseProxy::StaticFilter,
                             btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    static_boxes.emplace_back(o->getBroadphaseHandle()->m_aabbMin, o->getBroadphaseHandle()->m_aabbMax);
    statics.push_back(std::move(o));
  }

  // a body Bullet moves only where it is put (Episode::Step puts it, step by step): the boat
  // strikes it as a static, and Bullet gives it the velocity of its move for the contact.
  btRigidBody* AddKinematic(btCollisionShape* shape, const btTransform& pose, Tag tag) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
    auto b = std::make_unique<btRigidBody>(info);
    // a body of no mass is made static; a static one the world leaves asleep where it was added
    // (its box never moves in the broadphase, so the boat would sail through it).
    b->setCollisionFlags((b->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
                         btCollisionObject::CF_KINEMATIC_OBJECT);
    b->setActivationState(DISABLE_DEACTIVATION);
    b->setWorldTransform(pose);
    b->setInterpolationWorldTransform(pose);
    b->setUserIndex(tag);
    world.addRigidBody(b.get());
    kinematics.push_back(std::move(b));
    return kinematics.back().get();
  }
};

}  // namespace tacksim
