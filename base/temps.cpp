#include "base/temps.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "base/error.h"

namespace tacksim {
namespace {

namespace fs = std::filesystem;

// this process's registered paths, in the order they were made. Never destroyed: a signal may
// come while static destructors run.
struct Registry {
  std::recursive_mutex mu;
  std::vector<std::pair<std::string, TempKind>> paths;
};

// what the next signal sets instead of ending the process (SetStopFlag), or null.
std::atomic<std::atomic<bool>*> g_stop_flag{nullptr};

Registry& Reg() {
  static Registry* r = new Registry;
  return *r;
}

std::string Errno(int e) { return std::strerror(e); }

// removes one path as its kind says; whether it is gone.
bool RemovePath(const std::string& path, TempKind kind) {
  std::error_code ec;
  switch (kind) {
    case TempKind::kFile:
      return ::unlink(path.c_str()) == 0 || errno == ENOENT;
    case TempKind::kTree:
      // a writer on another thread may add a file while the tree goes: try again until it is gone.
      for (int i = 0; i < 5; ++i) {
        fs::remove_all(path, ec);
        if (!fs::exists(fs::symlink_status(path, ec))) return true;
      }
      return false;
    case TempKind::kEmptyDir:
      return ::rmdir(path.c_str()) == 0 || errno == ENOENT;
  }
  return false;
}

// the process id in a temporary's name (`.NAME.tmpPID[EXT]`), or 0 when `entry` is none of
// `target`'s.
long TempPid(const std::string& entry, const std::string& name, const std::string& ext) {
  const std::string prefix = "." + name + ".tmp";
  if (entry.compare(0, prefix.size(), prefix) != 0) return 0;
  size_t i = prefix.size(), digits = 0;
  while (i < entry.size() && std::isdigit(static_cast<unsigned char>(entry[i])) && digits < 10) ++i, ++digits;
  if (digits == 0) return 0;
  const std::string rest = entry.substr(i);
  if (!rest.empty() && rest != ext) return 0;
  return std::stol(entry.substr(prefix.size(), digits));
}

[[noreturn]] void OnSignal(int sig) {
  Registry& r = Reg();
  r.mu.lock();  // held to the end: nothing is made or committed after this
  int removed = 0;
  for (auto it = r.paths.rbegin(); it != r.paths.rend(); ++it) removed += RemovePath(it->first, it->second);
  const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
  std::fprintf(stderr, "tacksim: stopped by %s; %d temporary path%s removed\n", name, removed, removed == 1 ? "" : "s");
  std::fflush(stderr);
  ::_exit(128 + sig);
}

}  // namespace

std::string TempPathFor(const std::string& target) {
  const fs::path p(target);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()) +
                             p.extension().string()))
      .string();
}

int RemoveStaleTemps(const std::string& target) {
  const fs::path p(target);
  const std::string name = p.filename().string(), ext = p.extension().string();
  if (name.empty() || name == "." || name == "..") return 0;
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  std::vector<std::pair<fs::path, long>> stale;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const long pid = TempPid(it->path().filename().string(), name, ext);
    // a process that runs (or that we may not signal) is alive: its temporaries are its own.
    if (pid <= 0 || pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    stale.emplace_back(it->path(), pid);
  }
  int removed = 0;
  for (const auto& [path, pid] : stale) {
    fs::remove_all(path, ec);
    if (ec) continue;
    ++removed;
    std::fprintf(stderr, "tacksim: removed %s, left by process %ld that did not finish\n", path.c_str(), pid);
  }
  return removed;
}

std::string NotARegularFile(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) return "";
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  if (S_ISLNK(st.st_mode)) return "a symbolic link";
  if (S_ISDIR(st.st_mode)) return "a directory";
  return "not a regular file";
}

TempLock::TempLock() { Reg().mu.lock(); }
TempLock::~TempLock() { Reg().mu.unlock(); }

void RegisterTemp(const std::string& path, TempKind kind) {
  TempLock lock;
  Reg().paths.emplace_back(path, kind);
}

void ForgetTemp(const std::string& path) {
  TempLock lock;
  auto& v = Reg().paths;
  for (auto it = v.end(); it != v.begin();) {
    if ((--it)->first == path) {
      v.erase(it);
      return;
    }
  }
}

int CreateTempFile(const std::string& temp, const std::string& target) {
  TempLock lock;
  for (int attempt = 0;; ++attempt) {
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      RegisterTemp(temp, TempKind::kFile);
      return fd;
    }
    const int e = errno;
    // the name carries this process's id: what is there is this process's own leftover.
    if (e == EEXIST && attempt == 0 && ::unlink(temp.c_str()) == 0) continue;
    throw InputError(target + ": cannot write file: " + Errno(e));
  }
}

void CreateTempDir(const std::string& temp, const std::string& target) {
  TempLock lock;
  std::error_code ec;
  for (int attempt = 0;; ++attempt) {
    if (::mkdir(temp.c_str(), 0777) == 0) {
      RegisterTemp(temp, TempKind::kTree);
      return;
    }
    const int e = errno;
    if (e == EEXIST && attempt == 0 && fs::remove_all(temp, ec) > 0) continue;
    throw InputError(target + ": cannot create directory: " + Errno(e));
  }
}

void WriteAll(int fd, const std::string& data, const std::string& target) {
  const char* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, std::min<size_t>(left, size_t{1} << 30));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(target + ": cannot write file: " + Errno(n < 0 ? errno : ENOSPC));
    p += n;
    left -= static_cast<size_t>(n);
  }
}

void CloseChecked(int fd, const std::string& target) {
  if (::close(fd) != 0 && errno != EINTR) throw InputError(target + ": cannot write file: " + Errno(errno));
}

void CommitTempFile(const std::string& temp, const std::string& target) {
  TempLock lock;
  if (const std::string what = NotARegularFile(target); !what.empty()) {
    DiscardTemp(temp);
    throw InputError(target + ": is " + what + ", not a regular file; tacksim replaces only regular files");
  }
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int e = errno;
    DiscardTemp(temp);
    throw InputError(target + ": cannot write file: " + Errno(e));
  }
  ForgetTemp(temp);
}

void DiscardTemp(const std::string& temp) {
  TempLock lock;
  RemovePath(temp, TempKind::kTree);
  ForgetTemp(temp);
}

void RemoveTempsOnSignal() {
  std::signal(SIGXFSZ, SIG_IGN);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  // every thread made after this inherits the mask; this one takes the signals.
  std::thread([set] {
    int sig = 0;
    for (;;) {
      while (sigwait(&set, &sig) != 0) {
      }
      // a command that stops itself is told once; the next signal ends the process.
      std::atomic<bool>* flag = g_stop_flag.exchange(nullptr);
      if (!flag) break;
      flag->store(true);
    }
    OnSignal(sig);
  }).detach();
}

void SetStopFlag(std::atomic<bool>* flag) { g_stop_flag.store(flag); }

}  // namespace tacksim
