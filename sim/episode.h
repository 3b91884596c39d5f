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
#include "models/hydrostatics.h"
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

/// Roll, pitch, yaw (Z-Y-X: R = Rz(yaw)·Ry(pitch)·Rx(roll)) of a rotation.
Eigen::Vector3d EulerZyx(const Eigen::Matrix3d& R);

/// The wrench of each source in the last step: body frame, about the centre of gravity.
struct ForceBreakdown {
  static constexpr int kCount = 6;
  static constexpr const char* kNames[kCount] = {"sail", "windage", "keel", "rudder", "hull", "hydrostatics"};
  Wrench by_source[kCount];
  Wrench Total() const;
};

/// What motion capture delivered last: a delayed, noisy pose.
struct SensedPose {
  bool valid = false;
  double stamp_s = 0.0;  ///< when the sample was taken
  Eigen::Vector2d p_world = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
};

enum class Outcome { kRunning, kGoal, kGoalAdjacent, kCollision, kWall, kTimeout, kDiverged };
const char* OutcomeName(Outcome o);

/// What guidance asks of the PID at one control tick.
struct GuidanceCommand {
  double heading_rad = 0.0;
  std::string mode = "hold";
  std::string action = "";
  int cell_col = -1, cell_row = -1;  ///< the maze cell guidance sees the boat in (-1: none)
  Outcome end = Outcome::kRunning;   ///< guidance may end the run (goal_adjacent)
  double bear_away_max_rad = kInf;   ///< how far past `heading_rad` the helm may bear away
};

/// The layer above the PID: a fixed heading here, the Q-table executor later.
class Guidance {
 public:
  virtual ~Guidance() = default;
  virtual GuidanceCommand Update(const SensedPose& sensed, double t_s) = 0;
};

/// Holds one heading.
class HoldHeading : public Guidance {
 public:
  explicit HoldHeading(double heading_rad) : heading_rad_(heading_rad) {}
  GuidanceCommand Update(const SensedPose&, double) override { return {heading_rad_, "hold", ""}; }

 private:
  double heading_rad_;
};

/// One row of trajectory.csv (SI units, radians).
struct TrajectoryRow {
  double t, x, y, z, roll, pitch, yaw, u, v, r;
  double rudder, sail, sheet, heading_set;
  std::string mode, action;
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

/// Points on the hull's waterline outline, body frame (x–y, from the CoG), m.
std::vector<Eigen::Vector2d> HullOutline(const HullParams& h, const Eigen::Vector3d& cog_hull);

/// An obstacle's footprint on the water, prepared for distance queries.
struct Footprint {
  explicit Footprint(const ObstacleParams& o);
  /// Signed distance (m, negative inside) from `p_world` to the footprint.
  double Distance(const Eigen::Vector2d& p_world) const;

  bool cylinder;
  Eigen::Vector2d center, half_size;
  double radius, cos_yaw, sin_yaw;
};

/// Shortest distance (m, negative inside) from the outline, placed at `p_world` with heading
/// `yaw_rad`, to the nearest footprint; +inf without obstacles.
double Clearance(const std::vector<Footprint>& obstacles,
                 const std::vector<Eigen::Vector2d>& outline_body, const Eigen::Vector2d& p_world,
                 double yaw_rad);

class Episode {
 public:
  /// A fresh world for `scene`; all randomness from `seed`. Heading errors count toward the
  /// RMS from `settle_s` on.
  Episode(const Scene& scene, uint64_t seed, std::unique_ptr<Guidance> guidance,
          double settle_s = 5.0);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  /// One physics step; does nothing once the episode is done.
  void Step();
  /// Steps until an outcome other than kRunning.
  Outcome Run();
  /// Whether steps append trajectory rows (on by default; batches turn it off).
  void set_logging(bool on) { logging_ = on; }
  /// Recorded actuator positions to replay: called every step with the time; when it returns
  /// true the rudder and sheet servos are sent straight to the values it gives (no PID, no trim
  /// law, no link delay), while guidance and sensing run as usual.
  using ActuatorSource = std::function<bool(double t_s, double* rudder_rad, double* sheet_rad)>;
  void set_actuator_source(ActuatorSource s) { actuator_source_ = std::move(s); }

  bool done() const { return outcome_ != Outcome::kRunning; }
  Outcome outcome() const { return outcome_; }
  const std::string& diverged_reason() const { return diverged_reason_; }
  double time_s() const { return static_cast<double>(step_) * dt_; }
  long steps() const { return step_; }
  const BoatState& state() const { return state_; }
  const ForceBreakdown& forces() const { return forces_; }
  const std::vector<TrajectoryRow>& trajectory() const { return rows_; }
  const EpisodeStats& stats() const { return stats_; }
  const MassProperties& mass() const { return mass_; }
  const Scene& scene() const { return scene_; }
  /// Depth of the keel line below the water at the present pose (upright reading), m.
  double Draft() const { return -(state_.p_world.z() - mass_.cog_hull.z()); }
  double rudder_rad() const { return rudder_.angle(); }
  double boom_rad() const { return boom_rad_; }
  const GuidanceCommand& command() const { return command_; }
  const Guidance& guidance() const { return *guidance_; }
  const Eigen::Vector3d& wind_at_sail() const { return wind_at_sail_; }
  const GustState& gusts() const { return gusts_; }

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

  Scene scene_;
  double dt_;
  int control_every_, mocap_every_, log_every_, gust_every_;
  double settle_s_;
  std::unique_ptr<Guidance> guidance_;
  Rng rng_;
  std::unique_ptr<Bullet> bullet_;

  // what follows from the boat's parameters, once
  MassProperties mass_;
  HullColumns columns_;
  double z_equilibrium_ = 0.0;
  Eigen::Vector3d r_keel_, r_rudder_, r_hull_, r_masthead_, r_windage_;  // body frame, from the CoG
  std::vector<Eigen::Vector2d> outline_body_;
  double outline_reach_m_ = 0.0;  // farthest outline point from the CoG
  std::vector<Footprint> footprints_;
  WindField wind_;
  OuStepper gust_speed_, gust_direction_, blower_jitter_;

  // the state of the step
  long step_ = 0;
  BoatState state_;
  ForceBreakdown forces_;
  GustState gusts_;
  Eigen::Vector3d wind_at_sail_ = Eigen::Vector3d::Zero();
  double awa_rad_ = 0.0;
  double boom_rad_ = 0.0;
  Outcome outcome_ = Outcome::kRunning;
  std::string diverged_reason_;

  // sensing, control, actuation
  DelayLine<SensedPose> mocap_line_;
  SensedPose sensed_;
  HeadingPid pid_;
  SurgeEstimator surge_;
  Helm helm_;
  bool logging_ = true;
  ActuatorSource actuator_source_;
  Helm::Order order_;  // the helm's last order (its manoeuvres)
  GuidanceCommand command_;
  DelayLine<Commands> command_line_;
  Servo rudder_, sheet_;

  std::vector<TrajectoryRow> rows_;
  EpisodeStats stats_;
};

}  // namespace tacksim
