// Shared by the libFuzzer targets: run a loader on the input bytes and accept
// only success or a UserError (bad input the user can fix). Anything else —
// another exception, a crash, a sanitizer report, a hang or a huge allocation —
// reaches libFuzzer as a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/core/error.h"

namespace tb::fuzz {

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs f(); a UserError is the expected way to refuse bad input. With
// TB_FUZZ_VERBOSE set, the error is printed (to see why a seed is refused).
template <class F>
void ExpectUserErrorOnly(F&& f) {
  try {
    f();
  } catch (const UserError& e) {
    static const bool verbose = std::getenv("TB_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "UserError: %s\n", e.what());
  }
}

// A file path inside the assets folder, so relative paths in the input
// (meshes, CSVs, scenes) resolve as they do for the bundled files.
inline std::string AssetPath(const std::string& relative) { return std::string(TB_ASSETS_DIR) + "/" + relative; }

// Writes `size` bytes to `path` (aborts when it cannot: the fuzz set-up is broken).
inline void WriteBytes(const std::string& path, const void* data, size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size)) std::abort();
  std::fclose(f);
}

// An empty folder of this process for targets that load from files
// (/dev/shm when there is one, so writing each input stays cheap); removed at
// exit. Call it once (keep the result in a static).
inline const std::string& ScratchFolder(const std::string& name) {
  static std::string* folder = nullptr;  // never freed, so the exit handler can still read it
  std::error_code ec;
  const std::filesystem::path base =
      std::filesystem::is_directory("/dev/shm", ec) ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
  folder = new std::string((base / ("tb_fuzz_" + name + "_" + std::to_string(::getpid()))).string());
  std::filesystem::remove_all(*folder, ec);
  std::filesystem::create_directories(*folder);
  std::atexit([] {
    std::error_code e;
    std::filesystem::remove_all(*folder, e);
  });
  return *folder;
}

}  // namespace tb::fuzz
