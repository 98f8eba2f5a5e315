// Shared by the libFuzzer targets: run a loader on the input bytes and accept
// only success or a UserError (bad input the user can fix). Anything else —
// another exception, a crash, a sanitizer report, a hang or a huge allocation —
// reaches libFuzzer as a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/core/error.h"

namespace tb::fuzz {

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs f(); a UserError is the expected way to refuse bad input.
template <class F>
void ExpectUserErrorOnly(F&& f) {
  try {
    f();
  } catch (const UserError&) {
  }
}

// A file path inside the assets folder, so relative paths in the input
// (meshes, CSVs, scenes) resolve as they do for the bundled files.
inline std::string AssetPath(const std::string& relative) { return std::string(TB_ASSETS_DIR) + "/" + relative; }

}  // namespace tb::fuzz
