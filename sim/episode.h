#pragma once
// one closed-loop run of the boat in the pool: a fresh Bullet world, the wind and current
// fields, the sensors, the controller and the actuators, stepped at a fixed rate.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "models/boat.h"
#include "models/geometry.h"
#include "models/hydrostatics.h"
#include "models/wind.h"
#include "models/wrench.h"
#include "sim/control.h"
#include "sim/rng.h"
#include "sim/scene.h"

namespace tacksim {

/// True state of the boat's centre of gravity (pool frame unless named body).
struct BoatState {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_body = Eigen::Vector3d::Zero();
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  ///< Z-Y-X Euler angles
};

/// The sources of force on the boat, in the fixed order in which they are summed.
enum ForceSource : int { kSail, kWindage, kKeel, kRudder, kHull, kHydrostatics, kForceSourceCount };

/// The wrench of each source in the last step: body frame, about the centre of gravity.
struct ForceBreakdown {
  static constexpr int kCount = kForceSourceCount;
  static constexpr const char* kNames[kCount] = {"sail", "windage", "keel", "rudder", "hull", "hydrostatics"};
  Wrench by_source[kCount];
  const Wrench& operator[](ForceSource s) const { return by_source[s]; }
  Wrench& operator[](ForceSource s) { return by_source[s]; }
  Wrench Total() const;
};

/// What motion capture delivered last: a delayed, noisy pose.
struct SensedPose {
  bool valid = false;
  double stamp_s = 0.0;  ///< when the sample was taken
  Eigen::Vector2d p_world = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  /// the rest of the rigid body's pose at the sample, without noise (a capture frame's height,
  /// roll and pitch; guidance reads none of them)
  double z_m = 0.0, roll_rad = 0.0, pitch_rad = 0.0;
};

enum class Outcome { kRunning, kGoal, kGoalAdjacent, kCollision, kWall, kTimeout, kDiverged };
const char* OutcomeName(Outcome o);

/// Which layer of guidance is steering: a held heading, the coarse or the fine maze, or the
/// approach to the goal point once the maze is over.
enum class GuidanceMode { kHold, kCoarse, kFine, kGoal };
const char* GuidanceModeName(GuidanceMode m);

/// What guidance did at a tick: a maze move, or one of its own manoeuvres (none for a held heading).
enum class GuidanceAction { kNone, kLeft, kRight, kUp, kApproach, kRecover, kHold };
const char* GuidanceActionName(GuidanceAction a);  ///< "" for kNone

/// What guidance asks of the PID at one control tick.
struct GuidanceCommand {
  double heading_rad = 0.0;
  GuidanceMode mode = GuidanceMode::kHold;
  GuidanceAction action = GuidanceAction::kNone;
  int cell_col = -1, cell_row = -1;  ///< the maze cell guidance sees the boat in (-1: none)
  Outcome end = Outcome::kRunning;   ///< guidance may end the run (goal_adjacent)
  double bear_away_max_rad = kInf;   ///< how far past `heading_rad` the helm may bear away
};

/// Another boat of the pool where it is (sim/fleet.h): its centre, velocity and yaw, whether it
/// is still in the water (a boat whose run is over is not), and its sail's wind shadow.
struct BoatPlace {
  Eigen::Vector2d p_world{0.0, 0.0}, v_world{0.0, 0.0};
  double yaw_rad = 0.0;
  bool in_water = true;
  SailWake wake;
};

/// The layer above the PID: a fixed heading here, the Q-table executor later.
class Guidance {
 public:
  virtual ~Guidance() = default;
  virtual GuidanceCommand Update(const SensedPose& sensed, double t_s) = 0;
  /// The other boats of the pool as they are now (called before each step of a fleet's boat
  /// whose scene has `fleet.see_boats`); guidance that keeps clear of them reads it.
  virtual void SeeOtherBoats(const std::vector<BoatPlace>& /*others*/) {}
};

/// Holds one heading.
class HoldHeading : public Guidance {
 public:
  explicit HoldHeading(double heading_rad) : heading_rad_(heading_rad) {}
  GuidanceCommand Update(const SensedPose&, double) override {
    GuidanceCommand c;
    c.heading_rad = heading_rad_;
    return c;
  }

