#include "base/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "base/error.h"
#include "base/temps.h"

namespace tacksim {

namespace fs = std::filesystem;

std::string ExecutableDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string ReadTextFile(const std::string& path, const std::string& referrer, size_t max_bytes) {
  const std::string who = (referrer.empty() ? path : referrer) + ": ";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(who + "cannot read file '" + path + "'");
  if (!fs::is_regular_file(st)) throw InputError(who + "'" + path + "' is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw InputError(who + "'" + path + "' is " + std::to_string(size) + " bytes; the limit is " + std::to_string(max_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(who + "cannot read file '" + path + "'");
  // read at most one byte past the limit: a file that grows while it is read is refused too.
  std::string text(std::min<std::uintmax_t>(ec ? max_bytes : size, max_bytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  while (in && text.size() <= max_bytes) {
    char buf[65536];
    in.read(buf, sizeof buf);
    text.append(buf, static_cast<size_t>(in.gcount()));
  }
  if (text.size() > max_bytes) throw InputError(who + "'" + path + "' is over the limit of " + std::to_string(max_bytes) + " bytes");
  return text;
}

namespace {

// the directories missing on the way to `dir`, outermost first.
std::vector<fs::path> MissingDirs(const fs::path& dir) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path d = dir; !d.empty() && !fs::exists(fs::symlink_status(d, ec)); d = d.parent_path()) missing.push_back(d);
  std::reverse(missing.begin(), missing.end());
  return missing;
}

// makes the missing directories on the way to `dir`, each registered for a signal to remove
// while empty; appends them to `made`. InputError naming `dir` when one cannot be made.
void MakeDirs(const fs::path& dir, std::vector<std::string>* made) {
  for (const fs::path& d : MissingDirs(dir)) {
    TempLock lock;
    if (::mkdir(d.c_str(), 0777) != 0 && errno != EEXIST)
      throw InputError(dir.string() + ": cannot create directory: " + std::strerror(errno));
    RegisterTemp(d.string(), TempKind::kEmptyDir);
    made->push_back(d.string());
  }
}

// removes the directories of `made` that are still empty, innermost first, and forgets them.
void RemoveMadeDirs(std::vector<std::string>* made) {
  for (auto it = made->rbegin(); it != made->rend(); ++it) {
    ::rmdir(it->c_str());
    ForgetTemp(*it);
  }
  made->clear();
}

// the directories of `made` now hold outputs: a signal leaves them.
void KeepMadeDirs(std::vector<std::string>* made) {
  for (const std::string& d : *made) ForgetTemp(d);
  made->clear();
}

std::string RefusedTarget(const std::string& path, const std::string& what) {
  return path + ": is " + what + ", not a regular file; tacksim replaces only regular files";
}

// takes DIR/.tacksim.lock: its descriptor (the lock file registered), or -1 with `*holder` the
// process id the lock file names.
int TakeLock(const std::string& dir, long* holder) {
  const std::string path = dir + "/" + kLockFileName;
  for (;;) {
    TempLock registry;
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) throw InputError(dir + ": cannot take the directory: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      *holder = n > 0 ? std::strtol(buf, nullptr, 10) : 0;
      ::close(fd);
      return -1;
    }
    // the holder before may have removed the file between our open and our lock: take the file
    // that is there now.
    struct stat a, b;
    if (::fstat(fd, &a) != 0 || ::lstat(path.c_str(), &b) != 0 || a.st_ino != b.st_ino || a.st_dev != b.st_dev) {
      ::close(fd);
      continue;
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      const int e = errno;
      ::unlink(path.c_str());
      ::close(fd);
      throw InputError(dir + ": cannot take the directory: " + std::strerror(e));
    }
    RegisterTemp(path, TempKind::kFile);
    return fd;
  }
}

void ReleaseLock(const std::string& dir, int* fd) {
  if (*fd < 0) return;
  const std::string path = dir + "/" + kLockFileName;
  TempLock registry;
  ::unlink(path.c_str());  // while it is held: a waiting taker then finds the file gone and makes a new one
  ::close(*fd);
  ForgetTemp(path);
  *fd = -1;
}

std::string InUse(const std::string& dir, long holder) {
  return dir + ": in use by another tacksim run" + (holder > 0 ? " (process " + std::to_string(holder) + ")" : "") +
         "; wait for it to finish, or choose another --out";
}

}  // namespace

void OutputSet::Commit() {
  // every target checked before anything is written.
  for (const auto& f : files_) {
    RequireOutputPath(f.first);
    if (const std::string what = NotARegularFile(f.first); !what.empty()) throw InputError(RefusedTarget(f.first, what));
    RemoveStaleTemps(f.first);
  }
  std::vector<std::string> made, temps;
  const auto cleanup = [&] {
    for (const std::string& t : temps) DiscardTemp(t);
    RemoveMadeDirs(&made);
  };
  try {
    for (const auto& [path, content] : files_) {
      const fs::path dir = fs::path(path).parent_path();
      if (!dir.empty()) MakeDirs(dir, &made);
      const std::string temp = TempPathFor(path);
      const int fd = CreateTempFile(temp, path);
      temps.push_back(temp);
      try {
        WriteAll(fd, content, path);
      } catch (...) {
        ::close(fd);
        throw;
      }
      CloseChecked(fd, path);
    }
    // the renames under the registry's lock: a signal sees all the temporaries or all the files.
    TempLock lock;
    for (size_t i = 0; i < files_.size(); ++i) {
      CommitTempFile(temps[i], files_[i].first);
      temps[i].clear();
    }
  } catch (...) {
    temps.erase(std::remove(temps.begin(), temps.end(), std::string()), temps.end());
    cleanup();
    throw;
  }
  KeepMadeDirs(&made);
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  OutputSet o;
  o.Add(path, content);
  o.Commit();
}

void WriteNewFile(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) throw InputError(path + ": cannot write file: " + std::strerror(errno));
  try {
    WriteAll(fd, content, path);
  } catch (...) {
    ::close(fd);
    ::unlink(path.c_str());
    throw;
  }
  CloseChecked(fd, path);
}

