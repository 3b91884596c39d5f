#include "batch/batch.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <queue>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "sim/scene_io.h"

#ifdef TACKSIM_WITH_MPI
#include <mpi.h>
#endif

namespace tacksim {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json IdentityJson(const BatchIdentity& id, const Shard& sh) {
  nlohmann::ordered_json j = id.ToJson();
  if (sh.set) j["shard"] = sh.Text();
  return j;
}

/// Appends lines to runs.csv and flushes each, so that a killed batch leaves whole rows (and at
/// worst one torn last line, which --resume drops).
class RunsWriter {
 public:
  RunsWriter(const std::string& path, bool append) : path_(path) {
    f_ = std::fopen(path.c_str(), append ? "ab" : "wb");
    if (!f_) throw InputError(path + ": cannot write file: " + std::strerror(errno));
    std::setvbuf(f_, nullptr, _IONBF, 0);  // each row goes out whole in Write, nothing is left buffered
    if (!append) Write(RunsCsvHeader());
  }
  ~RunsWriter() {
    if (f_) std::fclose(f_);
  }
  RunsWriter(const RunsWriter&) = delete;
  RunsWriter& operator=(const RunsWriter&) = delete;
  /// One whole row, or none: a write that fails (a full disk) is cut back to the rows before it,
  /// so that runs.csv stays whole rows that --resume continues.
  void Write(const std::string& line) {
    const long before = std::ftell(f_);
    if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0) {
      const int err = errno;
      std::clearerr(f_);
      if (before >= 0 && ::ftruncate(::fileno(f_), before) == 0) std::fseek(f_, before, SEEK_SET);
      throw InputError(path_ + ": cannot write a row: " + std::strerror(err) +
                       "; the rows before it are kept: --resume continues the batch");
    }
  }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

/// Rank 0's side of the files, checked before anything is written: a fresh batch's runs.csv must
/// not exist; a resumed one's batch.json must match and its runs.csv hold leading seeds, which go
/// into `done`.
void CheckOutput(const BatchOptions& o, const std::string& identity, int begin, int end, std::vector<RunRecord>* done,
                 std::string* runs_text) {
  const std::string runs_path = o.out + "/runs.csv", batch_path = o.out + "/batch.json";
  std::error_code ec;
  if (!o.resume) {
    if (fs::exists(fs::symlink_status(runs_path, ec)))  // a dangling symlink too: fopen would follow it
      throw InputError(runs_path + ": exists; continue it with --resume, or choose another --out");
    return;
  }
  if (!fs::exists(batch_path, ec) || !fs::exists(runs_path, ec))
    throw InputError(o.out + ": --resume: no batch.json and runs.csv to continue");
  if (ReadTextFile(batch_path, "", kMaxSceneFileBytes) != identity)
    throw InputError(batch_path + ": --resume: written by another batch (scene, policy, seeds or shard differ)");
  *runs_text = ReadTextFile(runs_path, "", kMaxTableFileBytes);
  *done = ParseRunsCsv(*runs_text, runs_path);
  for (size_t i = 0; i < done->size(); ++i) {
    const uint64_t want = o.first_seed + static_cast<uint64_t>(begin) + i;
    if ((*done)[i].seed != want || static_cast<long>(i) >= end - begin)
      throw InputError(runs_path + ":" + std::to_string(i + 2) + ": seed " + std::to_string((*done)[i].seed) +
                       " where " + std::to_string(want) + " belongs");
  }
}

/// Begins runs.csv (and batch.json) for a fresh batch, or continues the checked one: a torn last
/// line is dropped before appending.
std::unique_ptr<RunsWriter> OpenRuns(const BatchOptions& o, const std::string& identity,
                                     const std::vector<RunRecord>& done, const std::string& runs_text) {
  const std::string runs_path = o.out + "/runs.csv";
  if (!o.resume) {
    WriteFileAtomically(o.out + "/batch.json", identity);
    return std::make_unique<RunsWriter>(runs_path, false);
  }
  std::string whole = RunsCsvHeader();
  for (const RunRecord& r : done) whole += RunsCsvRow(r);
  if (whole != runs_text) WriteFileAtomically(runs_path, whole);
  return std::make_unique<RunsWriter>(runs_path, true);
}

#ifdef TACKSIM_WITH_MPI
constexpr int kTagRecord = 1;

/// Rank 0 under MPI: its own share on a thread, the other ranks' rows from MPI, delivered to
/// `deliver` in seed order from `next_seed` up to `end_seed`.
void CollectOverMpi(const Scene& scene, const std::shared_ptr<const Policy>& policy, const BatchOptions& o,
                    const std::vector<int>& mine, uint64_t next_seed, uint64_t end_seed,
                    const std::function<void(const RunRecord&)>& deliver) {
  std::mutex mu;
  std::queue<RunRecord> local;
  std::exception_ptr local_error;
  std::thread own([&] {
    try {
      RunSeeds(scene, policy, o.first_seed, mine, o.jobs, [&](const RunRecord& r) {
        std::lock_guard<std::mutex> lock(mu);
        local.push(r);
      });
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      local_error = std::current_exception();
    }
  });
  std::map<uint64_t, RunRecord> pending;
  while (next_seed < end_seed) {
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
      for (; !local.empty(); local.pop(), progressed = true) pending.emplace(local.front().seed, local.front());
    }
    for (; !pending.empty() && pending.begin()->first == next_seed; ++next_seed) {
      deliver(pending.begin()->second);
      pending.erase(pending.begin());
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  own.join();
  if (local_error) std::rethrow_exception(local_error);
}
#endif

/// Runs this process's seeds: on threads alone, or as one rank of an MPI job.
void RunShare(const Scene& scene, const std::shared_ptr<const Policy>& policy, const BatchOptions& o,
              const MpiContext& mpi, const std::vector<int>& mine, uint64_t next_seed, uint64_t end_seed,
              const std::function<void(const RunRecord&)>& deliver) {
  if (mpi.size == 1) {
    RunSeeds(scene, policy, o.first_seed, mine, o.jobs, deliver, o.keep_trajectories);
    return;
  }
#ifdef TACKSIM_WITH_MPI
  if (mpi.rank != 0) {
    RunSeeds(scene, policy, o.first_seed, mine, o.jobs, [&](const RunRecord& r) {
      const std::string row = RunsCsvRow(r);
      MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kTagRecord, MPI_COMM_WORLD);
    });
  } else {
    CollectOverMpi(scene, policy, o, mine, next_seed, end_seed, deliver);
  }
#else
  (void)next_seed, (void)end_seed;
  throw std::logic_error("an MPI job without MPI support");
#endif
}

}  // namespace

