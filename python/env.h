#pragma once
// the C++ side of `import tacksim`: one closed-loop episode stepped by an outside agent at its
// decision rate, with its observation, reward and outcome; and a vector of them stepped on
// threads. No Python here (python/module.cpp binds it), so the stepping is the library's own:
// the Episode of tacksim hold and tacksim run, its PID, and for the maze action mode the
// PolicyExecutor of tacksim run.

#include <array>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "policy/qlearning.h"
#include "sim/episode.h"
#include "sim/executor.h"
#include "sim/snapshot.h"
#include "sim/scene.h"

namespace tacksim::gym {

/// What an action is: a maze move (left, right, up) for the executor, a heading for the PID, or
/// the rudder and sheet commands themselves.
enum class ActionMode { kMaze, kHeading, kRudderSheet };
/// "maze", "heading" or "rudder_sheet"; InputError otherwise.
ActionMode ParseActionMode(const std::string& name);

/// The reward computed in C++: the maze's terminal rewards paid on the physical outcome, the
/// same plus metres made good toward the goal, or none (0: Python's callable gives it).
enum class RewardMode { kMaze, kProgress, kNone };
RewardMode ParseRewardMode(const std::string& name);

/// The slowest decision rate, Hz: the scene's own rates' lower bound.
inline constexpr double kMinDecisionHz = 0.1;
/// The most threads a VecEnv takes (as `--jobs`).
inline constexpr int kMaxThreads = 1024;
/// The most environments a VecEnv holds (each has its own Bullet world: 16,384 of them are a
/// few GiB); 2^31 asked for made Python allocate 16 GiB of action bounds before C++ refused.
inline constexpr int kMaxEnvs = 16384;

struct EnvOptions {
  ActionMode action = ActionMode::kHeading;
  /// Steps per second of sim time; 0: the control rate (heading, rudder_sheet) or, for the maze
  /// mode, one step per decision (a step lasts until the boat is in a new maze state).
  double decision_hz = 0.0;
  RewardMode reward = RewardMode::kMaze;
};

/// The observation, float32 in this order (docs/python.md).
inline constexpr int kObsSize = 14;
extern const char* const kObsNames[kObsSize];
/// The dict observation's row for each obstacle, float32 in this order (docs/python.md).
inline constexpr int kObstacleFields = 9;
extern const char* const kObstacleFieldNames[kObstacleFields];

/// One caller at a time: the binding releases the GIL while C++ steps, so two Python threads
/// could step (or reset, or draw) one environment at once and corrupt it; the second one gets
/// std::runtime_error instead. Held for the whole call.
class Exclusive {
 public:
  Exclusive(std::atomic<bool>& busy, const char* what) : busy_(busy) {
    if (busy_.exchange(true, std::memory_order_acquire))
      throw std::runtime_error(std::string(what) +
                               " is in use by another thread: one thread at a time may step, reset or render it");
  }
  ~Exclusive() { busy_.store(false, std::memory_order_release); }
  Exclusive(const Exclusive&) = delete;
  Exclusive& operator=(const Exclusive&) = delete;

 private:
  std::atomic<bool>& busy_;
};

/// The true pose x, y, z, roll, pitch, yaw (m, rad).
struct Pose6 {
  double v[6];
};

class EnvCore {
 public:
  /// An environment of the scene of `model`; `maze_policy` gives the maze (its tables are used by
  /// nothing). In the maze mode, `plan` (a table of the same maze, or null) is what the
  /// executor's look-ahead follows after the agent's move: its greedy moves, read at every control
  /// tick (so a table being learned is followed as it is now). Throws InputError when the decision
  /// rate does not divide the physics rate or the plan does not fit.
  EnvCore(std::shared_ptr<const SceneModel> model, std::shared_ptr<const Policy> maze_policy,
          EnvOptions o, std::shared_ptr<const Policy> plan = nullptr);
  ~EnvCore();
  EnvCore(const EnvCore&) = delete;
  EnvCore& operator=(const EnvCore&) = delete;

  /// A fresh episode with all randomness from `seed`.
  void Reset(uint64_t seed);
  /// A fresh episode of another version of the scene (the same file with other overrides:
  /// Python's reset(options=)); the environment keeps it until given another. Throws InputError,
  /// changing nothing, when the decision rate does not fit its physics rate or the plan its maze.
  void Reset(uint64_t seed, std::shared_ptr<const SceneModel> model,
             std::shared_ptr<const Policy> maze_policy);
  /// One decision: `action` holds action_size() numbers (maze: the move 0, 1 or 2; heading: rad;
  /// rudder_sheet: rudder and sheet, rad). Returns the reward. Throws std::logic_error once the
  /// episode is over and std::invalid_argument for a move that is not 0, 1 or 2 or a number that
  /// is not finite.
  double Step(const double* action);
  /// Physics steps a decision for `model`'s rates (0: to the next maze state); InputError when
  /// the decision rate does not fit them, or the plan not the maze of `maze_policy`.
  int StepsPerDecision(const SceneModel& model, const Policy& maze_policy) const;
  /// Throws std::invalid_argument as Step does for a bad action, without stepping.
  void CheckAction(const double* action) const;
  /// Every action stepped since the last reset, action_size() numbers each: with seed() and the
  /// scene, the whole episode (it is deterministic, so stepping them again from a reset with that
  /// seed comes to the same state bit for bit: Python's get_state, set_state and pickling).
  const std::vector<double>& actions() const { return actions_; }
  /// Step() of each of `count` actions in turn (action_size() numbers each), stopping early if
  /// the episode ends; returns how many were stepped.
  size_t Replay(const double* actions, size_t count);

