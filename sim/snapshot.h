#pragma once
// what render/ draws: plain values of the pool and of one instant of a run, filled from a scene and
// an episode or from a recorded trajectory (sim/pool_view.h). Std and Eigen only: render/ may
// include this header of sim/ and no other (DESIGN.md §1).

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tacksim::render {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

/// The boat's drawn geometry, body frame (x forward, y port, z up) from its centre of gravity.
struct BoatShape {
  std::vector<Eigen::Vector2d> outline;  ///< waterline outline, bow to stern, port then starboard
  double deck_z_m = 0.03;                ///< deck height above the CoG
  double keel_z_m = -0.05;               ///< keel line
  Eigen::Vector3d mast_foot = Eigen::Vector3d::Zero();
  double mast_height_m = 0.6;
  double boom_length_m = 0.25;
  Eigen::Vector3d rudder_pivot = Eigen::Vector3d::Zero();
  double rudder_chord_m = 0.06, rudder_span_m = 0.12;
};

struct BlowerView {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double direction_rad = 0.0;
  double diameter_m = 0.6;
};

struct ObstacleView {
  bool box = true;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();  ///< box: x, y; cylinder: diameter twice
  double yaw_rad = 0.0;
  double height_m = 0.3;
  /// A moving obstacle (drawn where each frame has it): the points its motion passes through in
  /// order (a circle's as a polygon), closed when it comes round again; drawn as a faint route.
  bool moves = false;
  std::vector<Eigen::Vector2d> route_m;
  bool route_closed = false;
};

struct WindSample {
  Eigen::Vector2d p_m, v_mps;
};

/// The maze drawn over the pool: coarse cells, and the fine block's cells.
struct GridView {
  bool present = false;
  int cols = 0, rows = 0, border_cols = 0;
  bool has_block = false;
  int block_col = 0, block_row = 0, block_cols = 0, block_rows = 0;  ///< coarse cells
  int fine_cols = 0, fine_rows = 0;
};

/// Everything that does not move.
struct PoolView {
  std::string name;
  double width_m = 8.0, length_m = 10.0;
  bool walls = true;
  double wall_height_m = 0.3, wall_thickness_m = 0.1;
  std::vector<BlowerView> blowers;
  std::vector<ObstacleView> obstacles;
  Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
  double goal_radius_m = 0.2;
  Eigen::Vector2d start_m = Eigen::Vector2d(kUnknown, kUnknown);  ///< where runs start (NaN: not drawn)
  std::vector<WindSample> wind;  ///< arrows, sampled from the physics' own wind field
  bool gusts = false;            ///< the wind is gusty: the arrows are its mean (the key says so)
  GridView grid;
  BoatShape boat;
  /// Points marked with a cross (a real log's samples that its cleaning removed), and the key's
  /// words for them; none drawn when empty.
  std::vector<Eigen::Vector2d> marks_m;
  std::string marks_label;
};

/// One instant of a run. NaN (kUnknown) values and empty strings are drawn neutral.
struct BoatFrame {
  double t_s = 0.0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  ///< CoG
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double rudder_rad = kUnknown, boom_rad = kUnknown;
  double speed_mps = kUnknown, heading_set_rad = kUnknown;
  std::string mode, action, outcome;
  bool fine = false;  ///< in the fine block: its cells are drawn
  /// Where the pool's obstacles are at t_s, by index: a moving one's centre (pool x–y, m). An
  /// obstacle past the end, or NaN, is drawn where the pool has it.
  std::vector<Eigen::Vector2d> obstacles_m;
};

/// What a picture draws behind the boat: its track, and each moving obstacle's (by obstacle index;
/// empty for the standing ones), pool x–y, m.
struct Trails {
  std::vector<Eigen::Vector2d> boat;
  std::vector<std::vector<Eigen::Vector2d>> obstacles;
  /// Appends where `f` has the boat and each obstacle it places.
  void Add(const BoatFrame& f) {
    boat.emplace_back(f.p_world.x(), f.p_world.y());
    if (obstacles.size() < f.obstacles_m.size()) obstacles.resize(f.obstacles_m.size());
    for (size_t i = 0; i < f.obstacles_m.size(); ++i)
      if (std::isfinite(f.obstacles_m[i].x()) && std::isfinite(f.obstacles_m[i].y()))
        obstacles[i].push_back(f.obstacles_m[i]);
  }
};

/// kTop: orthographic from above, the whole pool (like the motion capture). kOblique: perspective
/// from behind (downwind of) and above the pool, the whole of it in view. kFollow: perspective from
/// behind and above the boat, following it (the sail, rudder and heel seen close).
enum class Camera { kTop, kOblique, kFollow };

/// The top camera's HUD space at a 720-pixel image side (it grows with the image): a band this
/// high above the pool, or a column this wide beside it. The renderer lays the view out with it,
/// `--size auto` leaves room for it.
constexpr double kHudBandPx = 112, kHudColumnPx = 330;

struct RenderOptions {
  int width = 1280, height = 720;
  Camera camera = Camera::kTop;
  int supersample = 1;  ///< anti-aliasing: draw at this many times the size, then average down
  bool grid = true;     ///< the maze's cells (and the fine block's while the boat is in it)
  bool wind = true;     ///< wind arrows
  bool hud = true;      ///< time, speed, headings, mode, action, outcome, the wind's colour key, a scale bar
};

/// Parses "top", "oblique" or "follow"; throws std::invalid_argument otherwise.
inline Camera ParseCamera(const std::string& name) {
  if (name == "top") return Camera::kTop;
  if (name == "oblique") return Camera::kOblique;
  if (name == "follow") return Camera::kFollow;
  throw std::invalid_argument("camera '" + name + "': expected top, oblique or follow");
}

}  // namespace tacksim::render
