#include "sim/pool_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "base/csv.h"
#include "base/error.h"
#include "base/format.h"
#include "base/files.h"
#include "models/wind.h"
#include "sim/yaml_reader.h"

namespace tacksim {

render::PoolView MakePoolView(const Scene& s, const Maze* maze) {
  render::PoolView v;
  v.name = s.name;
  v.width_m = s.pool.width_m;
  v.length_m = s.pool.length_m;
  v.walls = s.pool.walls;
  v.wall_height_m = s.pool.wall_height_m;
  v.wall_thickness_m = s.pool.wall_thickness_m;
  for (const BlowerParams& b : s.wind.blowers) v.blowers.push_back({b.p_world, b.direction_rad, b.diameter_m});
  for (const ObstacleParams& o : s.obstacles) {
    render::ObstacleView ov;
    ov.box = !o.cylinder();
    ov.center_m = o.center_m;
    ov.size_m = ov.box ? o.size_m : Eigen::Vector2d(2 * o.radius_m, 2 * o.radius_m);
    ov.yaw_rad = o.yaw_rad;
    if (o.moving()) {
      ov.moves = true;
      ov.center_m = ObstacleAt(o, 0.0).center;  // where it starts
      if (o.motion.kind == MotionKind::kCircle) {
        for (int k = 0; k < 72; ++k) {
          const double a = 2.0 * kPi * k / 72;
          ov.route_m.push_back(o.center_m + o.motion.radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
        ov.route_closed = true;
      } else {
        ov.route_m = PathPoints(o);
        ov.route_closed = o.motion.repeat == PathRepeat::kLoop;
      }
    }
    v.obstacles.push_back(ov);
  }
  v.goal_m = s.goal.position_m;
  v.goal_radius_m = s.goal.radius_m;
  v.start_m = s.start.position_m;
  // the arrows sample the physics' own wind field at the sail's height, gusts calm: its mean.
  v.gusts = s.wind.gusts.enabled;
  const WindField field(s.wind);
  const GustState calm;
  for (double y = 0.5; y < s.pool.length_m; y += 1.0)
    for (double x = 0.5; x < s.pool.width_m; x += 1.0) {
      const Eigen::Vector3d w = field.Velocity(calm, {x, y, 0.3});
      v.wind.push_back({{x, y}, w.head<2>()});
    }
  if (maze) {
    render::GridView& g = v.grid;
    g.present = true;
    g.cols = maze->coarse.cols;
    g.rows = maze->coarse.rows;
    g.border_cols = maze->spec.maze.border_cols;
    g.has_block = maze->has_block;
    g.block_col = maze->block_origin.col;
    g.block_row = maze->block_origin.row;
    g.block_cols = maze->block_cols;
    g.block_rows = maze->block_rows;
    g.fine_cols = maze->fine.cols;
    g.fine_rows = maze->fine.rows;
  }
  // the boat, from the CoG: hull outline, deck and keel line, a triangular sail of the rig's
  // span (√(AR·A)) with its foot three times the centre of effort's distance aft, the rudder.
  const BoatParams& b = s.boat;
  const Eigen::Vector3d cog = ComputeMassProperties(b).cog_hull;
  render::BoatShape& bs = v.boat;
  bs.outline = HullOutline(b.hull, cog);
  bs.deck_z_m = b.hull.depth_m - cog.z();
  bs.keel_z_m = -cog.z();
  bs.mast_foot = b.mast_m - cog;
  bs.mast_height_m = std::sqrt(b.sail.aspect_ratio * b.sail.area_m2);
  bs.boom_length_m = 3.0 * b.sail_ce_aft_m;
  bs.rudder_pivot = b.rudder_cp_m - cog;
  bs.rudder_chord_m = std::sqrt(b.rudder.area_m2 / b.rudder.aspect_ratio);
  bs.rudder_span_m = b.rudder.aspect_ratio * bs.rudder_chord_m;
  return v;
}

render::BoatFrame FrameOf(const Episode& e) {
  render::BoatFrame f;
  const BoatState& st = e.state();
  f.t_s = e.time_s();
  f.p_world = st.p_world;
  f.roll_rad = st.roll_rad;
  f.pitch_rad = st.pitch_rad;
  f.yaw_rad = st.yaw_rad;
  f.rudder_rad = e.rudder_rad();
  f.boom_rad = e.boom_rad();
  f.speed_mps = st.v_body.head<2>().norm();
  f.heading_set_rad = e.command().heading_rad;
  f.mode = GuidanceModeName(e.command().mode);
  f.action = GuidanceActionName(e.command().action);
  f.fine = e.command().mode == GuidanceMode::kFine;
  if (e.done()) f.outcome = OutcomeName(e.outcome());
  if (!e.moving_obstacles().empty()) {
    f.obstacles_m.assign(e.scene().obstacles.size(), Eigen::Vector2d(render::kUnknown, render::kUnknown));
    for (size_t i : e.moving_obstacles()) f.obstacles_m[i] = e.obstacle(i).center;
  }
  return f;
}

void AddToTrails(const Episode& e, render::Trails* trails) {
  trails->boat.push_back(e.state().p_world.head<2>());
  if (e.moving_obstacles().empty()) return;
  trails->obstacles.resize(e.scene().obstacles.size());
  for (size_t i : e.moving_obstacles()) trails->obstacles[i].push_back(e.obstacle(i).center);
}

RecordedTrack ReadRecordedTrack(const std::string& path) { return RecordedTrackFromCsv(ReadTextFile(path), path); }

RecordedTrack RecordedTrackFromCsv(const std::string& text, const std::string& path) {
  RecordedTrack t;
  for (CsvRow& row : ReadCsv(text, path)) {
    std::vector<std::string>& f = row.cells;
    if (t.names.empty()) {
      t.names = f;
      for (size_t i = 0; i < f.size(); ++i) t.col[f[i]] = static_cast<int>(i);
      for (const char* need : {"t", "x", "y", "yaw"})
        if (!t.Has(need)) throw InputError(path + ":1: no column '" + need + "' (need at least t,x,y,yaw)");
      continue;
    }
    if (f.size() < t.names.size()) f.resize(t.names.size());
    for (const char* need : {"t", "x", "y", "yaw"}) {
      const std::string& v = f[static_cast<size_t>(t.col[need])];
      double unused = 0.0;
      if (!ParseDecimal(v, &unused))
        throw InputError(Where(path, row.line) + ": " + need + ": not a number: " + Quoted(v));
    }
    t.rows.push_back(std::move(f));
  }
  if (t.rows.size() < 1) throw InputError(path + ": no rows");
  return t;
}

double RecordedTrack::Num(size_t row, const char* name) const {
  const auto it = col.find(name);
  if (it == col.end()) return render::kUnknown;
  const std::string& v = rows[row][static_cast<size_t>(it->second)];
  if (v.empty()) return render::kUnknown;
  double d = 0.0;
  return ParseDecimal(v, &d) ? d : render::kUnknown;
}

std::string RecordedTrack::Str(size_t row, const char* name) const {
  const auto it = col.find(name);
  return it == col.end() ? std::string() : rows[row][static_cast<size_t>(it->second)];
}

namespace {

// a moving obstacle's columns in a trajectory: obstacle<i>_x and _y, as tacksim writes them.
struct ObstacleColumns {
  size_t index;
  std::string x, y;
};

std::vector<ObstacleColumns> MovingObstacleColumns(const RecordedTrack& t) {
  std::vector<ObstacleColumns> out;
  for (const std::string& name : t.names) {
    int i = -1, used = 0;
    if (std::sscanf(name.c_str(), "obstacle%d_x%n", &i, &used) != 1 || used != static_cast<int>(name.size()) ||
        i < 0 || static_cast<size_t>(i) >= yaml::kMaxListLength)  // no scene lists more
      continue;
    const std::string y = "obstacle" + std::to_string(i) + "_y";
    if (t.Has(y.c_str())) out.push_back({static_cast<size_t>(i), name, y});
  }
  return out;
}

}  // namespace

render::BoatFrame FrameAt(const RecordedTrack& t, double time, double z_default) {
  size_t i = 0;
  while (i + 1 < t.rows.size() && t.Num(i + 1, "t") <= time) ++i;
  const size_t j = std::min(i + 1, t.rows.size() - 1);
  const double t0 = t.Num(i, "t"), t1 = t.Num(j, "t");
  const double a = (j == i || t1 <= t0) ? 0.0 : std::clamp((time - t0) / (t1 - t0), 0.0, 1.0);
  const auto lerp = [&](const char* n) {
    const double u = t.Num(i, n), v = t.Num(j, n);
    return std::isfinite(v) ? u + a * (v - u) : u;
  };
  const auto angle = [&](const char* n) {
    const double u = t.Num(i, n), v = t.Num(j, n);
    return std::isfinite(v) ? u + a * WrapAngle(v - u) : u;
  };
  render::BoatFrame f;
  f.t_s = time;
  const double z = lerp("z");
  f.p_world = {lerp("x"), lerp("y"), std::isfinite(z) ? z : z_default};
  const double roll = angle("roll"), pitch = angle("pitch");
  f.roll_rad = std::isfinite(roll) ? roll : 0.0;
  f.pitch_rad = std::isfinite(pitch) ? pitch : 0.0;
  f.yaw_rad = angle("yaw");
  f.rudder_rad = angle("rudder");
  f.boom_rad = angle("sail");
  f.heading_set_rad = angle("heading_set");
  const double u = lerp("u"), v = lerp("v");
  if (std::isfinite(u)) f.speed_mps = std::hypot(u, std::isfinite(v) ? v : 0.0);
  f.mode = t.Str(i, "mode");
  f.action = t.Str(i, "action");
  f.fine = f.mode == "fine";
  for (const ObstacleColumns& c : MovingObstacleColumns(t)) {
    if (f.obstacles_m.size() <= c.index)
      f.obstacles_m.resize(c.index + 1, Eigen::Vector2d(render::kUnknown, render::kUnknown));
    f.obstacles_m[c.index] = {lerp(c.x.c_str()), lerp(c.y.c_str())};
  }
  return f;
}

render::Trails TrailsOf(const RecordedTrack& t) {
  render::Trails trails;
  const std::vector<ObstacleColumns> cols = MovingObstacleColumns(t);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    render::BoatFrame f;
    f.p_world = {t.Num(r, "x"), t.Num(r, "y"), 0.0};
    for (const ObstacleColumns& c : cols) {
      if (f.obstacles_m.size() <= c.index)
        f.obstacles_m.resize(c.index + 1, Eigen::Vector2d(render::kUnknown, render::kUnknown));
      f.obstacles_m[c.index] = {t.Num(r, c.x.c_str()), t.Num(r, c.y.c_str())};
    }
    trails.Add(f);
  }
  return trails;
}

}  // namespace tacksim
