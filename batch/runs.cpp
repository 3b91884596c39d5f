#include "batch/runs.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "base/csv.h"
#include "base/error.h"
#include "base/format.h"
#include "sim/executor.h"
#include "sim/output.h"

namespace tacksim {

RunRecord RunPolicyEpisode(const std::shared_ptr<const SceneModel>& model, const std::shared_ptr<const Policy>& policy,
                           uint64_t seed, bool keep_trajectory) {
  auto executor = std::make_unique<PolicyExecutor>(policy, model->scene);
  const PolicyExecutor* ex = executor.get();
  Episode e(model, seed, std::move(executor));
  e.set_logging(keep_trajectory);
  e.Run();
  RunRecord r;
  r.seed = seed;
  r.outcome = e.outcome();
  r.time_s = e.time_s();
  r.min_clearance_m = e.stats().min_clearance_m;
  r.path_length_m = e.stats().path_length_m;
  r.heading_rms_deg = e.stats().HeadingRms() * kRadToDeg;
  r.max_heel_deg = e.stats().max_abs_roll_rad * kRadToDeg;
  r.tacks = ex->stats().tacks;
  r.fine_entries = ex->stats().fine_entries;
  r.fine_time_s = ex->stats().fine_time_s;
  if (r.outcome == Outcome::kDiverged) r.diverged_reason = e.diverged_reason();
  if (keep_trajectory) r.trajectory_csv = TrajectoryCsv(e);
  return r;
}

namespace {

constexpr const char* kColumns[] = {"seed",          "outcome",         "time_s",       "min_clearance_m",
                                    "path_length_m", "heading_rms_deg", "max_heel_deg", "tacks",
                                    "fine_entries",  "fine_time_s",     "diverged_reason"};
constexpr int kColumnCount = sizeof(kColumns) / sizeof(kColumns[0]);

Outcome OutcomeFromName(const std::string& s) {
  for (Outcome o : {Outcome::kGoal, Outcome::kGoalAdjacent, Outcome::kCollision, Outcome::kWall, Outcome::kTimeout,
                    Outcome::kDiverged}) {
    if (s == OutcomeName(o)) return o;
  }
  throw InputError("unknown outcome " + Quoted(s));
}

double ToDouble(const std::string& s) {
  if (s == "inf") return kInf;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) throw InputError("not a number: " + Quoted(s));
  return v;
}

template <class T>
T ToInteger(const std::string& s) {
  T v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) throw InputError("not an integer: " + Quoted(s));
  return v;
}

// a reason has no commas or newlines in the file: they are replaced by ';' and ' '.
std::string CsvSafe(std::string s) {
  for (char& c : s) {
    if (c == ',') c = ';';
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

std::string Number(double v) { return std::isfinite(v) ? FormatDouble(v) : (v > 0 ? "inf" : "nan"); }

}  // namespace

std::string RunsCsvHeader() {
  std::string h;
  for (int i = 0; i < kColumnCount; ++i) h += std::string(i ? "," : "") + kColumns[i];
  return h + "\n";
}

std::string RunsCsvRow(const RunRecord& r) {
  std::string s = std::to_string(r.seed) + "," + OutcomeName(r.outcome) + "," + Number(r.time_s) + "," +
                  Number(r.min_clearance_m) + "," + Number(r.path_length_m) + "," + Number(r.heading_rms_deg) + "," +
                  Number(r.max_heel_deg) + "," + std::to_string(r.tacks) + "," + std::to_string(r.fine_entries) + "," +
                  Number(r.fine_time_s) + "," + CsvSafe(r.diverged_reason);
  return s + "\n";
}

RunRecord ParseRunsCsvRow(const std::string& line, const std::string& where) {
  const std::vector<std::string> f = CsvCells(line);
  if (static_cast<int>(f.size()) != kColumnCount)
    throw InputError(where + ": expected " + std::to_string(kColumnCount) + " fields, found " + std::to_string(f.size()));
  try {
    RunRecord r;
    r.seed = ToInteger<uint64_t>(f[0]);
    r.outcome = OutcomeFromName(f[1]);
    r.time_s = ToDouble(f[2]);
    r.min_clearance_m = ToDouble(f[3]);
    r.path_length_m = ToDouble(f[4]);
    r.heading_rms_deg = ToDouble(f[5]);
    r.max_heel_deg = ToDouble(f[6]);
    r.tacks = ToInteger<int>(f[7]);
    r.fine_entries = ToInteger<int>(f[8]);
    r.fine_time_s = ToDouble(f[9]);
    r.diverged_reason = f[10];
    return r;
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

std::vector<RunRecord> ParseRunsCsv(const std::string& text, const std::string& file) {
  std::vector<RunRecord> out;
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a torn last line: the writer was killed
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line + "\n" != RunsCsvHeader()) throw InputError(file + ":1: not a tacksim runs.csv header");
      continue;
    }
    out.push_back(ParseRunsCsvRow(line, file + ":" + std::to_string(line_no)));
  }
  if (line_no == 0) throw InputError(file + ":1: empty, no runs.csv header");
  return out;
}

void RunSeeds(const Scene& scene, const std::shared_ptr<const Policy>& policy, uint64_t first,
              const std::vector<int>& indices, int jobs, const std::function<void(const RunRecord&)>& on_done,
              int keep_below) {
  const size_t n = indices.size();
  if (n == 0) return;
  // what the scene alone determines is worked out once, for every episode and thread.
  const std::shared_ptr<const SceneModel> model = MakeSceneModel(scene);
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(n)));
  // a window of slots: work on index i is handed out only once i − window has been delivered,
  // so the records waiting for an earlier one stay bounded whatever n is.
  const size_t window = 4 * static_cast<size_t>(jobs);
  std::vector<std::optional<RunRecord>> slots(window);
  std::mutex mu;
  std::condition_variable cv;
  size_t next = 0, delivered = 0;
  std::exception_ptr error;
  const auto worker = [&] {
    for (;;) {
      size_t i;
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return error || next >= n || next < delivered + window; });
        if (error || next >= n) return;
        i = next++;
      }
      try {
        RunRecord r = RunPolicyEpisode(model, policy, first + static_cast<uint64_t>(indices[i]), indices[i] < keep_below);
        std::lock_guard<std::mutex> lock(mu);
        slots[i % window] = std::move(r);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
      }
      cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  std::exception_ptr callback_error;
  while (delivered < n) {
    RunRecord r;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] { return error || slots[delivered % window].has_value(); });
      if (error) break;
      r = std::move(*slots[delivered % window]);
      slots[delivered % window].reset();
    }
    try {
      on_done(r);
    } catch (...) {
      callback_error = std::current_exception();
      std::lock_guard<std::mutex> lock(mu);
      error = callback_error;
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      ++delivered;
    }
    cv.notify_all();
    if (callback_error) break;
  }
  cv.notify_all();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace tacksim
