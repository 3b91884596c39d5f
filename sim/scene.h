#pragma once
// everything a run needs, resolved from scene YAML (after `extends`, the boat file and --set):
// plain parameter structs with units in their names and defaults in their initialisers.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "models/boat.h"
#include "models/geometry.h"
#include "models/param.h"
#include "models/wind.h"
#include "policy/params.h"

namespace tacksim {

struct PoolParams {
  double width_m = 8.0;         ///< x extent, > 0
  double length_m = 10.0;       ///< y extent, > 0
  bool walls = true;            ///< false: open water, nothing to hit
  double wall_height_m = 0.3;   ///< above the water, > 0
  double wall_thickness_m = 0.1;

  template <class A>
  void Serialize(A& a) {
    a.Scalar("width_m", width_m, kPositive);
    a.Scalar("length_m", length_m, kPositive);
    a.Bool("walls", walls);
    a.Scalar("wall_height_m", wall_height_m, kPositive);
    a.Scalar("wall_thickness_m", wall_thickness_m, kPositive);
  }
};

struct StartParams {
  Eigen::Vector2d position_m{1.8, 0.8};
  double heading_rad = 0.5 * kPi;  ///< yaw, CCW from +x
  double speed_mps = 0.0;          ///< initial surge speed (negative: sternway)
  double sway_mps = 0.0;           ///< initial sway speed, toward port positive
  double yaw_rate_rps = 0.0;       ///< initial yaw rate, CCW positive
  double heel_rad = 0.0;           ///< initial heel (roll), for experiments
  double heave_m = 0.0;            ///< initial height above the floating equilibrium, m

  template <class A>
  void Serialize(A& a) {
    a.Vector("position_m", position_m);
    a.Angle("heading_deg", heading_rad, kAnyValue);
    a.Scalar("speed_mps", speed_mps, Between(-1.0, 5.0));
    a.Scalar("sway_mps", sway_mps, Between(-2.0, 2.0));
    a.Angle("yaw_rate_dps", yaw_rate_rps, Between(-360.0, 360.0));
    a.Angle("heel_deg", heel_rad, Between(-80.0, 80.0));
    a.Scalar("heave_m", heave_m, Between(-0.05, 0.05));
  }
};

struct GoalParams {
  Eigen::Vector2d position_m{4.0, 9.5};
  double radius_m = 0.2;  ///< the paper's d_r

  template <class A>
  void Serialize(A& a) {
    a.Vector("position_m", position_m);
    a.Scalar("radius_m", radius_m, kPositive);
  }
};

/// Ceiling motion capture: samples the true pose at its rate, adds noise, delivers it late.
struct MocapParams {
  double rate_hz = 120.0;              ///< must divide physics.rate_hz
  double latency_s = 0.02;             ///< >= 0
  double noise_m = 0.002;              ///< position noise σ per axis, >= 0
  double yaw_noise_rad = 0.5 * kDegToRad;  ///< yaw noise σ

  template <class A>
  void Serialize(A& a) {
    a.Scalar("rate_hz", rate_hz, kPositive);
    a.Scalar("latency_s", latency_s, Between(0.0, 5.0));
    a.Scalar("noise_m", noise_m, Between(0.0, 1.0));
    a.Angle("yaw_noise_deg", yaw_noise_rad, Between(0.0, 45.0));
  }
};

struct SensorParams {
  MocapParams mocap;
  template <class A>
  void Serialize(A& a) {
    a.Struct("mocap", mocap);
  }
};

struct PidParams {
  double kp = 0.5;               ///< rad of rudder per rad of heading error, >= 0
  double ki = 0.2;               ///< per rad·s, >= 0
  double kd = 0.1;               ///< per rad/s, >= 0 (Kd·K < 1 with 0.2 s of loop delay)
  double integral_limit = 4.0;   ///< |∫e dt| cap, rad·s, >= 0 (Ki·cap reaches full rudder)

