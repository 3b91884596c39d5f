#include "live/session.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "base/angles.h"
#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"

namespace tacksim::live {
namespace {

using Json = nlohmann::ordered_json;

Json Pose(const BoatState& s) {
  return {{"x", s.p_world.x()}, {"y", s.p_world.y()},   {"z", s.p_world.z()},
          {"roll", s.roll_rad}, {"pitch", s.pitch_rad}, {"yaw", s.yaw_rad}};
}

// a rigid body of a capture frame: position and unit quaternion (x, y, z, w) of Z-Y-X angles.
Json Body(int id, const std::string& name, double x, double y, double z, double roll, double pitch,
          double yaw) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return {{"id", id},    {"name", name}, {"x", x},      {"y", y},     {"z", z},
          {"qx", q.x()}, {"qy", q.y()},  {"qz", q.z()}, {"qw", q.w()}};
}

}  // namespace

Session::Session(SessionOptions o) : options_(std::move(o)) {
  Begin(options_.load({}), options_.seed, Control::kHeading);
}

Session::~Session() {
  try {
    Finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "serve: %s\n", e.what());
  }
}

void Session::Begin(Scene scene, uint64_t seed, Control control) {
  // everything that can fail first (maze control's table, loaded or trained now), then the swap.
  std::shared_ptr<const Policy> policy;
  std::unique_ptr<Guidance> guidance;
  const PolicyExecutor* executor = nullptr;
  if (control == Control::kMaze) {
    policy = LoadOrTrainPolicy(scene, options_.policy_file);
    auto ex = std::make_unique<PolicyExecutor>(
        policy, scene, [this](const tacksim::State&) { return move_; }, true);
    executor = ex.get();
    guidance = std::move(ex);
  } else {
    guidance = std::make_unique<FollowHeading>(&heading_rad_);
  }
  auto episode = std::make_unique<Episode>(scene, seed, std::move(guidance));
  Finish();
  episode_ = std::move(episode);
  policy_ = std::move(policy);
  executor_ = executor;
  control_ = control;
  seed_ = seed;
  move_ = Action::kUp;
  heading_rad_ = scene.start.heading_rad;
  ++episode_index_;
  written_ = true;  // nothing to write until it steps or is commanded
  received_.clear();
  events_ = Json::array();
  failing_safe_ = false;
  servos_ = Servos{};
  servo_line_ = std::make_unique<DelayLine<Servos>>(scene.control.latency_s);
  // servo commands, once one has come due, drive the servos in place of the PID and trim law.
  episode_->set_actuator_source([this](double t, double* rudder, double* sheet) {
    Servos due;
    if (!failing_safe_ && servo_line_->Pop(t, &due)) servos_ = due;
    if (!servos_.active) return false;
    *rudder = servos_.rudder_rad;
    *sheet = servos_.sheet_rad;
    return true;
  });
  blower_speed_mps_.clear();
  for (const BlowerParams& b : scene.wind.blowers) blower_speed_mps_.push_back(b.speed_mps);
  blower_on_.assign(scene.wind.blowers.size(), 1);
  if (policy_) {
    const Eigen::Vector2d p = scene.start.position_m;
    maze_state_ = StateAt(policy_->maze, {p.x(), p.y()}, 0);
  }
  last_stamp_s_ = -1.0;
}

void Session::Reset(const Request& r) {
  // a bad override or table throws before anything changes.
  Begin(options_.load(r.overrides), r.seed, r.control);
  overrides_ = r.overrides;
}

void Session::Event(const std::string& name) {
  const Json e = {{"t", episode_->time_s()}, {"event", name}};
  events_.push_back(e);
  live_events_.push_back(e);
}

void Session::CheckCommand(const BoatCommand& c) const {
  if (c.kind == BoatCommand::Kind::kNone ||
      (c.kind == BoatCommand::Kind::kMove) == (control_ == Control::kMaze))
    return;
  throw ProtocolError(
      control_ == Control::kMaze
          ? "command: this episode is sailed by maze moves (reset with control heading for others)"
          : "move: this episode has heading control (reset with control maze for moves)");
}

void Session::Command(const BoatCommand& c, double wall_s) {
  using Kind = BoatCommand::Kind;
  CheckCommand(c);
  if (c.kind == Kind::kNone) return;
  const double t = episode_->time_s();
  ++commands_total_;
  written_ = false;
  if (failing_safe_) {
    failing_safe_ = false;
    servos_ = Servos{};
    Event("resumed");
  }
  switch (c.kind) {
    case Kind::kHeading:
      heading_rad_ = WrapAngle(c.heading_rad);
      servo_line_->Push(t, Servos{});  // the PID drives again once this is through the link
      received_.push_back({wall_s, t, "heading", heading_rad_, 0.0});
      break;
    case Kind::kServos:
      servo_line_->Push(t, Servos{true, c.rudder_rad, c.sheet_rad});
      received_.push_back({wall_s, t, "servos", c.rudder_rad, c.sheet_rad});
      break;
    default:
      move_ = c.move;
      received_.push_back({wall_s, t, ActionName(c.move), 0.0, 0.0});
      break;
  }
}

