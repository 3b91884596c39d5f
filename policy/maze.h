#pragma once
// the mazes of the paper: an 11 × 11 coarse grid over the pool and, for coarse-to-fine, a fine grid
// at twice the resolution over the 3 × 3 coarse cells around the obstacle. One projection from pool
// coordinates to cells serves training and execution alike.

#include <cstdint>
#include <string>
#include <vector>

#include "policy/params.h"

namespace tacksim {

struct Vec2 {
  double x = 0.0, y = 0.0;
};

struct Cell {
  int col = 0, row = 0;
  bool operator==(const Cell& o) const { return col == o.col && row == o.row; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

/// A regular grid of cells over an axis-aligned rectangle of the pool.
struct Grid {
  double x0_m = 0.0, y0_m = 0.0;        ///< the rectangle's bottom-left corner
  double cell_w_m = 1.0, cell_h_m = 1.0;
  int cols = 1, rows = 1;

  /// The cell containing `p`. A point on a border between cells belongs to the cell on its +x
  /// (+y) side, as floor() has it; points beyond the rectangle belong to the nearest edge cell.
  Cell CellOf(Vec2 p) const;
  /// The centre of `c`, m.
  Vec2 Centre(Cell c) const;
  bool Contains(Cell c) const { return c.col >= 0 && c.col < cols && c.row >= 0 && c.row < rows; }
  int Index(Cell c) const { return c.row * cols + c.col; }
};

/// An obstacle's footprint on the water: a box (possibly turned) or a circle.
struct Footprint2 {
  bool circle = false;
  Vec2 center;
  double half_x_m = 0.0, half_y_m = 0.0;  ///< box half sides along its own axes
  double radius_m = 0.0;                  ///< circle
  double yaw_rad = 0.0;                   ///< box rotation

  /// Signed distance (m, negative inside) from `p` to the footprint.
  double Distance(Vec2 p) const;
  /// Distance (m, 0 when they overlap) from the footprint to the rectangle [x0, x1] × [y0, y1].
  double DistanceToRect(double x0, double x1, double y0, double y1) const;
};

/// An obstacle agent's footprint and where it is over time, sampled every `dt_s` from t = 0.
struct MovingTrack {
  Footprint2 shape;              ///< its shape; `center` is where it starts
  double dt_s = 0.1;
  std::vector<Vec2> centre;      ///< at t = k·dt_s
  std::vector<Vec2> velocity;    ///< likewise, m/s
  bool periodic = true;          ///< after the last sample it begins again; else it stays at the last

  /// One period (periodic), or the time to its last sample.
  double span_s() const { return periodic ? dt_s * centre.size() : dt_s * (centre.size() - 1); }
  /// Its centre at `t_s`, linear between samples.
  Vec2 CentreAt(double t_s) const;
  /// Its velocity at `t_s`: the sample's at or before it (zero after the end of a track that stops).
  Vec2 VelocityAt(double t_s) const;
  /// Its footprint at `t_s`.
  Footprint2 At(double t_s) const;
};

/// Everything of the scene that the mazes depend on. Its hash is stored with a trained table.
struct MazeSpec {
  double pool_width_m = 8.0, pool_length_m = 10.0;
  MazeParams maze;
  std::vector<Footprint2> obstacles;
  double half_beam_m = 0.055;  ///< fine obstacle cells grow the footprint by this much
  Vec2 start_m, goal_m;
  bool coarse_to_fine = true;  ///< false: the coarse maze only (scenario 2)
  /// Obstacle agents the game moves (policy mode `moving`); they are not among `obstacles`, whose
  /// cells stand still. The fine block lies around the first standing obstacle or, without one,
  /// around the first agent where it starts.
  std::vector<MovingTrack> movers;
  double cell_time_s = 2.1;       ///< a move of one coarse cell's length takes this long in the game, on average
  double cell_time_spread = 0.8;  ///< training: each move's time is drawn from cell_time_s × (1 ± spread)

  /// Canonical text of every field, and its FNV-1a 64-bit hash in hex.
  std::string Canonical() const;
  std::string Hash() const;
};

enum class CellKind : uint8_t { kFree, kBoundary, kGoalRow, kObstacle };

struct CellInfo {
  CellKind kind = CellKind::kFree;
  double reward = 0.0;
  bool terminal = false;
};

/// The built mazes.
struct Maze {
  MazeSpec spec;
  Grid coarse;
  std::vector<CellInfo> coarse_cells;  ///< by Grid::Index
  Cell start, goal;                    ///< coarse cells of the start and goal points
  // coarse-to-fine: the block of coarse cells around the first obstacle, and the fine grid on it.
  bool has_block = false;
  Cell block_origin;                   ///< bottom-left coarse cell of the block
  int block_cols = 0, block_rows = 0;  ///< in coarse cells (3 × 3 unless clipped by the pool)
  Grid fine;
  std::vector<CellInfo> fine_cells;

  const CellInfo& CoarseInfo(Cell c) const { return coarse_cells[coarse.Index(c)]; }
  const CellInfo& FineInfo(Cell f) const { return fine_cells[fine.Index(f)]; }
  bool InBlock(Cell c) const {
    return has_block && c.col >= block_origin.col && c.col < block_origin.col + block_cols &&
           c.row >= block_origin.row && c.row < block_origin.row + block_rows;
  }
  /// The coarse cell a fine cell lies in.
  Cell CoarseOfFine(Cell f) const { return {block_origin.col + f.col / 2, block_origin.row + f.row / 2}; }
};

/// Builds the coarse maze (borders, goal-row rewards, obstacle cells, start and goal cells) and,
/// when `spec.coarse_to_fine` and there is an obstacle, the fine maze over its block.
Maze BuildMaze(const MazeSpec& spec);

}  // namespace tacksim