  template <class A>
  void Serialize(A& a) {
    a.Scalar("kp", kp, kNonNegative);
    a.Scalar("ki", ki, kNonNegative);
    a.Scalar("kd", kd, kNonNegative);
    a.Scalar("integral_limit", integral_limit, kNonNegative);
  }
};

/// How the helm tacks (sim/control.h, Helm): after the set heading crosses the wind the boat is
/// steered past the new close-hauled heading by `bear_away_deg` until it has way on again, and in
/// sternway the rudder is reversed, as a helmsman does to get out of irons.
struct TackParams {
  bool enabled = true;
  double bear_away_rad = 20.0 * kDegToRad;  ///< overshoot past the new heading, [0°, 45°]
  double fill_speed_mps = 0.2;              ///< surge speed that ends the overshoot, > 0
  double max_s = 8.0;                       ///< the overshoot ends after this anyway, > 0
  double sternway_mps = 0.03;               ///< surge below −this reverses the rudder, >= 0
  double ease_rad = 0.0;                    ///< extra sheet while bearing away (0: the trim law), [0°, 90°]
  double speed_window_s = 0.3;              ///< surge from mocap fixes this far apart, > 0

  template <class A>
  void Serialize(A& a) {
    a.Bool("enabled", enabled);
    a.Angle("bear_away_deg", bear_away_rad, Between(0.0, 45.0));
    a.Scalar("fill_speed_mps", fill_speed_mps, kPositive);
    a.Scalar("max_s", max_s, kPositive);
    a.Scalar("sternway_mps", sternway_mps, kNonNegative);
    a.Angle("ease_deg", ease_rad, Between(0.0, 90.0));
    a.Scalar("speed_window_s", speed_window_s, kPositive);
  }
};

/// A servo behind the radio link: it moves toward its command at a limited rate and stops at
/// its limits. Its linkage (servo horn, tiller arm, sheet winch) turns a command into the angle
/// it drives: gain · command + offset (the rudder blade's angle; for the sheet, the boom's
/// limit). An ideal linkage has gain 1, offset 0; a real one is measured or fitted (docs/calibration.md).
struct ServoParams {
  double max_rad = 45.0 * kDegToRad;       ///< |angle| limit
  double rate_rad_s = 360.0 * kDegToRad;   ///< slew rate, > 0
  double gain = 1.0;                       ///< driven angle per commanded angle, > 0
  double offset_rad = 0.0;                 ///< driven angle at a zero command

  /// The angle the linkage drives for a command, before the limits.
  double Linkage(double command_rad) const { return gain * command_rad + offset_rad; }

  template <class A>
  void Serialize(A& a) {
    a.Angle("max_deg", max_rad, Range{0.0, 90.0, true, false});
    a.Angle("rate_deg_s", rate_rad_s, kPositive);
    a.Scalar("gain", gain, Between(0.05, 5.0));
    a.Angle("offset_deg", offset_rad, Between(-45.0, 45.0));
  }
};

struct ControlParams {
  double rate_hz = 10.0;      ///< guidance and PID rate, must divide physics.rate_hz
  double latency_s = 0.08;    ///< command latency to the boat (radio, servo board), >= 0
  double upwind_rad = 0.5 * kPi;        ///< where guidance takes the wind to come from
  double no_go_rad = 45.0 * kDegToRad;  ///< headings closer to upwind are moved out to this
  int lookahead_moves = 3;  ///< the executor aims at the farthest of this many greedy moves in clear sight
  double tack_margin_rad = 30.0 * kDegToRad;  ///< a target this far past the no-go edge calls for a tack
  double lookout_m = 0.8;   ///< legs are checked this far ahead for obstacles and the border
  double clearance_m = 0.25;  ///< a leg passing an obstacle closer than this is blocked
  double tack_clearance_m = 0.6;  ///< no tack this close to an obstacle while another way is clear
  PidParams pid;
  TackParams tack;
  ServoParams rudder;
  ServoParams sail{90.0 * kDegToRad, 90.0 * kDegToRad};
  SailTrimParams trim;

