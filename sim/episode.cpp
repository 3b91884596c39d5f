#include "sim/episode.h"

#include "base/error.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <tuple>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "models/foil.h"
#include "models/hull.h"
#include "models/wind.h"
#include "sim/episode_bullet.h"

namespace tacksim {
namespace {

std::string Fmt(const char* fmt, double a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

}  // namespace

Wrench ForceBreakdown::Total() const {
  Wrench w;
  for (const Wrench& s : by_source) w += s;  // fixed order: sail, windage, keel, rudder, hull, hydro
  return w;
}

SceneModel::SceneModel(Scene s)
    : scene(std::move(s)),
      dt_s(1.0 / scene.physics.rate_hz),
      control_every(scene.StepsPer(scene.control.rate_hz)),
      mocap_every(scene.StepsPer(scene.sensors.mocap.rate_hz)),
      log_every(scene.StepsPer(scene.episode.log_rate_hz)),
      gust_every(scene.StepsPer(scene.wind.gusts.update_hz)),
      wind(scene.wind) {
  const BoatParams& b = scene.boat;
  const double g = scene.physics.gravity_mps2;
  const double rho_w = scene.physics.water_density_kgm3;

  // mass properties and the geometry of the force points, relative to the CoG.
  mass = ComputeMassProperties(b);
  const Eigen::Vector3d cog = mass.cog_hull;
  columns = BuildHullColumns(b.hull, cog, b.appendage_volume_m3, b.BulbCentre());
  r_keel = b.KeelCp() - cog;
  r_rudder = b.rudder_cp_m - cog;
  r_hull = b.HullCentre() - cog;
  r_windage = b.windage_center_m - cog;
  r_masthead = b.mast_m + Eigen::Vector3d(0, 0, b.sail_ce_height_m) - cog;
  added_mass = b.added_mass_surge > 0.0 || b.added_mass_sway > 0.0 || b.added_inertia_yaw > 0.0;
  added_mass_factors = Eigen::Vector3d(1.0 / (1.0 + b.added_mass_surge), 1.0 / (1.0 + b.added_mass_sway),
                                       1.0 / (1.0 + b.added_inertia_yaw));

  // float height upright in calm water: ρ·V(z) = m, V falls as z rises (bisection).
  double lo = -2.0 - b.hull.depth_m, hi = 2.0 + b.hull.depth_m;
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double v = Hydrostatics(columns, rho_w, g, mid, Eigen::Matrix3d::Identity()).volume_m3;
    (rho_w * v > mass.mass_kg ? lo : hi) = mid;
  }
  z_equilibrium_m = 0.5 * (lo + hi);

