// Helpers for tests that run in a child process (a threadsafe death test
// re-executes the test binary): what the process has mapped, and a way out
// that says why.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace tb::testing_util {

// True when a mapped file's path in /proc/self/maps contains `name`.
inline bool LibraryMapped(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find(name) != std::string::npos) return true;
  return false;
}

// Exits the child with `code` after saying why (the parent shows it on failure).
[[noreturn]] inline void ExitChild(int code, const std::string& why) {
  std::fprintf(stderr, "%s\n", why.c_str());
  std::fflush(stderr);
  std::_Exit(code);
}

}  // namespace tb::testing_util
