#include "engine/runner/run_claim.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <ctime>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace tb {
namespace {

constexpr const char* kFormat = "teachbench-run-lock";
constexpr int kAttempts = 8;

std::atomic<RunClaimHook> g_hook{nullptr};
std::atomic<bool> g_without_flock{false};

std::string HostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

// Who a lock file names: known only when it holds a whole lock text.
struct Owner {
  bool known = false;
  long pid = 0;
  std::string host;
};

Owner ReadOwner(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf, 0);
  Owner o;
  if (n <= 0 || size_t(n) == sizeof buf) return o;
  try {
    const nlohmann::json j = nlohmann::json::parse(std::string(buf, size_t(n)));
    if (j.at("format").get<std::string>() != kFormat) return o;
    o.pid = j.at("pid").get<long>();
    o.host = j.at("host").get<std::string>();
    o.known = o.pid > 0 && o.pid <= INT_MAX;
  } catch (const std::exception&) {
    o.known = false;
  }
  return o;
}

bool Alive(long pid) { return ::kill(pid_t(pid), 0) == 0 || errno == EPERM; }

// True while `path` still names the file open as `fd` (not removed, not made anew).
bool SameFile(int fd, const std::string& path) {
  struct stat a {}, b {};
  return ::fstat(fd, &a) == 0 && ::lstat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// Seconds since the file open as `fd` was last written (negative: a clock ahead of ours).
double AgeS(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return 0.0;
  timespec now {};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return double(now.tv_sec - st.st_mtim.tv_sec) + 1e-9 * double(now.tv_nsec - st.st_mtim.tv_nsec);
}

bool WriteOwner(int fd) {
  const std::string text = RunLockText(long(::getpid()), HostName());
  if (::ftruncate(fd, 0) != 0) return false;
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::pwrite(fd, text.data() + done, text.size() - done, off_t(done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += size_t(n);
  }
  return true;
}

// errno values of flock on a file system that has no such locks (Lustre
// without -o flock, some FUSE and network file systems).
bool FlockUnsupported(int e) { return e == ENOLCK || e == EOPNOTSUPP || e == ENOSYS || e == EINVAL; }

[[noreturn]] void Refuse(const std::string& dir, const std::string& lock, const Owner& o, bool no_owner_yet) {
  std::string who = "another teachbench";
  if (o.known) {
    who += " (pid " + std::to_string(o.pid);
    if (o.host != HostName()) who += " on " + o.host;
    who += ")";
  }
  std::string what = who + " is writing this run; wait for it or choose another --out";
  if (no_owner_yet) what = "another teachbench is claiming this run just now (" + lock + " names no owner yet); wait for it or choose another --out";
  if (o.known && o.host != HostName()) what += " (if that process is gone, remove " + lock + ")";
  ThrowUserError(dir, "", what);
}

// Moves a stale lock (the file judged, `dev`/`ino`) out of the way. Should a
// fresh claim have replaced it since it was judged, that one is put back.
void RemoveStale(const std::string& lock, dev_t dev, ino_t ino) {
  const std::string aside = lock + ".stale-" + std::to_string(::getpid());
  if (::rename(lock.c_str(), aside.c_str()) != 0) {
    if (errno == ENOENT) return;  // someone else removed it
    ThrowUserError(lock, "", std::string("cannot remove the stale lock: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::lstat(aside.c_str(), &st) == 0 && (st.st_dev != dev || st.st_ino != ino)) (void)!::link(aside.c_str(), lock.c_str());
  ::unlink(aside.c_str());
}

}  // namespace

std::string RunLockText(long pid, const std::string& host) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kRunLockVersion;
  j["pid"] = pid;
  j["host"] = host;
  return j.dump() + "\n";
}

bool RunLockNames(const std::string& lock_path, long pid) {
  const int fd = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const Owner o = ReadOwner(fd);
  ::close(fd);
  return o.known && o.pid == pid && o.host == HostName();
}

void SetRunClaimTestHook(RunClaimHook hook) { g_hook.store(hook); }
void SetRunClaimWithoutFlockForTest(bool without_flock) { g_without_flock.store(without_flock); }

RunFolderClaim::RunFolderClaim(const std::string& dir) : path_(dir + ".lock") {
  const bool try_flock = !g_without_flock.load();
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    bool created = true;
    int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0 && errno == EEXIST) {
      created = false;
      fd = ::open(path_.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW);
      if (fd < 0 && errno == ENOENT) continue;  // released in between
    }
    if (fd < 0) ThrowUserError(path_, "", std::string("cannot claim the run folder: ") + std::strerror(errno));

    by_flock_ = try_flock;
    if (try_flock) {
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        if (!SameFile(fd, path_)) {  // its holder released (removed) it while we locked it
          ::close(fd);
          continue;
        }
        // ours, whatever the file says (a killed holder's pid, or nothing yet)
        fd_ = fd;
        if (RunClaimHook hook = g_hook.load()) hook(path_);
        (void)WriteOwner(fd_);  // only for the messages of those refused
        return;
      }
      const int e = errno;
      if (e == EWOULDBLOCK) {  // a live process holds it: never taken, even while it is still empty
        const Owner o = ReadOwner(fd);
        ::close(fd);
        Refuse(dir, path_, o, !o.known);
      }
      if (!FlockUnsupported(e)) {
        ::close(fd);
        ThrowUserError(path_, "", std::string("cannot lock the run folder: ") + std::strerror(e));
      }
      by_flock_ = false;  // no flock here: the file itself is the claim
    }

    if (created) {
      fd_ = fd;
      if (RunClaimHook hook = g_hook.load()) hook(path_);
      if (!WriteOwner(fd_)) {
        const int e = errno;
        ::unlink(path_.c_str());
        ::close(fd_);
        fd_ = -1;
        ThrowUserError(path_, "", std::string("cannot write the run lock: ") + std::strerror(e));
      }
      return;
    }
    // someone's lock: stale only when its process is gone from this host, or
    // when it names no owner and is older than the grace period
    struct stat st {};
    const bool statted = ::fstat(fd, &st) == 0;
    const Owner o = ReadOwner(fd);
    const double age = AgeS(fd);
    ::close(fd);
    if (!statted) ThrowUserError(path_, "", std::string("cannot read the run lock: ") + std::strerror(errno));
    if (o.known && (o.host != HostName() || Alive(o.pid))) Refuse(dir, path_, o, false);
    if (!o.known && !(age >= kRunLockGraceS)) Refuse(dir, path_, o, true);
    RemoveStale(path_, st.st_dev, st.st_ino);
  }
  ThrowUserError(path_, "", "cannot claim the run folder (a lock file keeps coming back)");
}

RunFolderClaim::~RunFolderClaim() {
  if (fd_ < 0) return;
  if (SameFile(fd_, path_)) ::unlink(path_.c_str());  // while still locked: no one else holds this file
  ::close(fd_);
}

}  // namespace tb
