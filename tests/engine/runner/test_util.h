// Helpers for the replay tests: a temporary folder per test, writing small
// files, hashing files and running the teachbench executable.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/common/temp_dir.h"

namespace tb {

inline std::string WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// FNV-1a 64 of a file's bytes.
inline uint64_t HashFile(const std::string& path) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : ReadText(path)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// The bundled trajectory and scene paths.
inline std::string BundledCsv() { return std::string(TB_ASSETS_DIR) + "/trajectories/sawyer_wave.csv"; }

// A replay script for the bundled scene with a driver block and extras
// (a JSON fragment starting with ',' or empty).
inline std::string ScriptText(const std::string& driver, double duration_s, const std::string& extra = "") {
  std::ostringstream s;
  s << "{\"version\": 1, \"scene\": \"bed_bathing\", \"seed\": 0, \"duration_s\": " << duration_s
    << ", \"timestep\": 0.001, \"driver\": " << driver << extra << "}";
  return s.str();
}

inline std::string WaveDriver(const std::string& csv = BundledCsv(), const std::string& extra = "") {
  return "{\"type\": \"joint_trajectory\", \"robot\": \"sawyer\", \"csv\": \"" + csv +
         "\", \"sample_period_ms\": 22, \"interpolate\": false" + extra + "}";
}

}  // namespace tb