OutputDir::OutputDir(std::string dir) : dir_(std::move(dir)) {
  RequireOutputPath(dir_);
  struct stat st;
  if (::stat(dir_.c_str(), &st) == 0 && !S_ISDIR(st.st_mode)) {
    const std::string what = NotARegularFile(dir_);
    throw InputError(dir_ + ": is " + (what.empty() ? "a file" : what) + ", not a directory; name a directory for --out");
  }
  MakeDirs(dir_, &made_);
  long holder = 0;
  try {
    fd_ = TakeLock(dir_, &holder);
  } catch (...) {
    RemoveMadeDirs(&made_);
    throw;
  }
  if (fd_ < 0) {
    RemoveMadeDirs(&made_);
    throw InputError(InUse(dir_, holder));
  }
}

OutputDir::~OutputDir() {
  ReleaseLock(dir_, &fd_);
  RemoveMadeDirs(&made_);  // only those still empty go
}

std::string OutputPathProblem(const std::string& path) {
  if (path.empty()) return "an empty path; name a new file or directory";
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (!ec && p == p.root_path()) return path + " is the root directory; name a new directory";
  // a device, a FIFO or a socket is never an output, as a file or as a directory (as root,
  // --out /dev/null would have replaced /dev/null); a symlink to one neither.
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
    const std::string what = S_ISCHR(st.st_mode)    ? "a character device"
                             : S_ISBLK(st.st_mode)  ? "a block device"
                             : S_ISFIFO(st.st_mode) ? "a FIFO"
                             : S_ISSOCK(st.st_mode) ? "a socket"
                                                    : "not a file";
    return path + ": is " + what + "; tacksim writes only regular files and directories";
  }
  return "";
}

std::string NameProblem(const std::string& name, size_t max_length) {
  const std::string rule = "must be one folder name (no '/', not . or .., no control characters, at most " +
                           std::to_string(max_length) + " characters)";
  if (name.empty()) return rule + "; it is empty";
  if (name == "." || name == "..") return rule + "; it is " + name;
  if (name.size() > max_length) return rule + "; it has " + std::to_string(name.size());
  for (const char c : name) {
    if (c == '/' || c == '\\') return rule + "; it holds a '" + std::string(1, c) + "'";
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) return rule + "; it holds a control character";
  }
  return "";
}

