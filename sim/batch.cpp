#include "sim/batch.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "sim/csv.h"
#include "sim/executor.h"
#include "sim/output.h"
#include "sim/scene_io.h"

namespace tacksim {

RunRecord RunPolicyEpisode(const Scene& scene, const std::shared_ptr<const Policy>& policy, uint64_t seed) {
  auto executor = std::make_unique<PolicyExecutor>(policy, scene);
  const PolicyExecutor* ex = executor.get();
  Episode e(scene, seed, std::move(executor));
  e.set_logging(false);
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
  throw InputError("unknown outcome '" + s + "'");
}

double ToDouble(const std::string& s) {
  if (s == "inf") return kInf;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) throw InputError("not a number: '" + s + "'");
  return v;
}

template <class T>
T ToInteger(const std::string& s) {
  T v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) throw InputError("not an integer: '" + s + "'");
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

// quantile q of sorted v, linear between order statistics (type 7).
double Quantile(const std::vector<double>& v, double q) {
  const double h = (static_cast<double>(v.size()) - 1.0) * q;
  const size_t i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

nlohmann::ordered_json ProportionJson(const Proportion& p) {
  return {{"k", p.k}, {"n", p.n}, {"rate", p.p}, {"ci95", {p.lo, p.hi}}};
}

nlohmann::ordered_json SpreadJson(const Spread& s) {
  if (s.n == 0) return {{"n", 0}};
  return {{"n", s.n},     {"mean", s.mean}, {"min", s.min}, {"p5", s.p5},   {"p25", s.p25},
          {"p50", s.p50}, {"p75", s.p75},   {"p95", s.p95}, {"max", s.max}};
}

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

Proportion Wilson(int k, int n, double z) {
  Proportion p;
  p.k = k;
  p.n = n;
  if (n <= 0) return p;
  const double nn = n, ph = k / nn, z2 = z * z;
  const double centre = (ph + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z / (1 + z2 / nn) * std::sqrt(ph * (1 - ph) / nn + z2 / (4 * nn * nn));
  p.p = ph;
  p.lo = k == 0 ? 0.0 : std::max(0.0, centre - half);
  p.hi = k == n ? 1.0 : std::min(1.0, centre + half);
  return p;
}

Spread SpreadOf(std::vector<double> v) {
  Spread s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  s.min = v.front();
  s.max = v.back();
  s.p5 = Quantile(v, 0.05);
  s.p25 = Quantile(v, 0.25);
  s.p50 = Quantile(v, 0.50);
  s.p75 = Quantile(v, 0.75);
  s.p95 = Quantile(v, 0.95);
  return s;
}

void BatchAccumulator::Add(const RunRecord& r) {
  ++n_;
  ++by_outcome_[static_cast<int>(r.outcome)];
  if (std::isfinite(r.min_clearance_m)) clearance_.push_back(r.min_clearance_m);
  if (r.outcome == Outcome::kGoal || r.outcome == Outcome::kGoalAdjacent) to_goal_.push_back(r.time_s);
  rms_.push_back(r.heading_rms_deg);
  tacks_ += r.tacks;
}

BatchStats BatchAccumulator::Stats() const {
  BatchStats s;
  s.n = n_;
  std::copy(std::begin(by_outcome_), std::end(by_outcome_), s.by_outcome);
  const auto count = [&](Outcome o) { return s.by_outcome[static_cast<int>(o)]; };
  s.goal = Wilson(count(Outcome::kGoal), s.n);
  s.goal_or_adjacent = Wilson(count(Outcome::kGoal) + count(Outcome::kGoalAdjacent), s.n);
  s.collision = Wilson(count(Outcome::kCollision), s.n);
  s.collision_free = Wilson(s.n - count(Outcome::kCollision), s.n);
  s.wall = Wilson(count(Outcome::kWall), s.n);
  s.timeout = Wilson(count(Outcome::kTimeout), s.n);
  s.diverged = Wilson(count(Outcome::kDiverged), s.n);
  s.min_clearance_m = SpreadOf(clearance_);
  s.time_to_goal_s = SpreadOf(to_goal_);
  s.heading_rms_deg = SpreadOf(rms_);
  s.mean_tacks = s.n ? tacks_ / s.n : 0.0;
  return s;
}

BatchStats ComputeBatchStats(const std::vector<RunRecord>& records) {
  BatchAccumulator acc;
  for (const RunRecord& r : records) acc.Add(r);
  return acc.Stats();
}

nlohmann::ordered_json BatchIdentity::ToJson() const {
  return {{"scene_name", scene_name}, {"scene_sha256", scene_sha256}, {"maze_hash", maze_hash},
          {"policy", policy},         {"first_seed", first_seed},     {"seeds", seeds},
          {"tacksim_version", tacksim_version}};
}

nlohmann::ordered_json BatchSummaryJson(const BatchIdentity& id, const BatchStats& s) {
  nlohmann::ordered_json j = id.ToJson();
  j["episodes"] = s.n;
  nlohmann::ordered_json outcomes;
  for (Outcome o : {Outcome::kGoal, Outcome::kGoalAdjacent, Outcome::kCollision, Outcome::kWall, Outcome::kTimeout,
                    Outcome::kDiverged}) {
    outcomes[OutcomeName(o)] = s.by_outcome[static_cast<int>(o)];
  }
  j["outcomes"] = outcomes;
  j["rates"] = {{"goal", ProportionJson(s.goal)},
                {"goal_or_adjacent", ProportionJson(s.goal_or_adjacent)},
                {"collision", ProportionJson(s.collision)},
                {"collision_free", ProportionJson(s.collision_free)},
                {"wall", ProportionJson(s.wall)},
                {"timeout", ProportionJson(s.timeout)},
                {"diverged", ProportionJson(s.diverged)}};
  j["interval"] = "Wilson score, 95%";
  j["min_clearance_m"] = SpreadJson(s.min_clearance_m);
  j["time_to_goal_s"] = SpreadJson(s.time_to_goal_s);
  j["time_to_goal_over"] = "runs ending goal or goal_adjacent";
  j["heading_rms_deg"] = SpreadJson(s.heading_rms_deg);
  j["mean_tacks"] = s.mean_tacks;
  return j;
}

std::string BatchTable(const BatchStats& s) {
  char buf[160];
  std::string out;
  const auto rate = [&](const char* name, const Proportion& p) {
    std::snprintf(buf, sizeof buf, "  %-18s %5d / %-5d %6.1f%%   95%% CI %5.1f%% – %5.1f%%\n", name, p.k, p.n,
                  100 * p.p, 100 * p.lo, 100 * p.hi);
    out += buf;
  };
  rate("goal", s.goal);
  rate("goal or adjacent", s.goal_or_adjacent);
  rate("collision-free", s.collision_free);
  rate("wall", s.wall);
  rate("timeout", s.timeout);
  if (s.diverged.k) rate("diverged", s.diverged);
  if (s.min_clearance_m.n) {
    std::snprintf(buf, sizeof buf, "  min clearance      mean %.3f m, median %.3f m, 5%% %.3f m\n", s.min_clearance_m.mean,
                  s.min_clearance_m.p50, s.min_clearance_m.p5);
    out += buf;
  }
  if (s.time_to_goal_s.n) {
    std::snprintf(buf, sizeof buf, "  time to goal       mean %.1f s, median %.1f s, 95%% %.1f s\n", s.time_to_goal_s.mean,
                  s.time_to_goal_s.p50, s.time_to_goal_s.p95);
    out += buf;
  }
  return out;
}

void RunSeeds(const Scene& scene, const std::shared_ptr<const Policy>& policy, uint64_t first,
              const std::vector<int>& indices, int jobs, const std::function<void(const RunRecord&)>& on_done) {
  const size_t n = indices.size();
  if (n == 0) return;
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
        RunRecord r = RunPolicyEpisode(scene, policy, first + static_cast<uint64_t>(indices[i]));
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
