// tacksim._core: the library bound for Python (pybind11). The environments step in C++ with the
// GIL released; arrays cross as numpy arrays, never as per-step lists. python/tacksim/__init__.py
// builds the Gymnasium-style classes on top.

#include "render/module.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/files.h"
#include "batch/runs.h"
#include "batch/stats.h"
#include "policy/table_file.h"
#include "python/env.h"
#include "sim/policy_bridge.h"
#include "sim/pool_view.h"
#include "sim/scene_io.h"

namespace py = pybind11;

namespace tacksim::py_bind {
namespace {

using py::arg;
using tacksim::gym::EnvCore;
using tacksim::gym::EnvOptions;
using tacksim::gym::kObsSize;
using tacksim::gym::VecEnvCore;
using tacksim::gym::Exclusive;

using tacksim::gym::SceneVersion;

SceneVersion MakeVersion(const Scene& scene) {
  return {MakeSceneModel(scene), std::make_shared<const Policy>(
                                     MakePolicy(BuildMaze(MazeSpecFromScene(scene)), scene.policy))};
}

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
const std::string& NoNul(const std::string& path, const char* what) {
  if (path.find('\0') != std::string::npos)
    throw InputError(std::string(what) + ": a NUL byte in the path");
  return path;
}

std::shared_ptr<PyScene> LoadPyScene(const std::string& path,
                                     const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) NoNul(o, "override");
  return std::make_shared<PyScene>(std::make_shared<const SceneSource>(NoNul(path, "scene")), overrides);
}

/// A Scene pickles as its file's absolute path, its overrides and its SHA-256: unpickled, the
/// file is loaded again and must give the same scene (a file edited since is refused).
py::tuple PickleScene(const PyScene& s) {
  return py::make_tuple(std::filesystem::absolute(s.path).string(), s.overrides, SceneSha256(s.scene));
}

std::shared_ptr<PyScene> UnpickleScene(const py::tuple& t) {
  if (t.size() != 3) throw InputError("a pickled Scene: expected (path, overrides, sha256)");
  auto s = LoadPyScene(t[0].cast<std::string>(), t[1].cast<std::vector<std::string>>());
  if (SceneSha256(s->scene) != t[2].cast<std::string>())
    throw InputError(s->path + ": the scene is not the one pickled (the file or a file it names changed; "
                     "SHA-256 " + SceneSha256(s->scene) + ", pickled " + t[2].cast<std::string>() + ")");
  return s;
}

/// A Q-table policy of a scene's maze, editable from numpy; it pickles as its scene and its
/// table file's text (every Q value written exactly).
struct PyPolicy {
  std::shared_ptr<Policy> policy;
  std::shared_ptr<PyScene> scene;
};

/// The table as a writable numpy view indexed [col, row, counter, action] (as observations name
/// cells) over the table's own memory; `owner` keeps it alive.
py::array_t<double> TableView(QTable& t, py::handle owner) {
  const ssize_t d = sizeof(double), actions = kActionCount;
  const ssize_t counter = actions * d, col = t.counters() * counter, row = t.cols() * col;
  return py::array_t<double>({static_cast<ssize_t>(t.cols()), static_cast<ssize_t>(t.rows()),
                              static_cast<ssize_t>(t.counters()), actions},
                             {col, row, counter, d}, t.data(), owner);
}

void SetTable(QTable& t, const py::array_t<double, py::array::forcecast>& a, const char* name) {
  if (t.empty()) throw InputError(std::string(name) + ": this maze has no such table");
  if (a.ndim() != 4 || a.shape(0) != t.cols() || a.shape(1) != t.rows() ||
      a.shape(2) != t.counters() || a.shape(3) != kActionCount) {
    throw InputError(std::string(name) + ": expected shape (" + std::to_string(t.cols()) + ", " +
                     std::to_string(t.rows()) + ", " + std::to_string(t.counters()) + ", 3)");
  }
  auto r = a.unchecked<4>();
  const auto each = [&](auto&& f) {
    for (int c = 0; c < t.cols(); ++c)
      for (int row = 0; row < t.rows(); ++row)
        for (int k = 0; k < t.counters(); ++k)
          for (int x = 0; x < kActionCount; ++x) f(c, row, k, x);
  };
  // checked whole before anything is written: a refused array leaves the table as it was.
  each([&](int c, int row, int k, int x) {
    if (!std::isfinite(r(c, row, k, x)))
      throw InputError(std::string(name) + ": Q values must be finite");
  });
  each([&](int c, int row, int k, int x) {
    t.at({c, row}, k, static_cast<Action>(x)) = r(c, row, k, x);
  });
}

/// Every Q value of `p` finite, or InputError naming `use`: the table views let Python write inf
/// or nan into a table, which the file writer and the executor must never meet.
void CheckFinite(const Policy& p, const std::string& use) {
  for (const QTable* t : {&p.coarse, &p.fine}) {
    const size_t n = static_cast<size_t>(t->cols()) * t->rows() * t->counters() * kActionCount;
    for (size_t i = 0; i < (t->empty() ? 0 : n); ++i)
      if (!std::isfinite(t->data()[i]))
        throw InputError(use + ": the table holds a Q value that is not finite (written through its view)");
  }
}

/// The plan of an environment: checked finite, of the scene's maze (EnvCore checks the maze too).
std::shared_ptr<const Policy> PlanOf(const PyPolicy* plan) {
  if (!plan) return nullptr;
  CheckFinite(*plan->policy, "plan");
  return plan->policy;
}

EnvOptions MakeOptions(const std::string& action, double decision_hz, const std::string& reward) {
  EnvOptions o;
  o.action = tacksim::gym::ParseActionMode(action);
  o.decision_hz = decision_hz;
  o.reward = tacksim::gym::ParseRewardMode(reward);
  return o;
}

py::array_t<float> ObsArray(const float* obs) {
  py::array_t<float> a(kObsSize);
  std::memcpy(a.mutable_data(), obs, sizeof(float) * kObsSize);
  return a;
}

py::array_t<double> PoseArray(const tacksim::gym::Pose6& p) {
  py::array_t<double> a(6);
  std::memcpy(a.mutable_data(), p.v, sizeof p.v);
  return a;
}

/// The obstacles' rows of the dict observation (obstacle count × kObstacleFields).
py::array_t<float> ObstacleArray(const EnvCore& core) {
  py::array_t<float> a({static_cast<ssize_t>(core.obstacle_count()), static_cast<ssize_t>(tacksim::gym::kObstacleFields)});
  core.ObstacleObs(a.mutable_data());
  return a;
}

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
std::optional<std::vector<std::string>> OverrideTexts(const py::object& o) {
  if (o.is_none()) return std::nullopt;
  auto texts = o.cast<std::vector<std::string>>();
  for (const std::string& t : texts) NoNul(t, "override");
  return texts;
}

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

/// A VecEnv, its scene, each environment's version of it, and a drawing for render(indices).
struct PyVecEnv {
  std::shared_ptr<PyScene> scene;
  std::unique_ptr<VecEnvCore> core;
  PoolDrawing drawing;
};

/// The rows of a batch as numpy arrays, one per runs.csv column.
py::dict RecordsToArrays(const std::vector<RunRecord>& rows) {
  const size_t n = rows.size();
  py::array_t<uint64_t> seed(n);
  py::array_t<double> time_s(n), clearance(n), path(n), rms(n), heel(n), fine_time(n);
  py::array_t<int> tacks(n), fine(n), code(n);
  py::list outcome, reason;
  for (size_t i = 0; i < n; ++i) {
    const RunRecord& r = rows[i];
    seed.mutable_data()[i] = r.seed;
    code.mutable_data()[i] = tacksim::gym::OutcomeCode(r.outcome);
    outcome.append(OutcomeName(r.outcome));
    time_s.mutable_data()[i] = r.time_s;
    clearance.mutable_data()[i] = r.min_clearance_m;
    path.mutable_data()[i] = r.path_length_m;
    rms.mutable_data()[i] = r.heading_rms_deg;
    heel.mutable_data()[i] = r.max_heel_deg;
    tacks.mutable_data()[i] = r.tacks;
    fine.mutable_data()[i] = r.fine_entries;
    fine_time.mutable_data()[i] = r.fine_time_s;
    reason.append(r.diverged_reason);
  }
  py::dict d;
  d["seed"] = seed;
  d["outcome"] = py::module_::import("numpy").attr("array")(outcome);
  d["outcome_code"] = code;
  d["time_s"] = time_s;
  d["min_clearance_m"] = clearance;
  d["path_length_m"] = path;
  d["heading_rms_deg"] = rms;
  d["max_heel_deg"] = heel;
  d["tacks"] = tacks;
  d["fine_entries"] = fine;
  d["fine_time_s"] = fine_time;
  d["diverged_reason"] = py::module_::import("numpy").attr("array")(reason);
  return d;
}

}  // namespace
}  // namespace tacksim::py_bind