  ActionMode action_mode() const { return options_.action; }
  int action_size() const { return options_.action == ActionMode::kRudderSheet ? 2 : 1; }
  const float* obs() const { return obs_; }
  bool terminated() const;
  bool truncated() const;
  bool done() const { return episode_ && episode_->done(); }
  Outcome outcome() const { return episode_->outcome(); }
  double time_s() const { return episode_->time_s(); }
  Pose6 pose() const;
  double clearance_m() const { return episode_->stats().min_clearance_m; }
  uint64_t seed() const { return seed_; }
  /// The maze state the observation shows, and the moves the paper's rules allow in it.
  const State& maze_state() const { return maze_state_; }
  std::array<bool, kActionCount> allowed() const;
  /// Steps per second of sim time; 0 for the maze mode's steps to the next decision.
  double decision_hz() const;
  const Episode& episode() const { return *episode_; }
  const Maze& maze() const { return maze_policy_->maze; }
  const SceneModel& model() const { return *model_; }
  int obstacle_count() const { return static_cast<int>(model_->scene.obstacles.size()); }
  /// kObstacleFields numbers for each obstacle at `out`: where it is, how it moves, its shape,
  /// and its distance from the boat's sensed position (the dict observation).
  void ObstacleObs(float* out) const;
  /// The goal's x, y and radius at `out` (the episode's version's: the dict observation).
  void GoalObs(float* out) const;
  /// The true x, y after every decision of this episode (for pictures).
  const render::Trails& trail() const { return trail_; }
  /// Taken by Exclusive around every call from Python.
  std::atomic<bool>& busy() const { return busy_; }

 private:
  mutable std::atomic<bool> busy_{false};
  struct Fix {
    double stamp_s, x, y, yaw;
  };
  Fix SensedFix() const;
  void Observe();
  double Reward(double goal_distance_before) const;

  std::shared_ptr<const SceneModel> model_;
  std::shared_ptr<const Policy> maze_policy_;
  std::shared_ptr<const Policy> plan_;
  EnvOptions options_;
  int steps_per_decision_ = 0;  // physics steps a step; 0: to the next maze state
  uint64_t seed_ = 0;
  std::unique_ptr<Episode> episode_;
  const PolicyExecutor* executor_ = nullptr;  // maze mode: the episode's guidance
  MazeTracker tracker_;                       // other modes: the maze state of the sensed position
  // what the outside agent sets, read by the episode's guidance and actuator source.
  Action move_ = Action::kUp;
  double heading_rad_ = 0.0, rudder_rad_ = 0.0, sheet_rad_ = 0.0;
  State maze_state_;
  Fix last_fix_{};
  float obs_[kObsSize] = {};
  render::Trails trail_;
  std::vector<double> actions_;
};

/// Outcome codes in info and VecEnv arrays: the Outcome's index (0 running … 6 diverged).
inline int OutcomeCode(Outcome o) { return static_cast<int>(o); }

/// A version of a scene for one environment: its model and its maze.
struct SceneVersion {
  std::shared_ptr<const SceneModel> model;
  std::shared_ptr<const Policy> maze_policy;
};

/// `num_envs` environments stepped together on threads; after an episode ends, the next step of
/// that environment resets it (its action ignored, reward 0: Gymnasium's next-step autoreset).
/// Reset with seeds s_i, environment i's k-th episode has seed s_i + k·num_envs (s_i = first + i
/// for one first seed), so a run is the same for any number of threads.
class VecEnvCore {
 public:
  VecEnvCore(std::shared_ptr<const SceneModel> model, std::shared_ptr<const Policy> maze_policy,
             EnvOptions o, int num_envs, int threads, std::shared_ptr<const Policy> plan = nullptr);
  int num_envs() const { return static_cast<int>(envs_.size()); }
  int threads() const { return threads_; }
  void set_threads(int threads);
  const EnvCore& env(int i) const { return *envs_[static_cast<size_t>(i)]; }
  /// Taken by Exclusive around every call from Python.
  std::atomic<bool>& busy() const { return busy_; }

  /// Resets every environment i with seed seeds[i] and writes the observations (num_envs ×
  /// kObsSize); with `versions` (num_envs of them), environment i sails versions[i] of the scene
  /// from now on. Throws InputError, changing nothing, for a version an environment cannot sail.
  void Reset(const uint64_t* seeds, const std::vector<SceneVersion>* versions, float* obs);
  /// The seed environment i's next episode of its sequence has (the one an autoreset gives it).
  uint64_t next_seed(int i) const {
    const size_t k = static_cast<size_t>(i);
    return base_seeds_[k] + static_cast<uint64_t>(episodes_[k]) * envs_.size();
  }
  /// One step of every environment: `actions` is num_envs × action_size; writes observations,
  /// rewards, the end flags, and each environment's time, true pose (6), outcome code and
  /// clearance after the step.
  struct Out {
    float* obs;
    double* reward;
    bool* terminated;
    bool* truncated;
    double* t;
    double* pose;
    int* outcome;
    double* clearance;
  };
  void Step(const double* actions, const Out& out);

 private:
  /// Begins environment i's next episode of its sequence; returns its seed.
  uint64_t ResetToNext(size_t i);

  mutable std::atomic<bool> busy_{false};
  std::vector<std::unique_ptr<EnvCore>> envs_;
  std::vector<long> episodes_;  // episodes begun by each environment
  std::vector<char> pending_reset_;
  std::vector<uint64_t> base_seeds_;  // each environment's first seed of the sequence
  int threads_ = 1;
};

}  // namespace tacksim::gym
