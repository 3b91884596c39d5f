// finding and loading libtacksim_render.so (render/module.h). Linked into the executable; it
// depends on nothing but the dynamic loader.

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "base/files.h"
#include "render/module.h"

namespace tacksim::render {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("TACKSIM_RENDER_MODULE"); env && *env) {
    out.emplace_back(env);
    return out;
  }
  if (const std::string bin = ExecutableDir(); !bin.empty()) {
    out.push_back((fs::path(bin) / "libtacksim_render.so").string());
    out.push_back((fs::path(bin).parent_path() / "lib" / "libtacksim_render.so").string());
  }
#ifdef TACKSIM_RENDER_MODULE_BUILD_PATH
  out.emplace_back(TACKSIM_RENDER_MODULE_BUILD_PATH);
#endif
  return out;
}

const Module* Load(std::string* why) {
  for (const std::string& path : Candidates()) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      *why += "\n  " + path + ": no such file";
      continue;
    }
    // kept loaded for the life of the process (OSMesa keeps state of its own).
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      *why += "\n  " + path + ": " + dlerror();
      continue;
    }
    using Entry = const Module* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(h, "tacksim_render_module"));
    const Module* m = entry ? entry() : nullptr;
    if (m && m->abi == kModuleAbi) return m;
    *why += "\n  " + path + ": not a tacksim render module of this version";
  }
  return nullptr;
}

}  // namespace

const Module& LoadModule() {
  static std::once_flag once;
  static const Module* module = nullptr;
  static std::string why;
  std::call_once(once, [] { module = Load(&why); });
  if (!module) throw std::runtime_error("pictures need libtacksim_render.so, not found or not loadable:" + why);
  return *module;
}

}  // namespace tacksim::render
