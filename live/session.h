#pragma once
// one live session of tacksim serve: the pool with one boat in it, an episode at a time, driven
// by the requests and commands of an outside controller. No sockets here (live/server.h moves
// the bytes), so tests drive it directly. Lock-step and real time share it: a reset, a command
// at the present sim time, some physics steps, the state as a reply or a capture frame.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "live/protocol.h"
#include "sim/control.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/scene.h"

namespace tacksim::live {

/// The scene with a reset's overrides applied (after the command line's `--set`s); throws
/// InputError for a bad override.
using SceneLoader = std::function<Scene(const std::vector<SceneOverride>& overrides)>;

struct SessionOptions {
  SceneLoader load;
  uint64_t seed = 0;        ///< the first episode's
  std::string policy_file;  ///< maze control's table (empty: the scene's policy trained at reset)
  std::string out_dir;      ///< where each episode's files go (DIR/episode-NNN/); empty: nowhere
  std::string version;      ///< tacksim's, for summary.json
  std::string mode;         ///< "lockstep" or "realtime", for summary.json
};

/// How the boat fails safe when the controller falls silent: rudder amidships, sheet eased out.
struct FailSafe {
  double rudder_rad = 0.0;
  bool ease_sheet = true;  ///< the sheet to the trim law's sheet_max (else held where it is)
};

class Session {
 public:
  /// Loads the scene (no overrides) and begins episode 0 with the options' seed under heading
  /// control.
  /// Throws InputError as the loader does.
  explicit Session(SessionOptions o);
  /// Writes the present episode's files (Finish).
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Ends the present episode (its files written) and begins a new one: the scene loaded with
  /// `r.overrides`, seed `r.seed`, control `r.control`. Throws InputError for a bad override (the
  /// present episode then goes on).
  void Reset(const Request& r);
  /// A command, taken at the present sim time and recorded with `wall_s` (seconds since the
  /// server started): a heading set-point is the PID's at its next tick; servo commands reach the
  /// servos after the scene's link latency (control.latency_s) and hold until a heading comes;
  /// a move is the maze executor's at its next decision. ProtocolError for a move without maze
  /// control or a heading or servo command with it.
  void Command(const BoatCommand& c, double wall_s);
  /// Throws the ProtocolError that Command would, without taking the command.
  void CheckCommand(const BoatCommand& c) const;
  /// Switches a blower on or off or changes its speed, from the next step on. ProtocolError
  /// for an index the scene has no blower at.
  void Blower(const BlowerCommand& b, double wall_s);
  /// Fails safe at once (the boat's own receiver, no link delay): `failsafe()`'s rudder and
  /// sheet until the next command. An event "failsafe".
  void FailSafeNow(double wall_s);
  bool failing_safe() const { return failing_safe_; }

  /// The physics steps in `duration_s` of sim time: ProtocolError unless a whole number.
  long StepsOf(double duration_s) const;
  /// Up to `steps` physics steps (fewer when the episode ends).
  void Step(long steps);
  /// Maze control: steps to the executor's next decision (sim/executor.h) or the end.
  void StepToDecision();
  /// Whether the capture delivered a new sample since the last call (real time's frames).
  bool TakeNewFrame();

  /// The reply to a step or reset: time, true pose, velocities, the sensed pose, the servos,
  /// the events since the last reply, done and the outcome (docs/live.md).
  nlohmann::ordered_json State();
  /// A motion-capture rigid-body frame of the last sample: frame number, capture time, the
  /// boat's position and quaternion, and the obstacles' bodies.
  nlohmann::ordered_json Frame() const;
  /// The events since the last call (real time publishes them as they happen).
  nlohmann::ordered_json TakeEvents();
  /// The scene, rates, blowers and obstacles (the reply to info).
  nlohmann::ordered_json Info() const;
  /// The blowers' state: on, speed.
  nlohmann::ordered_json Blowers() const;

  /// Writes the present episode's files when it has stepped or been commanded (once).
  void Finish();

  const Episode& episode() const { return *episode_; }
  Control control() const { return control_; }
  int episode_index() const { return episode_index_; }
  long commands_received() const { return commands_total_; }
  void set_failsafe(const FailSafe& f) { failsafe_ = f; }

 private:
  struct Servos {
    bool active = false;  // the servo commands drive (else the PID and trim law)
    double rudder_rad = 0.0, sheet_rad = 0.0;
  };
  struct Received {
    double wall_s, t_s;
    std::string what;  // kind
    double a, b;       // heading, or rudder and sheet, or blower index and speed
  };
  void Begin(Scene scene, uint64_t seed, Control control);
  void Event(const std::string& name);
  void StepsDone(bool was_done);

  SessionOptions options_;
  std::unique_ptr<Episode> episode_;
  Control control_ = Control::kHeading;
  uint64_t seed_ = 0;
  std::vector<SceneOverride> overrides_;
  int episode_index_ = -1;
  bool written_ = true;
  // what the controller set, read by the episode's guidance and actuator source
  double heading_rad_ = 0.0;
  Action move_ = Action::kUp;
  std::unique_ptr<DelayLine<Servos>> servo_line_;
  Servos servos_;
  bool failing_safe_ = false;
  FailSafe failsafe_;
  std::shared_ptr<const Policy> policy_;      // maze control's table and maze
  const PolicyExecutor* executor_ = nullptr;  // maze control: the episode's guidance
  tacksim::State maze_state_;
  std::vector<double> blower_speed_mps_;
  std::vector<char> blower_on_;
  double last_stamp_s_ = -1.0;
  long frame_ = 0;
  nlohmann::ordered_json events_ = nlohmann::ordered_json::array();  // since the last reply
  nlohmann::ordered_json live_events_ =
      nlohmann::ordered_json::array();  // since the last TakeEvents
  std::vector<Received> received_;
  long commands_total_ = 0;
};

}  // namespace tacksim::live
