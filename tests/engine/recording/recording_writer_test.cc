#include "engine/recording/recording_writer.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/version.h"
#include "engine/recording/recording.h"
#include "tests/common/alloc_counter.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

bool BitwiseEqual(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

RecordingInfo SampleInfo() {
  RecordingInfo info;
  info.scene = "assets/scenes/zeno_arm.json";
  info.seed = 12345678901234ull;
  info.rates_hz = {{"physics", 1000.0}, {"record", 100.0}};
  info.attributes = {{"workflow", "ami"}, {"subject", "fast \"A\""}};
  return info;
}

// Values that stress a bitwise round trip.
double Special(int64_t i, int c) {
  switch ((i + c) % 7) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return -std::numeric_limits<double>::infinity();
    case 2: return -0.0;
    case 3: return std::numeric_limits<double>::denorm_min() * static_cast<double>(i + 1);
    case 4: return 1e308;
    case 5: return std::sin(0.1 * static_cast<double>(i)) * 1e-300;
    default: return 0.1 * static_cast<double>(i) + c;
  }
}

TEST(RecordingWriterTest, RoundTripIsBitwiseEqual) {
  TempDir tmp;
  std::string dir = tmp / "rec";
  const int64_t n = 1000;
  {
    RecordingWriterOptions opt;
    opt.block_bytes = 1000;  // many block hand-offs
    opt.blocks_per_stream = 2;
    opt.flush_every_rows = 37;
    RecordingWriter w;
    w.create(dir, SampleInfo(), opt);
    int t = w.addStream("time", StreamKind::kTime, {"t"}, {"s"}, 100);
    int q = w.addStream("q", StreamKind::kJointPositions, {"j0", "j1", "j2"}, {"rad", "rad", "m"}, 100);
    int c = w.addStream("odd", StreamKind::kCustom, {"a", "b", "c", "d", "e"}, {"", "N", "", "", ""}, 0);
    EXPECT_EQ(w.findStream("q"), q);
    EXPECT_EQ(w.findStream("nope"), -1);
    w.start();
    Eigen::MatrixXd m(n, 3);  // column-major: its rows are strided views
    for (int64_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) m(i, k) = std::cos(0.01 * static_cast<double>(i) + k);
    }
    for (int64_t i = 0; i < n; ++i) {
      double ti = 0.01 * static_cast<double>(i);
      w.append(t, &ti);
      if (i % 2 == 0) {
        w.append(q, m.row(i).transpose());
      } else {
        Eigen::Vector3d v = m.row(i).transpose();
        w.append(q, v);
      }
      double row[5];
      for (int k = 0; k < 5; ++k) row[k] = Special(i, k);
      w.append(c, row);
      if (i % 250 == 0) w.mark(ti, "event \"" + std::to_string(i) + "\",\n\ttab \x01 \xc3\xbc");
    }
    w.close();
    EXPECT_EQ(w.rowsFlushed(q), n);
    EXPECT_EQ(w.markersFlushed(), 4);
  }
  Recording r = Recording::Open(dir);
  EXPECT_TRUE(r.isComplete());
  EXPECT_FALSE(r.truncated()) << r.truncationMessage();
  EXPECT_EQ(r.info().scene, "assets/scenes/zeno_arm.json");
  EXPECT_EQ(r.info().seed, 12345678901234ull);
  EXPECT_EQ(r.info().rates_hz.at("physics"), 1000.0);
  EXPECT_EQ(r.info().attributes.at("subject"), "fast \"A\"");
  EXPECT_EQ(r.info().program_version, ProgramVersion());
  EXPECT_EQ(r.info().created.size(), 20u);  // 2024-05-01T12:00:00Z
  ASSERT_EQ(r.streamCount(), 3);
  EXPECT_EQ(r.stream(1).name, "q");
  EXPECT_EQ(r.stream(1).kind, StreamKind::kJointPositions);
  EXPECT_EQ(r.stream(1).units, (std::vector<std::string>{"rad", "rad", "m"}));
  EXPECT_EQ(r.stream(2).rate_hz, 0.0);
  const StreamData& t = r.data("time");
  const StreamData& q = r.data("q");
  const StreamData& c = r.data("odd");
  ASSERT_EQ(t.rows(), n);
  ASSERT_EQ(q.rows(), n);
  ASSERT_EQ(c.rows(), n);
  ASSERT_EQ(c.cols(), 5);
  for (int64_t i = 0; i < n; ++i) {
    ASSERT_TRUE(BitwiseEqual(t(i, 0), 0.01 * static_cast<double>(i))) << i;
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(BitwiseEqual(q(i, k), std::cos(0.01 * static_cast<double>(i) + k))) << i;
    }
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(BitwiseEqual(c(i, k), Special(i, k))) << i << " " << k;
  }
  ASSERT_EQ(r.markers().size(), 4u);
  EXPECT_TRUE(BitwiseEqual(r.markers()[1].t, 2.5));
  EXPECT_EQ(r.markers()[1].text, "event \"250\",\n\ttab \x01 \xc3\xbc");
  EXPECT_THROW(r.data("missing"), UserError);
}

