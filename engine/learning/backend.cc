// Finding and loading the libtorch module libtb_learning_torch.so on first use, so
// that libtorch's static initialisers (~0.6 s) run only in processes that use a
// network. Looked up, in order: $TB_LEARNING_TORCH_MODULE (a path; when set, the
// only place tried), next to the executable (/proc/self/exe, an installed layout),
// and where the build tree made it (TB_LEARNING_TORCH_MODULE, compiled in).
#include "engine/learning/backend.h"

#include <mutex>
#include <string>

#include "engine/core/error.h"
#include "engine/core/module_loader.h"
#include "engine/learning/torch_backend.h"

namespace tb {

const char* NoTorchMessage() {
  return "tb_learning: built without libtorch (TB_WITH_TORCH=OFF); install libtorch-dev "
         "(scripts/setup.sh) and configure with -DTB_WITH_TORCH=ON";
}

#ifdef TB_LEARNING_TORCH_MODULE

namespace {

constexpr const char* kModuleName = "libtb_learning_torch.so";
constexpr const char* kModuleEnv = "TB_LEARNING_TORCH_MODULE";

struct Loaded {
  const TorchBackend* backend = nullptr;
  std::string error;  // the UserError message when backend is null
};

Loaded Load() {
  ModuleSymbol m = FindModuleSymbol(kModuleName, kModuleEnv, TB_LEARNING_TORCH_MODULE, kTorchBackendFactoryName,
                                    "learning");
  if (m.address != nullptr) {
    auto factory = reinterpret_cast<TorchBackendFactory>(m.address);
    if (const TorchBackend* backend = factory(kTorchBackendAbi)) return Loaded{backend, ""};
    m.reason = m.path + " was built from other teachbench sources (interface version mismatch); rebuild it";
  }
  return Loaded{nullptr, ModuleLoadError("learning", kModuleName, kModuleEnv, m)};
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
