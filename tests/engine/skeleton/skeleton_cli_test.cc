// `teachbench skeleton info|calibrate|generate` through the real executable:
// exit codes, JSON shape, files written, one-line errors.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/csv.h"
#include "tests/common/exec.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using test::Exec;
using test::ExecResult;

const std::string kExe = TB_TEACHBENCH_EXE;
const std::string kClips = std::string(TB_ASSETS_DIR) + "/skeletons/";

ExecResult Teachbench(const std::string& args) { return Exec(kExe + " " + args); }

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(SkeletonCli, InfoJsonOfABundledClipWithAPasserBy) {
  ExecResult r = Teachbench("skeleton info " + kClips + "waving_s01.skeleton --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["valid_frames"], 60);
  EXPECT_EQ(j["bodies_seen"], 2);
  ASSERT_EQ(j["bodies"].size(), 2u);
  EXPECT_EQ(j["main_body_id"], j["bodies"][0]["body_id"]);
  EXPECT_EQ(j["bodies"][0]["frames"], 60);
  EXPECT_EQ(j["bodies"][1]["frames"], 22);
  for (const char* k : {"no_main_body", "untracked_arm_joint", "bone_length_jump"})
    EXPECT_EQ(j["dropped"][k], 0) << k;
  EXPECT_TRUE(j["median_arm_bone_m"]["left_upper"].is_number());
  EXPECT_EQ(j["degenerate_calibration_frames"], 0);

  r = Teachbench("skeleton info " + kClips + "waving_s04.skeleton --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid_frames"], 58);
  EXPECT_EQ(j["dropped"]["untracked_arm_joint"], 2);

  r = Teachbench("skeleton info " + kClips + "saluting_s02.skeleton");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("60 frames, 59 valid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 with an arm bone length jump"), std::string::npos) << r.out;
}

TEST(SkeletonCli, GenerateThenCalibrate) {
  TempDir dir;
  const std::string clip = dir / "w.skeleton", teacher = dir / "w.csv", cal = dir / "cal.csv";
  ExecResult r = Teachbench("skeleton generate --motion saluting --frames 45 --subject 2 --seed 7 --out " + clip +
                     " --teacher " + teacher + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json g = nlohmann::json::parse(r.out);
  EXPECT_EQ(g["frames"], 45);
  EXPECT_EQ(g["motion"], "saluting");
  EXPECT_TRUE(g["glitch_frames"].is_array());
  CsvTable t = ReadCsv(teacher);
  ASSERT_EQ(t.names.size(), 11u);
  EXPECT_EQ(t.names[0], "frame");
  EXPECT_EQ(t.names[1], "LShoulderPitch");
  EXPECT_EQ(t.names[10], "RWristYaw");
  EXPECT_EQ(t.data.rows(), 45);

  r = Teachbench("skeleton calibrate " + clip + " --out " + cal);
  ASSERT_EQ(r.code, 0) << r.err;
  CsvTable c = ReadCsv(cal);
  ASSERT_EQ(c.names.size(), 76u);
  EXPECT_EQ(c.names[1], "j1_x");
  EXPECT_EQ(c.names[75], "j25_z");
  nlohmann::json info = nlohmann::json::parse(Teachbench("skeleton info " + clip + " --json").out);
  EXPECT_EQ(c.data.rows(), info["valid_frames"].get<int>());
  // frame column: the 0-based file indices without the glitch and empty frames
  std::vector<int> kept;
  for (int f = 0; f < 45; ++f) {
    bool bad = false;
    for (const auto& key : {"glitch_frames", "empty_frames"})
      for (const auto& x : g[key]) bad = bad || x.get<int>() == f;
    if (!bad) kept.push_back(f);
  }
  ASSERT_EQ(c.data.rows(), int(kept.size()));
  for (int i = 0; i < c.data.rows(); ++i) EXPECT_EQ(c.data(i, 0), kept[size_t(i)]);
  // spine mid (joint 2) is the origin of every row
  for (int i = 0; i < c.data.rows(); ++i) EXPECT_NEAR((c.data.block<1, 3>(i, 4).norm()), 0, 1e-9);

  // the same command twice writes the same bytes
  const std::string again = dir / "again.skeleton";
  ASSERT_EQ(Teachbench("skeleton generate --motion saluting --frames 45 --subject 2 --seed 7 --out " + again).code, 0);
  EXPECT_EQ(ReadFile(again), ReadFile(clip));
}

TEST(SkeletonCli, RefusesToOverwriteWithoutTheFlag) {
  TempDir dir;
  const std::string clip = dir / "w.skeleton", cal = dir / "cal.csv";
  ASSERT_EQ(Teachbench("skeleton generate --motion waving --frames 10 --out " + clip).code, 0);
  const std::string before = ReadFile(clip);
  ExecResult r = Teachbench("skeleton generate --motion waving --frames 12 --out " + clip);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "teachbench: error: " + clip + ": already exists; pass --overwrite to replace it\n");
  EXPECT_EQ(ReadFile(clip), before);
  EXPECT_EQ(Teachbench("skeleton generate --motion waving --frames 12 --out " + clip + " --overwrite").code, 0);
  EXPECT_NE(ReadFile(clip), before);

  ASSERT_EQ(Teachbench("skeleton calibrate " + clip + " --out " + cal).code, 0);
  r = Teachbench("skeleton calibrate " + clip + " --out " + cal);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("already exists"), std::string::npos);
  EXPECT_EQ(Teachbench("skeleton calibrate " + clip + " --out " + cal + " --overwrite").code, 0);

  // an existing teacher file stops the generator before it writes anything
  const std::string other = dir / "x.skeleton";
  r = Teachbench("skeleton generate --motion waving --frames 10 --out " + other + " --teacher " + cal);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(other));
}