  outline_body = HullOutline(b.hull, cog);
  for (const Eigen::Vector2d& q : outline_body) outline_reach_m = std::max(outline_reach_m, q.norm());
  for (const ObstacleParams& o : scene.obstacles) footprints.emplace_back(PlacedAt(o, 0.0));
}

std::shared_ptr<const SceneModel> MakeSceneModel(const Scene& scene) {
  // an episode sails one boat: a pool of several is sailed by sim/fleet.h, which gives each boat
  // its own scene (Scene::AsBoat) and the others as bodies in its world.
  scene.RequireOneBoat();
  return std::make_shared<const SceneModel>(scene);
}

Episode::Episode(const Scene& scene, uint64_t seed, std::unique_ptr<Guidance> guidance, double settle_s)
    : Episode(MakeSceneModel(scene), seed, std::move(guidance), settle_s) {}

Episode::Episode(std::shared_ptr<const SceneModel> model, uint64_t seed, std::unique_ptr<Guidance> guidance,
                 double settle_s)
    : model_(std::move(model)),
      scene_(model_->scene),
      settle_s_(settle_s),
      guidance_(std::move(guidance)),
      rng_(seed),
      bullet_(std::make_unique<Bullet>()),
      gust_speed_({scene_.wind.gusts.speed_sigma_mps, scene_.wind.gusts.speed_tau_s}, model_->gust_every * model_->dt_s),
      gust_direction_({scene_.wind.gusts.direction_sigma_rad, scene_.wind.gusts.direction_tau_s},
                      model_->gust_every * model_->dt_s),
      blower_jitter_({scene_.wind.gusts.blower_jitter_frac, scene_.wind.gusts.blower_jitter_tau_s},
                     model_->gust_every * model_->dt_s),
      mocap_line_(scene_.sensors.mocap.latency_s),
      pid_(scene_.control.pid, scene_.control.rudder.max_rad),
      surge_(scene_.control.tack.speed_window_s),
      helm_(scene_.control.tack, scene_.control.upwind_rad, scene_.control.no_go_rad),
      command_line_(scene_.control.latency_s),
      rudder_(scene_.control.rudder),
      sheet_(scene_.control.sail) {
  footprints_ = model_->footprints;
  for (size_t i = 0; i < scene_.obstacles.size(); ++i)
    if (scene_.obstacles[i].moving()) moving_.push_back(i);
  BuildWorld();

  // start trimmed for the wind where the boat stands, rudder amidships, holding the start heading.
  gusts_.blower_scale.assign(scene_.wind.blowers.size(), 1.0);
  command_.heading_rad = scene_.start.heading_rad;
  ReadState();
  ComputeForces();
  const double sheet0 = TrimSheet(scene_.control.trim, awa_rad_);
  sheet_ = Servo(scene_.control.sail, sheet0);
  sheet_.SetTarget(sheet0);
  ComputeForces();
  stats_.min_clearance_m =
      Clearance(footprints_, model_->outline_body, state_.p_world.head<2>(), state_.yaw_rad);
  Log();
}

Episode::~Episode() = default;

void Episode::ReadState() {
  const btRigidBody* body = bullet_->boat.get();
  const btTransform& tf = body->getCenterOfMassTransform();
  const btMatrix3x3& basis = tf.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) state_.R_world_body(i, j) = basis[i][j];
  state_.p_world = FromBt(tf.getOrigin());
  state_.v_world = FromBt(body->getLinearVelocity());
  state_.w_world = FromBt(body->getAngularVelocity());
  state_.v_body = state_.R_world_body.transpose() * state_.v_world;
  state_.w_body = state_.R_world_body.transpose() * state_.w_world;
  const Eigen::Vector3d rpy = EulerZyx(state_.R_world_body);
  state_.roll_rad = rpy.x();
  state_.pitch_rad = rpy.y();
  state_.yaw_rad = rpy.z();
}

void Episode::Sense() {
  // motion capture: sample the true pose at its rate, add noise, deliver it after its latency.
  const double t = time_s();
  if (step_ % model_->mocap_every == 0) {
    const MocapParams& m = scene_.sensors.mocap;
    SensedPose s;
    s.valid = true;
    s.stamp_s = t;
    const double nx = rng_.Normal(), ny = rng_.Normal(), nyaw = rng_.Normal();
    s.p_world = state_.p_world.head<2>() + m.noise_m * Eigen::Vector2d(nx, ny);
    s.yaw_rad = WrapAngle(state_.yaw_rad + m.yaw_noise_rad * nyaw);
    s.z_m = state_.p_world.z();
    s.roll_rad = state_.roll_rad;
    s.pitch_rad = state_.pitch_rad;
    mocap_line_.Push(t, s);
  }
  if (mocap_line_.Pop(t, &sensed_)) surge_.Add(sensed_.stamp_s, sensed_.p_world, sensed_.yaw_rad);
}

void Episode::set_actuator_source(ActuatorSource s) {
  actuator_source_ = std::move(s);
  double rudder = 0.0, sheet = 0.0;
  if (actuator_source_ && actuator_source_(time_s(), &rudder, &sheet)) {
    rudder_ = Servo(scene_.control.rudder, rudder);
    sheet_ = Servo(scene_.control.sail, sheet);
  }
}

void Episode::Control() {
  // at the control rate: guidance sets a heading, the PID turns it into a rudder command, the
  // trim law turns the vane's apparent wind angle into a sheet command; both go over the link.
  const double t = time_s();
  if (step_ % model_->control_every == 0) {
    Commands c;
    if (sensed_.valid) {
      command_ = guidance_->Update(sensed_, t);
      order_ = helm_.Update(command_.heading_rad, sensed_.yaw_rad, surge_, t, command_.bear_away_max_rad);
      // the integral would carry the manoeuvre's large errors into the leg after it.
      if (order_.bearing_away || order_.rudder_sign < 0.0) pid_.ClearIntegral();
      c.rudder_rad = order_.rudder_sign * pid_.Update(order_.heading_rad, sensed_.yaw_rad, model_->control_every * model_->dt_s);
    }
    c.sheet_rad = TrimSheet(scene_.control.trim, awa_rad_);
    if (order_.ease_sheet) c.sheet_rad = scene_.control.trim.sheet_max_rad;
    else if (order_.bearing_away) c.sheet_rad = std::min(c.sheet_rad + scene_.control.tack.ease_rad, scene_.control.trim.sheet_max_rad);
    command_line_.Push(t, c);
  }
  Commands due;
  if (command_line_.Pop(t, &due)) {
    rudder_.SetTarget(due.rudder_rad);
    sheet_.SetTarget(due.sheet_rad);
  }
  double rudder = 0.0, sheet = 0.0;
  if (actuator_source_ && actuator_source_(t, &rudder, &sheet)) {
    rudder_.SetTarget(rudder);
    sheet_.SetTarget(sheet);
  }
  rudder_.Step(model_->dt_s);
  sheet_.Step(model_->dt_s);
}