void RequireOutputPath(const std::string& path) {
  const std::string problem = OutputPathProblem(path);
  if (problem.empty()) return;
  // a problem of the path's own names it; an empty or root path is named by the flag.
  throw InputError(problem.rfind(path + ": ", 0) == 0 && !path.empty() ? problem : "--out: " + problem);
}

StagedDir::StagedDir(std::string target, const std::string& exists_hint) : target_(std::move(target)) {
  RequireOutputPath(target_);
  RemoveStaleTemps(target_);
  const fs::path parent = fs::path(target_).parent_path();
  std::vector<std::string> made;
  if (!parent.empty()) MakeDirs(parent, &made);
  // the reservation: the target made empty now, with its lock inside.
  bool reserved = false;
  {
    TempLock registry;
    if (::mkdir(target_.c_str(), 0777) == 0) {
      RegisterTemp(target_, TempKind::kEmptyDir);
      reserved = true;
    } else if (errno != EEXIST) {
      const int e = errno;
      RemoveMadeDirs(&made);
      throw InputError(target_ + ": cannot create directory: " + std::strerror(e));
    }
  }
  if (!reserved) {
    // what is there: a reservation (the lock file alone), live or left by a killed run, or anything else.
    std::error_code ec;
    bool lock_alone = fs::is_directory(fs::symlink_status(target_, ec));
    int entries = 0;
    for (fs::directory_iterator it(target_, ec), end; lock_alone && !ec && it != end; it.increment(ec))
      lock_alone = ++entries == 1 && it->path().filename() == kLockFileName;
    if (!lock_alone || ec) {
      RemoveMadeDirs(&made);
      throw InputError(target_ + ": exists; " + exists_hint);
    }
    long holder = 0;
    lock_fd_ = TakeLock(target_, &holder);
    if (lock_fd_ < 0) {
      RemoveMadeDirs(&made);
      throw InputError(InUse(target_, holder));
    }
    RegisterTemp(target_, TempKind::kEmptyDir);
    std::fprintf(stderr, "tacksim: took over %s, reserved by a run that did not finish\n", target_.c_str());
  } else {
    long holder = 0;
    try {
      lock_fd_ = TakeLock(target_, &holder);
    } catch (...) {
      ::rmdir(target_.c_str());
      ForgetTemp(target_);
      RemoveMadeDirs(&made);
      throw;
    }
  }
  KeepMadeDirs(&made);  // the parents hold the reservation now
  temp_ = TempPathFor(target_);
  try {
    CreateTempDir(temp_, target_);
  } catch (...) {
    temp_.clear();
    Release();
    throw;
  }
}

void StagedDir::Release() {
  ReleaseLock(target_, &lock_fd_);
  ::rmdir(target_.c_str());
  ForgetTemp(target_);
}

StagedDir::~StagedDir() {
  if (!temp_.empty()) DiscardTemp(temp_);
  if (lock_fd_ >= 0) Release();
}

void StagedDir::Commit() {
  TempLock registry;
  // the built tree and the reservation change places in one step; the reservation, now under the
  // temporary name, goes.
  if (::renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    const std::string moved_lock = temp_ + "/" + kLockFileName;
    ::unlink(moved_lock.c_str());
    ::close(lock_fd_);
    lock_fd_ = -1;
    ::rmdir(temp_.c_str());
    ForgetTemp(target_ + "/" + kLockFileName);
    ForgetTemp(target_);
  } else {
    // a file system without the exchange: the reservation goes, then the tree takes its name.
    Release();
    if (::rename(temp_.c_str(), target_.c_str()) != 0)
      throw std::runtime_error(target_ + ": cannot write directory: " + std::strerror(errno));
  }
  ForgetTemp(temp_);
  temp_.clear();
}

}  // namespace tacksim
