#include "engine/recording/export.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/recording/recording_writer.h"
#include "tests/common/child_process.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

// The analytic recording that check_export.py recomputes independently.
// Demo k (k = 0, 1) has n samples at 100 Hz, t_i = i * 0.01:
//   time      t
//   q         sin(t + 0.5 j + k), j = 0..2 [rad]          joint_positions
//   qd        cos(t + 0.5 j + k) [rad/s]                  joint_velocities
//   q_target  sin(t + 0.1 + 0.5 j + k) [rad]              joint_targets (demo 0 only)
//   reward    exp(-t)                                     reward (demo 0 only)
//   contact   50 Hz, row m: t = m * 0.02, fx = m, fy = 2m, fz = -m [N]
//   slow      25 Hz, no time column, row m: count = m
//   markers   (0.5, "start, \"quoted\""), (1.0, "line\nbreak ü")
std::string MakeAnalyticRecording(const std::string& dir, int k, int n) {
  RecordingInfo info;
  info.scene = "analytic_scene";
  info.seed = 7 + k;
  info.rates_hz = {{"physics", 1000.0}, {"record", 100.0}};
  RecordingWriter w;
  w.create(dir, info);
  int t = w.addStream("time", StreamKind::kTime, {"t"}, {"s"}, 100);
  int q = w.addStream("q", StreamKind::kJointPositions, {"q0", "q1", "q2"}, {"rad", "rad", "rad"}, 100);
  int qd = w.addStream("qd", StreamKind::kJointVelocities, {"q0", "q1", "q2"},
                       {"rad/s", "rad/s", "rad/s"}, 100);
  int target = -1, reward = -1;
  if (k == 0) {
    target = w.addStream("q_target", StreamKind::kJointTargets, {"q0", "q1", "q2"},
                         {"rad", "rad", "rad"}, 100);
    reward = w.addStream("reward", StreamKind::kReward, {"reward"}, {""}, 100);
  }
  int contact = w.addStream("contact", StreamKind::kContactForces, {"t", "fx", "fy", "fz"},
                            {"s", "N", "N", "N"}, 50);
  int slow = w.addStream("slow", StreamKind::kCustom, {"count"}, {""}, 25);
  w.start();
  for (int i = 0; i < n; ++i) {
    double ti = i * 0.01;
    w.append(t, &ti);
    Eigen::Vector3d a, b, c;
    for (int j = 0; j < 3; ++j) {
      a[j] = std::sin(ti + 0.5 * j + k);
      b[j] = std::cos(ti + 0.5 * j + k);
      c[j] = std::sin(ti + 0.1 + 0.5 * j + k);
    }
    w.append(q, a);
    w.append(qd, b);
    if (k == 0) {
      w.append(target, c);
      double r = std::exp(-ti);
      w.append(reward, &r);
    }
    if (i % 2 == 0) {
      double m = i / 2;
      double row[4] = {m * 0.02, m, 2 * m, -m};
      w.append(contact, row);
    }
    if (i % 4 == 0) {
      double m = i / 4;
      w.append(slow, &m);
    }
    if (i == 50) w.mark(0.5, "start, \"quoted\"");
    if (i == 100) w.mark(1.0, "line\nbreak \xc3\xbc");
  }
  w.close();
  return dir;
}

TEST(ExportTest, ParsesFormatNames) {
  EXPECT_EQ(ParseExportFormat("csv"), ExportFormat::kCsv);
  EXPECT_EQ(ParseExportFormat("hdf5"), ExportFormat::kHdf5);
  EXPECT_EQ(ParseExportFormat("h5"), ExportFormat::kHdf5);
  EXPECT_EQ(ParseExportFormat("json"), ExportFormat::kJson);
  try {
    ParseExportFormat("xlsx");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "--format: unknown format 'xlsx'; use csv, hdf5 or json");
  }
}

