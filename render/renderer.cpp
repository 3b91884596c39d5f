#include "render/renderer.h"

#include "render/draw_util.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace tacksim::render {
namespace {

Eigen::Matrix4d Ortho(double l, double r, double b, double t, double n, double f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2 / (r - l);
  m(1, 1) = 2 / (t - b);
  m(2, 2) = -2 / (f - n);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 3) = -(t + b) / (t - b);
  m(2, 3) = -(f + n) / (f - n);
  return m;
}

Eigen::Matrix4d Perspective(double fovy_rad, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(fovy_rad / 2);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m;
}

Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& at, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (at - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix3d Rzyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void Vertex(const Eigen::Vector3d& p) { glVertex3d(p.x(), p.y(), p.z()); }
void Colour(double r, double g, double b, double a = 1.0) { glColor4d(r, g, b, a); }

// an upright box from z0 to z1 over a rotated rectangle.
void Box(const Eigen::Vector2d& c, const Eigen::Vector2d& size, double yaw, double z0, double z1,
         const Eigen::Vector3d& side, const Eigen::Vector3d& top) {
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  Eigen::Vector3d q[4];
  const double hx = size.x() / 2, hy = size.y() / 2;
  const double dx[4] = {-hx, hx, hx, -hx}, dy[4] = {-hy, -hy, hy, hy};
  for (int i = 0; i < 4; ++i) q[i] = {c.x() + cs * dx[i] - sn * dy[i], c.y() + sn * dx[i] + cs * dy[i], 0};
  glBegin(GL_QUADS);
  Colour(side.x(), side.y(), side.z());
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d a = q[i], b = q[(i + 1) % 4];
    Vertex({a.x(), a.y(), z0});
    Vertex({b.x(), b.y(), z0});
    Vertex({b.x(), b.y(), z1});
    Vertex({a.x(), a.y(), z1});
  }
  Colour(top.x(), top.y(), top.z());
  for (int i = 0; i < 4; ++i) Vertex({q[i].x(), q[i].y(), z1});
  glEnd();
}

void Cylinder(const Eigen::Vector2d& c, double r, double z0, double z1, const Eigen::Vector3d& side,
              const Eigen::Vector3d& top) {
  constexpr int kN = 32;
  glBegin(GL_QUAD_STRIP);
  Colour(side.x(), side.y(), side.z());
  for (int i = 0; i <= kN; ++i) {
    const double a = 2 * kPi * i / kN;
    Vertex({c.x() + r * std::cos(a), c.y() + r * std::sin(a), z0});
    Vertex({c.x() + r * std::cos(a), c.y() + r * std::sin(a), z1});
  }
  glEnd();
  glBegin(GL_TRIANGLE_FAN);
  Colour(top.x(), top.y(), top.z());
  Vertex({c.x(), c.y(), z1});
  for (int i = 0; i <= kN; ++i) Vertex({c.x() + r * std::cos(2 * kPi * i / kN), c.y() + r * std::sin(2 * kPi * i / kN), z1});
  glEnd();
}

void Arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double head) {
  const Eigen::Vector3d d = to - from;
  const double len = d.head<2>().norm();
  if (len < 1e-9) return;
  const Eigen::Vector2d u = d.head<2>() / len, n(-u.y(), u.x());
  const double h = std::min(head, 0.5 * len);
  glBegin(GL_LINES);
  Vertex(from);
  Vertex(to);
  for (const double side : {-1.0, 1.0}) {
    Vertex(to);
    Vertex({to.x() - h * u.x() + side * 0.5 * h * n.x(), to.y() - h * u.y() + side * 0.5 * h * n.y(), to.z()});
  }
  glEnd();
}

}  // namespace

struct Renderer::Gl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;
  int width = 0, height = 0;
};