void Session::Blower(const BlowerCommand& b, double wall_s) {
  const size_t n = blower_speed_mps_.size();
  if (b.index < 0 || static_cast<size_t>(b.index) >= n)
    throw ProtocolError("index: " + std::to_string(b.index) + ": the scene has " +
                        std::to_string(n) + " blower" + (n == 1 ? "" : "s"));
  const size_t i = static_cast<size_t>(b.index);
  if (b.on >= 0) blower_on_[i] = static_cast<char>(b.on);
  if (b.speed_mps >= 0.0) blower_speed_mps_[i] = b.speed_mps;
  std::vector<double> speeds(n);
  for (size_t k = 0; k < n; ++k) speeds[k] = blower_on_[k] ? blower_speed_mps_[k] : 0.0;
  episode_->SetBlowerSpeeds(speeds);
  ++commands_total_;
  written_ = false;
  received_.push_back(
      {wall_s, episode_->time_s(), "blower", static_cast<double>(b.index), speeds[i]});
  Event("blower");
}

void Session::FailSafeNow(double wall_s) {
  if (failing_safe_) return;
  failing_safe_ = true;
  const Scene& s = episode_->scene();
  servos_ = {
      true, failsafe_.rudder_rad,
      failsafe_.ease_sheet ? s.control.trim.sheet_max_rad : episode_->sheet_servo().target()};
  servo_line_ =
      std::make_unique<DelayLine<Servos>>(s.control.latency_s);  // what was on its way is lost
  received_.push_back(
      {wall_s, episode_->time_s(), "failsafe", servos_.rudder_rad, servos_.sheet_rad});
  Event("failsafe");
}

long Session::StepsOf(double duration_s) const {
  const double steps = duration_s * episode_->scene().physics.rate_hz;
  const double whole = std::round(steps);
  if (!(std::abs(steps - whole) <= 1e-6 * std::max(1.0, whole)) || whole < 1.0)
    throw ProtocolError("duration_s: " + FormatDouble(duration_s) +
                        " is not a whole number of physics steps (" +
                        FormatDouble(1.0 / episode_->scene().physics.rate_hz) + " s)");
  return static_cast<long>(whole);
}

void Session::StepsDone(bool was_done) {
  written_ = false;
  if (!was_done && episode_->done()) Event(OutcomeName(episode_->outcome()));
}

void Session::Step(long steps) {
  const bool was_done = episode_->done();
  for (long k = 0; k < steps && !episode_->done(); ++k) episode_->Step();
  StepsDone(was_done);
}

void Session::StepToDecision() {
  if (!executor_) throw ProtocolError("move: this episode has heading control");
  const bool was_done = episode_->done();
  StepToNextDecision(*episode_, *executor_, &maze_state_);
  StepsDone(was_done);
}

bool Session::TakeNewFrame() {
  const SensedPose& s = episode_->sensed();
  if (!s.valid || s.stamp_s == last_stamp_s_) return false;
  last_stamp_s_ = s.stamp_s;
  ++frame_;
  return true;
}

Json Session::State() {
  const Episode& e = *episode_;
  const BoatState& b = e.state();
  const SensedPose& s = e.sensed();
  Json j;
  j["v"] = kProtocolVersion;
  j["type"] = "state";
  j["episode"] = episode_index_;
  j["seed"] = seed_;
  j["t"] = e.time_s();
  j["steps"] = e.steps();
  j["pose"] = Pose(b);
  j["velocity"] = {{"u", b.v_body.x()}, {"v", b.v_body.y()}, {"r", b.w_body.z()}};
  j["sensed"] = {{"valid", s.valid},
                 {"stamp_s", s.stamp_s},
                 {"x", s.p_world.x()},
                 {"y", s.p_world.y()},
                 {"yaw", s.yaw_rad}};
  j["servos"] = {{"rudder_rad", e.rudder_rad()},
                 {"sheet_rad", e.sheet_servo().angle()},
                 {"boom_rad", e.boom_rad()}};
  j["wind"] = {{"x", e.wind_at_sail().x()}, {"y", e.wind_at_sail().y()}, {"awa", e.awa_rad()}};
  j["heading_set"] = e.command().heading_rad;
  if (policy_) {
    const auto allowed = Allowed(maze_state_.counter, MaxTacks(policy_->maze, maze_state_));
    j["maze"] = {{"fine", maze_state_.fine},
                 {"col", maze_state_.cell.col},
                 {"row", maze_state_.cell.row},
                 {"counter", maze_state_.counter},
                 {"allowed", {allowed[0], allowed[1], allowed[2]}}};
  }
  j["failsafe"] = failing_safe_;
  j["events"] = events_;
  events_ = Json::array();
  j["done"] = e.done();
  j["outcome"] = OutcomeName(e.outcome());
  return j;
}

