#pragma once
// loading scenes strictly, writing them back resolved, and hashing them for provenance.

#include <memory>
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

/// The folders besides a scene's own that its `extends:` and `boat.file` may name files in
/// (`--search-path`); for the whole process, as the command line is. A scene's references must
/// otherwise stay in the folder tree of the file loaded (symlinks resolved).
void SetSceneSearchPath(const std::vector<std::string>& dirs);
/// Adds one folder to it (tacksim suite: the suite folder's parent, whose scenes its own extend).
void AddSceneSearchPath(const std::string& dir);

/// Loads `path` (following `extends:` and `boat.file:`), applies `overrides` in order, validates.
/// Throws InputError on any problem.
Scene LoadScene(const std::string& path, const std::vector<SceneOverride>& overrides = {});

/// A scene file read and parsed once, to which sets of overrides are then applied again and again
/// (Python's reset(options=) changes an episode's scene this way, reading no file). With(o) is
/// LoadScene(path, o): LoadScene is built on it, so the two cannot differ.
class SceneSource {
 public:
  /// Reads `path` with its `extends:` and `boat.file:`; throws InputError as LoadScene does.
  explicit SceneSource(const std::string& path);
  /// The scene with `overrides` applied in order, validated; throws InputError as LoadScene does.
  Scene With(const std::vector<SceneOverride>& overrides) const;
  const std::string& path() const;

 private:
  struct Parsed;
  std::shared_ptr<const Parsed> parsed_;
};

/// Loads a scene from YAML text (for tests); `name` stands for the file in messages and
/// relative paths resolve against `base_dir`.
Scene LoadSceneFromString(const std::string& yaml, const std::string& name,
                          const std::string& base_dir,
                          const std::vector<SceneOverride>& overrides = {});

/// Loads a capture-to-pool transform file: the keys of a scene's `capture:` section at its root.
CaptureParams LoadCaptureFile(const std::string& path);

/// The fully resolved scene as canonical JSON text (degrees where the YAML keys say so).
std::string SceneToJson(const Scene& s);

/// One key a scene file (and --set) accepts, as the loader's own table of keys lists it.
struct SceneKey {
  std::string key;            ///< dotted path; a list's elements as `[i]`: wind.blowers[i].speed_mps
  std::string type;           ///< number, angle, integer, bool, string, one of …, vector of N, list
  std::string unit;           ///< from the key's suffix (m, m/s, °, s, Hz, …), or empty
  std::string default_value;  ///< built in, when no file sets it (a list element's: a new element's)
  std::string range;          ///< what a value must be, or the choices
  std::string why;            ///< what makes a number's range physical (empty for other types)
};

/// Every key, in the order of the structs' Serialize lists, with the defaults built into tacksim
/// (scenes/testbed.yaml sets many of them differently).
std::vector<SceneKey> SceneKeys();

/// docs/scene-reference.md: SceneKeys as Markdown tables, one per top-level section.
std::string SceneReferenceMarkdown();

/// SHA-256 (hex) of SceneToJson: the provenance of a run.
std::string SceneSha256(const Scene& s);

}  // namespace tacksim