void Episode::StepGusts() {
  // Ornstein–Uhlenbeck gusts, exact update over 1/update_hz, held in between.
  const GustParams& g = scene_.wind.gusts;
  if (!g.enabled || step_ % model_->gust_every != 0) return;
  gusts_.speed_mps = gust_speed_.Step(0.0, gusts_.speed_mps, rng_.Normal());
  gusts_.direction_rad = gust_direction_.Step(0.0, gusts_.direction_rad, rng_.Normal());
  for (double& s : gusts_.blower_scale) s = blower_jitter_.Step(1.0, s, rng_.Normal());
}

bool Episode::ComputeForces() {
  const PhysicsParams& ph = scene_.physics;
  const BoatParams& b = scene_.boat;
  const SceneModel& m = *model_;
  const Eigen::Matrix3d& R = state_.R_world_body;
  const Eigen::Matrix3d Rt = R.transpose();
  const Eigen::Vector3d& p = state_.p_world;
  const auto point_velocity = [&](const Eigen::Vector3d& r) {
    return Eigen::Vector3d(state_.v_body + state_.w_body.cross(r));
  };
  ForceBreakdown& w = forces_;

  // sail: the wind is sampled once, on the mast at the centre of effort's height (the jets vary
  // over metres, the boom swings the centre of effort by centimetres). The vane there sets the
  // boom; the flow past the centre of effort, which swings with the boom, makes the force.
  const Eigen::Vector3d masthead = p + R * m.r_masthead;
  wind_at_sail_ = (live_wind_ ? *live_wind_ : m.wind).Velocity(gusts_, masthead);
  // in the other boats' wind shadows (several boats in one pool, fleet.wake)
  if (!wakes_.empty()) wind_at_sail_ *= WakeFactor(wakes_, scene_.fleet.wake.decay, masthead.head<2>());
  const Eigen::Vector3d wind_body = Rt * wind_at_sail_;
  const Eigen::Vector3d apparent_masthead = wind_body - point_velocity(m.r_masthead);
  awa_rad_ = ApparentWindAngle(apparent_masthead);
  boom_rad_ = BoomAngle(sheet_.angle(), awa_rad_);
  const Eigen::Vector2d chord_sail = ChordAft(boom_rad_);
  const Eigen::Vector3d r_ce =
      m.r_masthead + b.sail_ce_aft_m * Eigen::Vector3d(chord_sail.x(), chord_sail.y(), 0);
  const Eigen::Vector3d v_app_ce = wind_body - point_velocity(r_ce);
  w[kSail] = ForceAt(FoilForce(b.sail, ph.air_density_kgm3, chord_sail, v_app_ce), r_ce);
  if (others_ > 0) {
    // this sail's shadow on the other boats: where the apparent wind takes it, as strong as the
    // sail's force along that wind.
    const Eigen::Vector3d app = R * apparent_masthead;
    const Eigen::Vector2d a2 = app.head<2>();
    const double q_area = 0.5 * ph.air_density_kgm3 * a2.squaredNorm() * b.sail.area_m2;
    const Eigen::Vector3d f_world = R * w[kSail].force;
    sail_wake_.p_world = masthead.head<2>();
    sail_wake_.apparent_mps = a2;
    sail_wake_.thrust_coefficient = q_area > 0.0 ? std::max(0.0, f_world.head<2>().dot(a2.normalized()) / q_area) : 0.0;
    sail_wake_.radius_m = std::sqrt(b.sail.area_m2 / kPi);
  }
  // windage of mast, rigging and topsides, in the air's flow at its centre (same wind field).
  const Eigen::Vector3d v_app_windage = wind_body - point_velocity(m.r_windage);
  w[kWindage] =
      ForceAt(BluffDrag(b.windage_cda_m2, ph.air_density_kgm3, v_app_windage), m.r_windage);

  // keel and rudder in the water's flow past them (current, minus the point's own motion).
  const Eigen::Vector3d current_body = Rt * CurrentVelocity(scene_.current, wind_at_sail_);
  static const Eigen::Vector2d kKeelChord = ChordAft(0.0);  // the keel is not turned
  w[kKeel] = ForceAt(FoilForce(b.keel, ph.water_density_kgm3, kKeelChord,
                               current_body - point_velocity(m.r_keel)),
                     m.r_keel);
  // positive rudder puts the trailing edge to port and turns the bow to port.
  w[kRudder] = ForceAt(FoilForce(b.rudder, ph.water_density_kgm3, ChordAft(-rudder_.angle()),
                                 current_body - point_velocity(m.r_rudder)),
                       m.r_rudder);
  w[kHull] =
      HullWrench(b.hull, ph.water_density_kgm3, ph.water_viscosity_m2ps, ph.gravity_mps2,
                 point_velocity(m.r_hull) - current_body, state_.w_body, m.r_hull, Rt.col(2));
  w[kHydrostatics] =
      Hydrostatics(m.columns, ph.water_density_kgm3, ph.gravity_mps2, p.z(), R).wrench;

  for (int i = 0; i < ForceBreakdown::kCount; ++i) {
    if (!w.by_source[i].IsFinite()) {
      SetDiverged(std::string(ForceBreakdown::kNames[i]) + " wrench is NaN" +
                  Fmt(" at t=%.2f s", time_s()));
      return false;
    }
  }
  return true;
}

