#include "engine/core/module_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include "engine/core/error.h"

namespace tb {
namespace {

std::string ExecutableDir() {
  std::vector<char> buf(4096);
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return "";
  const std::string exe(buf.data(), static_cast<std::size_t>(n));
  const std::size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "" : exe.substr(0, slash);
}

bool FromEnv(const char* env_var) {
  const char* env = std::getenv(env_var);
  return env != nullptr && *env != '\0';
}

}  // namespace

ModuleSymbol FindModuleSymbol(const char* file_name, const char* env_var, const std::string& built_path,
                              const char* symbol, const char* kind) {
  std::vector<std::string> candidates;
  if (FromEnv(env_var)) {
    candidates.push_back(std::getenv(env_var));
  } else {
    const std::string dir = ExecutableDir();
    if (!dir.empty()) candidates.push_back(dir + "/" + file_name);
    if (candidates.empty() || built_path != candidates.front()) candidates.push_back(built_path);
  }
  ModuleSymbol out;
  for (const std::string& path : candidates) {
    out.searched += (out.searched.empty() ? "" : ", ") + path;
    const bool exists = access(path.c_str(), F_OK) == 0;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* e = dlerror();
      // The reason of the first file that is there (missing ones say little).
      if (out.reason.empty() || exists) out.reason = e != nullptr ? e : "dlopen failed";
      if (exists) break;
      continue;
    }
    out.path = path;
    out.address = dlsym(handle, symbol);
    if (out.address == nullptr)
      out.reason = path + " has no " + symbol + " (not a teachbench " + kind + " module)";
    return out;
  }
  return out;
}

std::string ModuleLoadError(const char* kind, const char* file_name, const char* env_var, const ModuleSymbol& m) {
  return std::string("teachbench: cannot load the ") + kind + " module " + file_name + " (searched " + m.searched +
         "): " + m.reason + (FromEnv(env_var) ? "" : std::string(" (") + env_var + "=PATH says where it is)");
}

void* ModuleSymbolOnce(const char* file_name, const char* env_var, const std::string& built_path, const char* symbol,
                       const char* kind) {
  // one entry per symbol name, never removed (modules are never unloaded)
  static std::mutex mutex;
  static std::map<std::string, ModuleSymbol> found;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = found.find(symbol);
  if (it == found.end()) it = found.emplace(symbol, FindModuleSymbol(file_name, env_var, built_path, symbol, kind)).first;
  if (it->second.address == nullptr) throw UserError(ModuleLoadError(kind, file_name, env_var, it->second));
  return it->second.address;
}

}  // namespace tb