Renderer::Renderer(PoolView pool, RenderOptions options)
    : pool_(std::move(pool)), options_(options), gl_(std::make_unique<Gl>()) {
  if (options_.width < 16 || options_.height < 16 || options_.width > 8192 || options_.height > 8192)
    throw std::invalid_argument("image size must be between 16 and 8192 pixels a side");
  options_.supersample = std::clamp(options_.supersample, 1, 4);
  gl_->width = options_.width * options_.supersample;
  gl_->height = options_.height * options_.supersample;
  gl_->buffer.assign(static_cast<size_t>(gl_->width) * gl_->height * 4, 0);
  // llvmpipe rasterises on worker threads, one a core by default. On two cores or fewer the
  // drawing thread alone is faster (bench_render: 259 against 242 frames/s at 1280x720, 157
  // against 148 with H.264 encoding on its own thread) and leaves no worker threads running at
  // exit. Mesa reads the variable when it makes its first context; a value already set wins.
  if (std::thread::hardware_concurrency() <= 2) setenv("LP_NUM_THREADS", "0", 0);
  gl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!gl_->ctx) throw std::runtime_error("OSMesa: cannot create a context");
  if (!pool_.wind.empty()) {
    wind_min_ = 1e9;
    wind_max_ = 0.0;
    for (const WindSample& w : pool_.wind) {
      wind_min_ = std::min(wind_min_, w.v_mps.norm());
      wind_max_ = std::max(wind_max_, w.v_mps.norm());
    }
    if (wind_max_ - wind_min_ < 1e-6) wind_min_ = 0.0;
    wind_max_ = std::max(wind_max_, 1e-6);
  }

  view_ = Eigen::Matrix4d::Identity();
  if (options_.camera == Camera::kTop) FrameTop();
  else if (options_.camera == Camera::kOblique) FrameOblique();
  else FrameFollow();
}

void Renderer::FrameTop() {
  const double W = pool_.width_m, L = pool_.length_m;
  // the pool (with room for the blowers) fitted into the image beside the HUD's own space: a
  // band above it when the image is taller than the pool, else a column to its left.
  const double mx = 0.45, y0 = -0.45, y1 = L + 0.75;
  const double box_w = W + 2 * mx, box_h = y1 - y0;
  const double w_px = options_.width, h_px = options_.height, k = HudScale(options_);
  double ax0 = 0, ay0 = 0, aw = w_px, ah = h_px;  // the pool's rectangle, image pixels (y down)
  if (options_.hud) {
    if (w_px / h_px > box_w / box_h) {
      const int col = std::min(options_.width / 2, static_cast<int>(std::lround(kHudColumnPx * k)));
      hud_rect_ = cv::Rect(0, 0, col, options_.height);
      ax0 = col, aw = w_px - col;
    } else {
      int band = std::min(options_.height / 2, static_cast<int>(std::lround(kHudBandPx * k)));
      pixels_per_m_ = std::min(w_px / box_w, (h_px - band) / box_h);  // for the scale bar's width
      band = FitBand(band);
      hud_rect_ = cv::Rect(0, 0, options_.width, band);
      ay0 = band, ah = h_px - band;
    }
  }
  const double ppm = std::min(aw / box_w, ah / box_h);
  pixels_per_m_ = ppm;
  // the box's centre goes to the rectangle's centre; GL's y runs up from the image's bottom.
  const double cx = 0.5 * W, cy = 0.5 * (y0 + y1);
  const double px = ax0 + 0.5 * aw, py_up = h_px - (ay0 + 0.5 * ah);
  const double left = cx - px / ppm, bottom = cy - py_up / ppm;
  projection_ = Ortho(left, left + w_px / ppm, bottom, bottom + h_px / ppm, -10, 10);
}

