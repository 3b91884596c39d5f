#pragma once
// obstacle agents that move, as the maze game sees them: each one's track sampled in time (sim/
// samples it from the scene's motion, policy/ knows no physics), and what a boat's state holds of
// the nearest one — its coarse cell relative to the boat's in a 5 × 5 window (or "far") and the
// axis and sense of its motion (or "still"). See docs/policy.md, "Moving obstacle agents".

#include <vector>

#include "policy/maze.h"

namespace tacksim {

/// The obstacle part of a state: kObstacleCells relative cells ("far", then a
/// (2·kObstacleWindow + 1)² window) × kObstacleDirections (still, +x, −x, +y, −y). 0 is "far,
/// still": the only value of a maze without moving obstacles.
inline constexpr int kObstacleWindow = 2;
inline constexpr int kObstacleCells = (2 * kObstacleWindow + 1) * (2 * kObstacleWindow + 1) + 1;
inline constexpr int kObstacleDirections = 5;
inline constexpr int kObstacleStates = kObstacleCells * kObstacleDirections;
/// Below this speed (m/s) an obstacle agent counts as still.
inline constexpr double kStillSpeed = 0.02;

/// The feature of the agent nearest the boat's coarse cell `boat` (by distance from that cell's
/// centre) at `t_s`; "far, still" without agents. Encoded as cell · kObstacleDirections + direction,
/// the cell 1 + (dx + w) + (dy + w)·(2w + 1) for offsets dx, dy of at most w = kObstacleWindow, else 0.
int ObstacleFeature(const Maze& m, Cell boat, double t_s);
/// The parts of a feature: its offsets (far: false) and its direction (0 still, 1 +x, 2 −x, 3 +y, 4 −y).
bool FeatureOffset(int feature, int* dx, int* dy);
inline int FeatureDirection(int feature) { return feature % kObstacleDirections; }
const char* DirectionName(int direction);

/// True when an agent's footprint at `t_s` overlaps the cell of state (`fine`, `cell`): a coarse
/// cell it touches, or a fine cell within the boat's half-beam of it (as standing obstacles' cells).
bool AgentOccupies(const Maze& m, bool fine, Cell cell, double t_s);

}  // namespace tacksim
