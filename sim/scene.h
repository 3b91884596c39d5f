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
    const char* why = "a tank the boat can turn in to a small lake; larger than the boat (checked)";
    a.Scalar("width_m", width_m, Between(1.0, 1000.0, why));
    a.Scalar("length_m", length_m, Between(1.0, 1000.0, why));
    a.Bool("walls", walls);
    a.Scalar("wall_height_m", wall_height_m, Between(0.01, 10.0, "a kerb to a harbour wall"));
    a.Scalar("wall_thickness_m", wall_thickness_m, Between(0.01, 10.0, "a kerb to a harbour wall"));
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
    const char* why = "a boat as it is released: pushed off, or a log's first state";
    a.Vector("position_m", position_m, Between(-1000.0, 1000.0, kWhyInPool));
    a.Angle("heading_deg", heading_rad, Between(-360.0, 360.0, kWhyTurn));
    a.Scalar("speed_mps", speed_mps, Between(-1.0, 5.0, why));
    a.Scalar("sway_mps", sway_mps, Between(-2.0, 2.0, why));
    a.Angle("yaw_rate_dps", yaw_rate_rps, Between(-360.0, 360.0, why));
    a.Angle("heel_deg", heel_rad, Between(-80.0, 80.0, "short of capsized"));
    a.Scalar("heave_m", heave_m, Between(-0.05, 0.05, "a few centimetres off the floating equilibrium"));
  }
};

struct GoalParams {
  Eigen::Vector2d position_m{4.0, 9.5};
  double radius_m = 0.2;  ///< the paper's d_r

  template <class A>
  void Serialize(A& a) {
    a.Vector("position_m", position_m, Between(-1000.0, 1000.0, kWhyInPool));
    a.Scalar("radius_m", radius_m,
             Between(0.01, 10.0, "the paper's d_r is 0.2 m; the start must lie outside it (checked)"));
  }
};

/// How another boat of the pool is sailed: the scene's policy (its mode, trained for this boat's
/// start and goal) through the executor, holding its start heading, or its rudder and sheet
/// servos driven by recorded commands (`commands`: a log's t, rudder and sheet columns as the
/// scene's `capture` names and maps them, replayed from its first row at the pool's t = 0).
enum class BoatController { kPolicy, kHoldHeading, kRecorded };

/// Another boat in the pool (sim/fleet.h): the scene's boat, started and sent elsewhere.
struct OtherBoatParams {
  StartParams start;
  GoalParams goal;
  BoatController controller = BoatController::kPolicy;
  std::string commands;  ///< the recorded controller's commands file (resolved), else empty

  template <class A>
  void Serialize(A& a) {
    a.Struct("start", start);
    a.Struct("goal", goal);
    a.Enum("controller", controller,
           {{BoatController::kPolicy, "policy"}, {BoatController::kHoldHeading, "hold_heading"}, {BoatController::kRecorded, "recorded"}});
    a.Path("commands", commands);
  }
};

/// The wind shadow of each boat's sail on the others (docs/physics.md, "Wind shadow").
struct WakeParams {
  bool enabled = true;
  double decay = 0.1;  ///< the wake's spread k: its half-width grows r0 + k·x downstream

  template <class A>
  void Serialize(A& a) {
    a.Bool("enabled", enabled, "each sail's wind shadow (Jensen's top-hat wake) slows the wind at the other boats' sails");
    a.Scalar("decay", decay, Between(0.01, 0.5, "Jensen's wake spread: 0.04-0.075 outdoors, 0.1 in his note; more in a blower's turbulent air"));
  }
};

/// How the boats of a pool (`boats`) meet: whether each boat's executor keeps clear of the other
/// hulls (its lookout, clearance and look-ahead, as for obstacles, by the right-of-way rules; off
/// by default: it measured worse than sailing blind, docs/physics.md "Several boats"), and the
/// wind shadows. Read only by a scene with `boats`.
struct FleetParams {
  bool see_boats = false;
  WakeParams wake;

