#include "engine/workflows/ami/arm_retarget.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/model/kinematics.h"
#include "engine/model/urdf_loader.h"
#include "engine/scene/scene.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

// A person facing +x whose calibrated frame is the camera frame (torso at the
// origin, pelvis below, shoulders along y): calibration is the identity.
SkeletonJoints Body(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow, const Eigen::Vector3d& wrist,
                    bool right) {
  SkeletonJoints j;
  for (auto& p : j) p = Eigen::Vector3d(0, 0, 0.1);
  j[size_t(NtuIndex(kNtuSpineMid))] = Eigen::Vector3d::Zero();
  j[size_t(NtuIndex(kNtuSpineBase))] = Eigen::Vector3d(0, 0, -0.3);
  j[size_t(NtuIndex(kNtuLeftShoulder))] = Eigen::Vector3d(0, 0.2, 0.25);
  j[size_t(NtuIndex(kNtuRightShoulder))] = Eigen::Vector3d(0, -0.2, 0.25);
  j[size_t(NtuIndex(right ? kNtuRightShoulder : kNtuLeftShoulder))] = shoulder;
  j[size_t(NtuIndex(right ? kNtuRightElbow : kNtuLeftElbow))] = elbow;
  j[size_t(NtuIndex(right ? kNtuRightWrist : kNtuLeftWrist))] = wrist;
  return j;
}

// The joint angles of the robot at frame f (30 frames/s): a hammering-like
// sweep inside Zeno's limits, elbow always bent (so the upper arm's roll is
// observable).
Eigen::Vector4d ZenoPose(int f) {
  const double t = f / 30.0;
  return Eigen::Vector4d(0.4 + 0.3 * std::sin(2.0 * t), 0.3 + 0.15 * std::sin(1.3 * t + 0.5),
                         0.2 * std::sin(0.9 * t), 1.0 + 0.5 * std::sin(2.5 * t));
}

struct Fixture {
  RobotModel model;
  RobotArm arm;
};

Fixture Zeno() {
  Fixture f;
  f.model = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/zeno/zeno_arm.urdf");
  f.arm = FindRobotArm(f.model, {"shoulder_link", "elbow_link", "hand"}, Eigen::VectorXd::Zero(4), "test", "arm");
  return f;
}

// The person's arm made from the robot's own forward kinematics at `q`,
// scaled 1.4x (upper arm) and 1.3x (forearm): retargeting must give q back.
SkeletonClip ClipFromRobot(const Fixture& z, int frames, std::vector<Eigen::VectorXd>* truth, bool right = true) {
  SkeletonClip clip;
  std::vector<Eigen::Isometry3d> poses;
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd q = ZenoPose(f);
    truth->push_back(q);
    forwardKinematics(z.model, q, poses);
    const Eigen::Vector3d s = poses[size_t(z.arm.shoulder_link)].translation();
    const Eigen::Vector3d e = poses[size_t(z.arm.elbow_link)].translation();
    const Eigen::Vector3d w = poses[size_t(z.arm.wrist_link)].translation();
    const Eigen::Vector3d S(0, right ? -0.2 : 0.2, 0.25), E = S + 1.4 * (e - s), W = E + 1.3 * (w - e);
    clip.frames.push_back({f, Body(S, E, W, right)});
  }
  return clip;
}

TEST(RobotArm, ZenoChainSplitsAtTheElbow) {
  const Fixture z = Zeno();
  // shoulder_alpha, shoulder_beta move the elbow; elbow_theta (the upper
  // arm's roll, on its axis) and elbow_gamma only the wrist.
  EXPECT_EQ(z.arm.upper_dofs, (std::vector<int>{0, 1}));
  EXPECT_EQ(z.arm.lower_dofs, (std::vector<int>{2, 3}));
  EXPECT_NEAR(z.arm.upper_length_m, 0.12, 1e-9);  // zeno_arm.urdf: elbow 0.12 below the shoulder
  EXPECT_NEAR(z.arm.lower_length_m, 0.11, 1e-9);  // hand 0.11 below the elbow
  EXPECT_TRUE(z.arm.right);                        // shoulder at y = -0.105
}

TEST(RetargetSkeleton, RecoversTheJointAnglesTheArmWasMadeFrom) {
  const Fixture z = Zeno();
  std::vector<Eigen::VectorXd> truth;
  const SkeletonClip clip = ClipFromRobot(z, 61, &truth);
  const JointRecording rec = RetargetSkeleton(clip, z.model, z.arm, Eigen::VectorXd::Zero(4), {}, "clip");
  ASSERT_EQ(rec.joints, (std::vector<std::string>{"shoulder_alpha", "shoulder_beta", "elbow_theta", "elbow_gamma"}));
  // 2 s of frames -> 2 / 0.022 = 90.9: samples 0..90
  ASSERT_EQ(rec.samples(), 91);
  EXPECT_DOUBLE_EQ(rec.sample_period_s, 0.022);
  for (int i = 0; i < rec.samples(); ++i) {
    // 22 ms and 1/30 s meet every 1.1 s (sample 50 = frame 33): exact there
    // up to the IK tolerance (1e-7 m on 0.11 m); linear between frames
    // elsewhere (the sweep's curvature over 33 ms: < 2e-3 rad).
    const double t = i * 0.022, fr = t * 30.0;
    const int f0 = int(std::floor(fr + 1e-9));
    const double s = fr - f0;
    const Eigen::VectorXd q = f0 + 1 < int(truth.size()) ? Eigen::VectorXd((1 - s) * truth[size_t(f0)] + s * truth[size_t(f0 + 1)])
                                                         : truth.back();
    const double tol = i % 50 == 0 ? 1e-5 : 2e-3;
    for (int d = 0; d < 4; ++d) EXPECT_NEAR(rec.angles(i, d), q[d], tol) << "sample " << i << " dof " << d;
  }
}

