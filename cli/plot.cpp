#include "cli/plot.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "base/error.h"
#include "base/files.h"
#include "base/temps.h"
#include "sim/scene_io.h"

namespace tacksim {
namespace {

// the plot script: $TACKSIM_PLOT, else the installed copy beside the executable
// (PREFIX/bin/tacksim → PREFIX/share/tacksim/tacksim_plot.py), else the source tree's.
std::string PlotScript() {
  if (const char* env = std::getenv("TACKSIM_PLOT"); env && *env) return env;
  if (const std::string bin = ExecutableDir(); !bin.empty()) {
    const std::filesystem::path installed = std::filesystem::path(bin).parent_path() / "share" / "tacksim" / "tacksim_plot.py";
    std::error_code ec;
    if (std::filesystem::is_regular_file(installed, ec)) return installed.string();
  }
  return std::string(TACKSIM_SOURCE_DIR) + "/tools/tacksim_plot.py";
}

}  // namespace

void RunPlot(const std::vector<std::string>& args) {
  // the script's temporary picture of an earlier run that was killed goes first.
  for (size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--out") RemoveStaleTemps(args[i + 1]);
  // spawned with an argument vector, no shell: any path or label (quotes, spaces) goes through as is.
  std::vector<std::string> words = {"/usr/bin/python3", PlotScript()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  // its stderr comes back through a pipe: a refusal of bad input (exit 2) is our bad input too.
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw std::runtime_error("plotting: cannot make a pipe: " + std::string(std::strerror(errno)));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  // the child takes SIGINT and SIGTERM as usual (this process blocks them for its signal thread).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fd[1]);
  std::string err;
  char buf[4096];
  for (ssize_t n; (n = read(pipe_fd[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    err.append(buf, static_cast<size_t>(n));
  }
  close(pipe_fd[0]);
  if (rc != 0) throw std::runtime_error("plotting: cannot start /usr/bin/python3: " + std::string(std::strerror(rc)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string kind = args.empty() ? std::string() : args[0];
  while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
  const std::string last = err.substr(err.rfind('\n') + 1);  // npos + 1 is 0: the whole text
  if (WIFEXITED(status) && WEXITSTATUS(status) == 2) throw InputError("plot " + kind + ": " + last);
  if (!err.empty() && WIFEXITED(status) && WEXITSTATUS(status) == 0) std::fprintf(stderr, "%s\n", err.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("plotting failed: tacksim_plot.py " + kind +
                             (WIFEXITED(status) ? " exited " + std::to_string(WEXITSTATUS(status)) : " was killed") +
                             (last.empty() ? std::string() : ": " + last));
}

std::string WriteTempBeside(const std::string& target, const std::string& suffix, const std::string& text) {
  const std::string path = TempPathFor(target + suffix);
  RemoveStaleTemps(target + suffix);
  const int fd = CreateTempFile(path, target);
  try {
    WriteAll(fd, text, target);
    CloseChecked(fd, target);
  } catch (...) {
    ::close(fd);
    DiscardTemp(path);
    throw;
  }
  return path;
}

void RunPlotOnPool(const Scene& scene, std::vector<std::string> args, const std::string& out_png) {
  // the script draws the pool from the resolved scene as JSON, in a temporary file beside the picture.
  const std::string json = WriteTempBeside(out_png, ".scene.json", SceneToJson(scene));
  args.insert(args.end(), {"--scene-json", json, "--out", out_png});
  try {
    RunPlot(args);
  } catch (...) {
    DiscardTemp(json);
    throw;
  }
  DiscardTemp(json);
}

void DrawComparison(const std::string& dir, const std::string& sim_trajectory, const Scene* scene) {
  RunPlot({"error", dir + "/error.csv", "--out", dir + "/error.png"});
  if (scene) {
    RunPlotOnPool(*scene,
                  {"trajectories", sim_trajectory, dir + "/real_aligned.csv", "--labels", "sim", "real", "--title",
                   "real against sim"},
                  dir + "/overlay.png");
  }
}

void PlotBeside(const char* kind, const std::string& data) {
  const std::string png = std::filesystem::path(data).replace_extension(".png").string();
  RunPlot({kind, data, "--out", png});
  std::printf("%s\n", png.c_str());
}

}  // namespace tacksim