TEST(RecordingWriterTest, AppendAndMarkDoNotAllocate) {
  TempDir tmp;
  RecordingWriterOptions opt;
  opt.block_bytes = 512;  // frequent block hand-offs
  opt.blocks_per_stream = 3;
  opt.flush_every_rows = 50;
  opt.flush_every_sim_s = 0.2;
  opt.sync_to_disk = false;
  RecordingWriter w;
  w.create(tmp / "rec", RecordingInfo{}, opt);
  int t = w.addStream("time", StreamKind::kTime, {"t"}, {"s"}, 1000);
  int q = w.addStream("q", StreamKind::kJointPositions, {"a", "b", "c"}, {"", "", ""}, 1000);
  w.start();
  Eigen::MatrixXd m = Eigen::MatrixXd::Ones(3, 3);
  Eigen::Vector3d v(1, 2, 3);
  {
    testing_util::AllocationCounter probe_count;  // the counter itself sees an allocation
    std::vector<int>* probe = new std::vector<int>(3);
    delete probe;
    ASSERT_EQ(probe_count.count(), 2);
  }
  testing_util::AllocationCounter count;
  for (int i = 0; i < 5000; ++i) {
    double ti = 1e-3 * i;
    w.append(t, &ti);
    if (i % 2) {
      w.append(q, v);
    } else {
      w.append(q, m.row(1));
    }
    if (i % 100 == 0) w.mark(ti, "a marker with some text");
  }
  w.flush();
  EXPECT_EQ(count.count(), 0);
  w.close();
  EXPECT_EQ(Recording::Open(tmp / "rec").data("q").rows(), 5000);
}

TEST(RecordingWriterTest, StreamFilesAreHeaderPlusRows) {
  TempDir tmp;
  std::string dir = tmp / "rec";
  RecordingWriter w;
  w.create(dir, SampleInfo());
  int q = w.addStream("q", StreamKind::kJointPositions, {"a", "b"}, {"rad", "rad"}, 10);
  w.start();
  for (int i = 0; i < 7; ++i) {
    double row[2] = {1.0 * i, 2.0 * i};
    w.append(q, row);
  }
  w.close();
  // 32-byte header + 7 rows of 2 float64 = 144 bytes
  EXPECT_EQ(std::filesystem::file_size(dir + "/q.bin"), 32u + 7u * 16u);
  EXPECT_EQ(std::filesystem::file_size(dir + "/markers.jsonl"), 0u);
}

TEST(RecordingWriterTest, AutomaticFlushBySimTimeReachesTheFile) {
  TempDir tmp;
  std::string dir = tmp / "rec";
  RecordingWriterOptions opt;
  opt.flush_every_sim_s = 0.1;
  opt.sync_to_disk = false;
  RecordingWriter w;
  w.create(dir, SampleInfo(), opt);
  int t = w.addStream("time", StreamKind::kTime, {"t"}, {"s"}, 100);
  w.start();
  for (int i = 0; i <= 25; ++i) {
    double ti = 0.01 * i;
    w.append(t, &ti);
  }
  // flushes were requested after t = 0.1 and t = 0.2 (rows 0..20); the writer
  // thread completes them on its own, without flush()
  for (int k = 0; k < 1000 && w.rowsFlushed(t) < 21; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(w.rowsFlushed(t), 21);
  EXPECT_EQ(w.rowsAppended(t), 26);
  Recording r = Recording::Open(dir);  // readable while still being written
  EXPECT_FALSE(r.isComplete());
  EXPECT_EQ(r.data(0).rows(), 21);
  w.close();
}

TEST(RecordingWriterTest, DestructorWithoutCloseLeavesIncompleteButReadable) {
  TempDir tmp;
  std::string dir = tmp / "rec";
  {
    RecordingWriter w;
    w.create(dir, SampleInfo());
    int q = w.addStream("q", StreamKind::kJointPositions, {"a"}, {"rad"}, 10);
    w.start();
    for (int i = 0; i < 10; ++i) {
      double v = i;
      w.append(q, &v);
    }
    w.mark(0.5, "aborted");
  }
  Recording r = Recording::Open(dir);
  EXPECT_FALSE(r.isComplete());
  EXPECT_FALSE(r.truncated());
  EXPECT_EQ(r.data("q").rows(), 10);
  ASSERT_EQ(r.markers().size(), 1u);
  EXPECT_EQ(r.markers()[0].text, "aborted");
}

TEST(RecordingWriterTest, RefusesToOverwriteUnlessAsked) {
  TempDir tmp;
  std::string dir = tmp / "rec";
  {
    RecordingWriter w;
    w.create(dir, SampleInfo());
    w.addStream("q", StreamKind::kJointPositions, {"a"}, {"rad"}, 10);
    w.start();
    w.close();
  }
  RecordingWriter again;
  try {
    again.create(dir, SampleInfo());
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("already holds a recording"), std::string::npos);
  }
  RecordingWriterOptions opt;
  opt.overwrite = true;
  RecordingWriter w2;
  w2.create(dir, SampleInfo(), opt);
  w2.addStream("other", StreamKind::kCustom, {"x"}, {""}, 10);
  w2.start();
  w2.close();
  EXPECT_FALSE(std::filesystem::exists(dir + "/q.bin"));
  EXPECT_EQ(Recording::Open(dir).stream(0).name, "other");

  // a non-empty folder that is not a recording is never cleared
  std::string other = tmp / "docs";
  std::filesystem::create_directories(other);
  {
    FILE* f = std::fopen((other + "/notes.txt").c_str(), "w");
    std::fputs("keep me", f);
    std::fclose(f);
  }
  RecordingWriter w3;
  EXPECT_THROW(w3.create(other, SampleInfo(), opt), UserError);
  EXPECT_TRUE(std::filesystem::exists(other + "/notes.txt"));
}

