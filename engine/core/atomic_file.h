// Crash-safe writes of user data: write to a temporary file beside the target,
// flush it to disk, then rename over the target, so a reader sees either the
// old file or the complete new one.
#pragma once

#include <string>
#include <string_view>

namespace tb {

// Writes `contents` to `path` atomically. Throws UserError (naming the path)
// when the folder is missing or not writable.
void WriteFileAtomic(const std::string& path, std::string_view contents);

// Reads a whole file; throws UserError "PATH: cannot open: ..." when missing.
std::string ReadFile(const std::string& path);

}  // namespace tb