std::pair<int, int> Shard::Range(int seeds) const {
  const auto edge = [&](int i) { return static_cast<int>(static_cast<long long>(seeds) * i / n); };
  return {edge(k - 1), edge(k)};
}

Shard ParseShard(const std::string& s, const std::string& flag) {
  Shard sh;
  if (s.empty()) return sh;
  // digits only, at most 6 each: sscanf's %d of 99999999999 is undefined.
  const size_t slash = s.find('/');
  const auto number = [](const std::string& t) {
    return !t.empty() && t.size() <= 6 && t.find_first_not_of("0123456789") == std::string::npos ? std::stoi(t) : 0;
  };
  const int k = slash == std::string::npos ? 0 : number(s.substr(0, slash));
  const int n = slash == std::string::npos ? 0 : number(s.substr(slash + 1));
  if (n < 1 || k < 1 || k > n) throw InputError(flag + " " + (s.size() <= kMaxQuoted ? s : Quoted(s)) + ": expected K/N with 1 <= K <= N <= 999999");
  sh.k = k;
  sh.n = n;
  sh.set = true;
  return sh;
}

int ResolveJobs(int jobs) {
  if (jobs < 0) throw InputError("--jobs: must be >= 0 (0: one per hardware thread)");
  if (jobs > 0) return jobs;
  return std::max(1u, std::thread::hardware_concurrency());
}

