// tacksim._core: the library bound for Python (pybind11). The environments step in C++ with the
// GIL released; arrays cross as numpy arrays, never as per-step lists. python/tacksim/__init__.py
// builds the Gymnasium-style classes on top.

#include "render/module.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>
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

/// A loaded scene with what every environment of it shares: its model and its maze.
struct PyScene {
  Scene scene;
  std::string path;
  std::shared_ptr<const SceneModel> model;
  std::shared_ptr<const Policy> maze_policy;  // the maze, with empty tables

  PyScene(Scene s, std::string p) : scene(std::move(s)), path(std::move(p)) {
    model = MakeSceneModel(scene);
    maze_policy = std::make_shared<const Policy>(
        MakePolicy(BuildMaze(MazeSpecFromScene(scene)), scene.policy));
  }
};

/// `path` unless it holds a NUL byte (C's strings would end there: another file than named).
const std::string& NoNul(const std::string& path, const char* what) {
  if (path.find('\0') != std::string::npos)
    throw InputError(std::string(what) + ": a NUL byte in the path");
  return path;
}

std::shared_ptr<PyScene> LoadPyScene(const std::string& path,
                                     const std::vector<std::string>& overrides) {
  return std::make_shared<PyScene>(LoadScene(NoNul(path, "scene"), ParseOverrides(overrides)), path);
}

/// A Q-table policy of a scene's maze, editable from numpy.
struct PyPolicy {
  std::shared_ptr<Policy> policy;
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

/// An environment and, once render() is called, its drawing.
struct PyEnv {
  std::shared_ptr<PyScene> scene;
  std::unique_ptr<EnvCore> core;
  std::unique_ptr<render::Drawing> drawing;
  int width = 0, height = 0;
  std::string camera;
  bool hud = true;

  void Close() { drawing.reset(); }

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
    if (!drawing || w != width || h != height || cam != camera || with_hud != hud) {
      render::RenderOptions o;
      o.width = w;
      o.height = h;
      o.camera = render::ParseCamera(cam);
      o.hud = with_hud;
      hud = with_hud;
      drawing = render::LoadModule().drawing(MakePoolView(scene->scene, &core->maze()), o);
      width = w;
      height = h;
      camera = cam;
    }
    const render::Image img = drawing->Draw(FrameOf(core->episode()), core->trail());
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
      .def(
          "to_json", [](const PyScene& s) { return SceneToJson(s.scene); },
          "the fully resolved scene as canonical JSON text");

  m.def("load_scene", &LoadPyScene, arg("path"), arg("overrides") = std::vector<std::string>{});

  py::class_<PyPolicy>(m, "Policy")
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
      [](const PyScene& s) {
        py::gil_scoped_release release;
        return PyPolicy{std::make_shared<Policy>(Train(s.maze_policy->maze, s.scene.policy))};
      },
      arg("scene"), "the scene's policy trained in the maze, as tacksim train trains it");
  m.def(
      "empty_policy",
      [](const PyScene& s) { return PyPolicy{std::make_shared<Policy>(*s.maze_policy)}; },
      arg("scene"), "a policy of the scene's maze with every Q zero");
  m.def(
      "load_policy",
      [](const PyScene& s, const std::string& path) {
        return PyPolicy{std::make_shared<Policy>(
            PolicyFromYaml(ReadTextFile(NoNul(path, "policy"), "", kMaxTableFileBytes), path, s.maze_policy->maze))};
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
          [](PyEnv& e, uint64_t seed) {
            const Exclusive one(e.core->busy(), "this Env");
            {
              py::gil_scoped_release release;
              e.core->Reset(seed);
            }
            return py::make_tuple(ObsArray(e.core->obs()), e.Info());
          },
          arg("seed"))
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

  py::class_<VecEnvCore>(m, "VecEnvCore")
      .def(py::init([](const std::shared_ptr<PyScene>& s, const std::string& action,
                       double decision_hz, const std::string& reward, int num_envs, int threads,
                       const PyPolicy* plan) {
             if (!s) throw InputError("scene: None; expected a tacksim.Scene");
             return std::make_unique<VecEnvCore>(s->model, s->maze_policy,
                                                 MakeOptions(action, decision_hz, reward), num_envs,
                                                 threads, PlanOf(plan));
           }),
           arg("scene"), arg("action"), arg("decision_hz"), arg("reward"), arg("num_envs"),
           arg("threads"), arg("plan") = nullptr)
      .def_property_readonly("num_envs", &VecEnvCore::num_envs)
      .def_property("threads", &VecEnvCore::threads,
                    [](VecEnvCore& v, int threads) {
                      const Exclusive one(v.busy(), "this VecEnv");
                      v.set_threads(threads);
                    })
      .def_property_readonly("action_size",
                             [](const VecEnvCore& v) { return v.env(0).action_size(); })
      .def_property_readonly("decision_hz",
                             [](const VecEnvCore& v) -> py::object {
                               const double hz = v.env(0).decision_hz();
                               if (hz > 0.0) return py::float_(hz);
                               return py::none();
                             })
      .def(
          "reset",
          [](VecEnvCore& v, uint64_t seed) {
            const Exclusive one(v.busy(), "this VecEnv");
            py::array_t<float> obs({v.num_envs(), kObsSize});
            float* p = obs.mutable_data();
            {
              py::gil_scoped_release release;
              v.Reset(seed, p);
            }
            return obs;
          },
          arg("seed"))
      .def("reset_next",
           [](VecEnvCore& v) {
             const Exclusive one(v.busy(), "this VecEnv");
             py::array_t<float> obs(
                 {static_cast<ssize_t>(v.num_envs()), static_cast<ssize_t>(kObsSize)});
             py::array_t<uint64_t> seeds(v.num_envs());
             float* o = obs.mutable_data();
             uint64_t* s = seeds.mutable_data();
             {
               py::gil_scoped_release release;
               v.ResetNext(o, s);
             }
             return py::make_tuple(obs, seeds);
           })
      .def(
          "step",
          [](VecEnvCore& v,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& actions) {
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
          arg("actions"));
}
