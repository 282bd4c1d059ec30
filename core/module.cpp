#include "core/module.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "core/error.hpp"

namespace cfplan {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> searchDirectories() {
  std::vector<fs::path> dirs;
  // Set, it is the one place (a user moving the modules says where they are).
  if (const char* env = std::getenv("CFPLAN_MODULE_DIR"); env != nullptr && *env != '\0') return {fs::path(env)};
  // The executable, or the Python module, that this code was linked into.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&moduleSymbol), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    const fs::path here = fs::weakly_canonical(fs::path(info.dli_fname), ec).parent_path();
    if (!here.empty()) {
      dirs.push_back(here);
      dirs.push_back(here.parent_path() / "lib" / "cfplan");
    }
  }
#ifdef CFPLAN_MODULE_BUILD_DIR
  dirs.emplace_back(CFPLAN_MODULE_BUILD_DIR);
#endif
  std::vector<fs::path> unique;
  for (const fs::path& d : dirs) {
    if (std::find(unique.begin(), unique.end(), d) == unique.end()) unique.push_back(d);
  }
  return unique;
}

void* openModule(const std::string& module) {
  const std::string file = "libcfplan_" + module + ".so";
  std::string tried;
  for (const fs::path& dir : searchDirectories()) {
    const fs::path path = dir / file;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += "\n  " + path.string() + ": not there";
      continue;
    }
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) return handle;
    const char* why = dlerror();
    tried += "\n  " + path.string() + ": " + (why != nullptr ? why : "cannot be loaded");
  }
  throw Error(ExitCode::kInvalidInput, "cannot load " + file + ", which cfplan needs here (the installation is incomplete; set "
                                       "CFPLAN_MODULE_DIR to the folder that holds it). Tried:" + tried);
}

}  // namespace

void* moduleSymbol(const std::string& module, const char* symbol) {
  static std::mutex mutex;
  static std::map<std::string, void*> handles;  // never closed: their code may be running
  std::lock_guard<std::mutex> lock(mutex);
  void*& handle = handles[module];
  if (handle == nullptr) handle = openModule(module);
  void* address = dlsym(handle, symbol);
  if (address == nullptr) throw LogicError("libcfplan_" + module + ".so has no " + symbol + " (it is from another cfplan build)");
  return address;
}

}  // namespace cfplan