BatchResult RunBatch(const Scene& scene, const BatchOptions& o, const MpiContext& mpi, const BatchHooks& hooks) {
  scene.RequireOneBoat();
  if (o.seeds < 1) throw InputError("--seeds: must be >= 1");
  RequireOutputPath(o.out);
  if (o.shard.set && mpi.size > 1) throw InputError("--shard: not under mpirun (ranks already split the seeds)");
  if (o.keep_trajectories < 0 || o.keep_trajectories > std::min(o.seeds, kMaxKeptTrajectories))
    throw InputError("--keep-trajectories: must be in [0, " + std::to_string(std::min(o.seeds, kMaxKeptTrajectories)) +
                     "] (at most --seeds and " + std::to_string(kMaxKeptTrajectories) + ")");
  if (o.keep_trajectories > 0 && mpi.size > 1) throw InputError("--keep-trajectories: not under mpirun");
  BatchResult res;
  std::tie(res.begin, res.end) = o.shard.Range(o.seeds);
  res.runs_path = o.out + "/runs.csv";
  res.summary_path = o.out + "/summary.json";
  BatchIdentity id;
  id.scene_name = scene.name;
  id.scene_sha256 = SceneSha256(scene);
  id.maze_hash = MazeSpecFromScene(scene).Hash();
  id.policy = PolicyLabel(scene, o.policy_file);
  id.tacksim_version = o.version;
  id.first_seed = o.first_seed;
  id.seeds = o.seeds;
  const std::string identity = IdentityJson(id, o.shard).dump(2) + "\n";

  // rank 0 owns the files: checked first, then the policy, then the files begun.
  std::vector<RunRecord> done;
  std::string runs_text;
  // rank 0 takes the directory: a second batch into it is refused at once, not interleaved.
  std::unique_ptr<OutputDir> out_dir;
  if (mpi.rank == 0) out_dir = std::make_unique<OutputDir>(o.out);
  if (mpi.rank == 0) CheckOutput(o, identity, res.begin, res.end, &done, &runs_text);
  if (o.policy_file.empty() && mpi.rank == 0 && hooks.training) hooks.training(scene);
  const std::shared_ptr<const Policy> policy = LoadOrTrainPolicy(scene, o.policy_file);
  BatchAccumulator acc;
  for (const RunRecord& r : done) acc.Add(r);
  std::unique_ptr<RunsWriter> writer;
  if (mpi.rank == 0) writer = OpenRuns(o, identity, done, runs_text);
  long done_before = static_cast<long>(done.size());
#ifdef TACKSIM_WITH_MPI
  if (mpi.size > 1) MPI_Bcast(&done_before, 1, MPI_LONG, 0, MPI_COMM_WORLD);
#endif
  const long total = res.end - res.begin;
  // this process's runs: all of them, or every size-th under MPI (interleaved, so that rank 0
  // can write in seed order while the ranks work).
  std::vector<int> mine;
  for (long i = res.begin + done_before; i < res.end; ++i) {
    if ((i - res.begin - done_before) % mpi.size == mpi.rank) mine.push_back(static_cast<int>(i));
  }
  long written = done_before;
  const auto t0 = std::chrono::steady_clock::now();
  RunShare(scene, policy, o, mpi, mine, o.first_seed + static_cast<uint64_t>(res.begin + done_before),
           o.first_seed + static_cast<uint64_t>(res.end), [&](const RunRecord& r) {
             // a kept trajectory is whole on disk before its row: a resumed batch has every one
             if (!r.trajectory_csv.empty()) {
               std::filesystem::create_directories(o.out + "/trajectories");
               WriteFileAtomically(o.out + "/trajectories/seed_" + std::to_string(r.seed) + ".csv", r.trajectory_csv);
             }
             writer->Write(RunsCsvRow(r));
             acc.Add(r);
             ++written;
             if (hooks.progress) hooks.progress(written, total);
           });
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (mpi.rank != 0) return res;
  writer.reset();
  res.stats = acc.Stats();
  nlohmann::ordered_json summary = BatchSummaryJson(id, res.stats);
  if (o.shard.set) summary["shard"] = o.shard.Text();
  WriteFileAtomically(res.summary_path, summary.dump(2) + "\n");
  res.resumed = done_before;
  res.ran = total - done_before;
  return res;
}

