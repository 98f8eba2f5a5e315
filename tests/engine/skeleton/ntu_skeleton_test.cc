#include "engine/skeleton/ntu_skeleton.h"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/skeleton/ntu_text.h"

namespace tb {
namespace {

using test::Append;
using test::BodyLines;
using test::Join;
using test::StandingPerson;

const std::string kA = "72057594037931101";  // a real NTU body id (2^56 + 3165)
const std::string kB = "72057594037931102";

// The hand-written file: 3 frames; frame 0 has bodies A and B, frame 1 none,
// frame 2 only A. Line numbers (LF): 1 frame count; 2 body count; A: 3 info,
// 4 "25", 5-29 joints; B: 30 info, 31 "25", 32-56 joints; 57 "0"; 58 "1";
// A: 59 info, 60 "25", 61-85 joints.
std::vector<std::string> HandWrittenLines() {
  std::vector<std::string> l{"3", "2"};
  Append(l, BodyLines(kA, StandingPerson()));
  Append(l, BodyLines(kB, StandingPerson(1.0)));
  l.push_back("0");
  l.push_back("1");
  Append(l, BodyLines(kA, StandingPerson(0.05)));
  return l;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseNtuSkeleton(text, "clip.skeleton");
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(NtuSkeleton, ReadsTheHandWrittenFileWithTwoBodiesAndAnEmptyFrame) {
  const std::vector<std::string> lines = HandWrittenLines();
  ASSERT_EQ(lines.size(), 85u);
  NtuClip clip = ParseNtuSkeleton(Join(lines), "clip.skeleton");
  ASSERT_EQ(clip.frames.size(), 3u);
  ASSERT_EQ(clip.frames[0].bodies.size(), 2u);
  EXPECT_EQ(clip.frames[1].bodies.size(), 0u);
  ASSERT_EQ(clip.frames[2].bodies.size(), 1u);
  const NtuBody& a = clip.frames[0].bodies[0];
  EXPECT_EQ(a.body_id, 72057594037931101ull);  // exact: no detour through double
  EXPECT_EQ(clip.frames[0].bodies[1].body_id, 72057594037931102ull);
  EXPECT_EQ(a.clipped_edges, 0);
  EXPECT_EQ(a.hand_left_confidence, 1);
  EXPECT_EQ(a.hand_left_state, 1);
  EXPECT_EQ(a.hand_right_confidence, 1);
  EXPECT_EQ(a.hand_right_state, 1);
  EXPECT_EQ(a.is_restricted, 0);
  EXPECT_DOUBLE_EQ(a.lean.x(), 0.02764709);
  EXPECT_DOUBLE_EQ(a.lean.y(), 0.05745083);
  EXPECT_EQ(a.tracking_state, 2);
  // joint 5, left shoulder, of body A: (-0.17, 0.18, 3.0)
  const NtuJoint& ls = a.joints[size_t(NtuIndex(kNtuLeftShoulder))];
  EXPECT_DOUBLE_EQ(ls.position.x(), -0.17);
  EXPECT_DOUBLE_EQ(ls.position.y(), 0.18);
  EXPECT_DOUBLE_EQ(ls.position.z(), 3.0);
  EXPECT_DOUBLE_EQ(ls.depth_xy.x(), 250.5);
  EXPECT_DOUBLE_EQ(ls.depth_xy.y(), 200.25);
  EXPECT_DOUBLE_EQ(ls.color_xy.x(), 950.5);
  EXPECT_DOUBLE_EQ(ls.color_xy.y(), 540.25);
  EXPECT_EQ(ls.orientation, Eigen::Vector4d(0.5, -0.5, 0.25, -0.25));
  EXPECT_EQ(ls.tracking_state, kNtuTracked);
  // body B is 1 m along x; frame 2's A 5 cm
  EXPECT_DOUBLE_EQ(clip.frames[0].bodies[1].joints[0].position.x(), 1.0);
  EXPECT_DOUBLE_EQ(clip.frames[2].bodies[0].joints[1].position.x(), 0.05);
}

TEST(NtuSkeleton, CrlfReadsLikeLf) {
  const std::vector<std::string> lines = HandWrittenLines();
  const std::string lf = Join(lines), crlf = Join(lines, "\r\n");
  ASSERT_NE(lf, crlf);
  EXPECT_EQ(FormatNtuSkeleton(ParseNtuSkeleton(crlf, "c")), FormatNtuSkeleton(ParseNtuSkeleton(lf, "l")));
  // no newline at the end, trailing blanks: still the same file
  std::string no_eol = lf.substr(0, lf.size() - 1) + "  \n\n";
  EXPECT_EQ(FormatNtuSkeleton(ParseNtuSkeleton(no_eol, "n")), FormatNtuSkeleton(ParseNtuSkeleton(lf, "l")));
}

TEST(NtuSkeleton, FormatReproducesTheFileAndWritesAtomically) {
  const std::string text = Join(HandWrittenLines());
  NtuClip clip = ParseNtuSkeleton(text, "clip.skeleton");
  EXPECT_EQ(FormatNtuSkeleton(clip), text);
  TempDir dir;
  const std::string path = dir / "out.skeleton";
  WriteNtuSkeleton(path, clip);
  EXPECT_EQ(ReadFile(path), text);
  EXPECT_EQ(FormatNtuSkeleton(ReadNtuSkeleton(path)), text);
}

TEST(NtuSkeleton, MainBodyIsTheOneInMostFramesAndEmptyFramesAreDropped) {
  SkeletonClip clip = ExtractMainBody(ParseNtuSkeleton(Join(HandWrittenLines()), "clip.skeleton"));
  const SkeletonClipInfo& i = clip.info;
  EXPECT_EQ(i.frames, 3);
  EXPECT_EQ(i.valid_frames, 2);
  EXPECT_EQ(i.dropped_no_main_body, 1);
  EXPECT_EQ(i.dropped_untracked_arm_joint, 0);
  EXPECT_EQ(i.dropped_bone_length_jump, 0);
  ASSERT_TRUE(i.has_main_body);
  EXPECT_EQ(i.main_body_id, 72057594037931101ull);
  ASSERT_EQ(i.bodies.size(), 2u);
  EXPECT_EQ(i.bodies[0].frames, 2);
  EXPECT_EQ(i.bodies[1].frames, 1);
  EXPECT_EQ(i.bodies[0].tracked_joints, 50);
  ASSERT_EQ(clip.frames.size(), 2u);
  EXPECT_EQ(clip.frames[0].frame, 0);
  EXPECT_EQ(clip.frames[1].frame, 2);
  EXPECT_DOUBLE_EQ(clip.frames[1].joints[1].x(), 0.05);  // frame 2's body A, not B
  ASSERT_EQ(clip.dropped.size(), 1u);
  EXPECT_EQ(clip.dropped[0].first, 1);
  EXPECT_EQ(clip.dropped[0].second, DropReason::kNoMainBody);
}

TEST(NtuSkeleton, MainBodyTiesGoToTheMostTrackedJointsThenTheFirstSeen) {
  // A and B each in both frames; B listed first, A fully tracked, B has 3 joints inferred
  std::array<int, 25> some_inferred;
  some_inferred.fill(2);
  some_inferred[0] = some_inferred[13] = some_inferred[14] = 1;
  std::vector<std::string> l{"2"};
  for (int f = 0; f < 2; ++f) {
    l.push_back("2");
    Append(l, BodyLines(kB, StandingPerson(1.0), &some_inferred));
    Append(l, BodyLines(kA, StandingPerson()));
  }
  SkeletonClip clip = ExtractMainBody(ParseNtuSkeleton(Join(l), "tie.skeleton"));
  EXPECT_EQ(clip.info.main_body_id, 72057594037931101ull);
  EXPECT_EQ(clip.info.valid_frames, 2);
  EXPECT_DOUBLE_EQ(clip.frames[0].joints[0].x(), 0.0);  // A's joints, not B's

  // fully equal: the first seen (B) wins
  std::vector<std::string> e{"1", "2"};
  Append(e, BodyLines(kB, StandingPerson(1.0)));
  Append(e, BodyLines(kA, StandingPerson()));
  EXPECT_EQ(ExtractMainBody(ParseNtuSkeleton(Join(e), "tie.skeleton")).info.main_body_id, 72057594037931102ull);
}

TEST(NtuSkeleton, FrameWithAnUntrackedArmJointIsDroppedButInferredIsKept) {
  std::array<int, 25> lost_elbow, inferred_wrist;
  lost_elbow.fill(2);
  inferred_wrist.fill(2);
  lost_elbow[size_t(NtuIndex(kNtuRightElbow))] = kNtuNotTracked;
  inferred_wrist[size_t(NtuIndex(kNtuLeftWrist))] = kNtuInferred;
  std::array<int, 25> lost_knee;  // not an arm joint: kept
  lost_knee.fill(2);
  lost_knee[size_t(NtuIndex(kNtuLeftKnee))] = kNtuNotTracked;
  std::vector<std::string> l{"4", "1"};
  Append(l, BodyLines(kA, StandingPerson()));
  l.push_back("1");
  Append(l, BodyLines(kA, StandingPerson(), &lost_elbow));
  l.push_back("1");
  Append(l, BodyLines(kA, StandingPerson(), &inferred_wrist));
  l.push_back("1");
  Append(l, BodyLines(kA, StandingPerson(), &lost_knee));
  SkeletonClip clip = ExtractMainBody(ParseNtuSkeleton(Join(l), "x.skeleton"));
  EXPECT_EQ(clip.info.valid_frames, 3);
  EXPECT_EQ(clip.info.dropped_untracked_arm_joint, 1);
  ASSERT_EQ(clip.dropped.size(), 1u);
  EXPECT_EQ(clip.dropped[0].first, 1);
  EXPECT_EQ(clip.dropped[0].second, DropReason::kUntrackedArmJoint);
}

TEST(NtuSkeleton, ArmBoneLengthJumpOverThirtyPercentOfTheMedianIsDropped) {
  // left forearm 0.25 m in 7 frames, 0.33 m (+32 %) in frame 3, 0.32 m (+28 %) in frame 6
  const double forearm[9] = {0.25, 0.25, 0.25, 0.33, 0.25, 0.25, 0.32, 0.25, 0.25};
  std::vector<std::string> l{"9"};
  for (double f : forearm) {
    l.push_back("1");
    Append(l, BodyLines(kA, StandingPerson(0.0, f)));
  }
  const NtuClip ntu = ParseNtuSkeleton(Join(l), "jump.skeleton");
  SkeletonClip clip = ExtractMainBody(ntu);
  EXPECT_NEAR(clip.info.median_arm_bone_m[1], 0.25, 1e-9);  // left lower
  EXPECT_NEAR(clip.info.median_arm_bone_m[3], 0.25, 1e-9);  // right lower
  EXPECT_NEAR(clip.info.median_arm_bone_m[0], std::hypot(0.03, 0.28), 1e-9);  // left upper
  EXPECT_EQ(clip.info.valid_frames, 8);
  EXPECT_EQ(clip.info.dropped_bone_length_jump, 1);
  ASSERT_EQ(clip.dropped.size(), 1u);
  EXPECT_EQ(clip.dropped[0].first, 3);
  EXPECT_EQ(clip.dropped[0].second, DropReason::kBoneLengthJump);

  SkeletonFilterOptions strict;
  strict.bone_jump_fraction = 0.2;
  SkeletonClip s = ExtractMainBody(ntu, strict);
  EXPECT_EQ(s.info.dropped_bone_length_jump, 2);
}

TEST(NtuSkeleton, NoBodyAtAllHasNoMainBody) {
  SkeletonClip clip = ExtractMainBody(ParseNtuSkeleton("2\n0\n0\n", "empty.skeleton"));
  EXPECT_FALSE(clip.info.has_main_body);
  EXPECT_EQ(clip.info.frames, 2);
  EXPECT_EQ(clip.info.valid_frames, 0);
  EXPECT_EQ(clip.info.dropped_no_main_body, 2);
  EXPECT_TRUE(clip.info.bodies.empty());
  // zero frames is a valid (empty) file
  EXPECT_EQ(ParseNtuSkeleton("0\n", "zero.skeleton").frames.size(), 0u);
}

TEST(NtuSkeleton, TruncatedFileNamesTheLineWhereItEnds) {
  std::vector<std::string> l = HandWrittenLines();
  l.resize(40);  // body B's joints 1-9 (lines 32-40) present
  EXPECT_EQ(ErrorOf(Join(l)),
            "clip.skeleton: line 41: file ends before joint 10 of body 2 in frame 1 of 3 (truncated file?)");
  l = HandWrittenLines();
  l.resize(31);  // body B's joint count is the last line
  EXPECT_EQ(ErrorOf(Join(l)),
            "clip.skeleton: line 32: file ends before joint 1 of body 2 in frame 1 of 3 (truncated file?)");
  l = HandWrittenLines();
  l[0] = "4";
  EXPECT_EQ(ErrorOf(Join(l)),
            "clip.skeleton: line 86: file ends before frame 4 of 4 (line 1 says 4 frames; truncated file?)");
  // cut inside a line: that line has too few values
  std::string text = Join(HandWrittenLines());
  text = text.substr(0, text.find('\n', text.find("\n", 0) + 1) + 1 + 30);  // line 3 cut short
  EXPECT_NE(ErrorOf(text).find("clip.skeleton: line 3: expected 10 values (the body info line), got"),
            std::string::npos)
      << ErrorOf(text);
}

TEST(NtuSkeleton, JointLineWithElevenValuesNamesItsLine) {
  std::vector<std::string> l = HandWrittenLines();
  l[6] = l[6].substr(0, l[6].rfind(' '));  // line 7: joint 3 of body A without its tracking state
  EXPECT_EQ(ErrorOf(Join(l)), "clip.skeleton: line 7: expected 12 values, got 11");
  l = HandWrittenLines();
  l[30] = l[31];  // line 31 (body B's joint count) replaced by a joint line
  EXPECT_EQ(ErrorOf(Join(l)), "clip.skeleton: line 31: expected 1 value (the joint count), got 12");
  l = HandWrittenLines();
  l[31] += " 7";  // line 32: 13 values, CRLF file
  EXPECT_EQ(ErrorOf(Join(l, "\r\n")), "clip.skeleton: line 32: expected 12 values, got 13");
}

TEST(NtuSkeleton, BodyCountBeyondTheFileIsAnError) {
  std::vector<std::string> l = HandWrittenLines();
  l[57] = "2";  // frame 3 says 2 bodies, the file ends after one
  EXPECT_EQ(ErrorOf(Join(l)),
            "clip.skeleton: line 58: body count 2 runs past the end of the file (only 1 body follows, in frame 3 of "
            "3)");
  l = HandWrittenLines();
  l[1] = "3";  // frame 1 says 3 bodies: the next frame's body count is read as a body
  EXPECT_EQ(ErrorOf(Join(l)),
            "clip.skeleton: line 57: expected a body info line of 10 values, got 1 (does the body count 3 on line 2 "
            "say too many?)");
  l = HandWrittenLines();
  l[1] = "-1";
  EXPECT_EQ(ErrorOf(Join(l)),
            "clip.skeleton: line 2: the body count must be a whole number in 0..2147483647, got '-1'");
}

TEST(NtuSkeleton, NonNumbersNanAndOtherBadValuesNameTheLine) {
  auto with = [](int line, int value, const std::string& token) {
    std::vector<std::string> l = HandWrittenLines();
    std::string& s = l[size_t(line - 1)];
    std::vector<std::string> parts;
    size_t b = 0;
    while (b <= s.size()) {
      size_t e = s.find(' ', b);
      if (e == std::string::npos) e = s.size();
      parts.push_back(s.substr(b, e - b));
      b = e + 1;
    }
    parts[size_t(value - 1)] = token;
    s.clear();
    for (size_t i = 0; i < parts.size(); ++i) s += (i ? " " : "") + parts[i];
    return ErrorOf(Join(l));
  };
  EXPECT_EQ(with(10, 1, "abc"), "clip.skeleton: line 10: value 1 is not a number 'abc'");
  EXPECT_EQ(with(12, 2, "nan"), "clip.skeleton: line 12: value 2 is not finite 'nan'");
  EXPECT_EQ(with(12, 3, "NaN"), "clip.skeleton: line 12: value 3 is not finite 'NaN'");
  EXPECT_EQ(with(13, 1, "inf"), "clip.skeleton: line 13: value 1 is not finite 'inf'");
  EXPECT_EQ(with(14, 1, "1e400"), "clip.skeleton: line 14: value 1 is out of range '1e400'");
  EXPECT_EQ(with(15, 3, "3.0m"), "clip.skeleton: line 15: value 3 is not a number '3.0m'");
  EXPECT_EQ(with(9, 12, "3"), "clip.skeleton: line 9: the tracking state must be a whole number in 0..2, got '3'");
  EXPECT_EQ(with(3, 1, "body7"), "clip.skeleton: line 3: value 1 (bodyID) is not a whole number 'body7'");
  EXPECT_EQ(with(4, 1, "24"), "clip.skeleton: line 4: expected 25 joints (Kinect v2), got 24");
  EXPECT_EQ(with(1, 1, "2.5"), "clip.skeleton: line 1: the frame count must be a whole number in 0..2147483647, got '2.5'");
  // a leading '+' is a number, as strtod reads it
  EXPECT_EQ(with(10, 1, "+0.5"), "(no error)");
}

TEST(NtuSkeleton, OtherBrokenFiles) {
  EXPECT_EQ(ErrorOf(""), "clip.skeleton: empty file: expected the frame count on the first line");
  EXPECT_EQ(ErrorOf("\n \r\n"), "clip.skeleton: empty file: expected the frame count on the first line");
  std::vector<std::string> l = HandWrittenLines();
  l[0] = "2";
  EXPECT_EQ(ErrorOf(Join(l)), "clip.skeleton: line 58: unexpected content after the last frame (line 1 says 2 frames)");
  EXPECT_EQ(ErrorOf("frame,x,y\n1,2,3\n"), "clip.skeleton: line 1: value 1 is not a number 'frame,x,y'");
  EXPECT_EQ(ErrorOf("3 2\n"), "clip.skeleton: line 1: expected 1 value (the frame count), got 2");
  try {
    ReadNtuSkeleton("/nonexistent/clip.skeleton");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/clip.skeleton: cannot open: file does not exist or is not readable");
  }
}

TEST(NtuSkeleton, DamagedFilesNeverCrashOnlyThrowUserError) {
  const std::string good = Join(HandWrittenLines());
  std::mt19937_64 rng(3);
  const char junk[] = {'\0', '\n', '\r', ' ', '-', '.', 'e', '9', 'x', '\xff'};
  int errors = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text = good;
    if (trial % 2 == 0) text.resize(rng() % text.size());  // cut anywhere
    for (int k = int(rng() % 4); k > 0; --k) text[rng() % text.size()] = junk[rng() % sizeof junk];
    try {
      NtuClip clip = ParseNtuSkeleton(text, "damaged.skeleton");
      SkeletonClip c = ExtractMainBody(clip);
      EXPECT_LE(c.info.valid_frames, 3);
    } catch (const UserError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("damaged.skeleton: ", 0), 0u) << e.what();
      for (char c : std::string(e.what()))
        ASSERT_TRUE(c >= 0x20 && c < 0x7f) << "one printable line: " << e.what();
    }
  }
  EXPECT_GT(errors, 1000);
}

TEST(NtuSkeleton, DropReasonNames) {
  EXPECT_STREQ(DropReasonName(DropReason::kNoMainBody), "no_main_body");
  EXPECT_STREQ(DropReasonName(DropReason::kUntrackedArmJoint), "untracked_arm_joint");
  EXPECT_STREQ(DropReasonName(DropReason::kBoneLengthJump), "bone_length_jump");
}

}  // namespace
}  // namespace tb