void Renderer::FrameOblique() {
  const double aspect = static_cast<double>(options_.width) / options_.height;
  const double W = pool_.width_m, L = pool_.length_m;
  // the whole pool from behind (downwind) and 40° up, looking upwind at its centre: the camera
  // backs off until the walls' corners and the blowers' tops are in view, below a HUD band.
  pixels_per_m_ = 0.0;
  const double band = options_.hud ? FitBand(static_cast<int>(std::lround(std::min(
                                         0.5 * options_.height, kHudBandPx * HudScale(options_)))))
                                   : 0.0;
  if (options_.hud) hud_rect_ = cv::Rect(0, 0, options_.width, static_cast<int>(std::lround(band)));
  const double b = band / options_.height;  // the band's share of the image's height
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();  // the picture scaled into the rest, below it
  shift(0, 0) = shift(1, 1) = 1.0 - b;
  shift(1, 3) = -b;
  projection_ = shift * Perspective(40 * kPi / 180, aspect, 0.1, 100);
  const Eigen::Vector3d at(0.5 * W, 0.5 * L, 0.0), back(0.0, -std::cos(40 * kPi / 180), std::sin(40 * kPi / 180));
  double top = 0.3;
  for (const BlowerView& bl : pool_.blowers) top = std::max(top, bl.position_m.z() + 0.5 * bl.diameter_m);
  const double t = pool_.wall_thickness_m;
  std::vector<Eigen::Vector3d> corners;
  for (const double x : {-t, W + t})
    for (const double y : {-t, L + t}) corners.push_back({x, y, 0.0}), corners.push_back({x, y, top});
  for (const BlowerView& bl : pool_.blowers) corners.push_back(bl.position_m);
  for (double d = 2.0; d < 80.0; d *= 1.02) {
    view_ = LookAt(at + d * back, at, {0, 0, 1});
    bool inside = true;
    for (const Eigen::Vector3d& c : corners) {
      const Eigen::Vector4d q = projection_ * view_ * Eigen::Vector4d(c.x(), c.y(), c.z(), 1.0);
      inside &= q.w() > 0 && std::abs(q.x() / q.w()) < 0.96 && q.y() / q.w() < 0.96 - 2 * b && q.y() / q.w() > -0.96;
    }
    if (inside) break;
  }
}

void Renderer::FrameFollow() {
  const double aspect = static_cast<double>(options_.width) / options_.height;
  const double W = pool_.width_m, L = pool_.length_m;
  projection_ = Perspective(50 * kPi / 180, aspect, 0.05, 60);
  Follow(Eigen::Vector3d(0.5 * W, 0.5 * L, 0));
}

void Renderer::Follow(const Eigen::Vector3d& p) {
  // the follow camera rides 2.4 m behind (toward −y, downwind of the blowers) and 1.5 m above
  // the boat, looking upwind past it: big enough to see the sail, the rudder and the heel.
  if (options_.camera != Camera::kFollow) return;
  const Eigen::Vector3d at(p.x(), p.y() + 0.8, 0.0);
  view_ = LookAt(Eigen::Vector3d(p.x(), p.y() - 2.4, 1.5), at, {0, 0, 1});
}

Renderer::~Renderer() {
  if (!gl_ || !gl_->ctx) return;
  if (OSMesaGetCurrentContext() == gl_->ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(gl_->ctx);
}

Eigen::Vector2d Renderer::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector4d c = projection_ * view_ * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  const double x = c.x() / c.w(), y = c.y() / c.w();
  return {(x + 1) * 0.5 * options_.width, (1 - y) * 0.5 * options_.height};
}