PYBIND11_MODULE(_core, m) {
  using namespace tacksim;
  using namespace tacksim::py_bind;
  m.doc() = "tacksim's C++ library (see the tacksim package for the Gymnasium-style classes)";
  m.attr("__version__") = TACKSIM_PYTHON_VERSION;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  m.attr("OBS_NAMES") = [] {
    py::list l;
    for (const char* n : tacksim::gym::kObsNames) l.append(n);
    return py::tuple(l);
  }();
  m.attr("MAX_ENVS") = tacksim::gym::kMaxEnvs;
  m.attr("OBSTACLE_FIELDS") = [] {
    py::list l;
    for (const char* n : tacksim::gym::kObstacleFieldNames) l.append(n);
    return py::tuple(l);
  }();
  m.attr("OUTCOMES") = [] {
    py::list l;
    for (int i = 0; i <= static_cast<int>(Outcome::kDiverged); ++i)
      l.append(OutcomeName(static_cast<Outcome>(i)));
    return py::tuple(l);
  }();

  m.def(
      "set_search_path",
      [](const std::vector<std::string>& dirs) {
        for (const std::string& d : dirs) NoNul(d, "search path");
        SetSceneSearchPath(dirs);
      },
      arg("dirs"),
        "folders besides a scene's own that its extends: and boat.file: may name files in");

  py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene")
      .def_property_readonly("name", [](const PyScene& s) { return s.scene.name; })
      .def_property_readonly("path", [](const PyScene& s) { return s.path; })
      .def_property_readonly("sha256", [](const PyScene& s) { return SceneSha256(s.scene); })
      .def_property_readonly("physics_hz", [](const PyScene& s) { return s.scene.physics.rate_hz; })
      .def_property_readonly("control_hz", [](const PyScene& s) { return s.scene.control.rate_hz; })
      .def_property_readonly("timeout_s",
                             [](const PyScene& s) { return s.scene.episode.timeout_s; })
      .def_property_readonly("max_tacks",
                             [](const PyScene& s) { return s.scene.policy.maze.max_tacks; })
      .def_property_readonly("max_tacks_fine",
                             [](const PyScene& s) { return s.scene.policy.maze.max_tacks_fine; })
      .def_property_readonly("rudder_max",
                             [](const PyScene& s) { return s.scene.control.rudder.max_rad; })
      .def_property_readonly("sheet_max",
                             [](const PyScene& s) { return s.scene.control.sail.max_rad; })
      .def_property_readonly("maze_shape",
                             [](const PyScene& s) {
                               const Maze& mz = s.maze_policy->maze;
                               return py::make_tuple(mz.coarse.cols, mz.coarse.rows,
                                                     mz.has_block ? mz.fine.cols : 0,
                                                     mz.has_block ? mz.fine.rows : 0);
                             })
      .def_property_readonly("overrides", [](const PyScene& s) { return s.overrides; })
      .def_property_readonly("obstacle_count",
                             [](const PyScene& s) { return static_cast<int>(s.scene.obstacles.size()); })
      .def_property_readonly("goal",
                             [](const PyScene& s) {
                               const GoalParams& g = s.scene.goal;
                               return py::make_tuple(g.position_m.x(), g.position_m.y(), g.radius_m);
                             })
      .def(
          "to_json", [](const PyScene& s) { return SceneToJson(s.scene); },
          "the fully resolved scene as canonical JSON text")
      .def(py::pickle(&PickleScene, &UnpickleScene));

  m.def("load_scene", &LoadPyScene, arg("path"), arg("overrides") = std::vector<std::string>{});

  py::class_<PyPolicy>(m, "Policy")
      .def_property_readonly("scene", [](const PyPolicy& p) { return p.scene; })
      .def(py::pickle(
          [](const PyPolicy& p) {
            CheckFinite(*p.policy, "pickle");
            return py::make_tuple(p.scene, PolicyToYaml(*p.policy));
          },
          [](const py::tuple& t) {
            if (t.size() != 2) throw InputError("a pickled Policy: expected (scene, table text)");
            auto scene = t[0].cast<std::shared_ptr<PyScene>>();
            return PyPolicy{std::make_shared<Policy>(
                                PolicyFromYaml(t[1].cast<std::string>(), "a pickled Policy", scene->maze_policy->maze)),
                            scene};
          }))
      .def_property_readonly(
          "coarse",
          [](py::object self) { return TableView(self.cast<PyPolicy&>().policy->coarse, self); },
          "Q of the coarse maze, indexed [col, row, counter, action]: a view, writing it "
          "changes the table (copy() for a snapshot)")
      .def_property_readonly(
          "fine",
          [](py::object self) -> py::object {
            PyPolicy& p = self.cast<PyPolicy&>();
            if (p.policy->fine.empty()) return py::none();
            return TableView(p.policy->fine, self);
          },
          "Q of the fine block (a view, as coarse), or None without one")
      .def("set_coarse",
           [](PyPolicy& p, const py::array_t<double, py::array::forcecast>& a) {
             SetTable(p.policy->coarse, a, "coarse");
           })
      .def("set_fine",
           [](PyPolicy& p, const py::array_t<double, py::array::forcecast>& a) {
             SetTable(p.policy->fine, a, "fine");
           })
      .def(
          "greedy",
          [](const PyPolicy& p, bool fine, int col, int row, int counter) {
            const QTable& t = fine ? p.policy->fine : p.policy->coarse;
            if (t.empty() || col < 0 || row < 0 || col >= t.cols() || row >= t.rows() ||
                counter < 0 || counter >= t.counters())
              throw InputError("greedy: no such state");
            State s;
            s.fine = fine;
            s.cell = {col, row};
            s.counter = counter;
            return static_cast<int>(p.policy->Greedy(s));
          },
          arg("fine"), arg("col"), arg("row"), arg("counter"),
          "the table's greedy move (0 left, 1 right, 2 up), ties broken as tacksim run breaks them")
      .def(
          "save",
          [](const PyPolicy& p, const std::string& path) {
            CheckFinite(*p.policy, "save");
            WriteFileAtomically(NoNul(path, "save"), PolicyToYaml(*p.policy));
          },
          arg("path"), "writes the table file tacksim run --policy reads");

  m.def(
      "train",
      [](const std::shared_ptr<PyScene>& s) {
        if (!s) throw InputError("scene: None; expected a tacksim.Scene");
        py::gil_scoped_release release;
        return PyPolicy{std::make_shared<Policy>(Train(s->maze_policy->maze, s->scene.policy)), s};
      },
      arg("scene"), "the scene's policy trained in the maze, as tacksim train trains it");
  m.def(
      "empty_policy",
      [](const std::shared_ptr<PyScene>& s) {
        if (!s) throw InputError("scene: None; expected a tacksim.Scene");
        return PyPolicy{std::make_shared<Policy>(*s->maze_policy), s};
      },
      arg("scene"), "a policy of the scene's maze with every Q zero");
  m.def(
      "load_policy",
      [](const std::shared_ptr<PyScene>& s, const std::string& path) {
        if (!s) throw InputError("scene: None; expected a tacksim.Scene");
        return PyPolicy{std::make_shared<Policy>(PolicyFromYaml(
                            ReadTextFile(NoNul(path, "policy"), "", kMaxTableFileBytes), path, s->maze_policy->maze)),
                        s};
      },
      arg("scene"), arg("path"));

  m.def(
      "run_batch",
      [](const PyScene& s, int seeds, uint64_t first_seed, int jobs, const PyPolicy* policy) {
        if (seeds < 1) throw InputError("seeds: must be >= 1");
        if (jobs < 0) throw InputError("jobs: must be >= 0 (0: one per core)");
        if (policy) {
          // as tacksim batch --policy refuses a table of another maze.
          if (policy->policy->maze.spec.Hash() != s.maze_policy->maze.spec.Hash())
            throw InputError("policy: the table is of another maze than this scene's (maze_hash " +
                             policy->policy->maze.spec.Hash() + ", the scene's " +
                             s.maze_policy->maze.spec.Hash() + ")");
          CheckFinite(*policy->policy, "policy");
        }
        std::vector<RunRecord> rows;
        {
          py::gil_scoped_release release;
          const std::shared_ptr<const Policy> pol =
              policy ? std::make_shared<const Policy>(*policy->policy)
                     : LoadOrTrainPolicy(s.scene, "");
          std::vector<int> indices(static_cast<size_t>(seeds));
          for (int i = 0; i < seeds; ++i) indices[static_cast<size_t>(i)] = i;
          RunSeeds(s.scene, pol, first_seed, indices, jobs,
                   [&](const RunRecord& r) { rows.push_back(r); });
        }
        return RecordsToArrays(rows);
      },
      arg("scene"), arg("seeds"), arg("first_seed") = 0, arg("jobs") = 0, arg("policy") = nullptr);

  m.def(
      "wilson",
      [](int k, int n) {
        if (n < 0 || k < 0 || k > n) throw InputError("wilson: need 0 <= k <= n");
        const Proportion p = Wilson(k, n);
        return py::make_tuple(p.p, p.lo, p.hi);
      },
      arg("k"), arg("n"), "k/n and its Wilson score 95% interval (p, lo, hi)");

  py::class_<PyEnv>(m, "EnvCore")
      .def(py::init([](std::shared_ptr<PyScene> s, const std::string& action, double decision_hz,
                       const std::string& reward, const PyPolicy* plan) {
             if (!s) throw InputError("scene: None; expected a tacksim.Scene");
             auto e = std::make_unique<PyEnv>();
             e->core = std::make_unique<EnvCore>(s->model, s->maze_policy,
                                                 MakeOptions(action, decision_hz, reward),
                                                 PlanOf(plan));
             e->scene = std::move(s);
             return e;
           }),
           arg("scene"), arg("action"), arg("decision_hz"), arg("reward"), arg("plan") = nullptr)
      .def(
          "reset",
          [](PyEnv& e, uint64_t seed, const py::object& overrides) {
            const Exclusive one(e.core->busy(), "this Env");
            e.Reset(seed, OverrideTexts(overrides));
            return py::make_tuple(ObsArray(e.core->obs()), e.Info());
          },
          arg("seed"), arg("overrides") = py::none(),
          "a new episode; with overrides (a list of key=value), of that version of the scene from now on")
      .def("get_state",
           [](const PyEnv& e) {
             const Exclusive one(e.core->busy(), "this Env");
             return e.GetState();
           })
      .def(
          "set_state",
          [](PyEnv& e, const py::dict& d) {
            const Exclusive one(e.core->busy(), "this Env");
            e.SetState(d);
            return py::make_tuple(ObsArray(e.core->obs()), e.Info());
          },
          arg("state"))
      .def("obstacles",
           [](const PyEnv& e) {
             const Exclusive one(e.core->busy(), "this Env");
             return ObstacleArray(*e.core);
           })
      .def_property_readonly("obstacle_count", [](const PyEnv& e) { return e.core->obstacle_count(); })
      .def_property_readonly("version", [](const PyEnv& e) { return e.version; })
      .def_property_readonly("goal",
                             [](const PyEnv& e) {
                               const GoalParams& g = e.core->model().scene.goal;
                               py::array_t<float> a(3);
                               a.mutable_data()[0] = static_cast<float>(g.position_m.x());
                               a.mutable_data()[1] = static_cast<float>(g.position_m.y());
                               a.mutable_data()[2] = static_cast<float>(g.radius_m);
                               return a;
                             })
      .def("step", &PyEnv::Step, arg("action"))
      .def("render", &PyEnv::Render, arg("width"), arg("height"), arg("camera"), arg("hud") = true)
      .def("close", &PyEnv::Close,
           "frees the drawing (its OSMesa context); render() makes a new one")
      .def_property_readonly("action_size", [](const PyEnv& e) { return e.core->action_size(); })
      .def_property_readonly("decision_hz",
                             [](const PyEnv& e) -> py::object {
                               const double hz = e.core->decision_hz();
                               if (hz > 0.0) return py::float_(hz);
                               return py::none();
                             })
      .def_property_readonly("done", [](const PyEnv& e) { return e.core->done(); })
      .def_property_readonly("physics_steps",
                             [](const PyEnv& e) { return e.core->episode().steps(); });

  py::class_<PyVecEnv>(m, "VecEnvCore")
      .def(py::init([](const std::shared_ptr<PyScene>& s, const std::string& action,
                       double decision_hz, const std::string& reward, int num_envs, int threads,
                       const PyPolicy* plan) {
             if (!s) throw InputError("scene: None; expected a tacksim.Scene");
             auto v = std::make_unique<PyVecEnv>();
             v->core = std::make_unique<VecEnvCore>(s->model, s->maze_policy,
                                                    MakeOptions(action, decision_hz, reward),
                                                    num_envs, threads, PlanOf(plan));
             v->scene = s;
             return v;
           }),
           arg("scene"), arg("action"), arg("decision_hz"), arg("reward"), arg("num_envs"),
           arg("threads"), arg("plan") = nullptr)
      .def_property_readonly("num_envs", [](const PyVecEnv& v) { return v.core->num_envs(); })
      .def_property("threads", [](const PyVecEnv& v) { return v.core->threads(); },
                    [](PyVecEnv& v, int threads) {
                      const Exclusive one(v.core->busy(), "this VecEnv");
                      v.core->set_threads(threads);
                    })
      .def_property_readonly("action_size",
                             [](const PyVecEnv& v) { return v.core->env(0).action_size(); })
      .def_property_readonly("decision_hz",
                             [](const PyVecEnv& v) -> py::object {
                               const double hz = v.core->env(0).decision_hz();
                               if (hz > 0.0) return py::float_(hz);
                               return py::none();
                             })
      .def(
          "reset",
          [](PyVecEnv& v, const std::vector<uint64_t>& seeds, const py::object& overrides) {
            const Exclusive one(v.core->busy(), "this VecEnv");
            const size_t n = static_cast<size_t>(v.core->num_envs());
            if (seeds.size() != n)
              throw InputError("seed: expected one seed or " + std::to_string(n) + ", got " +
                               std::to_string(seeds.size()));
            // overrides: None (each keeps its version) or one list of key=value texts per environment.
            std::optional<std::vector<std::vector<std::string>>> texts;
            if (!overrides.is_none()) {
              texts = overrides.cast<std::vector<std::vector<std::string>>>();
              for (const auto& l : *texts)
                for (const std::string& t : l) NoNul(t, "override");
            }
            py::array_t<float> obs({static_cast<ssize_t>(n), static_cast<ssize_t>(kObsSize)});
            float* p = obs.mutable_data();
            {
              py::gil_scoped_release release;
              if (texts) {
                if (texts->size() != n)
                  throw InputError("overrides: expected one set for each of the " + std::to_string(n) +
                                   " environments, got " + std::to_string(texts->size()));
                std::vector<SceneVersion> versions;
                for (const auto& l : *texts) versions.push_back(v.scene->Version(l));
                v.core->Reset(seeds.data(), &versions, p);
              } else {
                v.core->Reset(seeds.data(), nullptr, p);
              }
            }
            return obs;
          },
          arg("seeds"), arg("overrides") = py::none())
      .def("next_seeds",
           [](const PyVecEnv& v) {
             py::array_t<uint64_t> seeds(v.core->num_envs());
             for (int i = 0; i < v.core->num_envs(); ++i) seeds.mutable_data()[i] = v.core->next_seed(i);
             return seeds;
           })
      .def(
          "step",
          [](PyVecEnv& pv,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& actions) {
            VecEnvCore& v = *pv.core;
            const Exclusive one(v.busy(), "this VecEnv");
            const long n = v.num_envs(), w = v.env(0).action_size();
            if (actions.size() != n * w) {
              throw std::invalid_argument("actions: expected " + std::to_string(n) + " x " +
                                          std::to_string(w) + " numbers, got " +
                                          std::to_string(actions.size()));
            }
            py::array_t<float> obs({n, static_cast<long>(kObsSize)});
            py::array_t<double> reward(n), t(n), clearance(n);
            py::array_t<bool> term(n), trunc(n);
            py::array_t<double> pose({n, 6L});
            py::array_t<int> outcome(n);
            VecEnvCore::Out out{obs.mutable_data(),     reward.mutable_data(),
                                term.mutable_data(),    trunc.mutable_data(),
                                t.mutable_data(),       pose.mutable_data(),
                                outcome.mutable_data(), clearance.mutable_data()};
            {
              py::gil_scoped_release release;
              v.Step(actions.data(), out);
            }
            py::dict info;
            info["t"] = t;
            info["pose"] = pose;
            // names, as Env's info and run_batch give them, and their codes beside them.
            py::list names;
            for (long i = 0; i < n; ++i)
              names.append(OutcomeName(static_cast<Outcome>(outcome.data()[i])));
            info["outcome"] = py::module_::import("numpy").attr("array")(names);
            info["outcome_code"] = outcome;
            info["clearance"] = clearance;
            return py::make_tuple(obs, reward, term, trunc, info);
          },
          arg("actions"))
      .def("obstacles",
           [](const PyVecEnv& v) {
             // every environment's obstacles (num_envs × count × fields): overrides change no
             // list's length, so every version has the scene's count.
             const Exclusive one(v.core->busy(), "this VecEnv");
             const int n = v.core->num_envs(), count = v.core->env(0).obstacle_count();
             const ssize_t f = tacksim::gym::kObstacleFields;
             py::array_t<float> a({static_cast<ssize_t>(n), static_cast<ssize_t>(count), f});
             for (int i = 0; i < n; ++i) v.core->env(i).ObstacleObs(a.mutable_data() + static_cast<ssize_t>(i) * count * f);
             return a;
           })
      .def("goals",
           [](const PyVecEnv& v) {
             const int n = v.core->num_envs();
             py::array_t<float> a({static_cast<ssize_t>(n), ssize_t{3}});
             for (int i = 0; i < n; ++i) {
               const GoalParams& g = v.core->env(i).model().scene.goal;
               float* r = a.mutable_data() + 3 * i;
               r[0] = static_cast<float>(g.position_m.x());
               r[1] = static_cast<float>(g.position_m.y());
               r[2] = static_cast<float>(g.radius_m);
             }
             return a;
           })
      .def(
          "render",
          [](PyVecEnv& v, int index, int w, int h, const std::string& cam, bool hud) {
            const Exclusive one(v.core->busy(), "this VecEnv");
            if (index < 0 || index >= v.core->num_envs())
              throw InputError("render: no environment " + std::to_string(index) + " of " +
                               std::to_string(v.core->num_envs()));
            return v.drawing.Draw(v.core->env(index), w, h, cam, hud);
          },
          arg("index"), arg("width"), arg("height"), arg("camera"), arg("hud") = true)
      .def("close", [](PyVecEnv& v) { v.drawing = PoolDrawing{}; });
}
