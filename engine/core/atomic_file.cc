#include "engine/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>

#include "engine/core/error.h"
#include "engine/core/read_hook.h"

namespace tb {

void WriteFileAtomic(const std::string& path, std::string_view contents) {
  std::string tmp = path + ".tmp." + std::to_string(::getpid());
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) ThrowUserError(path, "", std::string("cannot write: ") + std::strerror(errno));
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      ThrowUserError(path, "", std::string("write failed: ") + std::strerror(e));
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    ::unlink(tmp.c_str());
    ThrowUserError(path, "", std::string("rename failed: ") + std::strerror(e));
  }
}

namespace {
std::mutex g_read_hook_mutex;
std::function<void(const std::string&)> g_read_hook;
}  // namespace

std::function<void(const std::string&)> SetReadFileHook(std::function<void(const std::string&)> hook) {
  std::lock_guard<std::mutex> lock(g_read_hook_mutex);
  std::swap(g_read_hook, hook);
  return hook;
}

std::string ReadFile(const std::string& path) {
  {
    std::lock_guard<std::mutex> lock(g_read_hook_mutex);
    if (g_read_hook) g_read_hook(path);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowUserError(path, "", "cannot open: file does not exist or is not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool Exists(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

bool IsFile(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

bool IsFolder(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

}  // namespace tb