void Renderer::DrawPool(const BoatFrame& f) {
  const double W = pool_.width_m, L = pool_.length_m;
  // water
  glBegin(GL_QUADS);
  Colour(0.62, 0.79, 0.92);
  Vertex({0, 0, 0});
  Vertex({W, 0, 0});
  Vertex({W, L, 0});
  Vertex({0, L, 0});
  glEnd();
  // the maze: border columns shaded, coarse lines, the fine block's lines while the boat is in it.
  const GridView& g = pool_.grid;
  if (options_.grid && g.present) {
    const double cw = W / g.cols, ch = L / g.rows;
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glBegin(GL_QUADS);
    Colour(0.3, 0.4, 0.55, 0.18);
    for (const auto& [a, b] : {std::pair<double, double>{0, g.border_cols * cw}, {W - g.border_cols * cw, W}}) {
      Vertex({a, 0, 0.001});
      Vertex({b, 0, 0.001});
      Vertex({b, L, 0.001});
      Vertex({a, L, 0.001});
    }
    glEnd();
    glLineWidth(static_cast<float>(options_.supersample));
    glBegin(GL_LINES);
    Colour(0.25, 0.4, 0.6, 0.45);
    for (int i = 0; i <= g.cols; ++i) {
      Vertex({i * cw, 0, 0.002});
      Vertex({i * cw, L, 0.002});
    }
    for (int j = 0; j <= g.rows; ++j) {
      Vertex({0, j * ch, 0.002});
      Vertex({W, j * ch, 0.002});
    }
    glEnd();
    if (g.has_block) {
      const double x0 = g.block_col * cw, y0 = g.block_row * ch;
      const double fw = g.block_cols * cw / g.fine_cols, fh = g.block_rows * ch / g.fine_rows;
      glBegin(GL_LINES);
      Colour(0.15, 0.3, 0.55, f.fine ? 0.6 : 0.0);
      if (f.fine) {
        for (int i = 0; i <= g.fine_cols; ++i) {
          Vertex({x0 + i * fw, y0, 0.003});
          Vertex({x0 + i * fw, y0 + g.block_rows * ch, 0.003});
        }
        for (int j = 0; j <= g.fine_rows; ++j) {
          Vertex({x0, y0 + j * fh, 0.003});
          Vertex({x0 + g.block_cols * cw, y0 + j * fh, 0.003});
        }
      }
      glEnd();
      // the block's outline always
      glLineWidth(2.0f * options_.supersample);
      glBegin(GL_LINE_LOOP);
      Colour(0.15, 0.3, 0.55, 0.7);
      Vertex({x0, y0, 0.003});
      Vertex({x0 + g.block_cols * cw, y0, 0.003});
      Vertex({x0 + g.block_cols * cw, y0 + g.block_rows * ch, 0.003});
      Vertex({x0, y0 + g.block_rows * ch, 0.003});
      glEnd();
    }
    glDisable(GL_BLEND);
  }
  // goal and its radius
  glLineWidth(3.0f * options_.supersample);
  glBegin(GL_LINE_LOOP);
  Colour(0.05, 0.6, 0.15);
  for (int i = 0; i < 48; ++i) {
    const double a = 2 * kPi * i / 48;
    Vertex({pool_.goal_m.x() + pool_.goal_radius_m * std::cos(a), pool_.goal_m.y() + pool_.goal_radius_m * std::sin(a), 0.004});
  }
  glEnd();
  glPointSize(6.0f * options_.supersample);
  glBegin(GL_POINTS);
  Vertex({pool_.goal_m.x(), pool_.goal_m.y(), 0.004});
  glEnd();
  // the start: an open square, 0.3 m a side
  if (std::isfinite(pool_.start_m.x())) {
    glLineWidth(2.5f * options_.supersample);
    glBegin(GL_LINE_LOOP);
    Colour(0.1, 0.3, 0.85);
    for (const auto& [dx, dy] : {std::pair{-0.15, -0.15}, {0.15, -0.15}, {0.15, 0.15}, {-0.15, 0.15}})
      Vertex({pool_.start_m.x() + dx, pool_.start_m.y() + dy, 0.004});
    glEnd();
  }
  // wind arrows, coloured by speed
  if (options_.wind) {
    glLineWidth(1.5f * options_.supersample);
    const double scale = 0.8 / wind_max_;  // the strongest arrow is 0.8 m long
    for (const WindSample& w : pool_.wind) {
      const Eigen::Vector3d c = Speed((w.v_mps.norm() - wind_min_) / (wind_max_ - wind_min_));
      Colour(c.x(), c.y(), c.z());
      // centred on its sample point
      const Eigen::Vector3d h(0.5 * scale * w.v_mps.x(), 0.5 * scale * w.v_mps.y(), 0.0);
      const Eigen::Vector3d p(w.p_m.x(), w.p_m.y(), 0.02);
      Arrow(p - h, p + h, 0.12);
    }
  }
  // marked points (a real log's samples its cleaning removed): small crosses
  if (!pool_.marks_m.empty()) {
    glLineWidth(1.5f * options_.supersample);
    glBegin(GL_LINES);
    Colour(0.95, 0.45, 0.0);
    const double h = 0.05;
    for (const Eigen::Vector2d& m : pool_.marks_m) {
      Vertex({m.x() - h, m.y() - h, 0.007});
      Vertex({m.x() + h, m.y() + h, 0.007});
      Vertex({m.x() - h, m.y() + h, 0.007});
      Vertex({m.x() + h, m.y() - h, 0.007});
    }
    glEnd();
  }
  // walls, obstacles, blowers
  if (pool_.walls) {
    const double t = pool_.wall_thickness_m, h = pool_.wall_height_m;
    const Eigen::Vector3d side(0.55, 0.55, 0.58), top(0.75, 0.75, 0.78);
    Box({W / 2, -t / 2}, {W + 2 * t, t}, 0, -0.1, h, side, top);
    Box({W / 2, L + t / 2}, {W + 2 * t, t}, 0, -0.1, h, side, top);
    Box({-t / 2, L / 2}, {t, L}, 0, -0.1, h, side, top);
    Box({W + t / 2, L / 2}, {t, L}, 0, -0.1, h, side, top);
  }
  for (size_t i = 0; i < pool_.obstacles.size(); ++i) {
    const ObstacleView& o = pool_.obstacles[i];
    // a moving obstacle where the frame has it; its route faint on the water
    Eigen::Vector2d c = o.center_m;
    if (i < f.obstacles_m.size() && std::isfinite(f.obstacles_m[i].x()) && std::isfinite(f.obstacles_m[i].y()))
      c = f.obstacles_m[i];
    if (o.route_m.size() >= 2) {
      glLineWidth(1.0f * options_.supersample);
      glBegin(o.route_closed ? GL_LINE_LOOP : GL_LINE_STRIP);
      Colour(0.55, 0.45, 0.4);
      for (const Eigen::Vector2d& q : o.route_m) Vertex({q.x(), q.y(), 0.005});
      glEnd();
    }
    const Eigen::Vector3d side = o.moves ? Eigen::Vector3d(0.55, 0.3, 0.1) : Eigen::Vector3d(0.25, 0.2, 0.2);
    const Eigen::Vector3d top = o.moves ? Eigen::Vector3d(0.8, 0.45, 0.1) : Eigen::Vector3d(0.12, 0.1, 0.1);
    if (o.box) Box(c, o.size_m, o.yaw_rad, -0.05, o.height_m, side, top);
    else Cylinder(c, 0.5 * o.size_m.x(), -0.05, o.height_m, side, top);
  }
  for (const BlowerView& b : pool_.blowers) {
    const Eigen::Vector2d c = b.position_m.head<2>();
    Box(c, {0.25, b.diameter_m}, b.direction_rad, 0, b.position_m.z() + 0.5 * b.diameter_m, {0.15, 0.2, 0.45},
        {0.25, 0.3, 0.6});
    glLineWidth(3.0f * options_.supersample);
    Colour(0.1, 0.15, 0.5);
    const Eigen::Vector3d a(c.x(), c.y(), b.position_m.z() + 0.5 * b.diameter_m + 0.01);
    Arrow(a, {a.x() + 0.6 * std::cos(b.direction_rad), a.y() + 0.6 * std::sin(b.direction_rad), a.z()}, 0.18);
  }
}

