#include "policy/maze.h"

#include "base/format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tacksim {
namespace {

int FloorIndex(double t, int n) {
  // floor(t) clamped to [0, n - 1] without the library's floor (a call on x86-64 before SSE 4.1):
  // below 0 (and NaN) the first index, from n on the last, between them the truncation.
  if (!(t > 0.0)) return 0;
  if (t >= n) return n - 1;
  return static_cast<int>(t);
}

// distance between two convex polygons (0 when they overlap), by separating axes and then the
// closest vertex–edge pair.
double SegmentPointDistance(Vec2 a, Vec2 b, Vec2 p) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

bool Separated(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (const std::vector<Vec2>* poly : {&a, &b}) {
    const size_t n = poly->size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 p = (*poly)[i], q = (*poly)[(i + 1) % n];
      const double nx = q.y - p.y, ny = p.x - q.x;  // edge normal
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const Vec2& v : a) amin = std::min(amin, v.x * nx + v.y * ny), amax = std::max(amax, v.x * nx + v.y * ny);
      for (const Vec2& v : b) bmin = std::min(bmin, v.x * nx + v.y * ny), bmax = std::max(bmax, v.x * nx + v.y * ny);
      if (amax < bmin || bmax < amin) return true;
    }
  }
  return false;
}

double PolygonDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (!Separated(a, b)) return 0.0;
  double best = 1e300;
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<Vec2>& poly = pass ? b : a;
    const std::vector<Vec2>& pts = pass ? a : b;
    for (size_t i = 0; i < poly.size(); ++i) {
      for (const Vec2& p : pts) best = std::min(best, SegmentPointDistance(poly[i], poly[(i + 1) % poly.size()], p));
    }
  }
  return best;
}

}  // namespace

Cell Grid::CellOf(Vec2 p) const {
  return {FloorIndex((p.x - x0_m) / cell_w_m, cols), FloorIndex((p.y - y0_m) / cell_h_m, rows)};
}

Vec2 Grid::Centre(Cell c) const {
  return {x0_m + (c.col + 0.5) * cell_w_m, y0_m + (c.row + 0.5) * cell_h_m};
}

double Footprint2::Distance(Vec2 p) const {
  const double dx = p.x - center.x, dy = p.y - center.y;
  if (circle) return std::hypot(dx, dy) - radius_m;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double qx = std::abs(c * dx + s * dy) - half_x_m, qy = std::abs(-s * dx + c * dy) - half_y_m;
  return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0);
}

