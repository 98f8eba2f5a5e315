// Taught-frame CSVs: a round trip, clip paths relative to the CSV, and broken
// rows named by line.
#include "engine/workflows/teachme/taught_frames.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kHeader =
    "clip,frame,LShoulderPitch,LShoulderRoll,LElbowYaw,LElbowRoll,LWristYaw,RShoulderPitch,RShoulderRoll,RElbowYaw,"
    "RElbowRoll,RWristYaw\n";

TEST(TaughtFrames, RoundTripAndRelativeClips) {
  TempDir dir;
  fs::create_directories(dir / "clips");
  SkeletonGeneratorOptions g;
  g.frames = 20;
  g.passer_by_probability = 0;
  g.glitch_rate = 0;
  g.empty_start_probability = 0;
  const GeneratedClip clip = GenerateSkeletonClip(TestNao(), g);
  WriteNtuSkeleton(dir / "clips/a.skeleton", clip.clip);
  std::vector<TaughtRow> rows;
  for (int f : {3, 7, 11}) {
    TaughtRow r;
    r.clip = "clips/a.skeleton";
    r.frame = f;
    r.q = clip.teacher.row(f).transpose();
    rows.push_back(r);
  }
  WriteTaughtCsv(dir / "taught.csv", rows);
  EXPECT_EQ(ReadFile(dir / "taught.csv").rfind("# teachbench taught frames, version 1\nclip,frame,", 0), 0u);
  const std::vector<TaughtRow> back = ReadTaughtCsv(dir / "taught.csv");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].clip, "clips/a.skeleton");
  EXPECT_EQ(back[1].clip_path, dir / "clips/a.skeleton");
  EXPECT_EQ(back[1].frame, 7);
  EXPECT_EQ(back[1].line, 4);
  EXPECT_LT((back[2].q - rows[2].q).cwiseAbs().maxCoeff(), 1e-9);
  const SkeletonFrameSet set = LoadTaughtFrames(dir / "taught.csv", back);
  ASSERT_EQ(set.rows(), 3);
  EXPECT_EQ(set.frame[2], 11);
  EXPECT_EQ(set.clips.size(), 1u);
  EXPECT_LT((set.teacher.row(0).transpose() - rows[0].q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(TaughtFrames, BrokenRowsNameTheLine) {
  TempDir dir;
  const std::string p = dir / "t.csv";
  WriteFileAtomic(p, "clip,frame,a\n");
  EXPECT_NE(ErrorOf([&] { ReadTaughtCsv(p); }).find(p + ": line 1: expected the header clip,frame,LShoulderPitch"),
            std::string::npos);
  WriteFileAtomic(p, std::string(kHeader) + "x.skeleton,2,0,0,0,0,0,0,0,0,0\n");
  EXPECT_EQ(ErrorOf([&] { ReadTaughtCsv(p); }), p + ": line 2: expected 12 values, got 11");
  WriteFileAtomic(p, std::string(kHeader) + "x.skeleton,-1,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_EQ(ErrorOf([&] { ReadTaughtCsv(p); }), p + ": line 2, column 2 ('frame'): expected a frame index >= 0, got '-1'");
  WriteFileAtomic(p, std::string(kHeader) + "\nx.skeleton,1,0,0,0,0,nan,0,0,0,0,0\n");
  EXPECT_EQ(ErrorOf([&] { ReadTaughtCsv(p); }),
            p + ": line 3, column 7 ('LWristYaw'): expected a joint angle in rad, got 'nan'");
  WriteFileAtomic(p, "# teachbench taught frames, version 9\n" + std::string(kHeader));
  EXPECT_EQ(ErrorOf([&] { ReadTaughtCsv(p); }),
            p + ": line 1: taught-frame file version 9 is newer than this teachbench reads (1)");
  WriteFileAtomic(p, std::string(kHeader) + "missing.skeleton,1,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_EQ(ErrorOf([&] { LoadTaughtFrames(p, ReadTaughtCsv(p)); }),
            p + ": line 2: clip not found: " + dir / "missing.skeleton" + " (clip paths are relative to the CSV)");
  // a truncated skeleton: its own line, and the CSV row that named it
  WriteFileAtomic(dir / "cut.skeleton", "3\n1\n");
  WriteFileAtomic(p, std::string(kHeader) + "cut.skeleton,0,0,0,0,0,0,0,0,0,0,0\n");
  const std::string e = ErrorOf([&] { LoadTaughtFrames(p, ReadTaughtCsv(p)); });
  EXPECT_EQ(e.rfind(dir / "cut.skeleton: line ", 0), 0u) << e;
  EXPECT_NE(e.find("(named by " + p + ": line 2)"), std::string::npos) << e;
}

}  // namespace
}  // namespace tb
