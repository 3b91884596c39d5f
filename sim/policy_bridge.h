#pragma once
// what policy/ needs of a scene, taken out of it: the pool, the maze layout, the obstacles'
// footprints, the boat's half-beam, the start and the goal.

#include "policy/maze.h"
#include "sim/scene.h"

namespace tacksim {

/// The maze specification of `s`. Coarse-to-fine when `policy.mode` is c2f and there is an
/// obstacle (no obstacle is scenario 1 whatever the mode).
MazeSpec MazeSpecFromScene(const Scene& s);

}  // namespace tacksim
