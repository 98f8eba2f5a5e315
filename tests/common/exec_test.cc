// Checks the CLI tests' Exec helper: separate streams, exit codes, and output
// larger than a pipe buffer on both streams at once (no deadlock).
#include "tests/common/exec.h"

#include <gtest/gtest.h>

namespace tb::testing_util {
namespace {

TEST(Exec, CapturesStdoutAndStderrSeparatelyWithTheExitCode) {
  ExecResult r = Exec("echo out; echo err >&2; exit 3");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  r = Exec("(echo a; echo b >&2) 2>&1");
  EXPECT_EQ(r.out, "a\nb\n");
  EXPECT_EQ(r.err, "");
}

TEST(Exec, DrainsLargeOutputOnBothStreams) {
  // 200 kB each, three times a Linux pipe buffer: reading one stream to its
  // end before the other would block forever
  ExecResult r = Exec("head -c 200000 /dev/zero | tr '\\0' a >&2; head -c 200000 /dev/zero | tr '\\0' b");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, std::string(200000, 'a'));
  EXPECT_EQ(r.out, std::string(200000, 'b'));
}

TEST(Exec, KilledOrMissingCommands) {
  EXPECT_EQ(Exec("kill -9 $$").code, -1);
  ExecResult r = Exec("/no/such/program");
  EXPECT_EQ(r.code, 127);  // the shell's "not found"
  EXPECT_NE(r.err.find("/no/such/program"), std::string::npos);
}

}  // namespace
}  // namespace tb::testing_util