 private:
  double heading_rad_;
};

/// Follows the heading its owner sets between steps (Python's Env, tacksim serve).
class FollowHeading : public Guidance {
 public:
  explicit FollowHeading(const double* heading_rad) : heading_rad_(heading_rad) {}
  GuidanceCommand Update(const SensedPose&, double) override {
    GuidanceCommand c;
    c.heading_rad = *heading_rad_;
    return c;
  }

 private:
  const double* heading_rad_;
};

/// One row of trajectory.csv (SI units, radians).
struct TrajectoryRow {
  double t, x, y, z, roll, pitch, yaw, u, v, r;
  double rudder, sail, sheet, heading_set;
  GuidanceMode mode;
  GuidanceAction action;
  int cell_col, cell_row;
  double clearance;
  double wind_x, wind_y, awa;
  double mocap_x, mocap_y, mocap_yaw;
};

/// Running totals over the episode, for summary.json.
struct EpisodeStats {
  double min_clearance_m = kInf;
  double path_length_m = 0.0;
  double heading_sq_sum = 0.0;  ///< Σ (set − true yaw)² over steps after the settle time, outside tack manoeuvres
  long heading_samples = 0;
  double max_abs_roll_rad = 0.0;
  double HeadingRms() const { return heading_samples ? std::sqrt(heading_sq_sum / heading_samples) : 0.0; }
};

/// What follows from a scene alone (MuJoCo's model beside its data): the scene itself, the
/// boat's mass properties and floating height, its hull columns and force points, the obstacles'
/// footprints, the wind field and the step counts of every rate. Computed once and shared,
/// read-only, by every episode of the scene (a batch's threads included).
struct SceneModel {
  explicit SceneModel(Scene s);

  Scene scene;
  double dt_s;
  int control_every, mocap_every, log_every, gust_every;  ///< physics steps per tick of each
  MassProperties mass;
  HullColumns columns;
  double z_equilibrium_m = 0.0;  ///< CoG height floating upright in calm water
  Eigen::Vector3d r_keel, r_rudder, r_hull, r_masthead, r_windage;  ///< body frame, from the CoG
  /// Added mass as what of the surge and sway forces and the yaw moment the rigid body feels:
  /// m / (m + m_a) and I / (I + I_a); all 1 without added mass (and then not applied at all).
  Eigen::Vector3d added_mass_factors = Eigen::Vector3d::Ones();
  bool added_mass = false;
  std::vector<Eigen::Vector2d> outline_body;
  double outline_reach_m = 0.0;  ///< farthest outline point from the CoG
  std::vector<Footprint> footprints;
  WindField wind;
};

/// The model of `scene`, to share between episodes.
std::shared_ptr<const SceneModel> MakeSceneModel(const Scene& scene);

class Episode {
 public:
  /// A fresh world for `scene`; all randomness from `seed`. Heading errors count toward the
  /// RMS from `settle_s` on.
  Episode(const Scene& scene, uint64_t seed, std::unique_ptr<Guidance> guidance,
          double settle_s = 5.0);
  /// The same on a model shared with other episodes.
  Episode(std::shared_ptr<const SceneModel> model, uint64_t seed, std::unique_ptr<Guidance> guidance,
          double settle_s = 5.0);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  /// One physics step; does nothing once the episode is done.
  void Step();
  /// The sensing half of the next Step, run now (once; Step then skips it): motion capture's
  /// sample due at this step is delivered, so that a caller can see what guidance will be given
  /// before the step's control runs (Python's maze mode ends its steps there).
  void SenseAhead();
  /// Whether the next Step is a control tick (guidance and the PID run in it).
  bool ControlDue() const { return step_ % model_->control_every == 0; }
  /// What motion capture delivered last (valid once its first sample has arrived).
  const SensedPose& sensed() const { return sensed_; }
  /// The vane's apparent wind angle in the last step, rad (0 from dead ahead, + from port).
  double awa_rad() const { return awa_rad_; }
  /// Steps until an outcome other than kRunning.
  Outcome Run();
  /// Whether steps append trajectory rows (on by default; batches turn it off).
  void set_logging(bool on) { logging_ = on; }
  /// Recorded actuator positions to replay: called every step with the time; when it returns
  /// true the rudder and sheet servos are sent straight to the values it gives (no PID, no trim
  /// law, no link delay), while guidance and sensing run as usual. The servos start at rest where
  /// the source's values at the current time put them: a replay starts in the middle of a run,
  /// with the rudder and sheet already where the log had them.
  using ActuatorSource = std::function<bool(double t_s, double* rudder_rad, double* sheet_rad)>;
  void set_actuator_source(ActuatorSource s);

