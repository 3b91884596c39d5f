#pragma once
// --set overrides for the scene loader (sim/scene_io.cpp): each as the YAML layer it reads, and
// `[*]` keys as one override for each element of the list they name. Internal to the library.

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sim/scene.h"
#include "sim/scene_io.h"

namespace tacksim::yaml {

/// "wind.blowers[1].speed_mps" → the nested YAML {wind: {blowers: {"[1]": {speed_mps: v}}}};
/// `where` names the override in errors.
YAML::Node OverrideNode(const SceneOverride& o, const std::string& where);

/// "wind.blowers[*].speed_mps" → one override for each element the list has in `scene` now
/// (each `[*]` of a key in turn), appended to `out`; an empty list is an error, not nothing done.
void ExpandStars(const SceneOverride& o, const Scene& scene, const std::string& where,
                 std::vector<SceneOverride>* out);

}  // namespace tacksim::yaml
