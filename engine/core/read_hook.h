// A hook on ReadFile (atomic_file.h), for tests that count how often a run
// reads each file ("each file read once per run"). Not for production use:
// one hook for the process, called on the reading thread.
#pragma once

#include <functional>
#include <string>

namespace tb {

// Called with the path of every ReadFile before it opens the file; an empty
// function removes the hook. Returns the hook it replaced.
std::function<void(const std::string& path)> SetReadFileHook(std::function<void(const std::string& path)> hook);

}  // namespace tb