TEST(RetargetSkeleton, BaxterPointsItsArmWhereThePersonDoes) {
  // 7 dofs for two directions: the angles are not unique, the directions are.
  RobotModel m = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/baxter/baxter_arm.urdf");
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.numDofs());
  const RobotArm arm = FindRobotArm(m, {"left_lower_shoulder", "left_lower_elbow", "left_lower_forearm"}, q0, "t", "a");
  EXPECT_FALSE(arm.right);
  SkeletonClip clip;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> dirs;
  for (int f = 0; f < 61; ++f) {
    const double t = f / 30.0;
    // upper arm forward-out and a little down, forearm swinging up and down (waving)
    const Eigen::Vector3d u = Eigen::Vector3d(0.7, 0.5, -0.2 + 0.1 * std::sin(3 * t)).normalized();
    const Eigen::Vector3d v = Eigen::Vector3d(0.5, 0.1, 0.6 + 0.4 * std::sin(6 * t)).normalized();
    const Eigen::Vector3d S(0, 0.2, 0.25), E = S + 0.3 * u, W = E + 0.27 * v;
    clip.frames.push_back({f, Body(S, E, W, false)});
    dirs.emplace_back(u, v);
  }
  const JointRecording rec = RetargetSkeleton(clip, m, arm, q0, {}, "clip");
  std::vector<Eigen::Isometry3d> poses;
  // at the samples on frames (every 1.1 s: sample 50 = frame 33)
  for (int i = 0; i < rec.samples(); i += 50) {
    forwardKinematics(m, rec.angles.row(i).transpose(), poses);
    const Eigen::Vector3d s = poses[size_t(arm.shoulder_link)].translation();
    const Eigen::Vector3d e = poses[size_t(arm.elbow_link)].translation();
    const Eigen::Vector3d w = poses[size_t(arm.wrist_link)].translation();
    const auto& [u, v] = dirs[size_t(i / 50 * 33)];
    EXPECT_LT(std::acos(std::min(1.0, (e - s).normalized().dot(u))), 1e-5) << "sample " << i;
    EXPECT_LT(std::acos(std::min(1.0, (w - e).normalized().dot(v))), 1e-5) << "sample " << i;
  }
}

TEST(RetargetSkeleton, ReadsASkeletonFileThroughTheScene) {
  // zeno_ami's workflow block names the arm; the clip goes through the NTU
  // writer and reader.
  const Fixture z = Zeno();
  std::vector<Eigen::VectorXd> truth;
  const SkeletonClip clip = ClipFromRobot(z, 31, &truth);
  NtuClip file;
  for (const SkeletonFrame& f : clip.frames) {
    NtuBody b;
    b.body_id = 7;
    for (size_t k = 0; k < b.joints.size(); ++k) {
      b.joints[k].position = f.joints[k];
      b.joints[k].tracking_state = kNtuTracked;
    }
    file.frames.push_back({{b}});
  }
  const std::string path = (fs::temp_directory_path() / ("tb_retarget_" + std::to_string(::getpid()) + ".skeleton")).string();
  WriteNtuSkeleton(path, file);
  const RetargetRobot robot = LoadRetargetRobot("zeno_ami");
  const JointRecording rec = LoadAmiRecording(path, &robot);
  fs::remove(path);
  ASSERT_EQ(rec.samples(), 46);  // 1 s
  // 7 significant digits in the file: ~1e-7 m on the positions
  for (int d = 0; d < 4; ++d) EXPECT_NEAR(rec.angles(0, d), truth[0][d], 1e-3) << d;
  // sample 45 at 0.99 s = frame 29.7: between frames 29 and 30
  for (int d = 0; d < 4; ++d) EXPECT_NEAR(rec.angles(45, d), 0.3 * truth[29][d] + 0.7 * truth[30][d], 2e-3) << d;
  ASSERT_FALSE(rec.notes.empty());
  EXPECT_NE(rec.notes[0].find("right arm of 31 skeleton frames retargeted onto"), std::string::npos) << rec.notes[0];
}

TEST(RetargetSkeleton, BadInputNamesTheFile) {
  try {
    LoadAmiRecording("person.skeleton", nullptr);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("person.skeleton: a skeleton clip becomes joint angles of a robot"),
              std::string::npos)
        << e.what();
  }
  const Fixture z = Zeno();
  try {
    FindRobotArm(z.model, {"shoulder_link", "knee", "hand"}, Eigen::VectorXd::Zero(4), "s.json", "workflow.arm_links");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "s.json: workflow.arm_links: no link 'knee' in robot 'zeno_arm'");
  }
  try {
    FindRobotArm(z.model, {"shoulder_link", "hand", "elbow_link"}, Eigen::VectorXd::Zero(4), "s.json", "arm");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("is the chain shoulder, elbow, wrist?"), std::string::npos) << e.what();
  }
  SkeletonClip one;
  std::vector<Eigen::VectorXd> truth;
  one.frames.push_back(ClipFromRobot(z, 1, &truth).frames[0]);
  EXPECT_THROW(RetargetSkeleton(one, z.model, z.arm, Eigen::VectorXd::Zero(4), {}, "c"), UserError);
  ArmRetargetOptions o;
  o.side = "middle";
  EXPECT_THROW(RetargetSkeleton(one, z.model, z.arm, Eigen::VectorXd::Zero(4), o, "c"), UserError);
}

}  // namespace
}  // namespace tb