double Footprint2::DistanceToRect(double x0, double x1, double y0, double y1) const {
  if (circle) {
    const double px = std::clamp(center.x, x0, x1), py = std::clamp(center.y, y0, y1);
    return std::max(0.0, std::hypot(center.x - px, center.y - py) - radius_m);
  }
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  std::vector<Vec2> box;
  for (const auto& [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const double lx = u * half_x_m, ly = v * half_y_m;
    box.push_back({center.x + c * lx - s * ly, center.y + s * lx + c * ly});
  }
  const std::vector<Vec2> rect{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return PolygonDistance(box, rect);
}

std::string MazeSpec::Canonical() const {
  std::string s = "pool " + FormatDouble(pool_width_m) + " " + FormatDouble(pool_length_m) + "\n";
  s += "grid " + std::to_string(maze.cols) + " " + std::to_string(maze.rows) + " border " +
       std::to_string(maze.border_cols) + " tacks " + std::to_string(maze.max_tacks) + " " +
       std::to_string(maze.max_tacks_fine) + "\ngoal_rewards";
  for (double r : maze.goal_rewards) s += " " + FormatDouble(r);
  s += "\nhalf_beam " + FormatDouble(half_beam_m) + "\nstart " + FormatDouble(start_m.x) + " " + FormatDouble(start_m.y) + "\ngoal " +
       FormatDouble(goal_m.x) + " " + FormatDouble(goal_m.y) + "\nc2f " + (coarse_to_fine ? "1" : "0") + "\n";
  const auto shape = [](const Footprint2& o) {
    return std::string(o.circle ? "circle " : "box ") + FormatDouble(o.center.x) + " " + FormatDouble(o.center.y) + " " +
           FormatDouble(o.half_x_m) + " " + FormatDouble(o.half_y_m) + " " + FormatDouble(o.radius_m) + " " + FormatDouble(o.yaw_rad);
  };
  for (const Footprint2& o : obstacles) s += "obstacle " + shape(o) + "\n";
  // only a maze with agents has these lines, so that every other maze keeps its hash.
  if (!movers.empty()) s += "cell_time " + FormatDouble(cell_time_s) + " spread " + FormatDouble(cell_time_spread) + "\n";
  for (const MovingTrack& t : movers) {
    s += "agent " + shape(t.shape) + " dt " + FormatDouble(t.dt_s) + (t.periodic ? " periodic" : " stops") + "\n";
    for (size_t k = 0; k < t.centre.size(); ++k) {
      s += " " + FormatDouble(t.centre[k].x) + " " + FormatDouble(t.centre[k].y) + " " + FormatDouble(t.velocity[k].x) + " " +
           FormatDouble(t.velocity[k].y) + "\n";
    }
  }
  return s;
}

std::string MazeSpec::Hash() const {
  uint64_t h = 14695981039346656037ULL;  // FNV-1a, 64 bit
  for (unsigned char ch : Canonical()) h = (h ^ ch) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Maze BuildMaze(const MazeSpec& spec) {
  Maze m;
  m.spec = spec;
  const MazeParams& p = spec.maze;
  m.coarse = Grid{0.0, 0.0, spec.pool_width_m / p.cols, spec.pool_length_m / p.rows, p.cols, p.rows};
  m.coarse_cells.assign(static_cast<size_t>(p.cols * p.rows), CellInfo{});
  // border columns, then the goal row between them, then the obstacles' cells.
  for (int r = 0; r < p.rows; ++r) {
    for (int c = 0; c < p.cols; ++c) {
      CellInfo& info = m.coarse_cells[m.coarse.Index({c, r})];
      if (c < p.border_cols || c >= p.cols - p.border_cols) {
        info = {CellKind::kBoundary, -1.0, true};
      } else if (r == p.rows - 1) {
        info = {CellKind::kGoalRow, p.goal_rewards[static_cast<size_t>(c - p.border_cols)], true};
      }
    }
  }
  // an obstacle's cells: its centre's, and every other cell its footprint overlaps (a long boom
  // spans several)
  for (const Footprint2& o : spec.obstacles) {
    m.coarse_cells[m.coarse.Index(m.coarse.CellOf(o.center))] = {CellKind::kObstacle, -1.0, true};
    for (int r = 0; r < p.rows; ++r)
      for (int c = 0; c < p.cols; ++c) {
        const double x0 = c * m.coarse.cell_w_m, y0 = r * m.coarse.cell_h_m;
        if (o.DistanceToRect(x0, x0 + m.coarse.cell_w_m, y0, y0 + m.coarse.cell_h_m) <= 0.0)
          m.coarse_cells[m.coarse.Index({c, r})] = {CellKind::kObstacle, -1.0, true};
      }
  }
  m.start = m.coarse.CellOf(spec.start_m);
  m.goal = m.coarse.CellOf(spec.goal_m);
  if (!spec.coarse_to_fine || (spec.obstacles.empty() && spec.movers.empty())) return m;

  // the fine maze: the 3 × 3 coarse cells around the first obstacle at twice the resolution (the
  // first agent where it starts when none stands still).
  const Cell oc = m.coarse.CellOf(spec.obstacles.empty() ? spec.movers[0].shape.center : spec.obstacles[0].center);
  const int c0 = std::max(0, oc.col - 1), c1 = std::min(p.cols - 1, oc.col + 1);
  const int r0 = std::max(0, oc.row - 1), r1 = std::min(p.rows - 1, oc.row + 1);
  m.has_block = true;
  m.block_origin = {c0, r0};
  m.block_cols = c1 - c0 + 1;
  m.block_rows = r1 - r0 + 1;
  m.fine = Grid{c0 * m.coarse.cell_w_m, r0 * m.coarse.cell_h_m, 0.5 * m.coarse.cell_w_m,
                0.5 * m.coarse.cell_h_m, 2 * m.block_cols, 2 * m.block_rows};
  m.fine_cells.assign(static_cast<size_t>(m.fine.cols * m.fine.rows), CellInfo{});
  for (int r = 0; r < m.fine.rows; ++r) {
    for (int c = 0; c < m.fine.cols; ++c) {
      const Cell f{c, r};
      // a fine cell keeps its coarse cell's border or goal-row reward; it is an obstacle only
      // where the footprint grown by the boat's half-beam overlaps it.
      CellInfo info = m.CoarseInfo(m.CoarseOfFine(f));
      if (info.kind == CellKind::kObstacle) info = CellInfo{};
      const double x0 = m.fine.x0_m + c * m.fine.cell_w_m, y0 = m.fine.y0_m + r * m.fine.cell_h_m;
      for (const Footprint2& o : spec.obstacles) {
        if (o.DistanceToRect(x0, x0 + m.fine.cell_w_m, y0, y0 + m.fine.cell_h_m) < spec.half_beam_m) {
          info = {CellKind::kObstacle, -1.0, true};
        }
      }
      m.fine_cells[m.fine.Index(f)] = info;
    }
  }
  return m;
}

}  // namespace tacksim
