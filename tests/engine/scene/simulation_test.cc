#include "engine/scene/simulation.h"

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

SceneDesc Bundled(const std::string& name) {
  return LoadScene(std::string(TB_ASSETS_DIR) + "/scenes/" + name + ".json");
}

TEST(SimulationTest, BedBathingLoadsRobotToolAndPerson) {
  Simulation sim(Bundled("bed_bathing"));
  ASSERT_EQ(sim.numRobots(), 1);
  const SimRobot& r = sim.robot(0);
  EXPECT_EQ(r.model.numDofs(), 7);
  EXPECT_GE(r.model.linkIndex("tool_cloth"), 0);
  // the initial joint values of the scene file are applied
  EXPECT_NEAR(sim.world().q(r.world_index)[1], -0.4401, 1e-9);  // "right_j1" in bed_bathing.json
  EXPECT_GE(sim.world().groupId("person"), 0);
  EXPECT_GE(sim.world().groupId("tool"), 0);
}

TEST(SimulationTest, FiveSecondRunIsBitwiseRepeatable) {
  auto run = [] {
    Simulation sim(Bundled("bed_bathing"));
    // drive the arm somewhere so the hash covers motion, not only rest
    Eigen::VectorXd q = sim.world().q(0);
    q[0] += 0.3;
    q[3] -= 0.2;
    sim.world().setJointTargets(0, q);
    for (int i = 0; i < 5000; ++i) EXPECT_EQ(sim.step(), StepStatus::kOk);
    return sim.world().stateHash();
  };
  uint64_t a = run(), b = run();
  EXPECT_EQ(a, b);
}

TEST(SimulationTest, RunningDragSpringPullsTheLinkTowardsTheTarget) {
  Simulation sim(Bundled("bed_bathing"));
  sim.world().setTeachMode(0, true);
  const SimRobot& r = sim.robot(0);
  int link = r.model.linkIndex("right_l5");
  Eigen::Vector3d grab = sim.world().linkPose(r.world_index, link).translation();
  ASSERT_TRUE(sim.beginDrag(r.link_pick[size_t(link)], grab));
  Eigen::Vector3d target = grab + Eigen::Vector3d(0.0, 0.0, 0.10);
  sim.dragTo(target);
  double d0 = (sim.dragPoint() - target).norm();
  for (int i = 0; i < 1500; ++i) sim.advance(0.001);
  double d1 = (sim.dragPoint() - target).norm();
  EXPECT_NEAR(d0, 0.10, 1e-9);
  EXPECT_LT(d1, 0.03) << "the spring should pull the grabbed point most of the way";
  sim.endDrag();
  EXPECT_FALSE(sim.world().hasPerturbation());
}

TEST(SimulationTest, PausedDragPosesTheArmThroughIk) {
  Simulation sim(Bundled("bed_bathing"));
  sim.control().pause();
  const SimRobot& r = sim.robot(0);
  int link = r.model.linkIndex("tool_pad");
  Eigen::Vector3d grab = sim.world().linkPose(r.world_index, link).translation();
  ASSERT_TRUE(sim.beginDrag(r.link_pick[size_t(link)], grab));
  Eigen::Vector3d target = grab + Eigen::Vector3d(0.05, -0.04, 0.06);
  sim.dragTo(target);
  // no physics step ran, the grabbed point now sits on the target (IK, 1 mm)
  EXPECT_EQ(sim.world().stepCount(), 0u);
  EXPECT_LT((sim.dragPoint() - target).norm(), 1e-3);
  // joint limits hold
  Eigen::VectorXd q = sim.world().q(r.world_index);
  for (int d = 0; d < r.model.numDofs(); ++d) {
    EXPECT_GE(q[d], r.model.dofJoint(d).lower - 1e-9);
    EXPECT_LE(q[d], r.model.dofJoint(d).upper + 1e-9);
  }
}

TEST(SimulationTest, UnknownJointInSceneIsAUserError) {
  SceneDesc d = Bundled("bed_bathing");
  d.robots[0].initial_joints["no_such_joint"] = 1.0;
  try {
    Simulation sim(d);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_joint"), std::string::npos);
  }
}

// A mesh that is not a mesh (any file a URDF names, /etc/passwd here) is an
// error naming the URDF, the link and the mesh, not only the file.
TEST(SimulationTest, ABadMeshIsNamedWithItsUrdfAndLink) {
  const std::string urdf = (std::filesystem::path(::testing::TempDir()) / "tb_bad_mesh.urdf").lexically_normal().string();
  {
    std::FILE* f = std::fopen(urdf.c_str(), "w");
    std::fputs("<robot name=\"r\"><link name=\"shell\"><visual><geometry><mesh filename=\"/etc/passwd\"/>"
               "</geometry></visual></link></robot>", f);
    std::fclose(f);
  }
  SceneDesc d = ParseScene("{\"version\": 1, \"robots\": [{\"urdf\": \"" + urdf + "\"}]}", "s.json");
  try {
    Simulation sim(d);
    FAIL();
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(urdf + ": link 'shell': visual mesh '/etc/passwd': ", 0), 0u) << m;
  }
}

TEST(SimulationTest, EveryBundledSceneRunsTwoSecondsWithoutDiverging) {
  for (const char* name : {"bed_bathing", "bed_bathing_flexed", "nao_teaching", "zeno_ami", "baxter_ami"}) {
    Simulation sim(Bundled(name));
    for (int i = 0; i < 2000; ++i) ASSERT_EQ(sim.step(), StepStatus::kOk) << name << ": " << sim.statusMessage();
  }
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

TEST(SimulationTest, DynamicObjectsAreDrawnWhereThePhysicsHasThem) {
  SceneDesc d = ParseScene(R"({"version": 1, "objects": [
      {"name": "table", "shape": "box", "size": [0.5, 0.5, 0.1], "position": [2, 0, 0.05]},
      {"name": "cube", "shape": "box", "size": [0.1, 0.1, 0.1], "position": [0, 0, 1.0], "dynamic": true, "mass": 0.5}]})",
                           "inline.json");
  Simulation sim(d);
  for (int i = 0; i < 1500; ++i) sim.step();
  DrawList list;
  sim.appendDrawList(list, false);
  ASSERT_EQ(list.items.size(), 2u);
  // the cube fell from 1 m and rests on the ground: its centre at half its size
  EXPECT_NEAR(list.items[1].model(2, 3), 0.05, 2e-3);
  EXPECT_NEAR(list.items[0].model(0, 3), 2.0, 1e-9);  // the fixed table stays
}

}  // namespace
}  // namespace tb
