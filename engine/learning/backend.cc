// Finding and loading the libtorch module libtb_learning_torch.so on first use, so
// that libtorch's static initialisers (~0.6 s) run only in processes that use a
// network. Looked up, in order: $TB_LEARNING_TORCH_MODULE (a path; when set, the
// only place tried), next to the executable (/proc/self/exe, an installed layout),
// and where the build tree made it (TB_LEARNING_TORCH_MODULE, compiled in).
#include "engine/learning/backend.h"

#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/learning/torch_backend.h"

#ifdef TB_LEARNING_TORCH_MODULE
#include <dlfcn.h>
#include <unistd.h>
#endif

namespace tb {

const char* NoTorchMessage() {
  return "tb_learning: built without libtorch (TB_WITH_TORCH=OFF); install libtorch-dev "
         "(scripts/setup.sh) and configure with -DTB_WITH_TORCH=ON";
}

#ifdef TB_LEARNING_TORCH_MODULE

namespace {

constexpr const char* kModuleName = "libtb_learning_torch.so";

std::string ExecutableDir() {
  std::vector<char> buf(4096);
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return "";
  const std::string exe(buf.data(), static_cast<std::size_t>(n));
  const std::size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "" : exe.substr(0, slash);
}

std::vector<std::string> Candidates() {
  const char* env = std::getenv("TB_LEARNING_TORCH_MODULE");
  if (env != nullptr && *env != '\0') return {env};
  std::vector<std::string> out;
  const std::string dir = ExecutableDir();
  if (!dir.empty()) out.push_back(dir + "/" + kModuleName);
  const std::string built = TB_LEARNING_TORCH_MODULE;
  if (out.empty() || built != out.front()) out.push_back(built);
  return out;
}

struct Loaded {
  const TorchBackend* backend = nullptr;
  std::string error;  // the UserError message when backend is null
};

// The first candidate that loads; a file that is there but fails stops the search
// (its reason is the one worth reporting).
Loaded Load() {
  const std::vector<std::string> candidates = Candidates();
  std::string searched, reason;
  for (const std::string& path : candidates) {
    searched += (searched.empty() ? "" : ", ") + path;
    const bool exists = access(path.c_str(), F_OK) == 0;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* e = dlerror();
      // The reason of the first file that is there (missing ones say little).
      if (reason.empty() || exists) reason = e != nullptr ? e : "dlopen failed";
      if (exists) break;
      continue;
    }
    auto factory = reinterpret_cast<TorchBackendFactory>(dlsym(handle, kTorchBackendFactoryName));
    if (factory == nullptr) {
      reason = path + " has no " + kTorchBackendFactoryName + " (not a teachbench learning module)";
      break;
    }
    if (const TorchBackend* backend = factory(kTorchBackendAbi)) return Loaded{backend, ""};
    reason = path + " was built from other teachbench sources (interface version mismatch); rebuild it";
    break;
  }
  const char* env = std::getenv("TB_LEARNING_TORCH_MODULE");
  const bool from_env = env != nullptr && *env != '\0';
  return Loaded{nullptr, std::string("teachbench: cannot load the learning module ") + kModuleName + " (searched " +
                             searched + "): " + reason +
                             (from_env ? "" : " (TB_LEARNING_TORCH_MODULE=PATH says where it is)")};
}

}  // namespace

bool TorchAvailable() { return true; }

const TorchBackend& Torch() {
  // Never unloaded: implementations made by the module live in objects until exit.
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = Load(); });
  if (loaded.backend == nullptr) throw UserError(loaded.error);
  return *loaded.backend;
}

void UseOneTorchThread() { Torch().useOneTorchThread(); }

#else  // TB_WITH_TORCH=OFF: every network constructor and model file throws.

bool TorchAvailable() { return false; }

const TorchBackend& Torch() { throw UserError(NoTorchMessage()); }

void UseOneTorchThread() {}

#endif

}  // namespace tb
