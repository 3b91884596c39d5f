// Episode's world: the pool's walls, the obstacles (static, or kinematic when they move) and the
// boat's body; when a step may leave out the collision pass; and the contacts a step ends with.

#include "sim/episode_bullet.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace tacksim {

void Episode::BuildWorld() {
  const BoatParams& b = scene_.boat;
  const double g = scene_.physics.gravity_mps2;
  const Eigen::Vector3d cog = model_->mass.cog_hull;
  const MassProperties& mass = model_->mass;
  btDiscreteDynamicsWorld& world = bullet_->world;
  world.setGravity(btVector3(0, 0, -g));
  world.setForceUpdateAllAabbs(false);

  // the pool's walls, from below the keel to above the deck.
  const PoolParams& pool = scene_.pool;
  if (pool.walls) {
    const double t = pool.wall_thickness_m, h = pool.wall_height_m;
    const double zc = 0.5 * (h - kUnderwaterDepth), hz = 0.5 * (h + kUnderwaterDepth);
    const double W = pool.width_m, L = pool.length_m;
    struct WallBox {
      double cx, cy, hx, hy;
    } walls[] = {{-0.5 * t, 0.5 * L, 0.5 * t, 0.5 * L + t},
                 {W + 0.5 * t, 0.5 * L, 0.5 * t, 0.5 * L + t},
                 {0.5 * W, -0.5 * t, 0.5 * W + t, 0.5 * t},
                 {0.5 * W, L + 0.5 * t, 0.5 * W + t, 0.5 * t}};
    for (const WallBox& w : walls) {
      btTransform pose(btQuaternion::getIdentity(), btVector3(w.cx, w.cy, zc));
      bullet_->AddStatic(bullet_->Keep(new btBoxShape(btVector3(w.hx, w.hy, hz))), pose, kTagWall);
    }
  }
  // obstacles: boxes and upright cylinders standing in the water.
  for (const ObstacleParams& o : scene_.obstacles) {
    const double hz = kUnderwaterDepth;
    btCollisionShape* shape =
        o.cylinder()
            ? static_cast<btCollisionShape*>(new btCylinderShapeZ(btVector3(o.radius_m, o.radius_m, hz)))
            : static_cast<btCollisionShape*>(new btBoxShape(btVector3(0.5 * o.size_m.x(), 0.5 * o.size_m.y(), hz)));
    const Eigen::Vector2d c = ObstacleAt(o, 0.0).center;
    btTransform pose(btQuaternion(btVector3(0, 0, 1), o.yaw_rad), btVector3(c.x(), c.y(), 0.0));
    if (o.moving())
      bullet_->AddKinematic(bullet_->Keep(shape), pose, kTagObstacle);
    else
      bullet_->AddStatic(bullet_->Keep(shape), pose, kTagObstacle);
  }

  // the boat: hull box, keel fin and bulb in one compound body about the CoG.
  auto compound = std::make_unique<btCompoundShape>();
  const auto add_child = [&](btCollisionShape* s, const Eigen::Vector3d& centre_hull) {
    compound->addChildShape(btTransform(btQuaternion::getIdentity(), ToBt(centre_hull - cog)), bullet_->Keep(s));
  };
  const HullParams& hp = b.hull;
  add_child(new btBoxShape(btVector3(0.5 * hp.length_m, 0.5 * hp.beam_m, 0.5 * hp.depth_m)),
            Eigen::Vector3d(0, 0, 0.5 * hp.depth_m));
  const double fin_chord = b.keel.area_m2 / b.fin_depth_m;
  add_child(new btBoxShape(btVector3(0.5 * fin_chord, 0.003, 0.5 * b.fin_depth_m)),
            Eigen::Vector3d(b.keel_x_m, 0, -0.5 * b.fin_depth_m));
  add_child(new btCylinderShapeX(btVector3(0.5 * b.bulb_length_m, b.bulb_radius_m, b.bulb_radius_m)),
            b.BulbCentre());
  // Bullet takes a diagonal inertia; the parts all sit on the centreline, so only I_xz is
  // dropped (zero when the fin and hull share a station).
  const btVector3 inertia(mass.inertia_cog(0, 0), mass.inertia_cog(1, 1), mass.inertia_cog(2, 2));
  btRigidBody::btRigidBodyConstructionInfo info(mass.mass_kg, nullptr, compound.get(), inertia);
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  bullet_->boat = std::make_unique<btRigidBody>(info);
  for (int i = 0; i < compound->getNumChildShapes(); ++i) {
    // Bullet tests a part against a static by the part's world box: each of its half-sides is at
    // most the part's half-diagonal h (a row of a rotation is a unit vector), so the box lies
    // within √3·h of the part's centre in any orientation.
    const btCollisionShape* child = compound->getChildShape(i);
    btVector3 lo, hi;
    child->getAabb(btTransform::getIdentity(), lo, hi);  // about the part's own centre, margin included
    const double reach = compound->getChildTransform(i).getOrigin().length() + std::sqrt(3.0) * 0.5 * (hi - lo).length();
    bullet_->boat_reach_m = std::max(bullet_->boat_reach_m, reach);
  }
  bullet_->boat_shape = std::move(compound);
  btRigidBody* body = bullet_->boat.get();
  const StartParams& st = scene_.start;
  const btQuaternion q_start = btQuaternion(btVector3(0, 0, 1), st.heading_rad) * btQuaternion(btVector3(1, 0, 0), st.heel_rad);
  body->setCenterOfMassTransform(
      btTransform(q_start, btVector3(st.position_m.x(), st.position_m.y(), model_->z_equilibrium_m + st.heave_m)));
  const double c = std::cos(st.heading_rad), sn = std::sin(st.heading_rad);
  body->setLinearVelocity(btVector3(c * st.speed_mps - sn * st.sway_mps, sn * st.speed_mps + c * st.sway_mps, 0));
  body->setAngularVelocity(btVector3(0, 0, st.yaw_rate_rps));
  body->setActivationState(DISABLE_DEACTIVATION);
  body->setSleepingThresholds(0, 0);
  body->setUserIndex(kTagBoat);
  world.addRigidBody(body);
}

