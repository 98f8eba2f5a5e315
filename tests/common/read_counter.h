// Counts the files ReadFile reads while alive (engine/core/read_hook.h), for
// the tests of "each file is read once per run".
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "engine/core/read_hook.h"

namespace tb {

class ReadCounter {
 public:
  ReadCounter() {
    previous_ = SetReadFileHook([this](const std::string& path) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counts_[Key(path)];
    });
  }
  ~ReadCounter() { SetReadFileHook(previous_); }
  ReadCounter(const ReadCounter&) = delete;
  ReadCounter& operator=(const ReadCounter&) = delete;

  // How often `path` was read (compared as canonical paths).
  int of(const std::string& path) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = counts_.find(Key(path));
    return it == counts_.end() ? 0 : it->second;
  }

 private:
  static std::string Key(const std::string& path) {
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
    return ec ? path : p.string();
  }
  mutable std::mutex mutex_;
  std::map<std::string, int> counts_;
  std::function<void(const std::string&)> previous_;
};

}  // namespace tb
