#pragma once
// what policy/ needs of a scene, taken out of it: the pool, the maze layout, the obstacles'
// footprints, the boat's half-beam, the start and the goal.

#include <memory>
#include <string>

#include "policy/maze.h"
#include "policy/qlearning.h"
#include "sim/scene.h"

namespace tacksim {

/// The maze specification of `s`. Coarse-to-fine when `policy.mode` is c2f and there is an
/// obstacle (no obstacle is scenario 1 whatever the mode).
MazeSpec MazeSpecFromScene(const Scene& s);

/// How `s` gets its policy: `file`, or "trained on the fly (N episodes, seed S)" when it is empty.
std::string PolicyLabel(const Scene& s, const std::string& file);

/// The policy that sails `s`: the Q-table in `file` (which must fit the scene's maze: InputError
/// otherwise) or, when `file` is empty, the scene's policy trained now.
std::shared_ptr<const Policy> LoadOrTrainPolicy(const Scene& s, const std::string& file);

}  // namespace tacksim