  /// For replays of real logs: contacts with the walls and obstacles (and reaching the goal) are
  /// recorded in contacts() instead of ending the run, which then ends at the timeout (or on
  /// diverging). Touches within 0.5 s of the last are one contact.
  void set_run_to_timeout(bool on) { run_to_timeout_ = on; }
  struct Contact {
    double t_s;    ///< when it began
    Outcome kind;  ///< kWall or kCollision (an obstacle)
  };
  const std::vector<Contact>& contacts() const { return contacts_; }
  bool done() const { return outcome_ != Outcome::kRunning; }
  Outcome outcome() const { return outcome_; }
  const std::string& diverged_reason() const { return diverged_reason_; }
  double time_s() const { return static_cast<double>(step_) * model_->dt_s; }
  /// Obstacle i's centre and velocity now (a moving one's on its path).
  ObstaclePose obstacle(size_t i) const { return ObstacleAt(model_->scene.obstacles[i], time_s()); }
  /// Several boats in one pool (sim/fleet.h): `n` other boats of this episode's hull, as
  /// kinematic boxes its boat strikes (outcome `collision`, struck_boat() says which) and measures
  /// its clearance against; out of the water until placed. Call before the first Step.
  void AddOtherBoats(size_t n);
  /// Where the other boats will be at the end of the next Step, in the order added; a boat not
  /// in the water (its run over) is put far outside the pool. With `fleet.wake.enabled` their
  /// sails' shadows slow the wind at this boat's sail in the next Step; with `fleet.see_boats`
  /// guidance is shown them (Guidance::SeeOtherBoats).
  using BoatPlace = tacksim::BoatPlace;
  void PlaceOtherBoats(const std::vector<BoatPlace>& places);
  /// This boat's sail's wind shadow as the last step left it (for the other boats of a pool).
  const SailWake& sail_wake() const { return sail_wake_; }
  /// The other boat this one struck (its index as added), or -1.
  int struck_boat() const { return struck_boat_; }
  /// Ends the run now with `o` (another boat struck this one in that boat's world).
  void EndAs(Outcome o);
  /// The obstacles' footprints now (the moving ones where they are; then the other boats').
  const std::vector<Footprint>& footprints() const { return footprints_; }
  /// The indices of the scene's moving obstacles, in order.
  const std::vector<size_t>& moving_obstacles() const { return moving_; }
  /// For each logged trajectory row, each moving obstacle's x, y, vx, vy (m, m/s).
  const std::vector<double>& obstacle_log() const { return obstacle_log_; }
  long steps() const { return step_; }
  const BoatState& state() const { return state_; }
  const ForceBreakdown& forces() const { return forces_; }
  const std::vector<TrajectoryRow>& trajectory() const { return rows_; }
  const EpisodeStats& stats() const { return stats_; }
  const MassProperties& mass() const { return model_->mass; }
  const Scene& scene() const { return model_->scene; }
  /// Depth of the keel line below the water at the present pose (upright reading), m.
  double Draft() const { return -(state_.p_world.z() - model_->mass.cog_hull.z()); }
  double rudder_rad() const { return rudder_.angle(); }
  const Servo& rudder_servo() const { return rudder_; }
  const Servo& sheet_servo() const { return sheet_; }
  double boom_rad() const { return boom_rad_; }
  const GuidanceCommand& command() const { return command_; }
  const Guidance& guidance() const { return *guidance_; }
  const Eigen::Vector3d& wind_at_sail() const { return wind_at_sail_; }
  const GustState& gusts() const { return gusts_; }
  /// Free steps (sim/bullet_world.h, BulletWorld): while the boat is out of reach of every wall and
  /// obstacle, a step leaves out Bullet's collision pass and contact solver, which can find
  /// nothing, and gives the same bits. On by default; off only to test that claim.
  void set_free_steps(bool on) { free_steps_ = on; }
  /// The pool's blowers switched live (tacksim serve), from the next step on: blower i's exit
  /// speed, m/s (0: off), for each of the scene's blowers. std::invalid_argument for a count that
  /// is not the scene's or a speed that is negative or not finite.
  void SetBlowerSpeeds(const std::vector<double>& speed_mps);
  long free_steps_taken() const;

