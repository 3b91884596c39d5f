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

/// What makes `path` no place for outputs (empty, the root directory, a device, a FIFO or a
/// socket, also behind a symlink), or "".
std::string OutputPathProblem(const std::string& path);
/// InputError "--out: " + OutputPathProblem(path) when there is one.
void RequireOutputPath(const std::string& path);

/// What makes `name` (read from a file: a campaign's run name) no single folder or file name, or
/// "": empty, "." or "..", a '/' or '\\', a control character, over `max_length` bytes.
std::string NameProblem(const std::string& name, size_t max_length);

/// Files written all-or-nothing: each goes to a temporary name first (base/temps.h), and only
/// when all are written are they renamed into place. A target that exists and is not a regular
/// file (a device, a FIFO, a socket, a symlink, a directory) is refused before anything is
/// written: tacksim replaces only regular files. On failure, whatever was created (temporary
/// files, directories) is removed and InputError names the path and, for a failed write, the
/// system's reason ("No space left on device").
class OutputSet {
 public:
  void Add(std::string path, std::string content) { files_.emplace_back(std::move(path), std::move(content)); }
  void Commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

/// One file, all-or-nothing (an OutputSet of one).
void WriteFileAtomically(const std::string& path, const std::string& content);

/// A file written inside a directory this process is building (a StagedDir's path()), which
/// the directory's commit makes visible: created new (never through a symlink), errors named
/// as OutputSet's.
void WriteNewFile(const std::string& path, const std::string& content);

/// The name of the lock file that marks an output directory as taken.
inline constexpr const char* kLockFileName = ".tacksim.lock";

/// An output directory held by this process for its run: made when missing, and taken under a
/// lock (flock on DIR/.tacksim.lock, which holds the taker's process id) so that a second
/// tacksim writing into it is refused at once: InputError "DIR: in use by another tacksim run
/// (process N); …". Released when destroyed: the lock file removed, and the directories it made
/// too when nothing was written into them. A path that exists and is not a directory is refused.
class OutputDir {
 public:
  explicit OutputDir(std::string dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
  int fd_ = -1;
  std::vector<std::string> made_;  // the directories made, outermost first
};

/// A new directory built under a temporary name beside its target (`.NAME.tmpPID`) and renamed
/// onto it by Commit(); destroyed uncommitted, the temporary tree is removed. The target is
/// reserved at once (made empty, with its lock file), so that a second writer is refused before
/// either has worked: "TARGET: in use by another tacksim run (process N)"; a target that exists
/// otherwise is refused: InputError "TARGET: exists; " + `exists_hint`. A reservation that a
/// killed run left (the lock file alone, its process gone) is taken over, and said so.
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
  void Release();
  std::string target_, temp_;
  int lock_fd_ = -1;
};

}  // namespace tacksim
