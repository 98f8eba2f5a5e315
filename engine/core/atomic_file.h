// Crash-safe writes of user data: write to a temporary file beside the target,
// flush it to disk, then rename over the target, so a reader sees either the
// old file or the complete new one.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace tb {

// Writes `contents` to `path` atomically. Throws UserError (naming the path)
// when the folder is missing or not writable.
void WriteFileAtomic(const std::string& path, std::string_view contents);

// Reads a whole file; throws UserError "PATH: cannot open: ..." when missing.
std::string ReadFile(const std::string& path);

// What a user's path names, without throwing: std::filesystem's one-argument
// queries throw filesystem_error when the path cannot be looked at (a name
// longer than the system allows, a loop of links, a folder that is not
// readable); these answer false then, so the caller's "not found" message
// names the path.
bool Exists(const std::filesystem::path& path);
bool IsFile(const std::filesystem::path& path);    // a regular file (or a link to one)
bool IsFolder(const std::filesystem::path& path);  // a folder (or a link to one)

}  // namespace tb
