// RunFolderClaim against a second real process (tb_run_claim_helper): a claim
// caught between creating its lock and writing its pid is never taken for
// stale, and the lock of a killed holder is taken over. Each test runs with
// flock (the default) and as on a file system without it (the lock's content
// decides, with a grace period for a lock that names no owner).
#include "engine/runner/run_claim.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Starts the helper with `args`; its stderr goes to the file `err`.
pid_t StartHelper(const std::vector<std::string>& args, const std::string& err) {
  static const std::string exe = TB_RUN_CLAIM_HELPER;
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = ::fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (err_fd >= 0) ::dup2(err_fd, STDERR_FILENO);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  if (err_fd >= 0) ::close(err_fd);
  return pid;
}

// The helper's exit status (-1: killed).
int WaitHelper(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -2;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Kills the helper should a test end (fail) before it did.
struct HelperGuard {
  pid_t pid;
  ~HelperGuard() {
    int status = 0;
    if (pid > 0 && ::waitpid(pid, &status, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
  }
};

bool WaitForFile(const std::string& path) {
  for (int i = 0; i < 12000; ++i) {  // 60 s: only a hang gets there
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The message of claiming `dir` in this process, or "" when it was claimed.
std::string ClaimError(const std::string& dir) {
  try {
    RunFolderClaim claim(dir);
    return "";
  } catch (const UserError& e) {
    return e.what();
  }
}

// A file's size, -1 when it is not there.
long SizeOf(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? -1 : long(n);
}

void MakeOlder(const std::string& path, double seconds) {
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  timespec times[2] = {st.st_atim, st.st_mtim};
  times[0].tv_sec -= time_t(seconds);
  times[1].tv_sec -= time_t(seconds);
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

class RunClaimTest : public ::testing::TestWithParam<bool> {  // true: without flock
 protected:
  void SetUp() override {
    fs::create_directories(tmp_ / "out");
    SetRunClaimWithoutFlockForTest(withoutFlock());
  }
  void TearDown() override { SetRunClaimWithoutFlockForTest(false); }
  bool withoutFlock() const { return GetParam(); }
  std::vector<std::string> helperArgs(std::vector<std::string> rest, bool pause) const {
    std::vector<std::string> a;
    if (withoutFlock()) a.push_back("--no-flock");
    if (pause) a.insert(a.end(), {"--pause", paused(), go()});
    a.insert(a.end(), rest.begin(), rest.end());
    return a;
  }
  std::string dir() const { return tmp_ / "out/run-0"; }
  std::string lock() const { return dir() + ".lock"; }
  std::string paused() const { return tmp_ / "paused"; }
  std::string go() const { return tmp_ / "go"; }
  std::string err() const { return tmp_ / "helper.err"; }

  TempDir tmp_;
};

// The race that lost a run: the first writer has created the lock and not yet
// written its pid; the second read "", took the pid for 0 and the lock for
// stale, and both held the claim.
TEST_P(RunClaimTest, ALockCaughtBeforeItsPidIsWrittenIsNotTaken) {
  const pid_t holder = StartHelper(helperArgs({"claim", dir()}, true), err());
  ASSERT_GT(holder, 0);
  HelperGuard guard{holder};
  ASSERT_TRUE(WaitForFile(paused())) << ReadText(err());
  // the state in between: the lock is there and still empty
  ASSERT_TRUE(fs::exists(lock()));
  EXPECT_EQ(SizeOf(lock()), 0);
  const std::string e = ClaimError(dir());
  EXPECT_THAT(e, HasSubstr(dir() + ": another teachbench is claiming this run just now (" + lock() +
                           " names no owner yet); wait for it or choose another --out"));
  EXPECT_TRUE(fs::exists(lock()));  // the holder's lock is left alone
  EXPECT_EQ(SizeOf(lock()), 0);
  WriteText(go(), "go");
  EXPECT_EQ(WaitHelper(holder), 0) << ReadText(err());  // the holder's claim went through
  EXPECT_FALSE(fs::exists(lock()));                     // and was released
  EXPECT_EQ(ClaimError(dir()), "");
  EXPECT_FALSE(fs::exists(lock()));
}

TEST_P(RunClaimTest, ALiveHolderIsNamedAndAKilledHoldersLockIsTakenOver) {
  const std::string held = tmp_ / "held";
  const pid_t holder = StartHelper(helperArgs({"claim", dir(), held}, false), err());
  ASSERT_GT(holder, 0);
  HelperGuard guard{holder};
  ASSERT_TRUE(WaitForFile(held)) << ReadText(err());
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  EXPECT_EQ(ReadText(lock()), RunLockText(holder, host));
  EXPECT_THAT(ClaimError(dir()), HasSubstr(dir() + ": another teachbench (pid " + std::to_string(holder) +
                                           ") is writing this run; wait for it or choose another --out"));
  ::kill(holder, SIGKILL);
  EXPECT_EQ(WaitHelper(holder), -1);
  ASSERT_TRUE(fs::exists(lock()));  // a killed holder leaves its lock behind
  {
    RunFolderClaim claim(dir());  // its process is gone: taken over at once
    EXPECT_EQ(claim.byFlock(), !withoutFlock());
    EXPECT_EQ(ReadText(lock()), RunLockText(::getpid(), host));
  }
  EXPECT_FALSE(fs::exists(lock()));
}

// Killed between creating the lock and writing its pid: with flock the lock
// is free at once; without, an empty lock is stale only after the grace period.
TEST_P(RunClaimTest, AnEmptyLockOfAKilledHolderIsRecoverable) {
  const pid_t holder = StartHelper(helperArgs({"claim", dir()}, true), err());
  ASSERT_GT(holder, 0);
  HelperGuard guard{holder};
  ASSERT_TRUE(WaitForFile(paused())) << ReadText(err());
  ::kill(holder, SIGKILL);
  EXPECT_EQ(WaitHelper(holder), -1);
  ASSERT_TRUE(fs::exists(lock()));
  EXPECT_EQ(SizeOf(lock()), 0);
  if (withoutFlock()) {
    EXPECT_THAT(ClaimError(dir()), HasSubstr("is claiming this run just now"));
    MakeOlder(lock(), kRunLockGraceS - 2);
    EXPECT_THAT(ClaimError(dir()), HasSubstr("is claiming this run just now"));
    MakeOlder(lock(), 4);  // now past the grace period
  }
  EXPECT_EQ(ClaimError(dir()), "");
  EXPECT_FALSE(fs::exists(lock()));
}

// Two claims in one process (two runs of the GUI into one folder) exclude each other too.
TEST_P(RunClaimTest, TwoClaimsInOneProcessExcludeEachOther) {
  RunFolderClaim first(dir());
  EXPECT_THAT(ClaimError(dir()),
              HasSubstr("another teachbench (pid " + std::to_string(::getpid()) + ") is writing this run"));
}

// A lock that holds another host's process is never judged from here.
TEST_P(RunClaimTest, ALockOfAnotherHostIsNotTakenWithoutFlock) {
  WriteText(lock(), RunLockText(999999999, "some-other-host"));
  MakeOlder(lock(), 3600);
  const std::string e = ClaimError(dir());
  if (withoutFlock()) {
    EXPECT_THAT(e, HasSubstr("another teachbench (pid 999999999 on some-other-host) is writing this run; wait for it "
                             "or choose another --out (if that process is gone, remove " + lock() + ")"));
  } else {
    EXPECT_EQ(e, "");  // no process holds its flock: whoever wrote it is gone
  }
}

INSTANTIATE_TEST_SUITE_P(FlockAndWithout, RunClaimTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "WithoutFlock" : "Flock"; });

}  // namespace
}  // namespace tb