void Episode::SetDiverged(const std::string& why) {
  outcome_ = Outcome::kDiverged;
  diverged_reason_ = why;
}

void Episode::SenseAhead() {
  if (done() || sensed_ahead_) return;
  Sense();
  sensed_ahead_ = true;
}

void Episode::Step() {
  if (done()) return;
  if (!sensed_ahead_) Sense();
  sensed_ahead_ = false;
  Control();
  StepGusts();
  if (!ComputeForces()) {
    Log();
    return;
  }
  // one Bullet step of exactly dt with this step's forces; Bullet clears them afterwards.
  Wrench total = forces_.Total();
  if (model_->added_mass) {
    // added mass: (m + m_a)·a = F along surge and sway, (I + I_a)·ṙ = N in yaw, and Bullet's body
    // has m and I, so it is given F·m/(m + m_a) and N·I/(I + I_a). The water's weight and
    // buoyancy are not the water's inertia: the hydrostatic wrench goes as it is. (The Munk
    // moment and the other cross terms of a rotating frame are left out.)
    const Wrench& h = forces_[kHydrostatics];
    const Eigen::Vector3d& k = model_->added_mass_factors;
    total.force.x() = h.force.x() + (total.force.x() - h.force.x()) * k.x();
    total.force.y() = h.force.y() + (total.force.y() - h.force.y()) * k.y();
    total.torque.z() = h.torque.z() + (total.torque.z() - h.torque.z()) * k.z();
  }
  btRigidBody* body = bullet_->boat.get();
  body->applyCentralForce(ToBt(state_.R_world_body * total.force));
  body->applyTorque(ToBt(state_.R_world_body * total.torque));
  // the moving obstacles where they are at the end of the step (a kinematic body with another
  // body in the world: no free steps, BulletWorld::CanStepFree).
  const double t_next = static_cast<double>(step_ + 1) * model_->dt_s;
  for (size_t k = 0; k < moving_.size(); ++k) {
    const size_t i = moving_[k];
    const Eigen::Vector2d c = ObstacleAt(scene_.obstacles[i], t_next).center;
    btTransform pose = bullet_->kinematics[k]->getWorldTransform();
    pose.setOrigin(btVector3(c.x(), c.y(), 0.0));
    bullet_->kinematics[k]->setWorldTransform(pose);
    footprints_[i].center = c;
  }
  bullet_->world.free_step = free_steps_ && FarFromEverything();
  bullet_->world.stepSimulation(model_->dt_s, 0, model_->dt_s);
  ++step_;

  const Eigen::Vector2d p_before = state_.p_world.head<2>();
  ReadState();
  if (!state_.p_world.allFinite() || !state_.v_world.allFinite() || !state_.w_world.allFinite()) {
    SetDiverged("boat state is not finite" + Fmt(" at t=%.2f s", time_s()));
  } else if (state_.v_world.norm() > scene_.physics.max_speed_mps) {
    SetDiverged(Fmt("boat speed %.1f m/s", state_.v_world.norm()) + " exceeds physics.max_speed_mps" +
                Fmt(" at t=%.2f s", time_s()));
  }
  if (!done()) {
    stats_.path_length_m += (state_.p_world.head<2>() - p_before).norm();
    // the outline lies within its reach of the CoG: test it only when that could set a new minimum.
    const Eigen::Vector2d p_xy = state_.p_world.head<2>();
    double lower = kInf;
    for (const Footprint& f : footprints_) lower = std::min(lower, f.Distance(p_xy) - model_->outline_reach_m);
    if (lower < stats_.min_clearance_m)
      stats_.min_clearance_m = std::min(stats_.min_clearance_m, Clearance(footprints_, model_->outline_body, p_xy, state_.yaw_rad));
    stats_.max_abs_roll_rad = std::max(stats_.max_abs_roll_rad, std::abs(state_.roll_rad));
    // tracking error of the set heading, outside the helm's tack manoeuvres (whose overshoot and
    // backing down depart from it on purpose).
    if (time_s() >= settle_s_ - 1e-9 && !order_.Manoeuvring()) {
      const double e = WrapAngle(command_.heading_rad - state_.yaw_rad);
      stats_.heading_sq_sum += e * e;
      ++stats_.heading_samples;
    }
    CheckOutcome();
  }
  if (logging_ && (step_ % model_->log_every == 0 || done())) Log();
}