TEST(RecordingWriterTest, ProgrammerErrorsThrow) {
  TempDir tmp;
  RecordingWriter w;
  w.create(tmp / "rec", SampleInfo());
  EXPECT_THROW(w.addStream("bad/name", StreamKind::kCustom, {"x"}, {""}, 1), std::invalid_argument);
  EXPECT_THROW(w.addStream("markers", StreamKind::kCustom, {"x"}, {""}, 1), std::invalid_argument);
  EXPECT_THROW(w.addStream("m", StreamKind::kMarkers, {"x"}, {""}, 1), std::invalid_argument);
  EXPECT_THROW(w.addStream("u", StreamKind::kCustom, {"x", "y"}, {""}, 1), std::invalid_argument);
  EXPECT_THROW(w.addStream("e", StreamKind::kCustom, {}, {}, 1), std::invalid_argument);
  int a = w.addStream("a", StreamKind::kCustom, {"x", "y"}, {"", ""}, 1);
  EXPECT_THROW(w.addStream("a", StreamKind::kCustom, {"x"}, {""}, 1), std::invalid_argument);
  double row[2] = {1, 2};
  EXPECT_THROW(w.append(a, row), std::out_of_range);  // before start
  w.start();
  EXPECT_THROW(w.addStream("late", StreamKind::kCustom, {"x"}, {""}, 1), std::logic_error);
  EXPECT_THROW(w.append(a, Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  EXPECT_THROW(w.append(5, row), std::out_of_range);
  w.append(a, row);
  w.close();
}

// The child writes rows with regular flushes and reports each flushed count
// through a pipe; the parent kills it with SIGKILL and reads what is there.
TEST(RecordingWriterTest, KilledWriterLeavesFlushedRowsReadable) {
  TempDir tmp;
  std::string dir = tmp / "killed";
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    try {
      RecordingWriterOptions opt;
      opt.sync_to_disk = false;  // a killed process keeps what reached the kernel
      opt.flush_every_sim_s = 0;
      RecordingWriter w;
      w.create(dir, SampleInfo(), opt);
      int t = w.addStream("time", StreamKind::kTime, {"t"}, {"s"}, 1000);
      int q = w.addStream("q", StreamKind::kJointPositions, {"a", "b", "c"}, {"rad", "rad", "rad"}, 1000);
      w.start();
      for (int64_t i = 0; i < 100000000; ++i) {
        double ti = 1e-3 * static_cast<double>(i);
        w.append(t, &ti);
        double row[3] = {std::sin(ti), std::cos(ti), static_cast<double>(i)};
        w.append(q, row);
        if (i % 97 == 96) {
          w.mark(ti, "flush");
          w.flush();
          int64_t rows = i + 1;
          if (::write(fds[1], &rows, sizeof(rows)) != sizeof(rows)) break;
        }
      }
    } catch (...) {
    }
    ::_exit(3);
  }
  ::close(fds[1]);
  int64_t flushed = 0, v = 0;
  while (flushed < 5000 && ::read(fds[0], &v, sizeof(v)) == sizeof(v)) flushed = v;
  // keep it writing a little longer so the kill lands mid-run
  for (int k = 0; k < 20 && ::read(fds[0], &v, sizeof(v)) == sizeof(v); ++k) flushed = v;
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GE(flushed, 5000);

  Recording r = Recording::Open(dir);
  EXPECT_FALSE(r.isComplete());
  const StreamData& t = r.data("time");
  const StreamData& q = r.data("q");
  EXPECT_GE(t.rows(), flushed);
  EXPECT_GE(q.rows(), flushed);
  for (int64_t i = 0; i < q.rows(); ++i) {
    double ti = 1e-3 * static_cast<double>(i);
    ASSERT_TRUE(BitwiseEqual(q(i, 0), std::sin(ti))) << i;
    ASSERT_TRUE(BitwiseEqual(q(i, 1), std::cos(ti))) << i;
    ASSERT_EQ(q(i, 2), static_cast<double>(i));
  }
  for (int64_t i = 0; i < t.rows(); ++i) ASSERT_TRUE(BitwiseEqual(t(i, 0), 1e-3 * static_cast<double>(i)));
  EXPECT_GE(static_cast<int64_t>(r.markers().size()), flushed / 97);
}

}  // namespace
}  // namespace tb
