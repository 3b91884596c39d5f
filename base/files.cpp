#include "base/files.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "base/error.h"

namespace tacksim {

namespace fs = std::filesystem;

namespace {
std::string TempSuffix() { return ".tmp" + std::to_string(::getpid()); }
}  // namespace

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

void OutputSet::Commit() {
  for (const auto& f : files_) RequireOutputPath(f.first);
  std::vector<fs::path> created_dirs, temps;
  const auto cleanup = [&] {
    std::error_code ec;
    for (const fs::path& t : temps) fs::remove(t, ec);
    for (auto it = created_dirs.rbegin(); it != created_dirs.rend(); ++it) fs::remove(*it, ec);
  };
  const std::string suffix = TempSuffix();
  for (const auto& [path, content] : files_) {
    const fs::path target(path);
    const fs::path dir = target.parent_path();
    std::error_code ec;
    if (!dir.empty() && !fs::exists(dir, ec)) {
      // remember every level we make, so that a failure can take them away again.
      std::vector<fs::path> missing;
      for (fs::path d = dir; !d.empty() && !fs::exists(d, ec); d = d.parent_path()) missing.push_back(d);
      if (!fs::create_directories(dir, ec) && ec) {
        cleanup();
        throw InputError(dir.string() + ": cannot create directory: " + ec.message());
      }
      created_dirs.insert(created_dirs.end(), missing.rbegin(), missing.rend());
    }
    const fs::path temp = target.string() + suffix;
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (out) temps.push_back(temp);
    out << content;
    out.close();
    if (!out) {
      cleanup();
      throw InputError(target.string() + ": cannot write file");
    }
  }
  for (const auto& [path, content] : files_) {
    std::error_code ec;
    fs::rename(path + suffix, path, ec);
    if (ec) {
      cleanup();
      throw InputError(path + ": cannot write file: " + ec.message());
    }
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  OutputSet o;
  o.Add(path, content);
  o.Commit();
}

std::string OutputPathProblem(const std::string& path) {
  if (path.empty()) return "an empty path; name a new file or directory";
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (!ec && p == p.root_path()) return path + " is the root directory; name a new directory";
  return "";
}

void RequireOutputPath(const std::string& path) {
  if (const std::string problem = OutputPathProblem(path); !problem.empty()) throw InputError("--out: " + problem);
}

StagedDir::StagedDir(std::string target, const std::string& exists_hint) : target_(std::move(target)) {
  RequireOutputPath(target_);
  std::error_code ec;
  if (fs::exists(target_, ec)) throw InputError(target_ + ": exists; " + exists_hint);
  const fs::path p(target_);
  temp_ = (p.parent_path() / ("." + p.filename().string() + TempSuffix())).string();
  fs::remove_all(temp_, ec);
  if (!fs::create_directories(temp_, ec) || ec) {
    temp_.clear();
    throw InputError(target_ + ": cannot create directory: " + ec.message());
  }
}

StagedDir::~StagedDir() {
  std::error_code ec;
  if (!temp_.empty()) fs::remove_all(temp_, ec);
}

void StagedDir::Commit() {
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw std::runtime_error(target_ + ": cannot write directory: " + ec.message());
  temp_.clear();
}

}  // namespace tacksim