TEST(ExportTest, AlignsStreamsToTheTimeStream) {
  TempDir tmp;
  Recording r = Recording::Open(MakeAnalyticRecording(tmp / "a", 0, 40));
  EXPECT_EQ(ReferenceStream(r), 0);
  EXPECT_EQ(AlignedSampleCount(r), 40);
  // contact (50 Hz, "t" column): nearest previous time -> row floor(i / 2)
  StreamData c = AlignStream(r, r.findStream("contact"), 40);
  // slow (25 Hz, no time column): by rate -> row floor(i / 4)
  StreamData s = AlignStream(r, r.findStream("slow"), 40);
  ASSERT_EQ(c.rows(), 40);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(c(i, 1), i / 2) << i;
    EXPECT_EQ(s(i, 0), i / 4) << i;
  }
  EXPECT_EQ(AlignStream(r, r.findStream("q"), 40), r.data("q"));
}

// Rates 10^600 apart: the row by rate is beyond any int64 (converting it was
// undefined behaviour); it is the stream's last row.
TEST(ExportTest, AlignsByRateWhenTheRatesAreFarApart) {
  TempDir tmp;
  const std::string dir = tmp / "far";
  RecordingInfo info;
  info.scene = "far";
  RecordingWriter w;
  w.create(dir, info);
  const int q = w.addStream("q", StreamKind::kJointPositions, {"q0"}, {"rad"}, 1e-300);
  const int fast = w.addStream("fast", StreamKind::kCustom, {"v"}, {""}, 1e300);
  w.start();
  for (int i = 0; i < 3; ++i) {
    const double v = i;
    w.append(q, &v);
    w.append(fast, &v);
  }
  w.close();
  Recording r = Recording::Open(dir);
  StreamData a = AlignStream(r, r.findStream("fast"), 3);
  ASSERT_EQ(a.rows(), 3);
  EXPECT_EQ(a(0, 0), 0);
  EXPECT_EQ(a(1, 0), 2);
  EXPECT_EQ(a(2, 0), 2);
}

TEST(ExportTest, RefusesPartialRecordingsAndExistingOutput) {
  TempDir tmp;
  std::string dir = MakeAnalyticRecording(tmp / "a", 0, 20);
  fs::resize_file(dir + "/q.bin", fs::file_size(dir + "/q.bin") - 3);
  std::string out = tmp / "out.h5";
  try {
    ExportRecordings({dir}, ExportFormat::kHdf5, out);
    FAIL();
  } catch (const UserError& e) {
    std::string m = e.what();
    EXPECT_EQ(m.rfind(dir + "/q.bin: last row cut off", 0), 0u) << m;
    EXPECT_NE(m.find("--allow-partial"), std::string::npos);
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(out));
  ExportOptions partial;
  partial.allow_partial = true;
  ExportRecordings({dir}, ExportFormat::kHdf5, out, partial);
  EXPECT_TRUE(fs::exists(out));
  // an existing output is kept unless overwriting is asked for
  EXPECT_THROW(ExportRecordings({dir}, ExportFormat::kHdf5, out, partial), UserError);
  partial.overwrite = true;
  ExportRecordings({dir}, ExportFormat::kCsv, tmp / "csv", partial);
  ExportRecordings({dir}, ExportFormat::kCsv, tmp / "csv", partial);
  EXPECT_TRUE(fs::exists(tmp / "csv" + "/q.csv"));
  // Found by hostile-input testing: the partial export's meta.json said "complete": true
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(tmp / "csv" + "/meta.json"));
  EXPECT_EQ(m["complete"], false);
  EXPECT_NE(m["truncated"].get<std::string>().find("q.bin: last row cut off"), std::string::npos);
  ExportRecordings({dir}, ExportFormat::kJson, tmp / "partial.json", partial);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(tmp / "partial.json"))["recordings"][0]["complete"], false);
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
    EXPECT_EQ(e.path().string().find(".old."), std::string::npos) << e.path();
  }
  EXPECT_THROW(ExportRecordings({tmp / "missing"}, ExportFormat::kCsv, tmp / "x"), UserError);
}

