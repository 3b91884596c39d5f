#pragma once
// loading scenes strictly, writing them back resolved, and hashing them for provenance.

#include <string>
#include <vector>

#include "base/error.h"
#include "sim/scene.h"

namespace tacksim {

/// One `--set key.path=value` override, e.g. `wind.blowers[1].speed_mps=3.5`.
struct SceneOverride {
  std::string key;
  std::string value;
};

/// Parses "key.path=value"; throws InputError when there is no '=' or no key.
SceneOverride ParseOverride(const std::string& text);
/// ParseOverride of each `--set` value, in order.
std::vector<SceneOverride> ParseOverrides(const std::vector<std::string>& texts);

/// Loads `path` (following `extends:` and `boat.file:`), applies `overrides` in order, validates.
/// Throws InputError on any problem.
Scene LoadScene(const std::string& path, const std::vector<SceneOverride>& overrides = {});

/// Loads a scene from YAML text (for tests); `name` stands for the file in messages and
/// relative paths resolve against `base_dir`.
Scene LoadSceneFromString(const std::string& yaml, const std::string& name,
                          const std::string& base_dir,
                          const std::vector<SceneOverride>& overrides = {});

/// Loads a capture-to-pool transform file: the keys of a scene's `capture:` section at its root.
CaptureParams LoadCaptureFile(const std::string& path);

/// The fully resolved scene as canonical JSON text (degrees where the YAML keys say so).
std::string SceneToJson(const Scene& s);

/// SHA-256 (hex) of SceneToJson: the provenance of a run.
std::string SceneSha256(const Scene& s);

}  // namespace tacksim
