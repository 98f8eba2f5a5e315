#include "engine/model/urdf_loader.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/model/test_util.h"

namespace tb {
namespace {

using ::testing::HasSubstr;
using testing_util::EnvGuard;
using testing_util::ScratchDir;

const std::string kRobots = std::string(TB_ASSETS_DIR) + "/robots/";

// The message of the UserError that `f` throws ("" if it throws none).
template <typename F>
std::string UserErrorOf(F f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

std::string Robot(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"test_bot\">\n" + body + "\n</robot>\n";
}

const char* kTwoLinks = R"(
  <link name="base"/>
  <link name="arm"/>
)";

std::string JointXml(const std::string& name, const std::string& type,
                     const std::string& parent = "base", const std::string& child = "arm") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"5\" "
         "velocity=\"2\"/></joint>";
}

TEST(UrdfLoader, NaoUpperBody) {
  const RobotModel m = LoadUrdf(kRobots + "nao/nao_upper.urdf");
  EXPECT_EQ(m.name, "nao_upper");
  ASSERT_EQ(m.numDofs(), 10);
  const char* names[] = {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
                         "LWristYaw",      "RShoulderPitch", "RShoulderRoll", "RElbowYaw",
                         "RElbowRoll",     "RWristYaw"};
  for (int d = 0; d < 10; ++d) EXPECT_EQ(m.dofJoint(d).name, names[d]) << d;
  EXPECT_EQ(m.links[0].name, "torso");
  // limits from the brief (rad), right roll joints mirrored
  const auto& lsr = m.joints[m.jointIndex("LShoulderRoll")];
  EXPECT_DOUBLE_EQ(lsr.lower, -0.314159);
  EXPECT_DOUBLE_EQ(lsr.upper, 1.32645);
  const auto& rsr = m.joints[m.jointIndex("RShoulderRoll")];
  EXPECT_DOUBLE_EQ(rsr.lower, -1.32645);
  EXPECT_DOUBLE_EQ(rsr.upper, 0.314159);
  const auto& ler = m.joints[m.jointIndex("LElbowRoll")];
  EXPECT_DOUBLE_EQ(ler.lower, -1.54462);
  EXPECT_DOUBLE_EQ(ler.upper, -0.0349066);
  const auto& rer = m.joints[m.jointIndex("RElbowRoll")];
  EXPECT_DOUBLE_EQ(rer.lower, 0.0349066);
  EXPECT_DOUBLE_EQ(rer.upper, 1.54462);
  EXPECT_DOUBLE_EQ(m.joints[m.jointIndex("LWristYaw")].upper, 1.82387);
  EXPECT_DOUBLE_EQ(m.joints[m.jointIndex("RShoulderPitch")].lower, -2.08567);
  EXPECT_TRUE(m.joints[m.jointIndex("LShoulderPitch")].axis.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(m.joints[m.jointIndex("LElbowYaw")].axis.isApprox(Eigen::Vector3d::UnitX()));

  // the head is an OBJ referenced by package://, resolved to a real file
  const Link& head = m.links[m.linkIndex("Head")];
  ASSERT_EQ(head.visuals.size(), 1u);
  EXPECT_EQ(head.visuals[0].type, GeometryType::kMesh);
  EXPECT_TRUE(std::filesystem::is_regular_file(head.visuals[0].mesh_path));
  EXPECT_THAT(head.visuals[0].mesh_path, HasSubstr("nao/meshes/head.obj"));
  // named robot-level material
  EXPECT_TRUE(head.visuals[0].rgba.isApprox(Eigen::Vector4f(0.95f, 0.95f, 0.93f, 1.0f)));
  // both hands share the hand mesh
  const Link& rh = m.links[m.linkIndex("r_gripper")];
  EXPECT_EQ(rh.visuals[0].mesh_path, m.links[m.linkIndex("l_gripper")].visuals[0].mesh_path);
  EXPECT_THAT(rh.visuals[0].mesh_path, HasSubstr("nao/meshes/hand.obj"));
  // every link has mass; parents come first
  for (size_t i = 0; i < m.links.size(); ++i) {
    EXPECT_GT(m.links[i].inertial.mass, 0.0) << m.links[i].name;
    if (m.links[i].parent_joint >= 0) {
      const Joint& j = m.joints[m.links[i].parent_joint];
      EXPECT_EQ(j.child_link, static_cast<int>(i));
      EXPECT_LT(j.parent_link, static_cast<int>(i));
    }
  }
}

TEST(UrdfLoader, SawyerArmWithWashclothTool) {
  const RobotModel m = LoadUrdf(kRobots + "sawyer/sawyer_arm.urdf");
  ASSERT_EQ(m.numDofs(), 7);
  const double lower[] = {-3.0503, -3.8095, -3.0426, -3.0439, -2.9761, -2.9761, -4.7124};
  const double upper[] = {3.0503, 2.2736, 3.0426, 3.0439, 2.9761, 2.9761, 4.7124};
  const double effort[] = {80, 80, 40, 40, 9, 9, 9};
  const double velocity[] = {1.74, 1.328, 1.957, 1.957, 3.485, 3.485, 4.545};
  for (int d = 0; d < 7; ++d) {
    const Joint& j = m.dofJoint(d);
    EXPECT_EQ(j.name, "right_j" + std::to_string(d));
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_TRUE(j.axis.isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_DOUBLE_EQ(j.lower, lower[d]);
    EXPECT_DOUBLE_EQ(j.upper, upper[d]);
    EXPECT_DOUBLE_EQ(j.effort, effort[d]);
    EXPECT_DOUBLE_EQ(j.velocity, velocity[d]);
  }
  EXPECT_EQ(m.links[0].name, "base");
  const char* tool[] = {"tool_handle", "tool_pad", "tool_cloth"};
  const Eigen::Vector3d sizes[] = {{0.04, 0.04, 0.06}, {0.10, 0.05, 0.01}, {0.09, 0.04, 0.005}};
  int prev = m.linkIndex("right_hand");
  ASSERT_GE(prev, 0);
  for (int k = 0; k < 3; ++k) {
    const int li = m.linkIndex(tool[k]);
    ASSERT_GE(li, 0) << tool[k];
    const Link& l = m.links[li];
    ASSERT_EQ(l.collisions.size(), 1u);
    EXPECT_EQ(l.collisions[0].type, GeometryType::kBox);
    EXPECT_TRUE(l.collisions[0].size.isApprox(sizes[k])) << tool[k];
    // stacked: each piece hangs off the previous one, further along +z
    const Joint& j = m.joints[l.parent_joint];
    EXPECT_EQ(j.type, JointType::kFixed);
    EXPECT_EQ(j.parent_link, prev);
    EXPECT_GT(j.origin.translation().z(), 0.0);
    prev = li;
  }
  // handle 0.06 + pad 0.01 + cloth 0.005 = 0.075 m: the cloth's far face
  const Joint& pad = m.joints[m.links[m.linkIndex("tool_pad")].parent_joint];
  const Joint& cloth = m.joints[m.links[m.linkIndex("tool_cloth")].parent_joint];
  const Joint& handle = m.joints[m.links[m.linkIndex("tool_handle")].parent_joint];
  EXPECT_NEAR(handle.origin.translation().z() + pad.origin.translation().z() +
                  cloth.origin.translation().z() + 0.005 / 2,
              0.075, 1e-12);
}

TEST(UrdfLoader, BaxterAndZenoArms) {
  const RobotModel b = LoadUrdf(kRobots + "baxter/baxter_arm.urdf");
  ASSERT_EQ(b.numDofs(), 7);
  const char* names[] = {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"};
  const double lower[] = {-1.70168, -2.147, -3.05418, -0.05, -3.059, -1.5708, -3.059};
  const double upper[] = {1.70168, 1.047, 3.05418, 2.618, 3.059, 2.094, 3.059};
  for (int d = 0; d < 7; ++d) {
    EXPECT_EQ(b.dofJoint(d).name, names[d]);
    EXPECT_DOUBLE_EQ(b.dofJoint(d).lower, lower[d]);
    EXPECT_DOUBLE_EQ(b.dofJoint(d).upper, upper[d]);
  }
  EXPECT_TRUE(b.dofJoint(1).origin.translation().isApprox(Eigen::Vector3d(0.069, 0, 0.27035)));
  EXPECT_TRUE(b.dofJoint(6).origin.translation().isApprox(Eigen::Vector3d(0.115975, 0, 0)));

  const RobotModel z = LoadUrdf(kRobots + "zeno/zeno_arm.urdf");
  ASSERT_EQ(z.numDofs(), 4);
  EXPECT_EQ(z.dofJoint(0).name, "shoulder_alpha");
  EXPECT_EQ(z.dofJoint(1).name, "shoulder_beta");
  EXPECT_EQ(z.dofJoint(2).name, "elbow_theta");
  EXPECT_EQ(z.dofJoint(3).name, "elbow_gamma");
  for (int d = 0; d < 4; ++d) EXPECT_LT(z.dofJoint(d).lower, z.dofJoint(d).upper);
}

TEST(UrdfLoader, OrdersLinksParentFirstWhateverTheDocumentOrder) {
  const std::string xml = Robot(R"(
    <link name="tip"/>
    <link name="mid"/>
    <link name="root"/>
    <joint name="j2" type="continuous"><parent link="mid"/><child link="tip"/></joint>
    <joint name="j1" type="prismatic"><parent link="root"/><child link="mid"/>
      <axis xyz="0 0 2"/><limit lower="-0.1" upper="0.2" effort="10" velocity="0.5"/>
      <dynamics damping="0.7"/></joint>
  )");
  const RobotModel m = LoadUrdfFromString(xml, "chain.urdf");
  ASSERT_EQ(m.links.size(), 3u);
  EXPECT_EQ(m.links[0].name, "root");
  EXPECT_EQ(m.links[1].name, "mid");
  EXPECT_EQ(m.links[2].name, "tip");
  EXPECT_EQ(m.dofJoint(0).name, "j1");
  EXPECT_EQ(m.dofJoint(0).type, JointType::kPrismatic);
  EXPECT_TRUE(m.dofJoint(0).axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_DOUBLE_EQ(m.dofJoint(0).lower, -0.1);
  EXPECT_DOUBLE_EQ(m.dofJoint(0).upper, 0.2);
  EXPECT_DOUBLE_EQ(m.dofJoint(0).damping, 0.7);
  EXPECT_EQ(m.dofJoint(1).type, JointType::kContinuous);
  EXPECT_EQ(m.dofJoint(1).lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.dofJoint(1).upper, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.links[1].parent_joint, m.jointIndex("j1"));
  EXPECT_EQ(m.source_path, "chain.urdf");
}

TEST(UrdfLoader, InertialIsRotatedIntoLinkAxes) {
  // principal moments 1, 2, 3 about an inertial frame turned 90 deg about z:
  // the link's x axis is the inertial frame's -y, so Ixx(link) = 2, Iyy = 1
  const std::string xml = Robot(R"(
    <link name="l"><inertial>
      <origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>
      <mass value="2.5"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/>
    </inertial></link>)");
  const RobotModel m = LoadUrdfFromString(xml, "inertia.urdf");
  const Inertial& in = m.links[0].inertial;
  EXPECT_DOUBLE_EQ(in.mass, 2.5);
  EXPECT_TRUE(in.com.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  Eigen::Matrix3d expected = Eigen::Vector3d(2, 1, 3).asDiagonal();
  EXPECT_TRUE(in.inertia.isApprox(expected, 1e-12)) << in.inertia;
  // a 45 deg turn mixes the moments: Ixx = Iyy = 1.5, Ixy = -0.5 (R diag(1,2) R^T)
  const std::string xml45 = Robot(R"(
    <link name="l"><inertial>
      <origin xyz="0 0 0" rpy="0 0 0.7853981633974483"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/>
    </inertial></link>)");
  const Eigen::Matrix3d i45 = LoadUrdfFromString(xml45, "i45.urdf").links[0].inertial.inertia;
  EXPECT_NEAR(i45(0, 0), 1.5, 1e-12);
  EXPECT_NEAR(i45(1, 1), 1.5, 1e-12);
  EXPECT_NEAR(i45(0, 1), -0.5, 1e-12);
  EXPECT_NEAR(i45(1, 0), -0.5, 1e-12);
  EXPECT_NEAR(i45(2, 2), 3.0, 1e-12);
}

TEST(UrdfLoader, GeometryOriginsAndColours) {
  ScratchDir dir("geom");
  dir.write("meshes/part.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string xml = Robot(R"(
    <material name="blue"><color rgba="0 0 1 1"/></material>
    <link name="l">
      <visual><origin xyz="1 2 3" rpy="0 0 1.5707963267948966"/>
        <geometry><box size="0.1 0.2 0.3"/></geometry><material name="blue"/></visual>
      <visual><geometry><cylinder radius="0.05" length="0.4"/></geometry>
        <material name="inline_red"><color rgba="1 0 0 0.5"/></material></visual>
      <visual><geometry><sphere radius="0.07"/></geometry></visual>
      <visual><geometry><mesh filename="meshes/part.obj" scale="2 3 4"/></geometry></visual>
      <collision><origin xyz="0 0 0.5" rpy="1.5707963267948966 0 0"/>
        <geometry><cylinder radius="0.01" length="0.02"/></geometry></collision>
    </link>)");
  const std::string urdf = dir.write("robot.urdf", xml);
  const RobotModel m = LoadUrdf(urdf);
  const Link& l = m.links[0];
  ASSERT_EQ(l.visuals.size(), 4u);
  EXPECT_EQ(l.visuals[0].type, GeometryType::kBox);
  EXPECT_TRUE(l.visuals[0].size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(l.visuals[0].origin.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  // rpy (0, 0, pi/2): x -> y
  EXPECT_TRUE((l.visuals[0].origin.linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(l.visuals[0].rgba.isApprox(Eigen::Vector4f(0, 0, 1, 1)));
  EXPECT_EQ(l.visuals[1].type, GeometryType::kCylinder);
  EXPECT_TRUE(l.visuals[1].size.isApprox(Eigen::Vector3d(0.05, 0.4, 0)));
  EXPECT_TRUE(l.visuals[1].rgba.isApprox(Eigen::Vector4f(1, 0, 0, 0.5f)));
  EXPECT_EQ(l.visuals[2].type, GeometryType::kSphere);
  EXPECT_DOUBLE_EQ(l.visuals[2].size.x(), 0.07);
  EXPECT_TRUE(l.visuals[2].rgba.isApprox(Geometry().rgba));  // default grey
  EXPECT_EQ(l.visuals[3].type, GeometryType::kMesh);
  EXPECT_TRUE(l.visuals[3].mesh_scale.isApprox(Eigen::Vector3d(2, 3, 4)));
  EXPECT_EQ(std::filesystem::weakly_canonical(l.visuals[3].mesh_path),
            std::filesystem::weakly_canonical(dir.file("meshes/part.obj")));
  ASSERT_EQ(l.collisions.size(), 1u);
  // rpy (pi/2, 0, 0): z -> -y
  EXPECT_TRUE((l.collisions[0].origin.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
}

// ---- errors: one line naming the file and the element

TEST(UrdfLoaderErrors, MissingFile) {
  const std::string msg = UserErrorOf([] { LoadUrdf("/nonexistent/dir/arm.urdf"); });
  EXPECT_THAT(msg, HasSubstr("/nonexistent/dir/arm.urdf"));
  EXPECT_THAT(msg, HasSubstr("cannot open"));
}

TEST(UrdfLoaderErrors, BrokenXmlNamesLine) {
  ScratchDir dir("badxml");
  const std::string urdf =
      dir.write("arm.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n  </lnk>\n</robot>\n");
  const std::string msg = UserErrorOf([&] { LoadUrdf(urdf); });
  EXPECT_THAT(msg, HasSubstr("arm.urdf: line "));
  EXPECT_THAT(msg, HasSubstr("XML error"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(UrdfLoaderErrors, FloatingJointIsUnsupported) {
  const std::string msg = UserErrorOf([] {
    LoadUrdfFromString(Robot(std::string(kTwoLinks) + JointXml("j3", "floating")), "arm.urdf");
  });
  EXPECT_THAT(msg, HasSubstr("arm.urdf: joint 'j3'"));
  EXPECT_THAT(msg, HasSubstr("unsupported joint type 'floating'"));
  const std::string planar = UserErrorOf([] {
    LoadUrdfFromString(Robot(std::string(kTwoLinks) + JointXml("jp", "planar")), "arm.urdf");
  });
  EXPECT_THAT(planar, HasSubstr("joint 'jp'"));
  EXPECT_THAT(planar, HasSubstr("unsupported joint type"));
  const std::string unknown = UserErrorOf([] {
    LoadUrdfFromString(Robot(std::string(kTwoLinks) + JointXml("jx", "ball")), "arm.urdf");
  });
  EXPECT_THAT(unknown, HasSubstr("joint 'jx'"));
  EXPECT_THAT(unknown, HasSubstr("unknown joint type 'ball'"));
}

TEST(UrdfLoaderErrors, MissingLinkReference) {
  const std::string msg = UserErrorOf([] {
    LoadUrdfFromString(Robot(std::string(kTwoLinks) + JointXml("j1", "revolute", "base", "forearm")),
                       "arm.urdf");
  });
  EXPECT_THAT(msg, HasSubstr("arm.urdf: joint 'j1'"));
  EXPECT_THAT(msg, HasSubstr("child link 'forearm' is not defined"));
}

TEST(UrdfLoaderErrors, RevoluteWithoutLimit) {
  const std::string msg = UserErrorOf([] {
    LoadUrdfFromString(Robot(std::string(kTwoLinks) +
                             "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/>"
                             "<child link=\"arm\"/></joint>"),
                       "arm.urdf");
  });
  EXPECT_THAT(msg, HasSubstr("arm.urdf: joint 'j1'"));
  EXPECT_THAT(msg, HasSubstr("<limit"));
}

TEST(UrdfLoaderErrors, MissingInertialValues) {
  const std::string no_mass = UserErrorOf([] {
    LoadUrdfFromString(Robot("<link name=\"upper_arm\"><inertial><inertia ixx=\"1\" ixy=\"0\" "
                             "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
                       "arm.urdf");
  });
  EXPECT_THAT(no_mass, HasSubstr("arm.urdf: link 'upper_arm'"));
  EXPECT_THAT(no_mass, HasSubstr("<mass"));
  const std::string no_izz = UserErrorOf([] {
    LoadUrdfFromString(Robot("<link name=\"upper_arm\"><inertial><mass value=\"1\"/><inertia "
                             "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\"/></inertial></link>"),
                       "arm.urdf");
  });
  EXPECT_THAT(no_izz, HasSubstr("arm.urdf: link 'upper_arm'"));
  EXPECT_THAT(no_izz, HasSubstr("missing attribute 'izz'"));
  const std::string no_value = UserErrorOf([] {
    LoadUrdfFromString(Robot("<link name=\"upper_arm\"><inertial><mass/><inertia ixx=\"1\" "
                             "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
                       "arm.urdf");
  });
  EXPECT_THAT(no_value, HasSubstr("missing attribute 'value'"));
}

TEST(UrdfLoaderErrors, BadNumberReportedThroughUrdfdom) {
  // urdfdom's own complaint is captured, joined onto one line, and prefixed
  const std::string msg = UserErrorOf([] {
    LoadUrdfFromString(Robot("<link name=\"l\"><visual><geometry><box size=\"1 x 2\"/>"
                             "</geometry></visual></link>"),
                       "arm.urdf");
  });
  EXPECT_THAT(msg, HasSubstr("arm.urdf: urdfdom: "));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(UrdfLoaderErrors, MissingMesh) {
  ScratchDir dir("nomesh");
  const std::string urdf = dir.write(
      "arm.urdf", Robot("<link name=\"hand\"><visual><geometry><mesh filename=\"meshes/hand.stl\"/>"
                        "</geometry></visual></link>"));
  const std::string msg = UserErrorOf([&] { LoadUrdf(urdf); });
  EXPECT_THAT(msg, HasSubstr("arm.urdf: link 'hand': visual 0"));
  EXPECT_THAT(msg, HasSubstr("mesh file not found: 'meshes/hand.stl'"));
}

TEST(UrdfLoaderErrors, UnknownPackage) {
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", std::nullopt);
  EnvGuard ros("ROS_PACKAGE_PATH", std::nullopt);
  ScratchDir dir("nopkg");
  const std::string urdf = dir.write(
      "arm.urdf",
      Robot("<link name=\"hand\"><collision><geometry><mesh filename=\"package://nopkg_xyz/h.stl\"/>"
            "</geometry></collision></link>"));
  const std::string msg = UserErrorOf([&] { LoadUrdf(urdf); });
  EXPECT_THAT(msg, HasSubstr("arm.urdf: link 'hand': collision 0"));
  EXPECT_THAT(msg, HasSubstr("unknown package 'nopkg_xyz'"));
}

TEST(UrdfLoaderErrors, NotARobotAndUnknownGeometry) {
  EXPECT_THAT(UserErrorOf([] { LoadUrdfFromString("<model/>", "x.urdf"); }),
              HasSubstr("x.urdf: the root element must be <robot"));
  const std::string capsule = UserErrorOf([] {
    LoadUrdfFromString(Robot("<link name=\"l\"><collision><geometry><capsule radius=\"1\" "
                             "length=\"2\"/></geometry></collision></link>"),
                       "x.urdf");
  });
  EXPECT_THAT(capsule, HasSubstr("x.urdf: link 'l'"));
  EXPECT_THAT(capsule, HasSubstr("<capsule>"));
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

std::string InertialLink(const std::string& mass, const std::string& inertia) {
  return "<robot name=\"r\"><link name=\"a\"><inertial><mass value=\"" + mass + "\"/><inertia " + inertia +
         "/></inertial></link></robot>";
}

// Inertias ODE would abort on (dMassCheck) are refused when the URDF is read,
// naming the link: negative or non-positive-definite tensors and principal
// moments that break the triangle inequality (I1 <= I2 + I3), which no rigid
// body has. A solid cube's (all equal) and a thin rod's (I3 -> 0 on the axis,
// I1 = I2) are fine.
TEST(UrdfLoaderErrors, UnphysicalInertiaNamesTheLink) {
  const char* kCube = "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"";
  EXPECT_NO_THROW(LoadUrdfFromString(InertialLink("1", kCube), "cube.urdf"));
  EXPECT_NO_THROW(LoadUrdfFromString(
      InertialLink("1", "ixx=\"0.5\" ixy=\"0\" ixz=\"0\" iyy=\"0.5\" iyz=\"0\" izz=\"0.001\""), "rod.urdf"));
  EXPECT_THAT(UserErrorOf([] {
                LoadUrdfFromString(
                    InertialLink("1", "ixx=\"-0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\""), "neg.urdf");
              }),
              HasSubstr("neg.urdf: link 'a': <inertia>: not positive definite"));
  // positive diagonal, but the off-diagonal makes it indefinite (eigenvalues 0.3, -0.1, 0.1)
  EXPECT_THAT(UserErrorOf([] {
                LoadUrdfFromString(
                    InertialLink("1", "ixx=\"0.1\" ixy=\"0.2\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\""), "pd.urdf");
              }),
              HasSubstr("not positive definite"));
  EXPECT_THAT(UserErrorOf([] {
                LoadUrdfFromString(
                    InertialLink("1", "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\""), "tri.urdf");
              }),
              HasSubstr("triangle inequality"));
  EXPECT_THAT(UserErrorOf([&] { LoadUrdfFromString(InertialLink("1e308", kCube), "heavy.urdf"); }),
              HasSubstr("mass must be in [0, 1e6] kg"));
  EXPECT_THAT(UserErrorOf([&] { LoadUrdfFromString(InertialLink("-2", kCube), "light.urdf"); }),
              HasSubstr("mass must be in [0, 1e6] kg"));
}

// 200k nested elements would overflow the stack in the XML parser: refused
// after a few dozen levels with the line, before any parsing.
TEST(UrdfLoaderErrors, DeeplyNestedFileIsRefusedNotACrash) {
  std::string xml = "<robot name=\"r\">\n<link name=\"a\"/>\n";
  for (int i = 0; i < 200000; ++i) xml += "<x>";
  EXPECT_THAT(UserErrorOf([&] { LoadUrdfFromString(xml, "deep.urdf"); }),
              HasSubstr("deep.urdf: line 3: elements nested more than 64 deep"));
}

// A joint whose parent is its own descendant makes a kinematic loop: refused
// before urdfdom, which fails on it and leaks the loop's links (found by
// fuzz_urdf: a mutated <parent link> in the Sawyer arm).
// An end tag outside every element (the shared nesting check): a quoted "/>"
// or ">" in an attribute value is no tag end.
TEST(UrdfLoaderErrors, AnEndTagThatClosesNothingIsRefused) {
  EXPECT_THAT(UserErrorOf([] { LoadUrdfFromString("<robot name=\"r\"/>\n</link>\n<robot name=\"s\"/>", "stray.urdf"); }),
              HasSubstr("stray.urdf: line 2: an end tag that closes no element (</link>); this is not a URDF"));
  EXPECT_THAT(UserErrorOf([] {
                LoadUrdfFromString("<robot name=\"a/>b>\"><link name=\"l\"/></robot>", "quoted.urdf");
              }),
              ::testing::Not(HasSubstr("closes no element")));
}

TEST(UrdfLoaderErrors, KinematicLoopIsRefused) {
  const std::string three = std::string(kTwoLinks) + "<link name=\"hand\"/>";
  const std::string loop = UserErrorOf([&] {
    LoadUrdfFromString(Robot(three + JointXml("j1", "fixed", "base", "arm") + JointXml("j2", "fixed", "arm", "hand") +
                             JointXml("j3", "fixed", "hand", "base")),
                       "loop.urdf");
  });
  EXPECT_THAT(loop, HasSubstr("loop.urdf: joint '"));
  EXPECT_THAT(loop, HasSubstr("is its own ancestor (a kinematic loop)"));
  EXPECT_THAT(UserErrorOf([&] {
                LoadUrdfFromString(Robot(std::string(kTwoLinks) + JointXml("j1", "fixed", "arm", "arm")), "self.urdf");
              }),
              HasSubstr("link 'arm' is its own ancestor"));
}

// A UTF-8 sequence cut short at the end made TinyXML read past the text (an
// ASan heap-buffer-overflow in TiXmlBase::ReadName, found by fuzz_urdf): the
// text must be UTF-8.
TEST(UrdfLoaderErrors, TextThatIsNotUtf8IsRefused) {
  const std::string cut = "<robot name=\"r\">\n<link name=\"a\"/>\n<x y=\"0.01\xe4\xe4\xe4";
  EXPECT_THAT(UserErrorOf([&] { LoadUrdfFromString(cut, "cut.urdf"); }),
              HasSubstr("cut.urdf: line 3: not UTF-8 text (byte 0xE4); save the file as UTF-8"));
  // UTF-8 names and comments load
  const std::string ok = Robot("<!-- Gr\xc3\xbc\xc3\x9f" "e -->\n<link name=\"base\"/>");
  EXPECT_NO_THROW(LoadUrdfFromString(ok, "utf8.urdf"));
}

}  // namespace
}  // namespace tb
