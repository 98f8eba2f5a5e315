#include "engine/workflows/bed_bathing/wipe_demo.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"

namespace tb {
namespace {

PersonBody BundledPerson(const std::string& arm) {
  SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
  desc.person.arm_pose = arm;
  return MakePerson(desc.person);
}

// Signed distance of p to the union of the right arm's parts (independent of
// the generator's ray casting): min over capsules of |p - segment| - radius.
double ArmSignedDistance(const PersonBody& person, const Eigen::Vector3d& p) {
  double best = 1e9;
  for (const PersonPart& part : person.parts) {
    if (part.name.rfind("right_", 0) != 0 || part.name.find("thigh") != std::string::npos ||
        part.name.find("shin") != std::string::npos || part.name.find("foot") != std::string::npos)
      continue;
    const Geometry& g = part.geometry;
    Eigen::Vector3d c = g.origin.translation(), a = c, b = c;
    if (g.type == GeometryType::kCapsule) {
      Eigen::Vector3d half = g.origin.linear().col(2) * g.size.y() / 2;
      a = c - half;
      b = c + half;
    }
    Eigen::Vector3d ab = b - a;
    double s = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + s * ab)).norm() - g.size.x());
  }
  return best;
}

TEST(WipeDemo, BundledFilesAreWhatTheGeneratorWrites) {
  const std::string dir = ::testing::TempDir();
  std::vector<std::string> paths = WriteBundledWipeDemo(dir);
  CsvTable fresh = ReadCsv(paths[0]);
  CsvTable bundled = ReadCsv(BundledWipeDemoPath());
  ASSERT_EQ(fresh.names, bundled.names);
  ASSERT_EQ(fresh.data.rows(), bundled.data.rows());
  EXPECT_LT((fresh.data - bundled.data).cwiseAbs().maxCoeff(), 1e-9);
  WipePairsFile a = LoadWipePairs(paths[1]), b = LoadWipePairs(BundledWipePairsPath());
  EXPECT_DOUBLE_EQ(a.descending.t_elbow, b.descending.t_elbow);
  EXPECT_DOUBLE_EQ(a.ascending.t1, b.ascending.t1);
  ASSERT_EQ(a.straight.size(), 4u);
  ASSERT_EQ(a.flexed.size(), 4u);
  for (size_t m = 0; m < 4; ++m) {
    ASSERT_EQ(a.flexed[m].segments.size(), b.flexed[m].segments.size());
    EXPECT_EQ(a.straight[m].name, b.straight[m].name);
    EXPECT_LT((a.straight[m].segments[0].start - b.straight[m].segments[0].start).norm(), 1e-12);
    EXPECT_LT((a.flexed[m].segments[1].goal - b.flexed[m].segments[1].goal).norm(), 1e-12);
  }
}

TEST(WipeDemo, ClothSlidesOnTheSkinFacingIt) {
  const PersonBody person = BundledPerson("straight");
  WipeDemoOptions o;
  WipeDemo demo = GenerateWipeDemo(person, o);
  const Trajectory& t = demo.trajectory;
  ASSERT_EQ(t.samples(), 211);  // 2.4 s + 1.8 s at 0.02 s, both ends included
  for (Eigen::Index k = 0; k < t.samples(); ++k) {
    Eigen::Vector4d qv = t.positions.row(k).tail<4>().transpose();
    EXPECT_NEAR(qv.norm(), 1.0, 1e-9);
    Eigen::Quaterniond q(qv[0], qv[1], qv[2], qv[3]);
    Eigen::Vector3d z = q.toRotationMatrix().col(2);
    Eigen::Vector3d centre = t.positions.row(k).head<3>().transpose();
    // the flat bottom face rests on the skin: its deepest point along the
    // cloth's length is press_depth inside (it bridges the elbow step)
    const Eigen::Vector3d x = q.toRotationMatrix().col(0);
    double deepest = 1e9;
    for (int i = -20; i <= 20; ++i)
      deepest = std::min(deepest, ArmSignedDistance(person, centre + o.cloth_half_thickness_m * z +
                                                                o.cloth_half_length_m * i / 20.0 * x));
    // 0.5 mm: the generator samples the cloth length at 17 points
    EXPECT_NEAR(deepest, -o.press_depth_m, 5e-4) << "sample " << k;
    EXPECT_LT(z.z(), -0.9) << "cloth must face down into the arm, sample " << k;
    if (k > 0) {
      EXPECT_GE(qv.dot(t.positions.row(k - 1).tail<4>().transpose()), 0.0);
    }
  }
  // descending ends at the wrist end, ascending back at the shoulder end
  const ArmAxis arm = RightArmAxis(person);
  Eigen::Vector3d end_desc = t.positions.row(120).head<3>().transpose();
  Eigen::Vector3d end_asc = t.positions.row(210).head<3>().transpose();
  EXPECT_NEAR((end_desc - arm.fore_b).head<2>().norm(), o.end_offset_m, 1e-3);
  EXPECT_NEAR((end_asc - arm.upper_a).head<2>().norm(), o.start_offset_m, 1e-3);
  EXPECT_DOUBLE_EQ(demo.descending.t1, 2.4);
  EXPECT_GT(demo.descending.t_elbow, 0.5);
  EXPECT_LT(demo.descending.t_elbow, 2.0);
}

