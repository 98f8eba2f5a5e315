// A run folder claimed by one process at a time: "<dir>.lock", held with an
// flock(2) for as long as the claim lives. The kernel drops the lock when its
// process ends, however it ends, so a killed run's lock is taken over at once
// and a live one is never taken, whatever its file holds (even while it is
// still empty: the owner's pid is written after the lock is taken). On a file
// system without flock the file itself is the claim (created with O_EXCL) and
// its content decides: a lock of a process gone from this host is stale, an
// unreadable or empty one only when older than kRunLockGraceS.
#pragma once

#include <cstdint>
#include <string>

namespace tb {

// How old an unreadable or empty lock must be before a claimant on a file
// system without flock takes it as stale (its writer may just be slow).
inline constexpr double kRunLockGraceS = 10.0;
inline constexpr int kRunLockVersion = 1;

class RunFolderClaim {
 public:
  // Claims `dir` (the lock "<dir>.lock" beside it; the parent folder must
  // exist). Throws UserError naming `dir` when another live process holds it
  // ("another teachbench (pid N) is writing this run; ...").
  explicit RunFolderClaim(const std::string& dir);
  ~RunFolderClaim();  // releases: removes the lock file
  RunFolderClaim(const RunFolderClaim&) = delete;
  RunFolderClaim& operator=(const RunFolderClaim&) = delete;

  const std::string& lockPath() const { return path_; }
  bool byFlock() const { return by_flock_; }  // false: on a file system without flock

 private:
  std::string path_;
  int fd_ = -1;  // the lock file, open (and flocked) while the claim lives
  bool by_flock_ = true;
};

// The one-line content of a lock file: {"format": "teachbench-run-lock",
// "version": 1, "pid": N, "host": "NAME"}.
std::string RunLockText(long pid, const std::string& host);
// Whether the lock file `lock_path` names process `pid` of this host (a
// killed worker's claim its parent may remove); false for anything else.
bool RunLockNames(const std::string& lock_path, long pid);

// For tests only: called between creating (and locking) the lock file and
// writing the owner into it, with the lock's path; null (the default): none.
using RunClaimHook = void (*)(const std::string& lock_path);
void SetRunClaimTestHook(RunClaimHook hook);
// For tests only: claim as on a file system without flock.
void SetRunClaimWithoutFlockForTest(bool without_flock);

}  // namespace tb
