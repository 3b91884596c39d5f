#include "sim/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/error.h"
#include "policy/maze.h"
#include "policy/qlearning.h"
#include "sim/policy_bridge.h"


namespace tacksim {

int Scene::StepsPer(double rate_hz) const {
  return static_cast<int>(std::lround(physics.rate_hz / rate_hz));
}

std::string Scene::RateProblem(double rate_hz) const {
  const double k = physics.rate_hz / rate_hz;
  if (k >= 1.0 - 1e-9 && std::abs(k - std::round(k)) < 1e-9) return "";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", physics.rate_hz);
  return "must divide physics.rate_hz (" + std::string(rate) + ") a whole number of times";
}

std::pair<std::string, std::string> Scene::Validate() const {
  for (const auto& [key, rate_hz] : {std::pair<const char*, double>{"control.rate_hz", control.rate_hz},
                                     {"sensors.mocap.rate_hz", sensors.mocap.rate_hz},
                                     {"episode.log_rate_hz", episode.log_rate_hz},
                                     {"wind.gusts.update_hz", wind.gusts.update_hz}}) {
    if (std::string problem = RateProblem(rate_hz); !problem.empty()) return {key, problem};
  }
  if (control.trim.sheet_min_rad > control.trim.sheet_max_rad)
    return {"control.trim.sheet_min_deg", "must be <= control.trim.sheet_max_deg"};
  if (const auto [key, what] = ValidatePlaces(); !key.empty()) return {key, what};
  if (const auto [key, what] = policy.Validate(); !key.empty()) return {"policy." + key, what};
  if (const std::string problem = MazeProblem(BuildMaze(MazeSpecFromScene(*this))); !problem.empty()) {
    const size_t colon = problem.find(':');
    return {problem.substr(0, colon) + ".position_m", problem.substr(colon + 2)};
  }
  if (const auto [key, what] = capture.Validate(); !key.empty()) return {"capture." + key, what};
  // each other boat as its own scene: its start and goal where the scene's would have to be, and
  // its maze fit for training; then no two boats starting within two hull lengths of each other.
  for (size_t i = 0; i < boats.size(); ++i) {
    const std::string key = "boats[" + std::to_string(i) + "].";
    const Scene b = AsBoat(i + 1);
    std::pair<std::string, std::string> problem = b.ValidatePlaces();
    if (problem.first.empty() && boats[i].controller == BoatController::kPolicy) {
      if (const std::string maze = MazeProblem(BuildMaze(MazeSpecFromScene(b))); !maze.empty()) {
        const size_t colon = maze.find(':');
        problem = {maze.substr(0, colon) + ".position_m", maze.substr(colon + 2)};
      }
    }
    if (!problem.first.empty()) return {key + problem.first, problem.second};
    if ((boats[i].controller == BoatController::kRecorded) != !boats[i].commands.empty())
      return boats[i].commands.empty() ? std::pair<std::string, std::string>{key + "commands", "the recorded controller needs its commands file"}
                                       : std::pair<std::string, std::string>{key + "commands", "only the recorded controller reads commands"};
    for (size_t j = 0; j <= i; ++j) {
      const Eigen::Vector2d other = j == 0 ? start.position_m : boats[j - 1].start.position_m;
      if ((boats[i].start.position_m - other).norm() < 2.0 * boat.hull.length_m)
        return {key + "start.position_m", "must lie at least two hull lengths from boat " + std::to_string(j) + "'s start"};
    }
  }
  // a soft sail's camber blows to leeward on either tack; head to wind it has no side, so the
  // lift must fade out there (luff_deg) or it would jump from one tack's to the other's.
  for (const auto& [foil_name, foil] : {std::pair<const char*, const FoilParams*>{"keel", &boat.keel}, {"rudder", &boat.rudder}, {"sail", &boat.sail}})
    if (foil->camber > 0.0 && foil->luff_rad <= 0.0)
      return {std::string("boat.") + foil_name + ".camber", "needs luff_deg > 0 (a cambered soft sail luffs head to wind)"};
  // the boat must float: its hull fully under, plus fin and bulb, must displace its mass.
  const MassProperties m = ComputeMassProperties(boat);
  const double volume = boat.hull.WaterplaneArea() * boat.hull.depth_m + boat.appendage_volume_m3;
  const double can_float_kg = volume * physics.water_density_kgm3;
  if (can_float_kg <= m.mass_kg) {
    return {"boat.bulb_mass_kg", "the boat sinks: " + std::to_string(m.mass_kg) +
                                     " kg, but the hull displaces at most " + std::to_string(can_float_kg) + " kg"};
  }
  return {};
}

void Scene::RequireOneBoat() const {
  if (!boats.empty())
    throw InputError("boats: the scene has " + std::to_string(boats.size() + 1) +
                     " boats; this sails one (tacksim fleet sails a pool of several)");
}

Scene Scene::AsBoat(size_t i) const {
  Scene s = *this;
  s.boats.clear();
  if (i == 0) return s;
  s.start = boats[i - 1].start;
  s.goal = boats[i - 1].goal;
  return s;
}

// where things stand: the boat, the goal, the obstacles and the blowers against the pool and
// each other (issue 15: a goal inside the obstacle, a start on the goal, a box over the whole pool
// and a blower standing on the boat all loaded and ran).
std::pair<std::string, std::string> Scene::ValidatePlaces() const {
  const auto inside = [&](const Eigen::Vector2d& p) {
    return !pool.walls || (p.x() > 0.0 && p.x() < pool.width_m && p.y() > 0.0 && p.y() < pool.length_m);
  };
  const auto metres = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g m", v);
    return std::string(b);
  };
  const double hull = boat.hull.length_m;
  if (pool.walls && std::min(pool.width_m, pool.length_m) < 2.0 * hull)
    return {"pool.width_m", "the pool must be at least twice the hull's length (" + metres(2.0 * hull) +
                                ") each way, for the boat to turn in it"};
  if (!inside(start.position_m)) return {"start.position_m", "must lie inside the pool"};
  if (!inside(goal.position_m)) return {"goal.position_m", "must lie inside the pool"};
  // the goal's whole circle, so that the boat can sail into all of it (a circle through the wall
  // counts a wall contact as a goal).
  if (pool.walls && (goal.position_m.x() - goal.radius_m <= 0.0 || goal.position_m.x() + goal.radius_m >= pool.width_m ||
                     goal.position_m.y() - goal.radius_m <= 0.0 || goal.position_m.y() + goal.radius_m >= pool.length_m))
    return {"goal.radius_m", "the goal's circle must lie inside the pool's walls"};
  if ((start.position_m - goal.position_m).norm() <= goal.radius_m + 0.5 * hull)
    return {"goal.position_m", "must lie farther from the start than the goal's radius and half a hull (" +
                                   metres(goal.radius_m + 0.5 * hull) + ")"};
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const ObstacleParams& o = obstacles[i];
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    if (!inside(o.center_m)) return {key + ".center_m", "must lie inside the pool"};
    if (!o.cylinder() && (o.size_m.x() < 0.01 || o.size_m.y() < 0.01))
      return {key + ".size_m", "must be at least 0.01 m a side"};
    // the footprint's extent along the pool's axes
    const double c = std::abs(std::cos(o.yaw_rad)), sn = std::abs(std::sin(o.yaw_rad));
    const Eigen::Vector2d half = o.cylinder() ? Eigen::Vector2d(o.radius_m, o.radius_m)
                                              : Eigen::Vector2d(0.5 * (c * o.size_m.x() + sn * o.size_m.y()),
                                                                0.5 * (sn * o.size_m.x() + c * o.size_m.y()));
    if (pool.walls && (o.center_m.x() - half.x() < 0.0 || o.center_m.x() + half.x() > pool.width_m ||
                       o.center_m.y() - half.y() < 0.0 || o.center_m.y() + half.y() > pool.length_m))
      return {key + (o.cylinder() ? ".radius_m" : ".size_m"), "must fit within the pool's walls"};
    // a moving obstacle fits the pool wherever it goes: at each of a path's points (the pool is
    // convex), or its circle's extent.
    const ObstacleMotion& m = o.motion;
    std::vector<Eigen::Vector2d> reach;
    if (m.kind == MotionKind::kPath) {
      if (m.waypoints_m.size() < 2 || m.waypoints_m.size() % 2 != 0)
        return {key + ".motion.waypoints_m", "a path needs waypoints as x, y pairs, at least one"};
      reach = PathPoints(o);
    } else if (m.kind == MotionKind::kCircle) {
      for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1)})
        reach.push_back(o.center_m + m.radius_m * d);
    }
    for (const Eigen::Vector2d& p : reach) {
      if (pool.walls && (p.x() - half.x() < 0.0 || p.x() + half.x() > pool.width_m || p.y() - half.y() < 0.0 ||
                         p.y() + half.y() > pool.length_m))
        return {key + (m.kind == MotionKind::kPath ? ".motion.waypoints_m" : ".motion.radius_m"),
                "the moving obstacle must stay within the pool's walls"};
    }
    const Footprint f(PlacedAt(o, 0.0));  // where the episode begins
    if (f.Distance(start.position_m) < 0.5 * hull)
      return {"start.position_m", "must lie at least half a hull (" + metres(0.5 * hull) + ") clear of " + key};
    if (f.Distance(goal.position_m) < goal.radius_m)
      return {"goal.position_m", "the goal's circle must lie clear of " + key};
  }
  for (size_t i = 0; i < wind.blowers.size(); ++i) {
    const BlowerParams& b = wind.blowers[i];
    const std::string key = "wind.blowers[" + std::to_string(i) + "].position_m";
    if (b.p_world.z() < 0.0) return {key, "must be above the water (z >= 0)"};
    const Eigen::Vector2d p = b.p_world.head<2>();
    if (pool.walls && (p.x() < -5.0 || p.x() > pool.width_m + 5.0 || p.y() < -5.0 || p.y() > pool.length_m + 5.0))
      return {key, "must stand within 5 m of the pool"};
    if ((p - start.position_m).norm() < 0.5 * (hull + b.diameter_m))
      return {key, "must not stand on the boat's start"};
  }
  return {};
}

std::pair<std::string, std::string> CaptureParams::Validate() const {
  for (const auto& [name, ch] : {std::pair<const char*, const ChannelMap*>{"yaw", &yaw}, {"rudder", &rudder}, {"sheet", &sheet}}) {
    if (ch->sign != 1.0 && ch->sign != -1.0) return {std::string(name) + ".sign", "must be 1 or -1"};
    if (ch->column.empty()) return {std::string(name) + ".column", "must name a column"};
  }
  for (const std::string* c : {&columns.t, &columns.x, &columns.y})
    if (c->empty()) return {"columns", "t, x and y must each name a column"};
  if ((pool_x == "auto") != (pool_y == "auto")) return {"pool_x", "pool_x and pool_y are given together, or both auto"};
  if (pool_x == "auto") return {};
  const char ax = pool_x.back(), ay = pool_y.back();
  if (ax == ay) return {"pool_y", "must be another capture axis than pool_x (" + pool_x + ")"};
  const char third = static_cast<char>('x' + 'y' + 'z' - ax - ay);
  if (up != "auto" && up[0] != third)
    return {"up", "the capture's up axis is " + std::string(1, third) + " when pool_x is " + pool_x + " and pool_y " + pool_y};
  return {};
}

}  // namespace tacksim