TEST(WipeDemo, SecondPairIsRotatedAboutTheArm) {
  const PersonBody person = BundledPerson("straight");
  WipeDemoOptions o;
  auto motions = MakeWipeMotions(person, false, o);
  ASSERT_EQ(motions.size(), 4u);
  EXPECT_EQ(motions[0].name, "descending 1");
  EXPECT_EQ(motions[3].name, "ascending 2");
  const ArmAxis arm = RightArmAxis(person);
  Eigen::Vector3d d = (arm.upper_b - arm.upper_a).normalized();
  Eigen::Vector3d axis_point = arm.upper_a + o.start_offset_m * d;
  Eigen::Vector3d r1 = motions[0].segments[0].start.head<3>() - axis_point;
  Eigen::Vector3d r2 = motions[2].segments[0].start.head<3>() - axis_point;
  double angle = std::acos(r1.normalized().dot(r2.normalized())) * 180 / M_PI;
  EXPECT_NEAR(angle, o.second_pair_deg, 0.5);
  EXPECT_GT(r2.y(), r1.y());  // towards the outer (+y) side
  // ascending runs the same pair backwards
  EXPECT_EQ(motions[1].segments[0].start, motions[0].segments[0].goal);
  EXPECT_EQ(motions[1].segments[0].goal, motions[0].segments[0].start);
}

TEST(WipeDemo, FlexedMotionsSplitAtTheElbow) {
  const PersonBody person = BundledPerson("flexed");
  auto motions = MakeWipeMotions(person, true);
  ASSERT_EQ(motions.size(), 4u);
  for (const WipeMotionSpec& m : motions) {
    ASSERT_EQ(m.segments.size(), 2u);
    EXPECT_EQ(m.segments[0].goal, m.segments[1].start);
  }
  // the descending elbow pose sits above the elbow landmark
  Eigen::Vector3d elbow = motions[0].segments[0].goal.head<3>();
  EXPECT_LT((elbow - person.right_elbow).head<2>().norm(), 0.01);
  EXPECT_EQ(motions[0].segments[0].part, "upper_arm");
  EXPECT_EQ(motions[1].segments[0].part, "forearm");
}

TEST(WipeDemo, SegmentsSliceTheStrokes) {
  const PersonBody person = BundledPerson("straight");
  WipeDemo demo = GenerateWipeDemo(person);
  WipeSegmentSpec s{"descending", "upper_arm", {}, {}};
  Trajectory upper = SegmentDemo(demo, s);
  s.part = "forearm";
  Trajectory fore = SegmentDemo(demo, s);
  EXPECT_EQ(upper.times[0], 0.0);
  EXPECT_NEAR(upper.times[upper.samples() - 1], demo.descending.t_elbow, 1e-9);
  EXPECT_EQ(upper.samples() + fore.samples() - 1, 121);  // the elbow sample is shared
  EXPECT_EQ(upper.positions.row(upper.samples() - 1), fore.positions.row(0));
}

// The start/goal pairs file: a misspelt arm pose or segment key is refused.
TEST(WipeDemo, PairsFileUnknownKeysAreRefused) {
  const std::string good = WipePairsToJson(LoadWipePairs(BundledWipePairsPath()));
  auto error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      WipePairsFromJson(text, "p.json");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("\"flexed\"", "\"flexd\": [], \"flexed\"").find(": arms.flexd: unknown key; did you mean 'flexed'?"),
            std::string::npos);
  EXPECT_NE(error("\"part\"", "\"prt\": 1, \"part\"").find(": arms.flexed[0].segments[0].prt: unknown key; did you mean 'part'?"),
            std::string::npos)
      << error("\"part\"", "\"prt\": 1, \"part\"");
  EXPECT_EQ(error("\"poses\"", "\"poses\""), "no error");
}

}  // namespace
}  // namespace tb