void Episode::SetBlowerSpeeds(const std::vector<double>& speed_mps) {
  WindFieldParams w = scene_.wind;
  if (speed_mps.size() != w.blowers.size())
    throw std::invalid_argument(Fmt("%zu blower speeds for ", speed_mps.size()) + Fmt("%zu blowers", w.blowers.size()));
  for (size_t i = 0; i < speed_mps.size(); ++i) {
    if (!(speed_mps[i] >= 0.0) || !std::isfinite(speed_mps[i]))
      throw std::invalid_argument(Fmt("blower %zu: speed must be finite and >= 0", i));
    w.blowers[i].speed_mps = speed_mps[i];
  }
  live_wind_ = std::make_unique<WindField>(w);
}

long Episode::free_steps_taken() const { return bullet_->world.free_steps_taken; }

Outcome Episode::Run() {
  while (!done()) Step();
  return outcome_;
}

void Episode::Log() {
  // room for a whole run at once: growing the rows by doubling cost a tenth of an episode in
  // copies and page faults.
  if (rows_.empty()) {
    const double steps = scene_.episode.timeout_s * scene_.physics.rate_hz;
    rows_.reserve(static_cast<size_t>(std::max(0.0, steps) / model_->log_every) + 2);
  }
  const BoatState& s = state_;
  TrajectoryRow r;
  r.t = time_s();
  r.x = s.p_world.x();
  r.y = s.p_world.y();
  r.z = s.p_world.z();
  r.roll = s.roll_rad;
  r.pitch = s.pitch_rad;
  r.yaw = s.yaw_rad;
  r.u = s.v_body.x();
  r.v = s.v_body.y();
  r.r = s.w_body.z();
  r.rudder = rudder_.angle();
  r.sail = boom_rad_;
  r.sheet = sheet_.angle();
  r.heading_set = command_.heading_rad;
  r.mode = command_.mode;
  r.action = command_.action;
  r.cell_col = command_.cell_col;
  r.cell_row = command_.cell_row;
  r.clearance = Clearance(footprints_, model_->outline_body, s.p_world.head<2>(), s.yaw_rad);
  r.wind_x = wind_at_sail_.x();
  r.wind_y = wind_at_sail_.y();
  r.awa = awa_rad_;
  r.mocap_x = sensed_.valid ? sensed_.p_world.x() : kInf;
  r.mocap_y = sensed_.valid ? sensed_.p_world.y() : kInf;
  r.mocap_yaw = sensed_.valid ? sensed_.yaw_rad : kInf;
  rows_.push_back(std::move(r));
  for (const size_t i : moving_) {
    const ObstaclePose o = obstacle(i);
    obstacle_log_.insert(obstacle_log_.end(), {o.center.x(), o.center.y(), o.velocity.x(), o.velocity.y()});
  }
}

}  // namespace tacksim