bool Episode::FarFromEverything() {
  // the collision pass of this step sees the boat where it is now. Each step moves it at most
  // physics.max_speed_mps·dt (a faster one ends the episode as diverged before the next pass),
  // so a clearance of d beyond the boat's reach stays positive for d / (max speed·dt) steps.
  if (far_steps_left_ > 0) {
    --far_steps_left_;
    return true;
  }
  const btVector3 p = ToBt(state_.p_world);
  double d = kInf;
  for (const auto& [lo, hi] : bullet_->static_boxes) {
    const btVector3 gap(std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()}), std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()}),
                        std::max({lo.z() - p.z(), 0.0, p.z() - hi.z()}));
    d = std::min(d, static_cast<double>(gap.length()));
  }
  d -= bullet_->boat_reach_m + kFreeStepSlack;
  if (!(d > 0.0)) return false;
  const double per_step = scene_.physics.max_speed_mps * model_->dt_s;
  far_steps_left_ = static_cast<long>(std::min(1e6, std::floor(d / per_step)));
  return true;
}

void Episode::AddOtherBoats(size_t n) {
  const HullParams& h = scene_.boat.hull;
  ObstacleParams box;  // the hull's footprint, for the clearance
  box.size_m = {h.length_m, h.beam_m};
  box.center_m = {-1000.0, -1000.0};
  for (size_t i = 0; i < n; ++i) {
    btCollisionShape* shape = bullet_->Keep(new btBoxShape(btVector3(0.5 * h.length_m, 0.5 * h.beam_m, kUnderwaterDepth)));
    btRigidBody* b = bullet_->AddKinematic(shape, btTransform(btQuaternion::getIdentity(), btVector3(-1000.0, -1000.0, 0.0)),
                                           kTagOtherBoat);
    b->setUserIndex2(static_cast<int>(others_));
    footprints_.emplace_back(box);
    ++others_;
  }
}

void Episode::PlaceOtherBoats(const std::vector<BoatPlace>& places) {
  const size_t k0 = bullet_->kinematics.size() - others_, f0 = footprints_.size() - others_;
  for (size_t i = 0; i < others_ && i < places.size(); ++i) {
    const BoatPlace& p = places[i];
    const Eigen::Vector2d c = p.in_water ? p.p_world : Eigen::Vector2d(-1000.0 - 10.0 * i, -1000.0);
    btRigidBody* b = bullet_->kinematics[k0 + i].get();
    b->setWorldTransform(btTransform(btQuaternion(btVector3(0, 0, 1), p.yaw_rad), btVector3(c.x(), c.y(), 0.0)));
    Footprint& f = footprints_[f0 + i];
    f.center = c;
    f.cos_yaw = std::cos(p.yaw_rad);
    f.sin_yaw = std::sin(p.yaw_rad);
  }
  wakes_.clear();
  if (scene_.fleet.wake.enabled)
    for (const BoatPlace& p : places)
      if (p.in_water) wakes_.push_back(p.wake);
  if (scene_.fleet.see_boats) guidance_->SeeOtherBoats(places);
}

void Episode::EndAs(Outcome o) {
  if (!done()) outcome_ = o;
}

void Episode::CheckOutcome() {
  // contacts from this step's collision pass: obstacle (or another boat) first, then walls.
  bool wall = false, obstacle = false;
  btCollisionDispatcher& d = bullet_->dispatcher;
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    const btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    const int a = m->getBody0()->getUserIndex(), c = m->getBody1()->getUserIndex();
    if (a != kTagBoat && c != kTagBoat) continue;
    const int other = a == kTagBoat ? c : a;
    for (int j = 0; j < m->getNumContacts(); ++j) {
      if (m->getContactPoint(j).getDistance() > kContactDistance) continue;
      obstacle |= other == kTagObstacle || other == kTagOtherBoat;
      wall |= other == kTagWall;
      if (other == kTagOtherBoat && struck_boat_ < 0)
        struck_boat_ = (a == kTagBoat ? m->getBody1() : m->getBody0())->getUserIndex2();
    }
  }
  if (run_to_timeout_) {
    // a contact is recorded where it begins (touches within half a second of the last are the
    // same contact, rubbing along); the run goes on.
    for (const auto& [now, last, kind] : {std::tuple<bool, double*, Outcome>{obstacle, &obstacle_last_s_, Outcome::kCollision},
                                          {wall, &wall_last_s_, Outcome::kWall}}) {
      if (!now) continue;
      if (time_s() - *last > 0.5) contacts_.push_back({time_s(), kind});
      *last = time_s();
    }
    if (time_s() >= scene_.episode.timeout_s - 1e-9) outcome_ = Outcome::kTimeout;
    return;
  }
  const double to_goal = (state_.p_world.head<2>() - scene_.goal.position_m).norm();
  if (obstacle) {
    outcome_ = Outcome::kCollision;
  } else if (wall) {
    outcome_ = Outcome::kWall;
  } else if (to_goal <= scene_.goal.radius_m) {
    outcome_ = Outcome::kGoal;
  } else if (command_.end != Outcome::kRunning) {
    outcome_ = command_.end;
  } else if (time_s() >= scene_.episode.timeout_s - 1e-9) {
    outcome_ = Outcome::kTimeout;
  }
}

}  // namespace tacksim