// Found by hostile-input testing: a killed export left OUT.tmp.<pid> behind for good. The next
// export to that path removes the leftovers of processes that are gone, and
// keeps a live process's (another export running now).
TEST(ExportTest, TheNextExportRemovesAKilledExportsTemporaries) {
  TempDir tmp;
  std::string dir = MakeAnalyticRecording(tmp / "a", 0, 20);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // a pid that is certainly gone
  char host_name[256] = "";
  ASSERT_EQ(::gethostname(host_name, sizeof host_name - 1), 0);
  std::string host;
  for (const char* c = host_name; *c != 0; ++c) host += std::isalnum(static_cast<unsigned char>(*c)) || *c == '-' ? *c : '_';
  const std::string dead = tmp / ("out.h5.tmp." + host + "." + std::to_string(child));
  const std::string dead_dir = tmp / ("csv.old." + host + "." + std::to_string(child));
  const std::string live = tmp / ("out.h5.tmp." + host + "." + std::to_string(::getppid()));
  const std::string other = tmp / "out.h5.tmp.notes";
  // the same dead pid on another node (a shared folder): not ours to judge
  const std::string elsewhere = tmp / ("out.h5.tmp.othernode." + std::to_string(child));
  for (const std::string& f : {dead, live, other, elsewhere}) std::ofstream(f) << "partial";
  fs::create_directories(dead_dir + "/x");
  ExportRecordings({dir}, ExportFormat::kHdf5, tmp / "out.h5");
  ExportRecordings({dir}, ExportFormat::kCsv, tmp / "csv");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_dir));
  EXPECT_TRUE(fs::exists(live));   // the parent process is alive
  EXPECT_TRUE(fs::exists(other));  // not a pid: not ours to judge
  EXPECT_TRUE(fs::exists(elsewhere));
  EXPECT_TRUE(fs::exists(tmp / "out.h5"));
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

using testing_util::ExitChild;
using testing_util::LibraryMapped;

