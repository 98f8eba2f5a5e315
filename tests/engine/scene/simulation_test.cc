#include "engine/scene/simulation.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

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

// Golden determinism hash (as Box2D keeps one per sample): the bundled
// bed_bathing scene, 4 s at 1 kHz with a scripted joint motion that lowers the
// cloth onto the person and wipes, must end in exactly this World::stateHash().
// It guards against accidental changes to the physics, the contact setup, the
// scene loading or the step order between commits, which two runs in one
// process cannot see. A change meant to alter the simulation changes it: run
// with TB_UPDATE_GOLDEN=1 to print the new value, check the change is wanted,
// and paste it here. Bitwise results assume x86-64 (SSE2, no FMA contraction)
// and Debian 12's ODE 0.16 and glibc libm; another platform may need its own value.
// Changed once by issue 24: the joint-space contact LCP is now warm-started
// and solved to a stated residual with subspace minimisation (it used to stop
// on a small change of the multipliers, from 0), and every robot's FK, link
// masses and default gains come from physics/multibody (model/kinematics'
// FK, link offsets at q = 0, one gain formula) instead of world.cc's own
// forward pass and ODE's stored masses: the same physics, other last bits.
constexpr uint64_t kGoldenBedBathingHash = 0x61c5bb35a380b89cull;
// The same run in ODE's maximal coordinates (WorldOptions::stepper kOde; these
// changed with issue 24 too: multibody's FK, masses and gains),
// the hash from before joint-space stepping, and that with one simple space
// too (split_spaces off): ODE's own pair order, from before the spaces were split.
constexpr uint64_t kGoldenMaximalHash = 0xb9d10374ddf5bc85ull;
constexpr uint64_t kGoldenOneSpaceHash = 0x9f58865a8633db6aull;

uint64_t ScriptedBedBathingHash(std::vector<GroupPairStats>* contacts, bool collision_bits = true,
                                bool split_spaces = true, bool joint_space = true) {
  SimulationOptions so;
  so.collision_bits = collision_bits;
  so.split_spaces = split_spaces;
  so.stepper = (joint_space) ? Stepper::kAuto : Stepper::kOde;
  Simulation sim(Bundled("bed_bathing"), so);
  const Eigen::VectorXd q0 = sim.world().q(0);
  Eigen::VectorXd q = q0;
  for (int k = 1; k <= 4000; ++k) {
    const double t = 1e-3 * k;  // s
    q = q0;
    q[0] += 0.25 * std::sin(2 * kPi * 0.5 * t);                // sweep along the arm
    q[1] += 0.30 * (1 - std::cos(2 * kPi * 0.25 * t)) / 2;     // shoulder: lower onto the person
    q[3] -= 0.20 * std::sin(2 * kPi * 0.75 * t);               // elbow
    sim.world().setJointTargets(0, q);
    if (sim.step() != StepStatus::kOk) ADD_FAILURE() << "step " << k << ": " << sim.statusMessage();
  }
  *contacts = sim.contactStats();
  return sim.world().stateHash();
}

TEST(SimulationTest, ScriptedBedBathingRunMatchesTheGoldenStateHash) {
  std::vector<GroupPairStats> contacts;
  const uint64_t hash = ScriptedBedBathingHash(&contacts);
  char hex[32];
  std::snprintf(hex, sizeof hex, "0x%016llxull", static_cast<unsigned long long>(hash));
  if (std::getenv("TB_UPDATE_GOLDEN")) {
    GTEST_SKIP() << "new golden hash: constexpr uint64_t kGoldenBedBathingHash = " << hex << ";";
  }
  EXPECT_EQ(hash, kGoldenBedBathingHash)
      << "the scripted bed_bathing run ends in state hash " << hex
      << "; if the simulation was meant to change, update kGoldenBedBathingHash (see its comment)";
  // the run exercises the cloth's contacts with the person, not only free motion (1693 of 4000 steps)
  int wiping_steps = 0;
  for (const GroupPairStats& g : contacts) {
    const bool tool_person = (g.group_a == "tool" && g.group_b == "person") ||
                             (g.group_a == "person" && g.group_b == "tool");
    if (tool_person) wiping_steps = g.steps_in_contact;
  }
  EXPECT_GT(wiping_steps, 1000) << "the scripted motion no longer wipes the person";
  // the baseline paths are untouched
  std::vector<GroupPairStats> baseline;
  EXPECT_EQ(ScriptedBedBathingHash(&baseline, true, true, false), kGoldenMaximalHash);
  EXPECT_EQ(ScriptedBedBathingHash(&baseline, true, false, false), kGoldenOneSpaceHash);
}

// Joint coordinates and ODE's maximal ones are two solvers of the same
// dynamics: not the same bits, but the same contacts, as long and as hard.
TEST(SimulationTest, JointSpaceFindsTheSameContactsAsMaximalCoordinates) {
  std::vector<GroupPairStats> joint, maximal;
  ScriptedBedBathingHash(&joint, true, true, true);
  ScriptedBedBathingHash(&maximal, true, true, false);
  ASSERT_EQ(joint.size(), maximal.size());
  ASSERT_FALSE(joint.empty());
  for (size_t i = 0; i < joint.size(); ++i) {
    const std::string pair = joint[i].group_a + "-" + joint[i].group_b;
    EXPECT_EQ(joint[i].group_a, maximal[i].group_a);
    EXPECT_NEAR(joint[i].steps_in_contact, maximal[i].steps_in_contact, 0.01 * maximal[i].steps_in_contact + 2) << pair;
    EXPECT_NEAR(joint[i].max_force, maximal[i].max_force, 0.05 * maximal[i].max_force + 0.5) << pair;
    EXPECT_NEAR(joint[i].sum_force, maximal[i].sum_force, 0.03 * maximal[i].sum_force + 1.0) << pair;
    std::printf("%s: steps %d / %d, max %.3f / %.3f N, sum %.1f / %.1f N\n", pair.c_str(), joint[i].steps_in_contact,
                maximal[i].steps_in_contact, joint[i].max_force, maximal[i].max_force, joint[i].sum_force,
                maximal[i].sum_force);
  }
}