  template <class A>
  void Serialize(A& a) {
    a.Bool("see_boats", see_boats, "each executor keeps clear of the other hulls by the right-of-way rules; off: it measured worse than blind");
    a.Struct("wake", wake);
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
    a.Scalar("rate_hz", rate_hz, Between(1.0, 1000.0, "capture systems run at 30-360 Hz; must divide physics.rate_hz"));
    a.Scalar("latency_s", latency_s, Between(0.0, 5.0, "a capture pipeline's delay, milliseconds to a lagging link"));
    a.Scalar("noise_m", noise_m, Between(0.0, 1.0, "millimetres for optical capture, a metre for poor GPS"));
    a.Angle("yaw_noise_deg", yaw_noise_rad, Between(0.0, 45.0, "a heading still worth steering by"));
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
    const char* why = "rudder radians per radian of error: past 100 any error is full rudder";
    a.Scalar("kp", kp, Between(0.0, 100.0, why));
    a.Scalar("ki", ki, Between(0.0, 100.0, why));
    a.Scalar("kd", kd, Between(0.0, 100.0, why));
    a.Scalar("integral_limit", integral_limit, Between(0.0, 1000.0, "rad·s: Ki times it reaches full rudder"));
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
    const char* why = "a helmsman's tack of a small boat";
    a.Angle("bear_away_deg", bear_away_rad, Between(0.0, 45.0, why));
    a.Scalar("fill_speed_mps", fill_speed_mps, AboveUpTo(0.0, 5.0, "a speed the boat can reach"));
    a.Scalar("max_s", max_s, AboveUpTo(0.0, 600.0, why));
    a.Scalar("sternway_mps", sternway_mps, Between(0.0, 1.0, why));
    a.Angle("ease_deg", ease_rad, Between(0.0, 90.0, "the sheet's whole travel"));
    a.Scalar("speed_window_s", speed_window_s, AboveUpTo(0.0, 10.0, "a few mocap samples to a few seconds"));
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
    a.Angle("max_deg", max_rad, AboveUpTo(0.0, 90.0, "a rudder or boom swings at most square to the hull"));
    a.Angle("rate_deg_s", rate_rad_s, Between(1.0, 10000.0, "hobby servos slew 200-1000 °/s, sail winches tens; under 1 °/s nothing turns in a run"));
    a.Scalar("gain", gain, Between(0.05, 5.0, "a servo horn and linkage: driven degrees per commanded degree"));
    a.Angle("offset_deg", offset_rad, Between(-45.0, 45.0, "a linkage's trim"));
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
    a.Scalar("rate_hz", rate_hz, Between(0.1, 1000.0, kWhyRate));
    a.Scalar("latency_s", latency_s, Between(0.0, 5.0, "radio and servo board, milliseconds to a lagging link"));
    a.Angle("upwind_deg", upwind_rad, Between(-360.0, 360.0, kWhyTurn));
    a.Angle("no_go_deg", no_go_rad, Between(0.0, 89.0, "a boat sails at most square to the wind's side"));
    a.Integer("lookahead_moves", lookahead_moves, Between(1.0, 50.0, "moves of a maze of at most 101 cells a side"));
    a.Angle("tack_margin_deg", tack_margin_rad, Between(0.0, 45.0, "within the no-go zone's width"));
    const char* within = "a distance within the largest pool";
    a.Scalar("lookout_m", lookout_m, Between(0.0, 100.0, within));
    a.Scalar("clearance_m", clearance_m, Between(0.0, 100.0, within));
    a.Scalar("tack_clearance_m", tack_clearance_m, Between(0.0, 100.0, within));
    a.Struct("pid", pid);
    a.Struct("tack", tack);
    a.Struct("rudder", rudder);
    a.Struct("sail", sail);
    a.Struct("trim", trim);
  }
};

/// The fast preset's physics rate (docs/physics.md, "The physics rate").
inline constexpr double kFastPresetRateHz = 120.0;

struct PhysicsParams {
  double rate_hz = 240.0;               ///< fixed step, one Bullet step each
  std::string preset = "default";       ///< "fast": rate_hz is kFastPresetRateHz (LoadScene sets it)
  double gravity_mps2 = 9.81;
  double air_density_kgm3 = 1.2;
  double water_density_kgm3 = 1000.0;
  double water_viscosity_m2ps = 1.0e-6;  ///< kinematic
  double max_speed_mps = 20.0;           ///< beyond it the run has diverged