void Renderer::DrawBoat(const BoatFrame& f) {
  const BoatShape& s = pool_.boat;
  const Eigen::Matrix3d R = Rzyx(f.roll_rad, f.pitch_rad, f.yaw_rad);
  const auto W = [&](const Eigen::Vector3d& b) { return Eigen::Vector3d(f.p_world + R * b); };
  // hull: deck and sides from the waterline outline (ordered round the boat).
  std::vector<Eigen::Vector2d> ring;
  for (size_t i = 0; i < s.outline.size(); i += 2) ring.push_back(s.outline[i]);         // port, bow → stern
  for (size_t i = s.outline.size(); i-- > 0;)
    if (i % 2 == 1) ring.push_back(s.outline[i]);                                         // starboard, stern → bow
  glBegin(GL_QUAD_STRIP);
  Colour(0.85, 0.85, 0.82);
  for (size_t i = 0; i <= ring.size(); ++i) {
    const Eigen::Vector2d& q = ring[i % ring.size()];
    Vertex(W({q.x(), q.y(), s.keel_z_m}));
    Vertex(W({q.x(), q.y(), s.deck_z_m}));
  }
  glEnd();
  glBegin(GL_POLYGON);
  Colour(0.98, 0.98, 0.96);
  for (const Eigen::Vector2d& q : ring) Vertex(W({q.x(), q.y(), s.deck_z_m}));
  glEnd();
  glLineWidth(1.5f * options_.supersample);
  glBegin(GL_LINE_LOOP);
  Colour(0.1, 0.1, 0.1);
  for (const Eigen::Vector2d& q : ring) Vertex(W({q.x(), q.y(), s.deck_z_m + 0.001}));
  glEnd();
  // sail: a triangle from the tack (mast foot) up the mast and out along the boom.
  const bool boom_known = std::isfinite(f.boom_rad);
  const double boom = boom_known ? f.boom_rad : 0.0;
  const Eigen::Vector3d foot = s.mast_foot + Eigen::Vector3d(0, 0, 0.03);
  const Eigen::Vector3d head = s.mast_foot + Eigen::Vector3d(0, 0, s.mast_height_m);
  const Eigen::Vector3d clew = foot + s.boom_length_m * Eigen::Vector3d(-std::cos(boom), -std::sin(boom), 0);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glBegin(GL_TRIANGLES);
  if (boom_known) Colour(1.0, 0.55, 0.15, 0.85); else Colour(0.7, 0.7, 0.7, 0.8);
  Vertex(W(foot));
  Vertex(W(head));
  Vertex(W(clew));
  glEnd();
  glDisable(GL_BLEND);
  glLineWidth(2.5f * options_.supersample);
  glBegin(GL_LINES);
  Colour(0.1, 0.1, 0.1);
  Vertex(W(s.mast_foot));
  Vertex(W(head));
  Vertex(W(foot));
  Vertex(W(clew));
  glEnd();
  // rudder: below the water, drawn through it so that its angle shows from above.
  const double rudder = std::isfinite(f.rudder_rad) ? f.rudder_rad : 0.0;
  const Eigen::Vector3d chord(-std::cos(-rudder), -std::sin(-rudder), 0);
  const Eigen::Vector3d top = s.rudder_pivot + Eigen::Vector3d(0, 0, 0.5 * s.rudder_span_m);
  glDisable(GL_DEPTH_TEST);
  glLineWidth(4.0f * options_.supersample);
  glBegin(GL_LINES);
  if (std::isfinite(f.rudder_rad)) Colour(0.85, 0.1, 0.1); else Colour(0.5, 0.5, 0.5);
  Vertex(W(top));
  Vertex(W(top + s.rudder_chord_m * chord));
  glEnd();
  glEnable(GL_DEPTH_TEST);
}

