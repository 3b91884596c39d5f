#pragma once
// the C++ objects that tacksim._core wraps (python/module.cpp binds them): a scene with its
// versions, a table, an environment with its drawing, a vector of them; and the conversions
// between the library's values and numpy's arrays.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every file that casts: one set of casters for the module

#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "batch/runs.h"
#include "python/env.h"
#include "render/module.h"
#include "sim/pool_view.h"
#include "sim/scene_io.h"

namespace tacksim::py_bind {

namespace py = pybind11;
using tacksim::gym::EnvCore;
using tacksim::gym::EnvOptions;
using tacksim::gym::Exclusive;
using tacksim::gym::kObsSize;
using tacksim::gym::SceneVersion;
using tacksim::gym::VecEnvCore;

SceneVersion MakeVersion(const Scene& scene);

/// A loaded scene with what every environment of it shares: its model and its maze; and the
/// file as parsed, for the versions of it that reset(options={"overrides": …}) asks for.
struct PyScene {
  std::shared_ptr<const SceneSource> source;
  std::vector<std::string> overrides;  // the --set texts it was loaded with
  Scene scene;
  std::string path;
  std::shared_ptr<const SceneModel> model;
  std::shared_ptr<const Policy> maze_policy;  // the maze, with empty tables

  PyScene(std::shared_ptr<const SceneSource> src, std::vector<std::string> o)
      : source(std::move(src)), overrides(std::move(o)), scene(source->With(ParseOverrides(overrides))),
        path(source->path()) {
    SceneVersion v = MakeVersion(scene);
    model = std::move(v.model);
    maze_policy = std::move(v.maze_policy);
  }

  /// The scene with `more` overrides after its own, from the parsed file (no file read): its own
  /// model for no more; a few recent versions are kept, so that alternating sets cost nothing.
  SceneVersion Version(const std::vector<std::string>& more) const {
    if (more.empty()) return {model, maze_policy};
    std::string key;
    for (const std::string& t : more) key += t + '\n';
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (const auto& [k, v] : recent_)
        if (k == key) return v;
    }
    std::vector<std::string> all = overrides;
    all.insert(all.end(), more.begin(), more.end());
    SceneVersion v = MakeVersion(source->With(ParseOverrides(all)));
    std::lock_guard<std::mutex> lock(mu_);
    recent_.emplace_back(key, v);
    if (recent_.size() > kRecentVersions) recent_.pop_front();
    return v;
  }

 private:
  static constexpr size_t kRecentVersions = 16;
  mutable std::mutex mu_;
  mutable std::deque<std::pair<std::string, SceneVersion>> recent_;
};

/// `path` unless it holds a NUL byte (C's strings would end there: another file than named).
const std::string& NoNul(const std::string& path, const char* what);

std::shared_ptr<PyScene> LoadPyScene(const std::string& path,
                                     const std::vector<std::string>& overrides);

/// A Scene pickles as its file's absolute path, its overrides and its SHA-256: unpickled, the
/// file is loaded again and must give the same scene (a file edited since is refused).
py::tuple PickleScene(const PyScene& s);

std::shared_ptr<PyScene> UnpickleScene(const py::tuple& t);

/// A Q-table policy of a scene's maze, editable from numpy; it pickles as its scene and its
/// table file's text (every Q value written exactly).
struct PyPolicy {
  std::shared_ptr<Policy> policy;
  std::shared_ptr<PyScene> scene;
};

/// The table as a writable numpy view indexed [col, row, counter, action] (as observations name
/// cells) over the table's own memory; `owner` keeps it alive.
py::array_t<double> TableView(QTable& t, py::handle owner);

void SetTable(QTable& t, const py::array_t<double, py::array::forcecast>& a, const char* name);

/// Every Q value of `p` finite, or InputError naming `use`: the table views let Python write inf
/// or nan into a table, which the file writer and the executor must never meet.
void CheckFinite(const Policy& p, const std::string& use);

/// The plan of an environment: checked finite, of the scene's maze (EnvCore checks the maze too).
std::shared_ptr<const Policy> PlanOf(const PyPolicy* plan);

EnvOptions MakeOptions(const std::string& action, double decision_hz, const std::string& reward);

py::array_t<float> ObsArray(const float* obs);

py::array_t<double> PoseArray(const tacksim::gym::Pose6& p);

/// The obstacles' rows of the dict observation (obstacle count × kObstacleFields).
py::array_t<float> ObstacleArray(const EnvCore& core);

/// A drawing of an environment's pool, made again when the size, camera, HUD or the scene's
/// version changes.
struct PoolDrawing {
  std::unique_ptr<render::Drawing> drawing;
  int width = 0, height = 0;
  std::string camera;
  bool hud = true;
  const SceneModel* model = nullptr;

  py::array_t<uint8_t> Draw(const EnvCore& core, int w, int h, const std::string& cam, bool with_hud) {
    if (!drawing || w != width || h != height || cam != camera || with_hud != hud || model != &core.model()) {
      render::RenderOptions o;
      o.width = w;
      o.height = h;
      o.camera = render::ParseCamera(cam);
      o.hud = with_hud;
      drawing.reset();  // one OSMesa context at a time
      drawing = render::LoadModule().drawing(MakePoolView(core.model().scene, &core.maze()), o);
      width = w;
      height = h;
      camera = cam;
      hud = with_hud;
      model = &core.model();
    }
    const render::Image img = drawing->Draw(FrameOf(core.episode()), core.trail());
    py::array_t<uint8_t> rgb({img.height, img.width, 3});
    uint8_t* out = rgb.mutable_data();
    for (int y = 0; y < img.height; ++y) {
      const unsigned char* row = img.bgr + y * img.stride;
      for (int x = 0; x < img.width; ++x) {
        out[(y * img.width + x) * 3 + 0] = row[x * 3 + 2];
        out[(y * img.width + x) * 3 + 1] = row[x * 3 + 1];
        out[(y * img.width + x) * 3 + 2] = row[x * 3 + 0];
      }
    }
    return rgb;
  }
};

