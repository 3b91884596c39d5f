#include "policy/maze.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/policy/fixtures.h"

namespace tacksim {
namespace {

MazeSpec Testbed() { return TestbedSpec(); }

int FineObstacleCount(const Maze& m) {
  int n = 0;
  for (const CellInfo& c : m.fine_cells) n += c.kind == CellKind::kObstacle;
  return n;
}

TEST(GridTest, EveryCellCentreProjectsBackToItsCell) {
  const Maze m = BuildMaze(Testbed());
  for (const Grid* g : {&m.coarse, &m.fine}) {
    for (int r = 0; r < g->rows; ++r) {
      for (int c = 0; c < g->cols; ++c) EXPECT_EQ(g->CellOf(g->Centre({c, r})), (Cell{c, r})) << c << "," << r;
    }
  }
}

TEST(GridTest, BordersBelongToTheCellOnTheirPlusSideAndOutsidePointsToTheEdge) {
  const Grid g{0.0, 0.0, 1.0, 0.5, 8, 20};  // exactly representable borders
  EXPECT_EQ(g.CellOf({3.0, 1.0}), (Cell{3, 2}));
  EXPECT_EQ(g.CellOf({2.9999999, 0.9999999}), (Cell{2, 1}));
  EXPECT_EQ(g.CellOf({8.0, 10.0}), (Cell{7, 19}));  // the far edges belong to the last cells
  EXPECT_EQ(g.CellOf({-1.0, 42.0}), (Cell{0, 19}));
}

TEST(GridTest, CellsAreTheFloorOfTheCoordinateClampedToTheGrid) {
  const Grid g{0.4, -0.2, 0.7272727272727273, 0.9090909090909091, 11, 11};
  const auto by_floor = [](double t, int n) { return std::clamp(static_cast<int>(std::floor(t)), 0, n - 1); };
  for (int i = -300; i <= 1300; ++i) {
    const Vec2 p{0.4 + i * 0.0071, -0.2 + i * 0.0093};
    const Cell want{by_floor((p.x - g.x0_m) / g.cell_w_m, g.cols), by_floor((p.y - g.y0_m) / g.cell_h_m, g.rows)};
    EXPECT_EQ(g.CellOf(p), want) << p.x << "," << p.y;
  }
  EXPECT_EQ(g.CellOf({std::nan(""), 1e300}), (Cell{0, 10}));  // not a number: the first cell; far out: the last
}

TEST(MazeTest, CoarseMazeHasBordersGoalRewardsObstacleStartAndGoal) {
  const Maze m = BuildMaze(Testbed());
  for (int r = 0; r < 11; ++r) {
    for (int c : {0, 1, 9, 10}) {
      EXPECT_EQ(m.CoarseInfo({c, r}).kind, CellKind::kBoundary);
      EXPECT_EQ(m.CoarseInfo({c, r}).reward, -1.0);
      EXPECT_TRUE(m.CoarseInfo({c, r}).terminal);
    }
  }
  const double rewards[] = {0.1, 0.2, 0.5, 1.0, 0.5, 0.2, 0.1};
  for (int c = 2; c <= 8; ++c) {
    EXPECT_EQ(m.CoarseInfo({c, 10}).kind, CellKind::kGoalRow);
    EXPECT_EQ(m.CoarseInfo({c, 10}).reward, rewards[c - 2]);
  }
  EXPECT_EQ(m.CoarseInfo({5, 5}).kind, CellKind::kObstacle);
  EXPECT_EQ(m.CoarseInfo({5, 4}).kind, CellKind::kFree);
  EXPECT_EQ(m.start, (Cell{2, 0}));  // the bottom-left free cell
  EXPECT_EQ(m.goal, (Cell{5, 10}));
  // the block: the 3 × 3 coarse cells around the obstacle, 6 × 6 fine cells.
  EXPECT_TRUE(m.has_block);
  EXPECT_EQ(m.block_origin, (Cell{4, 4}));
  EXPECT_EQ(m.fine.cols, 6);
  EXPECT_EQ(m.fine.rows, 6);
  EXPECT_NEAR(m.fine.cell_w_m, 0.5 * 8.0 / 11.0, 1e-15);
}

TEST(MazeTest, ALongObstacleMakesEveryCoarseCellItOverlapsAnObstacleCell) {
  // a boom 3 m long across row 5 (x 0.2-3.2 m) and a box that only touches no other cell.
  MazeSpec s = Testbed();
  Footprint2 boom;
  boom.center = {1.7, 5.0};
  boom.half_x_m = 1.5;
  boom.half_y_m = 0.15;
  s.obstacles.push_back(boom);
  const Maze m = BuildMaze(s);
  const double w = 8.0 / 11.0;
  for (int c = 0; c < 11; ++c) {
    const bool overlaps = c * w < 3.2 && (c + 1) * w > 0.2;  // columns 0-4
    EXPECT_EQ(m.CoarseInfo({c, 5}).kind == CellKind::kObstacle, overlaps || c == 5) << "column " << c;
    EXPECT_NE(m.CoarseInfo({c, 4}).kind, CellKind::kObstacle) << "column " << c;
    EXPECT_NE(m.CoarseInfo({c, 6}).kind, CellKind::kObstacle) << "column " << c;
  }
  // the paper's 0.4 m box lies inside its one cell: the scenario's maze is as it was
  int obstacle_cells = 0;
  for (const CellInfo& i : BuildMaze(Testbed()).coarse_cells) obstacle_cells += i.kind == CellKind::kObstacle;
  EXPECT_EQ(obstacle_cells, 1);
}

TEST(MazeTest, FineObstacleCellsAreWhereTheGrownFootprintOverlaps) {
  // the testbed's 0.4 m box, grown to 0.51 m, at the coarse cell's centre (a fine corner):
  // the 2 × 2 fine cells of that coarse cell.
  const Maze m = BuildMaze(Testbed());
  EXPECT_EQ(FineObstacleCount(m), 4);
  for (int r = 2; r <= 3; ++r)
    for (int c = 2; c <= 3; ++c) EXPECT_EQ(m.FineInfo({c, r}).kind, CellKind::kObstacle);

  // a small post well inside one fine cell: only that cell.
  MazeSpec s = Testbed();
  const Maze base = BuildMaze(s);
  const Vec2 centre = base.fine.Centre({1, 4});
  Footprint2 post;
  post.circle = true;
  post.center = centre;
  post.radius_m = 0.05;
  s.obstacles = {post};
  s.half_beam_m = 0.02;
  Maze small = BuildMaze(s);
  EXPECT_EQ(FineObstacleCount(small), 1);
  EXPECT_EQ(small.FineInfo(small.fine.CellOf(centre)).kind, CellKind::kObstacle);

  // the same post grown by more than its distance to the next cell's border marks that one too.
  s.half_beam_m = 0.5 * base.fine.cell_w_m - 0.05 + 0.01;
  EXPECT_GT(FineObstacleCount(BuildMaze(s)), 1);

  // a box turned 45° across a coarse border: cells marked exactly where the exact distance is
  // below the half-beam, checked against dense sampling of each cell.
  Footprint2 turned;
  turned.center = {m.coarse.cell_w_m * 5.0, 5.0};  // on the border of coarse columns 4 and 5
  turned.half_x_m = turned.half_y_m = 0.15;
  turned.yaw_rad = 0.25 * M_PI;
  s.obstacles = {turned};
  s.half_beam_m = 0.055;
  const Maze t = BuildMaze(s);
  for (int r = 0; r < t.fine.rows; ++r) {
    for (int c = 0; c < t.fine.cols; ++c) {
      double sampled = 1e9;
      const double x0 = t.fine.x0_m + c * t.fine.cell_w_m, y0 = t.fine.y0_m + r * t.fine.cell_h_m;
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j)
          sampled = std::min(sampled, turned.Distance({x0 + i * t.fine.cell_w_m / 40, y0 + j * t.fine.cell_h_m / 40}));
      const bool marked = t.FineInfo({c, r}).kind == CellKind::kObstacle;
      constexpr double kSampling = 0.01;  // cell diagonal / 40, rounded up
      if (marked) {
        EXPECT_LT(std::max(sampled, 0.0), s.half_beam_m + kSampling) << c << "," << r;
      } else {
        EXPECT_GT(sampled, s.half_beam_m - kSampling) << c << "," << r;
      }
    }
  }
  EXPECT_GE(FineObstacleCount(t), 4);
}

TEST(MazeTest, CoarseOnlyOrNoObstacleHasNoBlock) {
  MazeSpec s = Testbed();
  s.coarse_to_fine = false;
  EXPECT_FALSE(BuildMaze(s).has_block);
  s.coarse_to_fine = true;
  s.obstacles.clear();
  EXPECT_FALSE(BuildMaze(s).has_block);
}

TEST(MazeTest, HashFollowsEveryField) {
  const MazeSpec a = Testbed();
  MazeSpec b = a;
  EXPECT_EQ(a.Hash(), b.Hash());
  b.obstacles[0].center.x += 1e-9;
  EXPECT_NE(a.Hash(), b.Hash());
  b = a;
  b.maze.goal_rewards[3] = 2.0;
  EXPECT_NE(a.Hash(), b.Hash());
  b = a;
  b.coarse_to_fine = false;
  EXPECT_NE(a.Hash(), b.Hash());
}

}  // namespace
}  // namespace tacksim
