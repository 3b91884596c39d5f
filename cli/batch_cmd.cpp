#include "cli/batch_cmd.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <queue>
#include <thread>

#include <nlohmann/json.hpp>

#include "policy/table_file.h"
#include "sim/batch.h"
#include "sim/output.h"
#include "sim/policy_bridge.h"
#include "sim/scene_io.h"
#include "tacksim_version.h"

#ifdef TACKSIM_WITH_MPI
#include <mpi.h>
#endif

namespace tacksim {
namespace {

namespace fs = std::filesystem;

int Jobs(int jobs) {
  if (jobs < 0) throw InputError("--jobs: must be >= 0 (0: one per hardware thread)");
  if (jobs > 0) return jobs;
  return std::max(1u, std::thread::hardware_concurrency());
}

std::string TrainingNote(const Scene& scene) {
  return std::to_string(scene.policy.episodes) + " episodes, seed " + std::to_string(scene.policy.seed);
}

/// How the batch got its policy, for batch.json and summary.json.
std::string PolicyLabel(const Scene& scene, const std::string& file) {
  return file.empty() ? "trained on the fly (" + TrainingNote(scene) + ")" : file;
}

/// The scene's policy: read from --policy (it must fit the scene's maze) or trained now.
std::shared_ptr<const Policy> ScenePolicy(const Scene& scene, const std::string& file, bool say) {
  const Maze maze = BuildMaze(MazeSpecFromScene(scene));
  if (!file.empty()) return std::make_shared<const Policy>(PolicyFromYaml(ReadTextFile(file), file, maze));
  if (say) std::fprintf(stderr, "no --policy: training the scene's policy (%s)\n", TrainingNote(scene).c_str());
  return std::make_shared<const Policy>(Train(maze, scene.policy));
}

/// done/total, episodes per second and the time left, redrawn on one stderr line when stderr is
/// a terminal; silent otherwise (logs, CI).
class Progress {
 public:
  Progress(long total, std::string label) : total_(total), label_(std::move(label)), tty_(::isatty(2) == 1) {
    start_ = last_ = std::chrono::steady_clock::now();
  }
  void Tick(long done) {
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    const double rate = s > 0 ? (done - done0_) / s : 0.0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    constexpr int kWidth = 30;
    const int fill = total_ ? static_cast<int>(kWidth * done / total_) : kWidth;
    std::fprintf(stderr, "\r%s [%s%s] %ld/%ld  %.0f ep/s  ETA %.0f s ", label_.c_str(), std::string(fill, '#').c_str(),
                 std::string(kWidth - fill, '.').c_str(), done, total_, rate, eta);
    if (done >= total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  void SetStart(long done) { done0_ = done; }

 private:
  long total_;
  std::string label_;
  bool tty_;
  long done0_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

struct Shard {
  int k = 1, n = 1;
  bool set = false;
};

Shard ParseShard(const std::string& s) {
  Shard sh;
  if (s.empty()) return sh;
  int k = 0, n = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n)
    throw InputError("--shard " + s + ": expected K/N with 1 <= K <= N");
  sh.k = k;
  sh.n = n;
  sh.set = true;
  return sh;
}

/// Index range [begin, end) of shard k of n over `seeds` seeds: contiguous blocks.
std::pair<int, int> ShardRange(const Shard& sh, int seeds) {
  const auto edge = [&](int k) { return static_cast<int>(static_cast<long long>(seeds) * k / sh.n); };
  return {edge(sh.k - 1), edge(sh.k)};
}

nlohmann::ordered_json IdentityJson(const BatchIdentity& id, const Shard& sh) {
  nlohmann::ordered_json j = id.ToJson();
  if (sh.set) j["shard"] = std::to_string(sh.k) + "/" + std::to_string(sh.n);
  return j;
}

void WriteAtomically(const std::string& path, const std::string& text) {
  OutputSet o;
  o.Add(path, text);
  o.Commit();
}

/// Appends lines to runs.csv and flushes each, so that a killed batch leaves whole rows (and at
/// worst one torn last line, which --resume drops).
class RunsWriter {
 public:
  RunsWriter(const std::string& path, bool append) : path_(path) {
    f_ = std::fopen(path.c_str(), append ? "ab" : "wb");
    if (!f_) throw InputError(path + ": cannot write file");
    if (!append) Write(RunsCsvHeader());
  }
  ~RunsWriter() {
    if (f_) std::fclose(f_);
  }
  void Write(const std::string& line) {
    if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0)
      throw std::runtime_error(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

#ifdef TACKSIM_WITH_MPI
constexpr int kTagRecord = 1;
#endif

}  // namespace

int RunBatchCmd(const BatchArgs& a, const MpiContext& mpi) {
  if (a.seeds < 1) throw InputError("--seeds: must be >= 1");
  const int jobs = Jobs(a.jobs);
  const Shard shard = ParseShard(a.shard);
  if (shard.set && mpi.size > 1) throw InputError("--shard: not under mpirun (ranks already split the seeds)");
  const Scene scene = LoadScene(a.scene, ParseOverrides(a.sets));

  BatchIdentity id;
  id.scene_name = scene.name;
  id.scene_sha256 = SceneSha256(scene);
  id.maze_hash = MazeSpecFromScene(scene).Hash();
  id.policy = PolicyLabel(scene, a.policy);
  id.tacksim_version = TACKSIM_VERSION;
  id.first_seed = a.first_seed;
  id.seeds = a.seeds;
  const std::string identity = IdentityJson(id, shard).dump(2) + "\n";
  const auto [begin, end] = ShardRange(shard, a.seeds);

  const std::string runs_path = a.out + "/runs.csv", batch_path = a.out + "/batch.json";
  // rank 0 owns the files; it says how many leading runs are already done.
  long done_before = 0;
  BatchAccumulator acc;
  std::unique_ptr<RunsWriter> writer;
  if (mpi.rank == 0) {
    std::error_code ec;
    if (a.resume) {
      if (!fs::exists(batch_path, ec) || !fs::exists(runs_path, ec))
        throw InputError(a.out + ": --resume: no batch.json and runs.csv to continue");
      if (ReadTextFile(batch_path) != identity)
        throw InputError(batch_path + ": --resume: written by another batch (scene, policy, seeds or shard differ)");
      const std::string text = ReadTextFile(runs_path);
      const std::vector<RunRecord> old = ParseRunsCsv(text, runs_path);
      for (size_t i = 0; i < old.size(); ++i) {
        const uint64_t want = a.first_seed + static_cast<uint64_t>(begin) + i;
        if (old[i].seed != want || static_cast<long>(i) >= end - begin)
          throw InputError(runs_path + ":" + std::to_string(i + 2) + ": seed " + std::to_string(old[i].seed) +
                           " where " + std::to_string(want) + " belongs");
        acc.Add(old[i]);
      }
      done_before = static_cast<long>(old.size());
      // drop a torn last line before appending.
      std::string whole = RunsCsvHeader();
      for (const RunRecord& r : old) whole += RunsCsvRow(r);
      if (whole != text) WriteAtomically(runs_path, whole);
      writer = std::make_unique<RunsWriter>(runs_path, true);
    } else {
      if (fs::exists(runs_path, ec))
        throw InputError(runs_path + ": exists; continue it with --resume, or choose another --out");
      WriteAtomically(batch_path, identity);
      writer = std::make_unique<RunsWriter>(runs_path, false);
    }
  }
#ifdef TACKSIM_WITH_MPI
  if (mpi.size > 1) MPI_Bcast(&done_before, 1, MPI_LONG, 0, MPI_COMM_WORLD);
#endif
  const auto policy = ScenePolicy(scene, a.policy, mpi.rank == 0);
  const long total = end - begin;
  // this process's runs: all of them, or every size-th under MPI (interleaved, so that rank 0
  // can write in seed order while the ranks work).
  std::vector<int> mine;
  for (long i = begin + done_before; i < end; ++i) {
    if ((i - begin - done_before) % mpi.size == mpi.rank) mine.push_back(static_cast<int>(i));
  }
  Progress progress(total, "batch");
  progress.SetStart(done_before);
  long written = done_before;
  const auto t0 = std::chrono::steady_clock::now();
  if (mpi.size == 1) {
    RunSeeds(scene, policy, a.first_seed, mine, jobs, [&](const RunRecord& r) {
      writer->Write(RunsCsvRow(r));
      acc.Add(r);
      progress.Tick(++written);
    });
  } else {
#ifdef TACKSIM_WITH_MPI
    if (mpi.rank != 0) {
      RunSeeds(scene, policy, a.first_seed, mine, jobs, [&](const RunRecord& r) {
        const std::string row = RunsCsvRow(r);
        MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kTagRecord, MPI_COMM_WORLD);
      });
    } else {
      // rank 0: its own share on a thread, the others' rows from MPI, written in seed order.
      std::mutex mu;
      std::queue<RunRecord> local;
      std::exception_ptr local_error;
      bool local_done = false;
      std::thread own([&] {
        try {
          RunSeeds(scene, policy, a.first_seed, mine, jobs, [&](const RunRecord& r) {
            std::lock_guard<std::mutex> lock(mu);
            local.push(r);
          });
        } catch (...) {
          std::lock_guard<std::mutex> lock(mu);
          local_error = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(mu);
        local_done = true;
      });
      std::map<uint64_t, RunRecord> pending;
      uint64_t next_seed = a.first_seed + static_cast<uint64_t>(begin + done_before);
      while (written < total) {
        bool progressed = false;
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, kTagRecord, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
          int len = 0;
          MPI_Get_count(&st, MPI_CHAR, &len);
          std::string row(static_cast<size_t>(len), '\0');
          MPI_Recv(row.data(), len, MPI_CHAR, st.MPI_SOURCE, kTagRecord, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          if (!row.empty() && row.back() == '\n') row.pop_back();
          RunRecord r = ParseRunsCsvRow(row, "rank " + std::to_string(st.MPI_SOURCE));
          pending.emplace(r.seed, std::move(r));
          progressed = true;
        }
        {
          std::lock_guard<std::mutex> lock(mu);
          if (local_error) break;
          while (!local.empty()) {
            pending.emplace(local.front().seed, local.front());
            local.pop();
            progressed = true;
          }
        }
        while (!pending.empty() && pending.begin()->first == next_seed) {
          writer->Write(RunsCsvRow(pending.begin()->second));
          acc.Add(pending.begin()->second);
          pending.erase(pending.begin());
          ++next_seed;
          progress.Tick(++written);
        }
        if (!progressed) std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      own.join();
      if (local_error) std::rethrow_exception(local_error);
    }
#endif
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (mpi.rank != 0) return 0;
  writer.reset();
  const BatchStats stats = acc.Stats();
  nlohmann::ordered_json summary = BatchSummaryJson(id, stats);
  if (shard.set) summary["shard"] = std::to_string(shard.k) + "/" + std::to_string(shard.n);
  WriteAtomically(a.out + "/summary.json", summary.dump(2) + "\n");
  const long ran = total - done_before;
  std::fprintf(stderr, "batch: %ld episodes in %.2f s (%.0f episodes/s, %d thread%s%s)%s\n", ran, wall_s,
               wall_s > 0 ? ran / wall_s : 0.0, jobs, jobs == 1 ? "" : "s",
               mpi.size > 1 ? (" per rank, " + std::to_string(mpi.size) + " ranks").c_str() : "",
               done_before ? (", " + std::to_string(done_before) + " resumed").c_str() : "");
  std::printf("%s: %d episodes, seeds %llu-%llu\n%s%s\n%s\n", scene.name.c_str(), stats.n,
              static_cast<unsigned long long>(a.first_seed + begin), static_cast<unsigned long long>(a.first_seed + end - 1),
              BatchTable(stats).c_str(), runs_path.c_str(), (a.out + "/summary.json").c_str());
  return 0;
}

namespace {

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

Axis ParseAxis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("--set " + text + ": expected KEY=V1,V2,...");
  Axis ax;
  ax.key = text.substr(0, eq);
  std::string rest = text.substr(eq + 1), v;
  size_t pos = 0;
  while (pos <= rest.size()) {
    const size_t comma = rest.find(',', pos);
    v = rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (v.empty()) throw InputError("--set " + text + ": empty value in the list");
    ax.values.push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return ax;
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string PlotScript() {
  if (const char* env = std::getenv("TACKSIM_PLOT")) return env;
  return std::string(TACKSIM_SOURCE_DIR) + "/tools/tacksim_plot.py";
}

}  // namespace

void RunPlot(const std::vector<std::string>& args) {
  std::string cmd = "/usr/bin/python3 '" + PlotScript() + "'";
  for (const std::string& s : args) cmd += " '" + s + "'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plotting failed: " + cmd);
}

void RunPlotOnPool(const std::string& scene_file, std::vector<std::string> args, const std::string& out_png) {
  // the script draws the pool from the resolved scene as JSON, in a file beside the picture.
  const std::string json = out_png + ".scene" + std::to_string(::getpid()) + ".json";
  OutputSet o;
  o.Add(json, SceneToJson(LoadScene(scene_file)));
  o.Commit();
  args.insert(args.end(), {"--scene-json", json, "--out", out_png});
  try {
    RunPlot(args);
  } catch (...) {
    std::remove(json.c_str());
    throw;
  }
  std::remove(json.c_str());
}

int RunSweepCmd(const SweepArgs& a) {
  if (a.seeds < 1) throw InputError("--seeds: must be >= 1");
  if (a.sets.empty()) throw InputError("--set: at least one KEY=V1,V2,... to sweep");
  const int jobs = Jobs(a.jobs);
  std::vector<Axis> axes;
  for (const std::string& s : a.sets) axes.push_back(ParseAxis(s));
  // every combination, the last key fastest; each is loaded (and so checked) before any runs.
  std::vector<std::vector<std::string>> combos{{}};
  for (const Axis& ax : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : combos)
      for (const std::string& v : ax.values) {
        next.push_back(c);
        next.back().push_back(v);
      }
    combos = std::move(next);
  }
  if (a.plot && std::count_if(axes.begin(), axes.end(), [](const Axis& ax) { return ax.values.size() > 1; }) != 2)
    throw InputError("--plot: a heatmap needs exactly two keys with more than one value each");
  std::vector<Scene> scenes;
  for (const auto& c : combos) {
    std::vector<SceneOverride> o;
    for (size_t i = 0; i < axes.size(); ++i) o.push_back(ParseOverride(axes[i].key + "=" + c[i]));
    scenes.push_back(LoadScene(a.scene, o));
  }
  std::string header;
  for (const Axis& ax : axes) header += ax.key + ",";
  header +=
      "episodes,goal_rate,goal_ci_lo,goal_ci_hi,goal_or_adjacent_rate,goal_or_adjacent_ci_lo,goal_or_adjacent_ci_hi,"
      "collision_rate,collision_ci_lo,collision_ci_hi,mean_min_clearance_m,mean_time_to_goal_s,mean_heading_rms_deg,"
      "mean_tacks\n";
  std::string csv = header;
  Progress progress(static_cast<long>(combos.size()) * a.seeds, "sweep");
  long done = 0;
  std::vector<int> indices(static_cast<size_t>(a.seeds));
  for (int i = 0; i < a.seeds; ++i) indices[static_cast<size_t>(i)] = i;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t c = 0; c < combos.size(); ++c) {
    const auto policy = ScenePolicy(scenes[c], a.policy, false);
    BatchAccumulator acc;
    RunSeeds(scenes[c], policy, a.first_seed, indices, jobs, [&](const RunRecord& r) {
      acc.Add(r);
      progress.Tick(++done);
    });
    const BatchStats s = acc.Stats();
    std::string row;
    for (const std::string& v : combos[c]) row += v + ",";
    const auto rate = [&](const Proportion& p) { return Fixed(p.p, 4) + "," + Fixed(p.lo, 4) + "," + Fixed(p.hi, 4) + ","; };
    row += std::to_string(s.n) + "," + rate(s.goal) + rate(s.goal_or_adjacent) + rate(s.collision) +
           (s.min_clearance_m.n ? Fixed(s.min_clearance_m.mean, 4) : "") + "," +
           (s.time_to_goal_s.n ? Fixed(s.time_to_goal_s.mean, 3) : "") + "," + Fixed(s.heading_rms_deg.mean, 3) + "," +
           Fixed(s.mean_tacks, 3) + "\n";
    csv += row;
  }
  const std::string csv_path = a.out + "/sweep.csv";
  WriteAtomically(csv_path, csv);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "sweep: %zu combinations x %d seeds in %.1f s\n", combos.size(), a.seeds, wall_s);
  std::printf("%s", csv.c_str());
  std::printf("%s\n", csv_path.c_str());
  if (a.plot) {
    std::vector<std::string> swept;
    for (const Axis& ax : axes)
      if (ax.values.size() > 1) swept.push_back(ax.key);
    const std::string png = a.out + "/sweep.png";
    RunPlot({"heatmap", csv_path, "--out", png, "--keys", swept[0] + "," + swept[1]});
    std::printf("%s\n", png.c_str());
  }
  return 0;
}

int RunMergeCmd(const MergeArgs& a) {
  if (a.dirs.empty()) throw InputError("merge: name the shard directories");
  nlohmann::ordered_json common;
  std::map<int, std::vector<RunRecord>> shards;
  int n_shards = 0;
  for (const std::string& d : a.dirs) {
    const std::string bj = d + "/batch.json";
    nlohmann::ordered_json j;
    try {
      j = nlohmann::ordered_json::parse(ReadTextFile(bj));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(bj + ": not a batch.json: " + e.what());
    }
    if (!j.contains("shard")) throw InputError(bj + ": not a shard (written without --shard)");
    const Shard sh = ParseShard(j["shard"].get<std::string>());
    j.erase("shard");
    if (common.is_null()) {
      common = j;
      n_shards = sh.n;
    } else if (j != common || sh.n != n_shards) {
      throw InputError(bj + ": from another batch than " + a.dirs.front());
    }
    if (shards.count(sh.k)) throw InputError(bj + ": shard " + std::to_string(sh.k) + " given twice");
    std::vector<RunRecord> rows = ParseRunsCsv(ReadTextFile(d + "/runs.csv"), d + "/runs.csv");
    const auto [begin, end] = ShardRange(sh, common["seeds"].get<int>());
    if (static_cast<int>(rows.size()) != end - begin)
      throw InputError(d + "/runs.csv: shard " + std::to_string(sh.k) + "/" + std::to_string(sh.n) + " has " +
                       std::to_string(rows.size()) + " of its " + std::to_string(end - begin) +
                       " runs (finish it with --resume)");
    shards[sh.k] = std::move(rows);
  }
  if (static_cast<int>(shards.size()) != n_shards)
    throw InputError("merge: " + std::to_string(shards.size()) + " of " + std::to_string(n_shards) + " shards given");
  BatchIdentity id;
  id.scene_name = common["scene_name"];
  id.scene_sha256 = common["scene_sha256"];
  id.maze_hash = common["maze_hash"];
  id.policy = common["policy"];
  id.tacksim_version = common["tacksim_version"];
  id.first_seed = common["first_seed"];
  id.seeds = common["seeds"];
  std::string runs = RunsCsvHeader();
  BatchAccumulator acc;
  for (const auto& [k, rows] : shards)
    for (const RunRecord& r : rows) {
      runs += RunsCsvRow(r);
      acc.Add(r);
    }
  const BatchStats stats = acc.Stats();
  OutputSet out;
  out.Add(a.out + "/batch.json", id.ToJson().dump(2) + "\n");
  out.Add(a.out + "/runs.csv", runs);
  out.Add(a.out + "/summary.json", BatchSummaryJson(id, stats).dump(2) + "\n");
  out.Commit();
  std::printf("%s: %d episodes from %d shards\n%s%s/runs.csv\n%s/summary.json\n", id.scene_name.c_str(), stats.n,
              n_shards, BatchTable(stats).c_str(), a.out.c_str(), a.out.c_str());
  return 0;
}

}  // namespace tacksim