/// Override texts from Python: None (keep the present version) or a list of "key=value".
std::optional<std::vector<std::string>> OverrideTexts(const py::object& o);

/// An environment and, once render() is called, its drawing.
struct PyEnv {
  std::shared_ptr<PyScene> scene;
  std::unique_ptr<EnvCore> core;
  std::vector<std::string> version;  // the overrides of the episode's scene beyond the Scene's own
  PoolDrawing drawing;

  void Close() { drawing = PoolDrawing{}; }

  /// A new episode; with overrides, of that version of the scene (kept for later resets).
  /// Overrides set values only (no list grows or shrinks), so the observation's shape holds.
  void Reset(uint64_t seed, const std::optional<std::vector<std::string>>& overrides) {
    if (!overrides) {
      py::gil_scoped_release release;
      core->Reset(seed);
      return;
    }
    {
      py::gil_scoped_release release;
      const SceneVersion v = scene->Version(*overrides);
      core->Reset(seed, v.model, v.maze_policy);
    }
    version = *overrides;
  }

  /// The episode as its seed, its scene's overrides and its actions (steps × action_size).
  py::dict GetState() const {
    const std::vector<double>& a = core->actions();
    const ssize_t w = core->action_size(), n = static_cast<ssize_t>(a.size()) / w;
    py::array_t<double> actions({n, w});
    std::copy(a.begin(), a.end(), actions.mutable_data());
    py::dict d;
    d["scene_sha256"] = SceneSha256(scene->scene);
    d["seed"] = core->seed();
    d["overrides"] = version;
    d["actions"] = actions;
    d["t"] = core->time_s();
    return d;
  }

  /// The episode of GetState again: reset with its seed and overrides, its actions stepped.
  void SetState(const py::dict& d) {
    for (const char* k : {"scene_sha256", "seed", "overrides", "actions"})
      if (!d.contains(k)) throw InputError(std::string("set_state: the state has no '") + k + "'");
    if (d["scene_sha256"].cast<std::string>() != SceneSha256(scene->scene))
      throw InputError("set_state: the state is of another scene than this Env's");
    const auto actions = d["actions"].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    const ssize_t w = core->action_size();
    if (actions.ndim() != 2 || actions.shape(1) != w)
      throw InputError("set_state: actions must be steps x " + std::to_string(w));
    const auto seed = d["seed"].cast<uint64_t>();
    if (seed > (uint64_t{1} << 53)) throw InputError("set_state: seed outside [0, 2^53]");
    const size_t n = static_cast<size_t>(actions.shape(0));
    for (size_t i = 0; i < n; ++i) core->CheckAction(actions.data() + i * w);
    Reset(seed, OverrideTexts(d["overrides"]));
    size_t done;
    {
      py::gil_scoped_release release;
      done = core->Replay(actions.data(), n);
    }
    if (done != n) throw InputError("set_state: the episode ended after " + std::to_string(done) + " of the " +
                                    std::to_string(n) + " actions (a state of another version of the scene?)");
  }

  py::dict Info() const {
    py::dict info;
    info["t"] = core->time_s();
    info["pose"] = PoseArray(core->pose());
    info["outcome"] = OutcomeName(core->outcome());
    info["outcome_code"] = tacksim::gym::OutcomeCode(core->outcome());
    info["clearance"] = core->clearance_m();
    info["seed"] = core->seed();
    if (core->action_mode() == tacksim::gym::ActionMode::kMaze) {
      const auto allowed = core->allowed();
      py::array_t<int8_t> mask(kActionCount);
      for (int i = 0; i < kActionCount; ++i)
        mask.mutable_data()[i] = allowed[static_cast<size_t>(i)] ? 1 : 0;
      info["action_mask"] = mask;
    }
    return info;
  }

  py::tuple Step(const py::array_t<double, py::array::c_style | py::array::forcecast>& action) {
    const Exclusive one(core->busy(), "this Env");
    if (action.size() != core->action_size()) {
      throw std::invalid_argument("action: expected " + std::to_string(core->action_size()) +
                                  " number(s), got " + std::to_string(action.size()));
    }
    double reward;
    {
      py::gil_scoped_release release;
      reward = core->Step(action.data());
    }
    return py::make_tuple(ObsArray(core->obs()), reward, core->terminated(), core->truncated(),
                          Info());
  }

  py::array_t<uint8_t> Render(int w, int h, const std::string& cam, bool with_hud) {
    const Exclusive one(core->busy(), "this Env");
    return drawing.Draw(*core, w, h, cam, with_hud);
  }
};

/// A VecEnv, its scene (whose versions its environments sail), and a drawing for render(indices).
struct PyVecEnv {
  std::shared_ptr<PyScene> scene;
  std::unique_ptr<VecEnvCore> core;
  PoolDrawing drawing;
};

/// The rows of a batch as numpy arrays, one per runs.csv column.
py::dict RecordsToArrays(const std::vector<RunRecord>& rows);

}  // namespace tacksim::py_bind
