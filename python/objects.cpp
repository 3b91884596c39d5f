#include "python/objects.h"

#include <cstring>
#include <filesystem>

#include "base/error.h"
#include "batch/stats.h"
#include "policy/table_file.h"
#include "sim/policy_bridge.h"

namespace tacksim::py_bind {

SceneVersion MakeVersion(const Scene& scene) {
  return {MakeSceneModel(scene), std::make_shared<const Policy>(
                                     MakePolicy(BuildMaze(MazeSpecFromScene(scene)), scene.policy))};
}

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

// (cols, rows, counters, 3), or (cols, rows, counters, obstacle features, 3) for a table with
// obstacle agents.
py::array_t<double> TableView(QTable& t, py::handle owner) {
  const ssize_t d = sizeof(double), actions = kActionCount;
  const ssize_t feature = actions * d, counter = t.obstacles() * feature, col = t.counters() * counter,
                row = t.cols() * col;
  if (t.obstacles() > 1)
    return py::array_t<double>({static_cast<ssize_t>(t.cols()), static_cast<ssize_t>(t.rows()),
                                static_cast<ssize_t>(t.counters()), static_cast<ssize_t>(t.obstacles()), actions},
                               {col, row, counter, feature, d}, t.data(), owner);
  return py::array_t<double>({static_cast<ssize_t>(t.cols()), static_cast<ssize_t>(t.rows()),
                              static_cast<ssize_t>(t.counters()), actions},
                             {col, row, counter, d}, t.data(), owner);
}

void SetTable(QTable& t, const py::array_t<double, py::array::forcecast>& a, const char* name) {
  if (t.empty()) throw InputError(std::string(name) + ": this maze has no such table");
  const bool agents = t.obstacles() > 1;
  const std::string shape = "(" + std::to_string(t.cols()) + ", " + std::to_string(t.rows()) + ", " +
                            std::to_string(t.counters()) + (agents ? ", " + std::to_string(t.obstacles()) : "") + ", 3)";
  if (a.ndim() != (agents ? 5 : 4) || a.shape(0) != t.cols() || a.shape(1) != t.rows() || a.shape(2) != t.counters() ||
      (agents && a.shape(3) != t.obstacles()) || a.shape(a.ndim() - 1) != kActionCount) {
    throw InputError(std::string(name) + ": expected shape " + shape);
  }
  const auto value = [&](int c, int row, int k, int o, int x) {
    return agents ? a.at(c, row, k, o, x) : a.at(c, row, k, x);
  };
  const auto each = [&](auto&& f) {
    for (int c = 0; c < t.cols(); ++c)
      for (int row = 0; row < t.rows(); ++row)
        for (int k = 0; k < t.counters(); ++k)
          for (int o = 0; o < t.obstacles(); ++o)
            for (int x = 0; x < kActionCount; ++x) f(c, row, k, o, x);
  };
  // checked whole before anything is written: a refused array leaves the table as it was.
  each([&](int c, int row, int k, int o, int x) {
    if (!std::isfinite(value(c, row, k, o, x))) throw InputError(std::string(name) + ": Q values must be finite");
  });
  each([&](int c, int row, int k, int o, int x) { t.at({c, row}, k, o, static_cast<Action>(x)) = value(c, row, k, o, x); });
}

void CheckFinite(const Policy& p, const std::string& use) {
  for (const QTable* t : {&p.coarse, &p.fine}) {
    const size_t n = static_cast<size_t>(t->cols()) * t->rows() * t->counters() * kActionCount;
    for (size_t i = 0; i < (t->empty() ? 0 : n); ++i)
      if (!std::isfinite(t->data()[i]))
        throw InputError(use + ": the table holds a Q value that is not finite (written through its view)");
  }
}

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

py::array_t<float> ObstacleArray(const EnvCore& core) {
  py::array_t<float> a({static_cast<ssize_t>(core.obstacle_count()), static_cast<ssize_t>(tacksim::gym::kObstacleFields)});
  core.ObstacleObs(a.mutable_data());
  return a;
}

std::optional<std::vector<std::string>> OverrideTexts(const py::object& o) {
  if (o.is_none()) return std::nullopt;
  auto texts = o.cast<std::vector<std::string>>();
  for (const std::string& t : texts) NoNul(t, "override");
  return texts;
}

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

}  // namespace tacksim::py_bind