  template <class A>
  void Serialize(A& a) {
    a.Scalar("rate_hz", rate_hz, Between(10.0, 10000.0, "the fixed step: fast enough for the boat, few enough steps to run"));
    // after rate_hz: LoadScene gives a fast preset its rate whatever a file set (not --set).
    a.Choice("preset", preset, {"default", "fast"},
             "fast: 120 Hz physics, the same rates as 240 Hz within their intervals at half the work (docs/physics.md)");
    a.Scalar("gravity_mps2", gravity_mps2, Between(1.0, 30.0, "the Moon's 1.6 to past Jupiter's; buoyancy needs weight"));
    a.Scalar("air_density_kgm3", air_density_kgm3, Between(0.1, 10.0, "air from high altitude to pressurised"));
    a.Scalar("water_density_kgm3", water_density_kgm3, Between(500.0, 2000.0, "fresh water 1000, sea 1025, brine"));
    a.Scalar("water_viscosity_m2ps", water_viscosity_m2ps,
             Between(1e-7, 1e-3, "water is 1e-6 at 20 °C; syrup-thick at the top"));
    a.Scalar("max_speed_mps", max_speed_mps, Between(0.1, 1000.0, "the divergence guard: far above any boat's speed"));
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
    a.Scalar("sign", sign, Between(-1.0, 1.0, "1 or -1 (checked)"));
    a.Scalar("scale", scale, AboveUpTo(0.0, 1e6, "radians per file unit (0.0174533 for degrees)"));
    a.Angle("offset_deg", offset_rad, Between(-360.0, 360.0, kWhyTurn));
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
  ChannelMap roll{"roll"};      ///< a plain log's heel (tacksim's sign: positive heels to starboard); optional

  template <class A>
  void Serialize(A& a) {
    a.Choice("up", up, {"auto", "y", "z"});
    a.Choice("pool_x", pool_x, {"auto", "x", "-x", "y", "-y", "z", "-z"});
    a.Choice("pool_y", pool_y, {"auto", "x", "-x", "y", "-y", "z", "-z"});
    a.Choice("forward", forward, {"x", "-x", "y", "-y", "z", "-z"});
    a.String("body", body);
    a.Scalar("scale", scale, Between(0.0, 1e6, "metres per file unit, 0: from the file"));
    a.Angle("rotation_deg", rotation_rad, Between(-360.0, 360.0, kWhyTurn));
    a.Vector("offset_m", offset_m, Between(-1e6, 1e6, "a capture origin in any room"));
    a.Struct("columns", columns);
    a.Scalar("time_scale", time_scale, AboveUpTo(0.0, 1e6, "seconds per unit of t (0.001 for milliseconds)"));
    a.Choice("heading", heading, {"pose", "course"});
    a.Struct("yaw", yaw);
    a.Struct("rudder", rudder);
    a.Struct("sheet", sheet);
    a.Struct("roll", roll);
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
    a.Scalar("timeout_s", timeout_s, AboveUpTo(0.0, 36000.0, "some sim time, at most ten hours"));
    a.Scalar("goal_approach_s", goal_approach_s, Between(0.0, 3600.0, "at most an hour"));
    a.Scalar("log_rate_hz", log_rate_hz, Between(1.0, 1000.0, kWhyRate));
  }
};

/// The YAML face of policy/'s parameters (policy/ itself knows nothing of the scene's archives).
struct MazeSection {
  MazeParams& m;
  template <class A>
  void Serialize(A& a) {
    const char* grid = "a grid a table can learn (the paper's is 11 x 11)";
    a.Integer("cols", m.cols, Between(3, 101, grid));
    a.Integer("rows", m.rows, Between(2, 101, grid));
    a.Integer("border_cols", m.border_cols, Between(0, 50, "fewer than half the columns (checked)"));
    a.Numbers("goal_rewards", m.goal_rewards,
              Between(-100.0, 100.0, "the paper's rewards lie in [-1, 1]; bounded ones keep every Q-value finite"));
    a.Integer("max_tacks", m.max_tacks, Between(1, 50, "tack steps in a row across the maze"));
    a.Integer("max_tacks_fine", m.max_tacks_fine, Between(1, 50, "tack steps in a row across the maze"));
  }
};

struct PolicySection {
  PolicyParams& p;
  template <class A>
  void Serialize(A& a) {
    a.Enum("mode", p.mode, {{PolicyMode::kCoarse, "coarse"}, {PolicyMode::kCoarseToFine, "c2f"}, {PolicyMode::kMoving, "moving"}});
    a.Scalar("alpha", p.alpha, AboveUpTo(0.0, 1.0, "a learning rate"));
    a.Scalar("gamma", p.gamma, Between(0.0, 1.0, "a discount"));
    a.Scalar("greedy", p.greedy, Between(0.0, 1.0, "a probability"));
    a.Integer("episodes", p.episodes, Between(1, 100000000, "training takes about 5 µs an episode"));
    a.Integer("seed", p.seed, Between(0, 2147483647, "a seed"));
    a.Integer("max_steps", p.max_steps, Between(1, 1000000, "moves per training episode"));
    a.Scalar("cell_time_s", p.cell_time_s,
             Between(0.1, 60.0, "the boat's time per coarse cell in the pool (2.1 s on average, docs/policy.md) within a wide margin"));
    a.Scalar("cell_time_spread", p.cell_time_spread,
             Between(0.0, 0.95, "the pool's times per cell spread from 0.4 to 3.9 s (deciles) about 2.1 s; a move's time stays positive"));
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
  std::vector<OtherBoatParams> boats;  ///< other boats in the pool besides this one (boat 0)
  FleetParams fleet;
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
    a.List("boats", boats);
    a.Struct("fleet", fleet);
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
  /// Throws InputError (naming `boats` and tacksim fleet) when the scene has other boats: what
  /// sails one boat (an Episode, a batch, a sweep, a suite) calls it before it starts.
  void RequireOneBoat() const;
  /// This scene as boat `i` of the pool sails it: boat 0 is the scene itself; boat i ≥ 1 has
  /// boats[i − 1]'s start and goal (and no other boats of its own).
  Scene AsBoat(size_t i) const;
  /// The part of Validate() about where things stand (pool, start, goal, obstacles, blowers).
  std::pair<std::string, std::string> ValidatePlaces() const;

  /// What is wrong with a rate of `rate_hz` for something stepped with the physics ("must divide
  /// physics.rate_hz (240) a whole number of times"), or "" when it divides.
  std::string RateProblem(double rate_hz) const;
  /// Physics steps per sample of something running at `rate_hz` (rates must divide).
  int StepsPer(double rate_hz) const;
};

}  // namespace tacksim