TEST(SkeletonCli, BrokenFilesGiveOneLineNamingTheFileAndLine) {
  TempDir dir;
  const std::string good = ReadFile(kClips + "saluting_s03.skeleton");
  // truncated after line 40
  size_t pos = 0;
  for (int i = 0; i < 40; ++i) pos = good.find('\n', pos) + 1;
  const std::string truncated = dir / "truncated.skeleton";
  std::ofstream(truncated) << good.substr(0, pos);
  ExecResult r = Teachbench("skeleton info " + truncated);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err, "teachbench: error: " + truncated +
                       ": line 41: file ends before joint 9 of body 1 in frame 2 of 60 (truncated file?)\n");

  // line 10 with 11 values
  std::string eleven = good;
  size_t l10 = 0;
  for (int i = 0; i < 9; ++i) l10 = eleven.find('\n', l10) + 1;
  const size_t end = eleven.find('\n', l10);
  const size_t last_space = eleven.rfind(' ', end);
  eleven.erase(last_space, end - last_space);
  const std::string bad = dir / "eleven.skeleton";
  std::ofstream(bad) << eleven;
  r = Teachbench("skeleton calibrate " + bad + " --out " + (dir / "o.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "teachbench: error: " + bad + ": line 10: expected 12 values, got 11\n");
  EXPECT_FALSE(fs::exists(dir / "o.csv"));

  r = Teachbench("skeleton info " + (dir / "missing.skeleton"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.err), 1);

  r = Teachbench("skeleton generate --motion dancing --frames 10 --out " + (dir / "d.skeleton"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "teachbench: error: --motion: expected waving or saluting, got 'dancing'\n");
  r = Teachbench("skeleton generate --motion waving --frames 0 --out " + (dir / "d.skeleton"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "teachbench: error: --frames: expected at least 1 frame, got 0\n");
  r = Teachbench("skeleton generate --motion waving --out " + (dir / "d.skeleton"));  // --frames is required
  EXPECT_EQ(r.code, 2);
}

}  // namespace
}  // namespace tb
