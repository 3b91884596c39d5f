#include "python/env.h"

#include <omp.h>
#include <pthread.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "base/angles.h"
#include "base/error.h"
#include "base/format.h"
#include "sim/pool_view.h"

namespace tacksim::gym {
namespace {

/// fn(i) for i in [0, n) on `threads` OpenMP threads (0: one per core). OpenMP keeps its threads
/// between calls, so that a vector step of a millisecond or two pays no thread start (starting
/// them at every step gave 1.3-1.5x on 2 threads). Each thread owns a fixed contiguous share of
/// the environments and steps it front to back, so an environment stays in one core's cache from
/// step to step; a thread done with its share takes the others' remaining environments from their
/// back end, so a slowed core hands work over. Against OpenMP's dynamic schedule (any thread
/// takes the next environment: half of them change core every step) that is 4-11% more
/// environment-steps a second on 2 threads in one process, and a static one (no hand-over) was
/// worse than either (BENCHMARKS.md, session 11). Each item writes only its own slots, so the
/// result is the same for any number of threads. When items throw, the lowest index's exception is
/// rethrown after all are done.
// set in the child of a fork: OpenMP's threads did not come along (libgomp's pool is unusable
// there and its next parallel region hangs), so the child steps its environments on its own thread.
std::atomic<bool> g_forked{false};
const int g_atfork = pthread_atfork(nullptr, nullptr, [] { g_forked.store(true); });

template <class Fn>
void ForEachEnv(size_t n, int threads, const Fn& fn) {
  (void)g_atfork;
  if (threads == 1 || g_forked.load()) {
    // one thread: no parallel region at all, the same results and the same exception.
    std::exception_ptr first;
    for (size_t i = 0; i < n; ++i) {
      try {
        fn(i);
      } catch (...) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
    return;
  }
  const int t = threads > 0 ? threads : omp_get_num_procs();
  // share k is [front, back) packed as front << 32 | back; its owner takes the front, others the
  // back, each claim one compare-and-swap. One cache line each, so owners do not contend.
  struct alignas(64) Share {
    std::atomic<uint64_t> range;
  };
  std::vector<Share> shares(static_cast<size_t>(t));
  for (size_t k = 0; k < shares.size(); ++k)
    shares[k].range.store((uint64_t{n * k / shares.size()} << 32) | (n * (k + 1) / shares.size()),
                          std::memory_order_relaxed);
  std::exception_ptr error;
  size_t error_at = n;
  std::mutex mu;
#pragma omp parallel num_threads(t)
  {
    // visit every share, own first: all are done even when OpenMP gives fewer than t threads.
    const size_t me = static_cast<size_t>(omp_get_thread_num());
    for (size_t v = 0; v < shares.size(); ++v) {
      std::atomic<uint64_t>& range = shares[(me + v) % shares.size()].range;
      const bool own = v == 0;
      uint64_t cur = range.load(std::memory_order_relaxed);
      for (;;) {
        const uint64_t front = cur >> 32, back = cur & 0xffffffffu;
        if (front >= back) break;
        const uint64_t next = own ? ((front + 1) << 32) | back : (front << 32) | (back - 1);
        if (!range.compare_exchange_weak(cur, next, std::memory_order_relaxed)) continue;
        const size_t i = own ? front : back - 1;
        try {
          fn(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mu);
          if (i < error_at) error = std::current_exception(), error_at = i;
        }
        cur = range.load(std::memory_order_relaxed);
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

double GoalDistance(const Episode& e) {
  return (e.state().p_world.head<2>() - e.scene().goal.position_m).norm();
}

}  // namespace

const char* const kObsNames[kObsSize] = {"x",        "y",       "yaw",    "vx",   "vy",
                                         "yaw_rate", "awa",     "aws",    "fine", "col",
                                         "row",      "counter", "rudder", "sheet"};
const char* const kObstacleFieldNames[kObstacleFields] = {"x",      "y",      "vx",       "vy",      "yaw",
                                                          "size_x", "size_y", "cylinder", "distance"};

ActionMode ParseActionMode(const std::string& name) {
  if (name == "maze") return ActionMode::kMaze;
  if (name == "heading") return ActionMode::kHeading;
  if (name == "rudder_sheet") return ActionMode::kRudderSheet;
  throw InputError("action '" + name + "': expected maze, heading or rudder_sheet");
}

RewardMode ParseRewardMode(const std::string& name) {
  if (name == "maze") return RewardMode::kMaze;
  if (name == "progress") return RewardMode::kProgress;
  if (name == "none") return RewardMode::kNone;
  throw InputError("reward '" + name + "': expected maze, progress or a callable");
}

EnvCore::EnvCore(std::shared_ptr<const SceneModel> model, std::shared_ptr<const Policy> maze_policy,
                 EnvOptions o, std::shared_ptr<const Policy> plan)
    : model_(std::move(model)),
      maze_policy_(std::move(maze_policy)),
      plan_(std::move(plan)),
      options_(o),
      tracker_(maze_policy_->maze) {
  if (plan_ && o.action != ActionMode::kMaze)
    throw InputError("plan: only the maze action mode has one");
  steps_per_decision_ = StepsPerDecision(*model_, *maze_policy_);
  Reset(0);
}

int EnvCore::StepsPerDecision(const SceneModel& model, const Policy& maze_policy) const {
  if (plan_ && plan_->maze.spec.Hash() != maze_policy.maze.spec.Hash())
    throw InputError("plan: the table is of another maze than this scene's");
  const Scene& scene = model.scene;
  const double hz = options_.decision_hz;
  // as the scene's rates are bounded (0.1 Hz to the physics rate): a rate of 1e-9 Hz made more
  // steps a decision than an int holds.
  if (hz != 0.0 && !(hz >= kMinDecisionHz && hz <= scene.physics.rate_hz))
    throw InputError("decision_hz " + FormatDouble(hz) + ": must be in [" + FormatDouble(kMinDecisionHz) +
                     ", physics.rate_hz " + FormatDouble(scene.physics.rate_hz) + "] (or None)");
  if (hz > 0.0) {
    const std::string problem = scene.RateProblem(hz);
    if (!problem.empty()) throw InputError("decision_hz: " + problem);
    return scene.StepsPer(hz);
  }
  return options_.action == ActionMode::kMaze ? 0 : model.control_every;
}

void EnvCore::Reset(uint64_t seed, std::shared_ptr<const SceneModel> model,
                    std::shared_ptr<const Policy> maze_policy) {
  const int steps = StepsPerDecision(*model, *maze_policy);  // throws before anything changes
  model_ = std::move(model);
  maze_policy_ = std::move(maze_policy);
  steps_per_decision_ = steps;
  Reset(seed);
}

EnvCore::~EnvCore() = default;

double EnvCore::decision_hz() const {
  return steps_per_decision_ > 0 ? model_->scene.physics.rate_hz / steps_per_decision_ : 0.0;
}

void EnvCore::Reset(uint64_t seed) {
  const Scene& scene = model_->scene;
  seed_ = seed;
  executor_ = nullptr;
  move_ = Action::kUp;
  heading_rad_ = scene.start.heading_rad;
  std::unique_ptr<Guidance> guidance;
  if (options_.action == ActionMode::kMaze) {
    auto ex = std::make_unique<PolicyExecutor>(
        plan_ ? plan_ : maze_policy_, scene, [this](const State&) { return move_; },
        plan_ != nullptr);
    executor_ = ex.get();
    guidance = std::move(ex);
  } else {
    guidance = std::make_unique<FollowHeading>(&heading_rad_);
  }
  episode_ = std::make_unique<Episode>(model_, seed, std::move(guidance));
  episode_->set_logging(false);
  if (options_.action == ActionMode::kRudderSheet) {
    // the servos go where the agent says, from where the episode starts them (trimmed, amidships).
    rudder_rad_ = episode_->rudder_servo().target();
    sheet_rad_ = episode_->sheet_servo().target();
    episode_->set_actuator_source([this](double, double* rudder, double* sheet) {
      *rudder = rudder_rad_;
      *sheet = sheet_rad_;
      return true;
    });
  }
  tracker_ = MazeTracker(maze());
  const Eigen::Vector2d start = scene.start.position_m;
  maze_state_ = StateAt(maze(), {start.x(), start.y()}, 0);
  trail_ = {};
  AddToTrails(*episode_, &trail_);
  actions_.clear();
  last_fix_ = SensedFix();
  for (int i = 3; i < 6; ++i) obs_[i] = 0.0f;
  Observe();
}

EnvCore::Fix EnvCore::SensedFix() const {
  const SensedPose& s = episode_->sensed();
  if (s.valid) return {s.stamp_s, s.p_world.x(), s.p_world.y(), s.yaw_rad};
  // before motion capture's first sample: where the boat was put in the water.
  const StartParams& st = model_->scene.start;
  return {0.0, st.position_m.x(), st.position_m.y(), st.heading_rad};
}

void EnvCore::Observe() {
  const Fix f = SensedFix();
  const double dt = f.stamp_s - last_fix_.stamp_s;
  if (dt > 0.0) {
    obs_[3] = static_cast<float>((f.x - last_fix_.x) / dt);
    obs_[4] = static_cast<float>((f.y - last_fix_.y) / dt);
    obs_[5] = static_cast<float>(WrapAngle(f.yaw - last_fix_.yaw) / dt);
  }
  last_fix_ = f;
  const Episode& e = *episode_;
  obs_[0] = static_cast<float>(f.x);
  obs_[1] = static_cast<float>(f.y);
  obs_[2] = static_cast<float>(f.yaw);
  obs_[6] = static_cast<float>(e.awa_rad());
  obs_[7] = static_cast<float>((e.wind_at_sail() - e.state().v_world).norm());
  obs_[8] = maze_state_.fine ? 1.0f : 0.0f;
  obs_[9] = static_cast<float>(maze_state_.cell.col);
  obs_[10] = static_cast<float>(maze_state_.cell.row);
  obs_[11] = static_cast<float>(maze_state_.counter);
  obs_[12] = static_cast<float>(e.rudder_servo().angle());
  obs_[13] = static_cast<float>(e.sheet_servo().angle());
}

bool EnvCore::terminated() const { return done() && outcome() != Outcome::kTimeout; }
bool EnvCore::truncated() const { return done() && outcome() == Outcome::kTimeout; }

Pose6 EnvCore::pose() const {
  const BoatState& s = episode_->state();
  return {{s.p_world.x(), s.p_world.y(), s.p_world.z(), s.roll_rad, s.pitch_rad, s.yaw_rad}};
}

std::array<bool, kActionCount> EnvCore::allowed() const {
  return Allowed(maze_state_.counter, MaxTacks(maze(), maze_state_));
}

double EnvCore::Reward(double goal_distance_before) const {
  if (options_.reward == RewardMode::kNone) return 0.0;
  const Episode& e = *episode_;
  double r =
      options_.reward == RewardMode::kProgress ? goal_distance_before - GoalDistance(e) : 0.0;
  // the maze's terminal rewards, paid on the physical outcome.
  const Maze& m = maze();
  const auto goal_row_reward = [&](int col) {
    if (col < 0 || col >= m.coarse.cols) return 0.0;
    const CellInfo& info = m.CoarseInfo({col, m.goal.row});
    return info.kind == CellKind::kGoalRow ? info.reward : 0.0;
  };
  switch (e.outcome()) {
    case Outcome::kGoal:
      r += goal_row_reward(m.goal.col);
      break;
    case Outcome::kGoalAdjacent:
      r += std::max(goal_row_reward(m.goal.col - 1), goal_row_reward(m.goal.col + 1));
      break;
    case Outcome::kCollision:
    case Outcome::kWall:
      r += -1.0;
      break;
    default:
      break;
  }
  return r;
}

void EnvCore::CheckAction(const double* action) const {
  for (int i = 0; i < action_size(); ++i) {
    if (!std::isfinite(action[i])) throw std::invalid_argument("action is not a finite number");
  }
  const double a = action[0];
  if (options_.action == ActionMode::kMaze && a != 0.0 && a != 1.0 && a != 2.0)
    throw std::invalid_argument("maze action must be 0 (left), 1 (right) or 2 (up)");
}

double EnvCore::Step(const double* action) {
  if (done()) throw std::logic_error("step() after the episode ended: call reset() first");
  CheckAction(action);
  actions_.insert(actions_.end(), action, action + action_size());
  switch (options_.action) {
    case ActionMode::kMaze:
      move_ = static_cast<Action>(static_cast<int>(action[0]));
      break;
    case ActionMode::kHeading:
      heading_rad_ = WrapAngle(action[0]);
      break;
    case ActionMode::kRudderSheet:
      rudder_rad_ = action[0];
      sheet_rad_ = action[1];
      break;
  }
  Episode& e = *episode_;
  const double d0 = GoalDistance(e);
  const bool maze = options_.action == ActionMode::kMaze;
  if (steps_per_decision_ > 0) {
    for (int k = 0; k < steps_per_decision_ && !e.done(); ++k) {
      const bool tick = e.ControlDue();
      e.Step();
      if (!maze && tick && e.sensed().valid)
        tracker_.Update({e.sensed().p_world.x(), e.sensed().p_world.y()});
    }
    if (maze && executor_->started()) maze_state_ = executor_->state();
  } else {
    StepToNextDecision(e, *executor_, &maze_state_);
  }
  if (!maze && tracker_.started()) maze_state_ = tracker_.state();
  AddToTrails(e, &trail_);
  Observe();
  return Reward(d0);
}

size_t EnvCore::Replay(const double* actions, size_t count) {
  const size_t w = static_cast<size_t>(action_size());
  size_t i = 0;
  for (; i < count && !done(); ++i) Step(actions + i * w);
  return i;
}

void EnvCore::ObstacleObs(float* out) const {
  const Fix f = SensedFix();
  const Scene& scene = model_->scene;
  for (size_t i = 0; i < scene.obstacles.size(); ++i) {
    const ObstacleParams& o = scene.obstacles[i];
    const bool cyl = o.cylinder();
    float* row = out + i * kObstacleFields;
    // as motion capture saw it, in the sample the boat's sensed position comes from.
    const ObstaclePose now = ObstacleAt(o, f.stamp_s);
    ObstacleParams placed = o;
    placed.center_m = now.center;
    row[0] = static_cast<float>(now.center.x());
    row[1] = static_cast<float>(now.center.y());
    row[2] = static_cast<float>(now.velocity.x());
    row[3] = static_cast<float>(now.velocity.y());
    row[4] = static_cast<float>(cyl ? 0.0 : o.yaw_rad);
    row[5] = static_cast<float>(cyl ? 2.0 * o.radius_m : o.size_m.x());
    row[6] = static_cast<float>(cyl ? 2.0 * o.radius_m : o.size_m.y());
    row[7] = cyl ? 1.0f : 0.0f;
    row[8] = static_cast<float>(Footprint(placed).Distance({f.x, f.y}));
  }
}

void EnvCore::GoalObs(float* out) const {
  const GoalParams& g = model_->scene.goal;
  out[0] = static_cast<float>(g.position_m.x());
  out[1] = static_cast<float>(g.position_m.y());
  out[2] = static_cast<float>(g.radius_m);
}

VecEnvCore::VecEnvCore(std::shared_ptr<const SceneModel> model,
                       std::shared_ptr<const Policy> maze_policy, EnvOptions o, int num_envs,
                       int threads, std::shared_ptr<const Policy> plan) {
  if (num_envs < 1 || num_envs > kMaxEnvs)
    throw InputError("num_envs " + std::to_string(num_envs) + ": must be in [1, " + std::to_string(kMaxEnvs) + "]");
  for (int i = 0; i < num_envs; ++i)
    envs_.push_back(std::make_unique<EnvCore>(model, maze_policy, o, plan));
  episodes_.assign(static_cast<size_t>(num_envs), 0);
  pending_reset_.assign(static_cast<size_t>(num_envs), 0);
  base_seeds_.resize(static_cast<size_t>(num_envs));
  for (size_t i = 0; i < base_seeds_.size(); ++i) base_seeds_[i] = i;
  set_threads(threads);
}

void VecEnvCore::set_threads(int threads) {
  // as --jobs is bounded: a million threads asked of OpenMP ended the interpreter.
  if (threads < 0 || threads > kMaxThreads)
    throw InputError("threads " + std::to_string(threads) + ": must be in [0, " + std::to_string(kMaxThreads) +
                     "] (0: one per core)");
  threads_ = threads;
}

uint64_t VecEnvCore::ResetToNext(size_t i) {
  const uint64_t seed = next_seed(static_cast<int>(i));
  envs_[i]->Reset(seed);
  ++episodes_[i];
  pending_reset_[i] = 0;
  return seed;
}

void VecEnvCore::Reset(const uint64_t* seeds, const std::vector<SceneVersion>* versions, float* obs) {
  if (versions) {
    if (versions->size() != envs_.size())
      throw InputError("overrides: expected one set for each of the " + std::to_string(envs_.size()) +
                       " environments, got " + std::to_string(versions->size()));
    for (size_t i = 0; i < envs_.size(); ++i) {
      try {
        envs_[i]->StepsPerDecision(*(*versions)[i].model, *(*versions)[i].maze_policy);
      } catch (const InputError& e) {
        throw InputError("environment " + std::to_string(i) + ": " + e.what());
      }
    }
  }
  std::copy(seeds, seeds + envs_.size(), base_seeds_.begin());
  std::fill(episodes_.begin(), episodes_.end(), 0);
  ForEachEnv(envs_.size(), threads_, [&](size_t i) {
    if (versions) envs_[i]->Reset(seeds[i], (*versions)[i].model, (*versions)[i].maze_policy);
    else envs_[i]->Reset(seeds[i]);
    episodes_[i] = 1;
    pending_reset_[i] = 0;
    std::copy(envs_[i]->obs(), envs_[i]->obs() + kObsSize, obs + i * kObsSize);
  });
}

void VecEnvCore::Step(const double* actions, const Out& out) {
  const size_t n = envs_.size();
  const size_t width = static_cast<size_t>(envs_[0]->action_size());
  // the actions are checked before any environment moves.
  for (size_t i = 0; i < n; ++i) envs_[i]->CheckAction(actions + i * width);
  ForEachEnv(n, threads_, [&](size_t i) {
    EnvCore& env = *envs_[i];
    double reward = 0.0;
    if (pending_reset_[i]) {
      ResetToNext(i);
    } else {
      reward = env.Step(actions + i * width);
      pending_reset_[i] = env.done();
    }
    std::copy(env.obs(), env.obs() + kObsSize, out.obs + i * kObsSize);
    out.reward[i] = reward;
    out.terminated[i] = env.terminated();
    out.truncated[i] = env.truncated();
    out.t[i] = env.time_s();
    const Pose6 p = env.pose();
    std::copy(p.v, p.v + 6, out.pose + i * 6);
    out.outcome[i] = OutcomeCode(env.outcome());
    out.clearance[i] = env.clearance_m();
  });
}

}  // namespace tacksim::gym