  template <class A>
  void Serialize(A& a) {
    a.Scalar("rate_hz", rate_hz, kPositive);
    a.Scalar("latency_s", latency_s, Between(0.0, 5.0));
    a.Angle("upwind_deg", upwind_rad, kAnyValue);
    a.Angle("no_go_deg", no_go_rad, Between(0.0, 89.0));
    a.Integer("lookahead_moves", lookahead_moves, Between(1.0, 50.0));
    a.Angle("tack_margin_deg", tack_margin_rad, Between(0.0, 45.0));
    a.Scalar("lookout_m", lookout_m, kNonNegative);
    a.Scalar("clearance_m", clearance_m, kNonNegative);
    a.Scalar("tack_clearance_m", tack_clearance_m, kNonNegative);
    a.Struct("pid", pid);
    a.Struct("tack", tack);
    a.Struct("rudder", rudder);
    a.Struct("sail", sail);
    a.Struct("trim", trim);
  }
};

struct PhysicsParams {
  double rate_hz = 240.0;               ///< fixed step, one Bullet step each
  double gravity_mps2 = 9.81;
  double air_density_kgm3 = 1.2;
  double water_density_kgm3 = 1000.0;
  double water_viscosity_m2ps = 1.0e-6;  ///< kinematic
  double max_speed_mps = 20.0;           ///< beyond it the run has diverged

  template <class A>
  void Serialize(A& a) {
    a.Scalar("rate_hz", rate_hz, Between(10.0, 10000.0));
    a.Scalar("gravity_mps2", gravity_mps2, kPositive);
    a.Scalar("air_density_kgm3", air_density_kgm3, kPositive);
    a.Scalar("water_density_kgm3", water_density_kgm3, kPositive);
    a.Scalar("water_viscosity_m2ps", water_viscosity_m2ps, kPositive);
    a.Scalar("max_speed_mps", max_speed_mps, kPositive);
  }
};

/// One recorded channel of a plain log (docs/sim-to-real.md): tacksim's value, in radians, is
/// sign · scale · the cell + offset.
struct ChannelMap {
  std::string column;
  double sign = 1.0;        ///< +1, or −1 for a log whose positive turns the other way
  double scale = 1.0;       ///< radians per file unit (0.0174533 for degrees), > 0
  double offset_rad = 0.0;  ///< added after the scale

  double Map(double cell) const { return sign * scale * cell + offset_rad; }
  template <class A>
  void Serialize(A& a) {
    a.String("column", column);
    a.Scalar("sign", sign, Between(-1.0, 1.0));
    a.Scalar("scale", scale, kPositive);
    a.Angle("offset_deg", offset_rad, Between(-360.0, 360.0));
  }
};

/// The columns of a plain log that hold its clock and position.
struct PlainColumns {
  std::string t = "t", x = "x", y = "y";
  template <class A>
  void Serialize(A& a) {
    a.String("t", t);
    a.String("x", x);
    a.String("y", y);
  }
};

/// How a motion-capture system's frame maps onto the pool, for reading real logs
/// (docs/sim-to-real.md). Pool position = rotation · (scale · ground) + offset, where ground is
/// the capture position along the capture axes named by pool_x and pool_y. A plain log's columns,
/// clock unit, heading and recorded commands are mapped here too.
struct CaptureParams {
  std::string up = "auto";      ///< y, z, or auto (Motive y; Vicon, plain z); names the pool axes when they are auto
  std::string pool_x = "auto";  ///< the capture axis that becomes pool x: x, -x, y, -y, z, -z, or auto (from up)
  std::string pool_y = "auto";  ///< the capture axis that becomes pool y
  std::string forward = "x";    ///< the rigid body's own axis that points at the bow (Motive, Vicon)
  std::string body;             ///< the Motive rigid body or Vicon object read, by name; empty: the first
  double scale = 0.0;           ///< metres per file unit; 0: from the file (Motive, Vicon units; plain 1)
  double rotation_rad = 0.0;    ///< the capture's ground axes turned by this about up, onto the pool's
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  ///< the pool position of the capture origin
  PlainColumns columns;         ///< a plain log's t, x and y columns
  double time_scale = 1.0;      ///< seconds per unit of a plain log's (and a commands file's) t, > 0
  std::string heading = "pose";  ///< pose: the yaw column or the body's bow; course: over ground, from the track
  ChannelMap yaw{"yaw"};        ///< a plain log's heading, CCW from the capture's x (before the rotation)
  ChannelMap rudder{"rudder"};  ///< recorded rudder command (tacksim's sign: positive turns CCW)
  ChannelMap sheet{"sheet"};    ///< recorded sheet command (the boom's limit from the centreline)