cv::Mat Renderer::Draw(const BoatFrame& f, const Trails& trails) {
  if (!OSMesaMakeCurrent(gl_->ctx, gl_->buffer.data(), GL_UNSIGNED_BYTE, gl_->width, gl_->height))
    throw std::runtime_error("OSMesa: cannot make the context current");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 at the top, as images are stored
  glViewport(0, 0, gl_->width, gl_->height);
  glClearColor(0.93f, 0.94f, 0.95f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  Follow(f.p_world);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection_.data());  // Eigen is column-major, as OpenGL expects
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view_.data());
  DrawPool(f);
  trail_drawn_ = trails.boat.size() >= 2;
  if (trail_drawn_) {
    glLineWidth(2.0f * options_.supersample);
    glBegin(GL_LINE_STRIP);
    Colour(0.75, 0.1, 0.45);
    for (const Eigen::Vector2d& q : trails.boat) Vertex({q.x(), q.y(), 0.006});
    glEnd();
  }
  obstacle_trail_drawn_ = false;
  for (size_t i = 0; i < trails.obstacles.size() && i < pool_.obstacles.size(); ++i) {
    if (trails.obstacles[i].size() < 2) continue;
    obstacle_trail_drawn_ = true;
    glLineWidth(2.0f * options_.supersample);
    glBegin(GL_LINE_STRIP);
    Colour(0.85, 0.5, 0.05);
    for (const Eigen::Vector2d& q : trails.obstacles[i]) Vertex({q.x(), q.y(), 0.0055});
    glEnd();
  }
  DrawBoat(f);
  glFinish();
  cv::Mat rgba(gl_->height, gl_->width, CV_8UC4, gl_->buffer.data());
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  if (options_.supersample > 1) {
    cv::Mat small;
    cv::resize(bgr, small, {options_.width, options_.height}, 0, 0, cv::INTER_AREA);
    bgr = small;
  }
  if (options_.hud) DrawHud(&bgr, f);
  return bgr;
}

}  // namespace tacksim::render