 private:
  struct Bullet;  // the Bullet objects, kept out of this header
  struct Commands {
    double rudder_rad = 0.0;
    double sheet_rad = 0.0;
  };

  void ReadState();
  void Sense();
  void Control();
  void StepGusts();
  bool ComputeForces();
  void CheckOutcome();
  void Log();
  void SetDiverged(const std::string& why);

  void BuildWorld();
  bool FarFromEverything();

  std::shared_ptr<const SceneModel> model_;
  const Scene& scene_;  // model_->scene
  double settle_s_;
  std::unique_ptr<Guidance> guidance_;
  Rng rng_;
  std::unique_ptr<Bullet> bullet_;
  OuStepper gust_speed_, gust_direction_, blower_jitter_;

  // the state of the step
  long step_ = 0;
  bool sensed_ahead_ = false;  // SenseAhead ran for step_
  bool free_steps_ = true;
  long far_steps_left_ = 0;  // steps to come that are certainly out of reach (FarFromEverything)
  std::unique_ptr<WindField> live_wind_;  // the blowers as SetBlowerSpeeds left them (null: the scene's)
  BoatState state_;
  ForceBreakdown forces_;
  GustState gusts_;
  Eigen::Vector3d wind_at_sail_ = Eigen::Vector3d::Zero();
  double awa_rad_ = 0.0;
  double boom_rad_ = 0.0;
  Outcome outcome_ = Outcome::kRunning;
  size_t others_ = 0;  ///< other boats: the last `others_` kinematic bodies and footprints
  std::vector<SailWake> wakes_;  ///< the other boats' sails' shadows on this one (fleet.wake)
  SailWake sail_wake_;
  int struck_boat_ = -1;
  std::string diverged_reason_;

  // sensing, control, actuation
  DelayLine<SensedPose> mocap_line_;
  SensedPose sensed_;
  HeadingPid pid_;
  SurgeEstimator surge_;
  Helm helm_;
  bool logging_ = true;
  ActuatorSource actuator_source_;
  bool run_to_timeout_ = false;
  double wall_last_s_ = -kInf, obstacle_last_s_ = -kInf;  // the last step in contact
  std::vector<Footprint> footprints_;  // the model's, the moving ones moved with the episode
  std::vector<size_t> moving_;
  std::vector<double> obstacle_log_;
  std::vector<Contact> contacts_;
  Helm::Order order_;  // the helm's last order (its manoeuvres)
  GuidanceCommand command_;
  DelayLine<Commands> command_line_;
  Servo rudder_, sheet_;

  std::vector<TrajectoryRow> rows_;
  EpisodeStats stats_;
};

}  // namespace tacksim
