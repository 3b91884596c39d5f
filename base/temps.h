#pragma once
// temporary outputs. Every output is written under a temporary name beside its target,
// `DIR/.NAME.tmpPID` (and NAME's extension again, so that a video writer picks its container),
// and renamed into place only when whole. This process's temporaries (and the lock files and
// directories it made for its outputs) are kept in one registry, so that SIGINT and SIGTERM
// remove them before the process ends; a temporary that an earlier process left when it was
// killed outright (kill -9) is recognised by its name and its dead process, and removed by the
// next run that writes the same target.
//
// The registry is the one mutable global of the project: signals are the process's, not a run's.

#include <atomic>
#include <string>

namespace tacksim {

/// `DIR/.NAME.tmpPID[.EXT]` for `target` `DIR/NAME[.EXT]`, PID this process's.
std::string TempPathFor(const std::string& target);

/// Removes the temporaries of `target` (`.NAME.tmpPID…`, files or trees) whose process PID is no
/// longer running, saying so on stderr ("tacksim: removed …, left by process PID that did not
/// finish"); returns how many.
int RemoveStaleTemps(const std::string& target);

/// What `path` is when it exists and is not a regular file ("a character device", "a FIFO",
/// "a socket", "a symbolic link", "a directory", …); "" when it is a regular file or nothing.
std::string NotARegularFile(const std::string& path);

/// Creates the temporary file `temp` for `target` (never an existing name, never through a
/// symlink), registered; returns its descriptor. InputError "TARGET: cannot write file: WHY".
int CreateTempFile(const std::string& temp, const std::string& target);

/// Creates the temporary directory `temp` for `target`, registered as a tree; InputError
/// "TARGET: cannot create directory: WHY".
void CreateTempDir(const std::string& temp, const std::string& target);

/// Writes all of `data` to `fd`; InputError "TARGET: cannot write file: WHY" (errno's text, so
/// a full disk says "No space left on device").
void WriteAll(int fd, const std::string& data, const std::string& target);

/// Closes `fd`; InputError as WriteAll when the close reports an error.
void CloseChecked(int fd, const std::string& target);

/// What a signal removes, and how.
enum class TempKind {
  kFile,      ///< unlinked
  kTree,      ///< a directory, removed with everything in it
  kEmptyDir,  ///< a directory this process made, removed only when empty
};

/// The registry's lock, held while a path is made and registered (so that a signal sees either
/// nothing or a registered path, never one it does not know) or while a commit of several steps
/// runs. Recursive: the functions below take it too.
class TempLock {
 public:
  TempLock();
  ~TempLock();
  TempLock(const TempLock&) = delete;
  TempLock& operator=(const TempLock&) = delete;
};

/// Registers a path this process made, for a signal to remove.
void RegisterTemp(const std::string& path, TempKind kind);

/// Forgets a registered path (it was committed, or removed by its owner).
void ForgetTemp(const std::string& path);

/// Renames `temp` onto `target` and forgets `temp`, under the registry's lock: a signal sees the
/// temporary or the target, never both nor neither. `target` must not be anything but a regular
/// file (NotARegularFile); InputError "TARGET: …" otherwise or when the rename fails.
void CommitTempFile(const std::string& temp, const std::string& target);

/// Removes a registered temporary (a file or a tree) and forgets it; never throws.
void DiscardTemp(const std::string& temp);

/// For main, before any thread starts: SIGINT, SIGTERM and SIGHUP then remove every registered
/// path (in reverse order of registration), say so in one line on stderr, and end the process
/// with 128 + the signal (130, 143, 129). SIGXFSZ is ignored, so that a file-size limit is an
/// error of the write ("File too large") rather than the end of the process. Children spawned
/// later must unblock the signals (posix_spawnattr_setsigmask with an empty set).
void RemoveTempsOnSignal();

/// For a command that ends its own work on a signal (tacksim serve, which writes its session's
/// files): once set, the first SIGINT, SIGTERM or SIGHUP sets `*flag` instead of ending the
/// process; another signal after it ends the process as above. Null: every signal ends it.
void SetStopFlag(std::atomic<bool>* flag);

}  // namespace tacksim