// Split spaces visit fewer pairs and order them differently: not the same
// bits, but the same contacts to within the solver's order effects.
TEST(SimulationTest, SplitSpacesFindTheSameContacts) {
  std::vector<GroupPairStats> split, one;
  ScriptedBedBathingHash(&split, true, true, false);
  ScriptedBedBathingHash(&one, true, false, false);
  ASSERT_EQ(split.size(), one.size());
  for (size_t i = 0; i < split.size(); ++i) {
    const std::string pair = split[i].group_a + "-" + split[i].group_b;
    EXPECT_EQ(split[i].group_a, one[i].group_a);
    EXPECT_NEAR(split[i].steps_in_contact, one[i].steps_in_contact, 0.01 * one[i].steps_in_contact + 2) << pair;
    EXPECT_NEAR(split[i].max_force, one[i].max_force, 0.05 * one[i].max_force + 0.5) << pair;
  }
}

// The collision bits only skip pairs nearCallback would reject: the same
// contacts in the same order, so the same state to the last bit.
TEST(SimulationTest, CollisionBitsChangeNothingButTheTime) {
  std::vector<GroupPairStats> with, without;
  EXPECT_EQ(ScriptedBedBathingHash(&with, true), ScriptedBedBathingHash(&without, false));
  ASSERT_EQ(with.size(), without.size());
  for (size_t i = 0; i < with.size(); ++i) {
    EXPECT_EQ(with[i].steps_in_contact, without[i].steps_in_contact) << with[i].group_a << "-" << with[i].group_b;
    EXPECT_EQ(with[i].max_force, without[i].max_force);
  }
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

namespace tb {
namespace {

// Found by hostile-input testing: ~50k objects of distinct groups made the
// World size a cap x cap collision matrix in int and crash. Now a scene with
// more contact groups than kMaxContactGroups is a UserError naming the file.
TEST(SimulationTest, TooManyContactGroupsIsAUserErrorNotACrash) {
  std::string text = R"({"version": 1, "objects": [)";
  for (int i = 0; i < kMaxContactGroups + 10; ++i)
    text += std::string(i ? "," : "") + R"({"shape": "sphere", "radius": 0.01, "position": [)" +
            std::to_string(0.03 * (i % 100)) + ", " + std::to_string(0.03 * (i / 100)) + R"(, 0.5]})";
  text += "]}";
  try {
    Simulation sim(ParseScene(text, "many.json"));
    ADD_FAILURE() << "a scene of " << kMaxContactGroups + 10 << " groups was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("many.json: objects: " + std::to_string(kMaxContactGroups + 12) +
                                         " contact groups"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
// Issue 24: the stepper is the caller's choice (SimulationOptions::stepper,
// the scene's "stepper", setStepper); a free body on the bed (a sponge) needs
// ODE for the whole world, so a joint-space request is refused with the
// reason, and the simulation stays as it was.
TEST(SimulationTest, TheStepperIsChosenAndARequestTheSceneCannotHonourIsRefused) {
  SceneDesc desc = Bundled("bed_bathing");
  Simulation plain(desc);
  EXPECT_STREQ(plain.stepperName(), "joint_space");
  EXPECT_EQ(plain.stepperNote(), "");
  ObjectDesc sponge;
  sponge.name = "sponge";
  sponge.geometry.type = GeometryType::kBox;
  sponge.geometry.size = Eigen::Vector3d(0.1, 0.1, 0.05);
  sponge.pose.translation() = Eigen::Vector3d(0.3, 0.2, 0.9);
  sponge.dynamic = true;
  sponge.mass = 0.1;
  desc.objects.push_back(sponge);
  Simulation sim(desc);
  EXPECT_STREQ(sim.stepperName(), "ode");
  EXPECT_EQ(sim.stepperNote(), "scene 'bed_bathing': body 'sponge' is free: the whole world steps in ODE");
  try {
    sim.setStepper(Stepper::kJointSpace);
    ADD_FAILURE() << "joint_space was honoured with a free body";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("stepper: the stepper 'joint_space' cannot be honoured: body 'sponge' is free"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(sim.stepperChoice(), Stepper::kAuto);
  EXPECT_EQ(sim.step(), StepStatus::kOk);
  sim.setStepper(Stepper::kOde);
  EXPECT_STREQ(sim.stepperName(), "ode");
  EXPECT_EQ(sim.stepperNote(), "") << "the caller chose ODE: nothing to say";
  desc.stepper = Stepper::kJointSpace;  // the scene's own "stepper"
  EXPECT_THROW(Simulation{desc}, UserError);
  // the free box in ODE beside the robot: it falls onto the bed and rests on it
  SceneDesc with = Bundled("bed_bathing");
  with.objects.push_back(sponge);
  Simulation fall(with);
  for (int i = 0; i < 1500; ++i) ASSERT_EQ(fall.step(), StepStatus::kOk) << fall.statusMessage();
  const BodyId box = fall.world().findBody("sponge");
  ASSERT_GE(box, 0);
  EXPECT_LT(fall.world().bodyPose(box).translation().z(), 0.9 - 0.05);
  EXPECT_LT(fall.world().pointVelocity(box, fall.world().bodyPose(box).translation()).norm(), 1e-2) << "at rest";
  EXPECT_EQ(fall.world().solverStats().ode_steps, 1500u);
}

}  // namespace tb