  template <class A>
  void Serialize(A& a) {
    a.Choice("up", up, {"auto", "y", "z"});
    a.Choice("pool_x", pool_x, {"auto", "x", "-x", "y", "-y", "z", "-z"});
    a.Choice("pool_y", pool_y, {"auto", "x", "-x", "y", "-y", "z", "-z"});
    a.Choice("forward", forward, {"x", "-x", "y", "-y", "z", "-z"});
    a.String("body", body);
    a.Scalar("scale", scale, kNonNegative);
    a.Angle("rotation_deg", rotation_rad, kAnyValue);
    a.Vector("offset_m", offset_m);
    a.Struct("columns", columns);
    a.Scalar("time_scale", time_scale, kPositive);
    a.Choice("heading", heading, {"pose", "course"});
    a.Struct("yaw", yaw);
    a.Struct("rudder", rudder);
    a.Struct("sheet", sheet);
  }
  /// (key, what is wrong) of the first inconsistency, or an empty key.
  std::pair<std::string, std::string> Validate() const;
};

struct EpisodeParams {
  double timeout_s = 120.0;    ///< > 0
  double log_rate_hz = 40.0;   ///< trajectory rows per second, must divide physics.rate_hz
  double goal_approach_s = 10.0;  ///< time allowed in the goal row near the goal to reach its radius

  template <class A>
  void Serialize(A& a) {
    a.Scalar("timeout_s", timeout_s, Between(0.0, 36000.0));
    a.Scalar("goal_approach_s", goal_approach_s, Between(0.0, 3600.0));
    a.Scalar("log_rate_hz", log_rate_hz, kPositive);
  }
};

/// The YAML face of policy/'s parameters (policy/ itself knows nothing of the scene's archives).
struct MazeSection {
  MazeParams& m;
  template <class A>
  void Serialize(A& a) {
    a.Integer("cols", m.cols, Between(3, 101));
    a.Integer("rows", m.rows, Between(2, 101));
    a.Integer("border_cols", m.border_cols, Between(0, 50));
    a.Numbers("goal_rewards", m.goal_rewards, kAnyValue);
    a.Integer("max_tacks", m.max_tacks, Between(1, 50));
    a.Integer("max_tacks_fine", m.max_tacks_fine, Between(1, 50));
  }
};

struct PolicySection {
  PolicyParams& p;
  template <class A>
  void Serialize(A& a) {
    a.Enum("mode", p.mode, {{PolicyMode::kCoarse, "coarse"}, {PolicyMode::kCoarseToFine, "c2f"}});
    a.Scalar("alpha", p.alpha, Range{0.0, 1.0, true, false});
    a.Scalar("gamma", p.gamma, Between(0.0, 1.0));
    a.Scalar("greedy", p.greedy, Between(0.0, 1.0));
    a.Integer("episodes", p.episodes, Between(1, 100000000));
    a.Integer("seed", p.seed, Between(0, 2147483647));
    a.Integer("max_steps", p.max_steps, Between(1, 1000000));
    MazeSection maze{p.maze};
    a.Struct("maze", maze);
  }
};

struct Scene {
  std::string name = "scene";
  PoolParams pool;
  WindFieldParams wind;
  CurrentParams current;
  std::vector<ObstacleParams> obstacles;
  StartParams start;
  GoalParams goal;
  BoatParams boat;
  SensorParams sensors;
  ControlParams control;
  PhysicsParams physics;
  EpisodeParams episode;
  PolicyParams policy;
  CaptureParams capture;

  template <class A>
  void Serialize(A& a) {
    a.String("name", name);
    a.Struct("pool", pool);
    a.Struct("wind", wind);
    a.Struct("current", current);
    a.List("obstacles", obstacles);
    a.Struct("start", start);
    a.Struct("goal", goal);
    a.BoatFile("boat", boat);
    a.Struct("sensors", sensors);
    a.Struct("control", control);
    a.Struct("physics", physics);
    a.Struct("episode", episode);
    PolicySection ps{policy};
    a.Struct("policy", ps);
    a.Struct("capture", capture);
  }

  /// Checks that involve more than one field. Returns (key path, what is wrong) of the first
  /// problem, or an empty key when the scene is consistent.
  std::pair<std::string, std::string> Validate() const;

  /// Physics steps per sample of something running at `rate_hz` (rates must divide).
  int StepsPer(double rate_hz) const;
};

}  // namespace tacksim