BatchStats MergeShards(const std::vector<std::string>& dirs, const std::string& out, BatchIdentity* id) {
  if (dirs.empty()) throw InputError("merge: name the shard directories");
  const OutputDir out_dir(out);
  nlohmann::ordered_json common;
  std::map<int, std::vector<RunRecord>> shards;
  int n_shards = 0;
  for (const std::string& d : dirs) {
    const std::string bj = d + "/batch.json";
    nlohmann::ordered_json j;
    try {
      j = nlohmann::ordered_json::parse(ReadTextFile(bj, "", kMaxSceneFileBytes));
    } catch (const nlohmann::json::parse_error& e) {
      // nlohmann's message quotes what it read: the byte alone is said.
      throw InputError(bj + ": not a batch.json (not JSON at byte " + std::to_string(e.byte) + ")");
    }
    if (!j.is_object()) throw InputError(bj + ": not a batch.json (not a JSON object)");
    for (const char* k : {"scene_name", "scene_sha256", "maze_hash", "policy", "tacksim_version"})
      if (!j.contains(k) || !j[k].is_string()) throw InputError(bj + ": " + k + ": missing, or not a string");
    if (!j.contains("seeds") || !j["seeds"].is_number_integer() || j["seeds"].get<long long>() < 1 ||
        j["seeds"].get<long long>() > 1000000000)
      throw InputError(bj + ": seeds: missing, or not an integer in [1, 1e9]");
    if (!j.contains("first_seed") || !j["first_seed"].is_number_unsigned())
      throw InputError(bj + ": first_seed: missing, or not an unsigned integer");
    if (!j.contains("shard")) throw InputError(bj + ": not a shard (written without --shard)");
    if (!j["shard"].is_string()) throw InputError(bj + ": shard: not a string K/N");
    const Shard sh = ParseShard(j["shard"].get<std::string>(), bj + ": shard");
    j.erase("shard");
    if (common.is_null()) {
      common = j;
      n_shards = sh.n;
    } else if (j != common || sh.n != n_shards) {
      throw InputError(bj + ": from another batch than " + dirs.front());
    }
    if (shards.count(sh.k)) throw InputError(bj + ": shard " + std::to_string(sh.k) + " given twice");
    std::vector<RunRecord> rows = ParseRunsCsv(ReadTextFile(d + "/runs.csv", "", kMaxTableFileBytes), d + "/runs.csv");
    const auto [begin, end] = sh.Range(common["seeds"].get<int>());
    if (static_cast<int>(rows.size()) != end - begin)
      throw InputError(d + "/runs.csv: shard " + sh.Text() + " has " + std::to_string(rows.size()) + " of its " +
                       std::to_string(end - begin) + " runs (finish it with --resume)");
    shards[sh.k] = std::move(rows);
  }
  if (static_cast<int>(shards.size()) != n_shards)
    throw InputError("merge: " + std::to_string(shards.size()) + " of " + std::to_string(n_shards) + " shards given");
  id->scene_name = common["scene_name"];
  id->scene_sha256 = common["scene_sha256"];
  id->maze_hash = common["maze_hash"];
  id->policy = common["policy"];
  id->tacksim_version = common["tacksim_version"];
  id->first_seed = common["first_seed"];
  id->seeds = common["seeds"];
  std::string runs = RunsCsvHeader();
  BatchAccumulator acc;
  for (const auto& [k, rows] : shards)
    for (const RunRecord& r : rows) {
      runs += RunsCsvRow(r);
      acc.Add(r);
    }
  const BatchStats stats = acc.Stats();
  OutputSet files;
  files.Add(out + "/batch.json", id->ToJson().dump(2) + "\n");
  files.Add(out + "/runs.csv", runs);
  files.Add(out + "/summary.json", BatchSummaryJson(*id, stats).dump(2) + "\n");
  files.Commit();
  return stats;
}

}  // namespace tacksim
