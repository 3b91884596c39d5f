#pragma once
// files in and out. Every output is written all-or-nothing: to a temporary name first, renamed
// into place only when everything is written, so that a failure never leaves a partial file.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace tacksim {

/// Size limits of what tacksim reads (hostile input: a scene naming /dev/zero or a 50 MB file
/// of keys must be refused, not read until memory runs out).
inline constexpr size_t kMaxSceneFileBytes = 1 << 20;    ///< a scene, boat or transform YAML: 1 MiB
inline constexpr size_t kMaxTableFileBytes = 64 << 20;   ///< a Q-table, runs.csv, a manifest: 64 MiB
inline constexpr size_t kMaxLogFileBytes = 128 << 20;    ///< a motion-capture log or trajectory: 128 MiB (about 2 GB to compare)

/// The bytes of a text file: a regular file (not a device, FIFO or directory, also behind a
/// symlink) of at most `max_bytes`. InputError "PATH: cannot read file 'PATH'" when it cannot be
/// read, "... is not a regular file" or "... is N bytes; the limit is M" otherwise; with a
/// `referrer` (where the path was named, e.g. "x.yaml:3:10: extends"), that stands first.
std::string ReadTextFile(const std::string& path, const std::string& referrer = "",
                         size_t max_bytes = kMaxLogFileBytes);

/// The directory of the running executable (from /proc/self/exe), or "" when it cannot be told:
/// where an installed tacksim looks for its plot script and render module.
std::string ExecutableDir();

/// What makes `path` no place for outputs (empty, or the root directory), or "".
std::string OutputPathProblem(const std::string& path);
/// InputError "--out: " + OutputPathProblem(path) when there is one.
void RequireOutputPath(const std::string& path);

/// Files written all-or-nothing: each goes to a temporary name first, and only when all are
/// written are they renamed into place. On failure, whatever was created (temporary files,
/// directories) is removed and InputError names the path.
class OutputSet {
 public:
  void Add(std::string path, std::string content) { files_.emplace_back(std::move(path), std::move(content)); }
  void Commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

/// One file, all-or-nothing (an OutputSet of one).
void WriteFileAtomically(const std::string& path, const std::string& content);

/// A new directory built under a temporary name beside its target (`.NAME.tmpPID`) and renamed
/// onto it by Commit(); destroyed uncommitted, the temporary tree is removed. A target that
/// exists is refused: InputError "TARGET: exists; " + `exists_hint`.
class StagedDir {
 public:
  StagedDir(std::string target, const std::string& exists_hint);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  /// Where to write until Commit().
  const std::string& path() const { return temp_; }
  const std::string& target() const { return target_; }
  void Commit();

 private:
  std::string target_, temp_;
};

}  // namespace tacksim
