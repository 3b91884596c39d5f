#include "policy/moving.h"

#include <cmath>
#include <cstdlib>

namespace tacksim {
namespace {

// the sample before `t_s` and the fraction of the way to the next one.
void Locate(const MovingTrack& t, double t_s, size_t* k, size_t* next, double* frac) {
  const size_t n = t.centre.size();
  double u = std::max(0.0, t_s) / t.dt_s;
  if (t.periodic) {
    u = std::fmod(u, static_cast<double>(n));
  } else if (u >= static_cast<double>(n - 1)) {
    *k = *next = n - 1;
    *frac = 0.0;
    return;
  }
  *k = std::min(n - 1, static_cast<size_t>(u));
  *next = t.periodic ? (*k + 1) % n : std::min(n - 1, *k + 1);
  *frac = u - static_cast<double>(*k);
}

}  // namespace

Vec2 MovingTrack::CentreAt(double t_s) const {
  if (centre.empty()) return shape.center;
  size_t k, next;
  double f;
  Locate(*this, t_s, &k, &next, &f);
  return {centre[k].x + f * (centre[next].x - centre[k].x), centre[k].y + f * (centre[next].y - centre[k].y)};
}

Vec2 MovingTrack::VelocityAt(double t_s) const {
  if (velocity.empty()) return {};
  if (!periodic && std::max(0.0, t_s) / dt_s >= static_cast<double>(centre.size() - 1)) return {};
  size_t k, next;
  double f;
  Locate(*this, t_s, &k, &next, &f);
  return velocity[k];
}

Footprint2 MovingTrack::At(double t_s) const {
  Footprint2 f = shape;
  f.center = CentreAt(t_s);
  return f;
}

int ObstacleFeature(const Maze& m, Cell boat, double t_s) {
  const Vec2 b = m.coarse.Centre(boat);
  const MovingTrack* nearest = nullptr;
  double best = 1e300;
  Vec2 where;
  for (const MovingTrack& t : m.spec.movers) {
    const Vec2 c = t.CentreAt(t_s);
    const double d = std::hypot(c.x - b.x, c.y - b.y);
    if (d < best) best = d, nearest = &t, where = c;
  }
  if (!nearest) return 0;
  const Cell oc = m.coarse.CellOf(where);
  const int dx = oc.col - boat.col, dy = oc.row - boat.row;
  constexpr int w = kObstacleWindow;
  const int cell = std::abs(dx) <= w && std::abs(dy) <= w ? 1 + (dx + w) + (dy + w) * (2 * w + 1) : 0;
  const Vec2 v = nearest->VelocityAt(t_s);
  int dir = 0;
  if (std::hypot(v.x, v.y) >= kStillSpeed) dir = std::abs(v.x) >= std::abs(v.y) ? (v.x > 0.0 ? 1 : 2) : (v.y > 0.0 ? 3 : 4);
  return cell * kObstacleDirections + dir;
}

bool FeatureOffset(int feature, int* dx, int* dy) {
  const int cell = feature / kObstacleDirections - 1;
  if (cell < 0) return false;
  constexpr int w = kObstacleWindow;
  *dx = cell % (2 * w + 1) - w;
  *dy = cell / (2 * w + 1) - w;
  return true;
}

const char* DirectionName(int direction) {
  switch (direction) {
    case 0: return "still";
    case 1: return "+x";
    case 2: return "-x";
    case 3: return "+y";
    case 4: return "-y";
  }
  return "?";
}

bool AgentOccupies(const Maze& m, bool fine, Cell cell, double t_s) {
  const Grid& g = fine ? m.fine : m.coarse;
  const double x0 = g.x0_m + cell.col * g.cell_w_m, y0 = g.y0_m + cell.row * g.cell_h_m;
  for (const MovingTrack& t : m.spec.movers) {
    const double d = t.At(t_s).DistanceToRect(x0, x0 + g.cell_w_m, y0, y0 + g.cell_h_m);
    if (fine ? d < m.spec.half_beam_m : d <= 0.0) return true;
  }
  return false;
}

}  // namespace tacksim