// HDF5 lives in a module loaded on the first HDF5 export (hdf5_file.h): a
// process that writes none never maps libhdf5 (nor its ~25 dependencies).
// Each case runs in a fresh child (a threadsafe death test re-executes this
// binary): a process loads the module once.
TEST(ExportHdf5Module, Hdf5IsLoadedByTheFirstHdf5ExportNotAtStartUp) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        TempDir tmp;
        const std::string dir = MakeAnalyticRecording(tmp / "a", 0, 20);
        ExportRecordings({dir}, ExportFormat::kCsv, tmp / "csv");
        if (LibraryMapped("libhdf5")) ExitChild(1, "libhdf5 is mapped before any HDF5 export");
        ExportRecordings({dir}, ExportFormat::kHdf5, tmp / "out.h5");
        if (!LibraryMapped("libhdf5")) ExitChild(2, "libhdf5 is not mapped after an HDF5 export");
        if (!fs::exists(tmp / "out.h5")) ExitChild(3, "no file");
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(ExportHdf5Module, AMissingModuleIsAOneLineUserError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("TB_RECORDING_HDF5_MODULE", "/nonexistent/libtb_recording_hdf5.so", 1);
        TempDir tmp;
        const std::string dir = MakeAnalyticRecording(tmp / "a", 0, 20);
        for (int attempt = 0; attempt < 2; ++attempt) {
          try {
            ExportRecordings({dir}, ExportFormat::kHdf5, tmp / "out.h5");
            ExitChild(1, "no error");
          } catch (const UserError& e) {
            const std::string what = e.what();
            if (what.find("teachbench: cannot load the HDF5 module libtb_recording_hdf5.so (searched "
                          "/nonexistent/libtb_recording_hdf5.so): ") != 0 ||
                what.find("No such file") == std::string::npos || what.find('\n') != std::string::npos)
              ExitChild(2, "unexpected message: " + what);
          }
        }
        if (fs::exists(tmp / "out.h5")) ExitChild(3, "a file was left");
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

// Every per-stream CSV starts with the time, for pandas.read_csv(f).plot(x=0);
// the times are hand-computed from the rates and the time stream.
TEST(ExportTest, EveryCsvFileStartsWithItsRowsTimes) {
  TempDir tmp;
  {
    RecordingWriter w;
    w.create(tmp / "rec", RecordingInfo{});
    int time = w.addStream("time", StreamKind::kTime, {"t"}, {"s"}, 100);
    int q = w.addStream("q", StreamKind::kJointPositions, {"a"}, {"rad"}, 100);
    int fast = w.addStream("fast", StreamKind::kCustom, {"x"}, {""}, 200);
    int ev = w.addStream("ev", StreamKind::kCustom, {"e"}, {""}, 0);
    w.start();
    for (int i = 0; i < 12; ++i) {
      double t = 0.5 + i * 0.01;
      if (i < 10) w.append(time, &t);  // q runs two rows past the time stream
      double v = i;
      w.append(q, &v);
    }
    for (int k = 0; k < 6; ++k) {
      double v = 10 + k;
      w.append(fast, &v);
    }
    for (int k = 0; k < 3; ++k) {
      double v = 20 + k;
      w.append(ev, &v);
    }
    w.close();
  }
  ExportOptions partial;
  partial.allow_partial = true;
  ExportRecordings({tmp / "rec"}, ExportFormat::kCsv, tmp / "csv", partial);
  CsvTable time = ReadCsv(tmp / "csv/time.csv");
  ASSERT_EQ(time.names, std::vector<std::string>({"t [s]"}));  // already starts with its time
  CsvTable q = ReadCsv(tmp / "csv/q.csv");
  ASSERT_EQ(q.names, std::vector<std::string>({"t [s]", "a [rad]"}));
  ASSERT_EQ(q.data.rows(), 12);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(q.data(k, 0), time.data(k, 0)) << k;  // bitwise
  EXPECT_NEAR(q.data(10, 0), 0.60, 1e-12);  // past the time stream: 100 Hz on
  EXPECT_NEAR(q.data(11, 0), 0.61, 1e-12);
  EXPECT_EQ(q.data(11, 1), 11.0);
  CsvTable fast = ReadCsv(tmp / "csv/fast.csv");
  ASSERT_EQ(fast.names, std::vector<std::string>({"t [s]", "x"}));
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(fast.data(k, 0), 0.5 + k * 0.005, 1e-12) << k;
  CsvTable ev = ReadCsv(tmp / "csv/ev.csv");  // event stream: row k is sample k
  ASSERT_EQ(ev.data.rows(), 3);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(ev.data(k, 0), time.data(k, 0)) << k;
  EXPECT_EQ(ReadFile(tmp / "csv/markers.csv").rfind("t [s],text\n", 0), 0u);

  // no time recorded at all: the stream's rate gives the time since its first row
  {
    RecordingWriter w;
    w.create(tmp / "untimed", RecordingInfo{});
    int a = w.addStream("a", StreamKind::kCustom, {"x"}, {""}, 10);
    int e = w.addStream("e", StreamKind::kCustom, {"y"}, {""}, 0);
    w.start();
    for (int k = 0; k < 3; ++k) {
      double v = k;
      w.append(a, &v);
      w.append(e, &v);
    }
    w.close();
  }
  ExportRecordings({tmp / "untimed"}, ExportFormat::kCsv, tmp / "csv2");
  EXPECT_EQ(ReadFile(tmp / "csv2/a.csv"), "t [s],x\n0,0\n0.1,1\n0.2,2\n");
  EXPECT_EQ(ReadFile(tmp / "csv2/e.csv"), "t [s],y\nnan,0\nnan,1\nnan,2\n");
}

// Exports to CSV, HDF5 and JSON and lets Debian's h5py, numpy and pandas check
// shapes, names, attributes and values against the closed forms above.
TEST(ExportTest, ExportsReadBackWithPython) {
  if (std::system("/usr/bin/python3 -c 'import h5py, numpy, pandas' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 lacks h5py, numpy or pandas";
  }
  TempDir tmp;
  const int n0 = 200, n1 = 150;
  std::string a = MakeAnalyticRecording(tmp / "rec_a", 0, n0);
  std::string b = MakeAnalyticRecording(tmp / "rec_b", 1, n1);
  ExportRecordings({a}, ExportFormat::kCsv, tmp / "csv");
  ExportRecordings({a, b}, ExportFormat::kCsv, tmp / "csv_multi");
  ExportRecordings({a, b}, ExportFormat::kHdf5, tmp / "demos.hdf5");
  ExportRecordings({a, b}, ExportFormat::kJson, tmp / "demos.json");
  std::string cmd = std::string("/usr/bin/python3 ") + TB_SOURCE_DIR +
                    "/tests/engine/recording/check_export.py" + " --csv " + (tmp / "csv") +
                    " --csv-multi " + (tmp / "csv_multi") + " --hdf5 " + (tmp / "demos.hdf5") +
                    " --json " + (tmp / "demos.json") + " --n0 " + std::to_string(n0) +
                    " --n1 " + std::to_string(n1);
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

}  // namespace
}  // namespace tb
