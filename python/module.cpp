// tacksim._core: the library bound for Python (pybind11). The environments step in C++ with the
// GIL released; arrays cross as numpy arrays, never as per-step lists. python/tacksim/__init__.py
// builds the Gymnasium-style classes on top; python/objects.h holds what is bound.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/files.h"
#include "batch/stats.h"
#include "batch/suite.h"
#include "policy/table_file.h"
#include "python/objects.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"

PYBIND11_MODULE(_core, m) {
  using namespace tacksim;
  using namespace tacksim::py_bind;
  using py::arg;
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
          [](const PyPolicy& p, bool fine, int col, int row, int counter, int obstacle) {
            const QTable& t = fine ? p.policy->fine : p.policy->coarse;
            if (t.empty() || col < 0 || row < 0 || col >= t.cols() || row >= t.rows() ||
                counter < 0 || counter >= t.counters() || obstacle < 0 || obstacle >= t.obstacles())
              throw InputError("greedy: no such state");
            State s;
            s.fine = fine;
            s.cell = {col, row};
            s.counter = counter;
            s.obstacle = obstacle;
            return static_cast<int>(p.policy->Greedy(s));
          },
          arg("fine"), arg("col"), arg("row"), arg("counter"), arg("obstacle") = 0,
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
  m.def(
      "mcnemar",
      [](int b, int c) {
        if (b < 0 || c < 0) throw InputError("mcnemar: need b, c >= 0");
        return McNemarExact(b, c);
      },
      arg("b"), arg("c"),
      "McNemar's exact two-sided p: of the paired runs that differ, b went one way and c the other");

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
                               py::array_t<float> a(3);
                               e.core->GoalObs(a.mutable_data());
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
              if (texts) {  // VecEnvCore::Reset refuses a count other than num_envs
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
             for (int i = 0; i < n; ++i) v.core->env(i).GoalObs(a.mutable_data() + 3 * i);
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
