// Finding and loading one of teachbench's own shared modules (a dlopen'ed .so
// whose heavy dependencies, libtorch, HDF5 or assimp, only processes that need them
// load). Looked up, in order: $ENV_VAR (a path; when set, the only place
// tried), next to the executable (/proc/self/exe, an installed layout), and
// `built_path`, where the build tree made it.
#pragma once

#include <string>

namespace tb {

struct ModuleSymbol {
  void* address = nullptr;  // the symbol in the first module that loaded, or null
  std::string path;         // that module's path
  std::string searched;     // every path tried, ", "-separated
  std::string reason;       // why not, when address is null
};

// Never unloads a module. `kind` names the module in a wrong file's reason:
// "PATH has no SYMBOL (not a teachbench KIND module)". A file that is there but
// fails to load stops the search (its reason is the one worth reporting).
ModuleSymbol FindModuleSymbol(const char* file_name, const char* env_var, const std::string& built_path,
                              const char* symbol, const char* kind);

// The one-line message for a module that cannot be loaded: "teachbench: cannot
// load the KIND module FILE (searched ...): REASON (ENV_VAR=PATH says where it is)".
std::string ModuleLoadError(const char* kind, const char* file_name, const char* env_var, const ModuleSymbol& m);

// FindModuleSymbol once per process (thread-safe, on the first call), then the
// symbol's address; UserError(ModuleLoadError(..)) on every call when it
// cannot be had. The arguments of the first call are the ones used.
void* ModuleSymbolOnce(const char* file_name, const char* env_var, const std::string& built_path, const char* symbol,
                       const char* kind);

}  // namespace tb