Json Session::Frame() const {
  const Episode& e = *episode_;
  const SensedPose& s = e.sensed();
  Json j;
  j["v"] = kProtocolVersion;
  j["type"] = "frame";
  j["frame"] = frame_;
  j["t"] = s.stamp_s;             // when the sample was taken, sim time
  j["delivered_t"] = e.time_s();  // when it came out of the capture pipeline
  Json bodies = Json::array();
  bodies.push_back(
      Body(1, "boat", s.p_world.x(), s.p_world.y(), s.z_m, s.roll_rad, s.pitch_rad, s.yaw_rad));
  int id = 2;
  for (const ObstacleParams& o : e.scene().obstacles) {
    const Eigen::Vector2d c = ObstacleAt(o, s.stamp_s).center;  // where it was when the sample was taken
    bodies.push_back(Body(id++, "obstacle", c.x(), c.y(), 0.0, 0.0, 0.0, o.yaw_rad));
  }
  j["bodies"] = std::move(bodies);
  return j;
}

Json Session::TakeEvents() {
  Json out = std::move(live_events_);
  live_events_ = Json::array();
  return out;
}

Json Session::Blowers() const {
  Json out = Json::array();
  for (size_t i = 0; i < blower_speed_mps_.size(); ++i)
    out.push_back({{"index", i},
                   {"on", static_cast<bool>(blower_on_[i])},
                   {"speed_mps", blower_speed_mps_[i]}});
  return out;
}

Json Session::Info() const {
  const Scene& s = episode_->scene();
  Json j;
  j["v"] = kProtocolVersion;
  j["type"] = "info";
  j["tacksim_version"] = options_.version;
  j["mode"] = options_.mode;
  j["scene_name"] = s.name;
  j["scene_sha256"] = SceneSha256(s);
  j["physics_rate_hz"] = s.physics.rate_hz;
  j["control_rate_hz"] = s.control.rate_hz;
  j["capture_rate_hz"] = s.sensors.mocap.rate_hz;
  j["link_latency_s"] = s.control.latency_s;
  j["pool_m"] = {s.pool.width_m, s.pool.length_m};
  j["goal"] = {
      {"x", s.goal.position_m.x()}, {"y", s.goal.position_m.y()}, {"radius_m", s.goal.radius_m}};
  Json obstacles = Json::array();
  int id = 2;
  for (const ObstacleParams& o : s.obstacles)
    obstacles.push_back({{"id", id++},
                         {"shape", o.cylinder() ? "cylinder" : "box"},
                         {"x", o.center_m.x()},
                         {"y", o.center_m.y()},
                         {"size_m", {o.size_m.x(), o.size_m.y()}},
                         {"radius_m", o.radius_m},
                         {"yaw", o.yaw_rad}});
  j["obstacles"] = std::move(obstacles);
  j["blowers"] = Blowers();
  j["episode"] = episode_index_;
  j["control"] = ControlName(control_);
  return j;
}

void Session::Finish() {
  if (written_ || options_.out_dir.empty()) return;
  written_ = true;
  const Episode& e = *episode_;
  Json summary = EpisodeSummary(e, seed_, options_.version);
  summary["served"] = options_.mode;
  summary["control"] = ControlName(control_);
  Json overrides = Json::array();
  for (const SceneOverride& o : overrides_) overrides.push_back(o.key + "=" + o.value);
  summary["overrides"] = std::move(overrides);
  summary["commands_received"] = received_.size();
  std::string csv = "wall_s,t,command,a,b\n";
  for (const Received& r : received_)
    csv += FormatDouble(r.wall_s) + "," + FormatDouble(r.t_s) + "," + r.what + "," +
           FormatDouble(r.a) + "," + FormatDouble(r.b) + "\n";
  char name[32];
  std::snprintf(name, sizeof name, "/episode-%03d", episode_index_);
  const std::string dir = options_.out_dir + name;
  OutputSet out;
  out.Add(dir + "/trajectory.csv", TrajectoryCsv(e));
  out.Add(dir + "/summary.json", summary.dump(2) + "\n");
  out.Add(dir + "/commands.csv", csv);
  out.Commit();
}

}  // namespace tacksim::live
