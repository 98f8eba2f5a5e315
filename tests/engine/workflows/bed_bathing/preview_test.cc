// The preview physics (the arm's links kinematic at the IK solution, the tool
// on a wrist that is a shadow of the servoed arm) against the full physics
// (the arm's dynamics under its servos): the same plan, the same scene,
// forces per motion compared.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/model/kinematics.h"
#include "engine/runner/runner.h"
#include "engine/scene/scene.h"
#include "engine/workflows/bed_bathing/task.h"

namespace tb {
namespace {

BedBathingPlan BundledPlan(const SceneDesc& desc, double tau) {
  const Simulation probe(desc);
  const WipePairsFile pairs = LoadWipePairs(BundledWipePairsPath());
  BedBathingPlanOptions po;
  po.tau_scale = tau;
  return MakeBedBathingPlan(LoadWipeDemo(BundledWipeDemoPath(), pairs),
                            MakeWipeMotions(probe.scene().person(), desc.person.arm_pose == "flexed"), po);
}

// Within `fraction` of the full physics' value, or 1 N.
bool Close(double preview, double full, double fraction) {
  return std::abs(preview - full) <= std::max(1.0, fraction * full);
}

// The max force (a 10 ms peak) and the mean force of every motion within 15 %
// or 1 N, both arms at the thesis's three tau values (the bound).
TEST(BedBathingPreview, ForcesPerMotionCloseToTheFullPhysics) {
  for (const char* arm : {"straight", "flexed"}) for (const double tau : {1.5, 2.0, 3.0}) {
    SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
    desc.person.arm_pose = arm;
    const BedBathingPlan plan = BundledPlan(desc, tau);
    const BedBathingPlanRun full = RunBedBathingPlan(desc, plan, {}, BedBathingPhysics::kFull);
    const BedBathingPlanRun preview = RunBedBathingPlan(desc, plan, {}, BedBathingPhysics::kPreview);
    ASSERT_TRUE(full.outcome.ok()) << arm << full.outcome.text();
    ASSERT_TRUE(preview.outcome.ok()) << arm << preview.outcome.text();
    ASSERT_EQ(full.motions.size(), 4u);
    ASSERT_EQ(preview.motions.size(), 4u);
    for (size_t m = 0; m < 4; ++m) {
      const MotionMetrics& f = full.motions[m];
      const MotionMetrics& p = preview.motions[m];
      EXPECT_TRUE(Close(p.max_force_N, f.max_force_N, 0.15)) << arm << " tau " << tau << " " << f.name << ": max "
                                                             << p.max_force_N << " N preview vs " << f.max_force_N << " N full";
      EXPECT_TRUE(Close(p.mean_force_N, f.mean_force_N, 0.15))
          << arm << " tau " << tau << " " << f.name << ": mean " << p.mean_force_N << " N preview vs "
          << f.mean_force_N << " N full";
      EXPECT_GT(p.contact_samples, p.samples / 2) << arm << " " << f.name;  // it wipes, it does not hover
    }
    // the same run: the same planned length and markers to wipe
    EXPECT_NEAR(preview.sim_time_s, full.sim_time_s, 0.05) << arm;
    EXPECT_EQ(preview.markers_total, full.markers_total);
  }
}

TEST(BedBathingPreview, TheArmIsAtTheIkSolutionAtEveryControlStep) {
  // whenever the executor sets new joint targets (its IK solution), the
  // kinematic arm's joints are those targets exactly; at every step its links
  // are where forward kinematics of its joints puts them (the tool aside: its
  // three links ride the wrist, on the one dynamic body)
  SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
  const BedBathingPlan plan = BundledPlan(desc, 2.0);
  auto task = std::make_unique<BedBathingTask>(plan, BedBathingSettings{}, BedBathingPhysics::kPreview);
  task->adjustScene(desc);
  SimulationOptions so;
  so.timestep = kPreviewTimestep;
  Simulation sim(desc, so);
  BedBathingTask* t = task.get();
  TaskSession session(sim, std::move(task));
  const int robot = t->executor()->robotIndex();
  const int wr = sim.robot(robot).world_index;
  const RobotModel& model = sim.robot(robot).model;
  const Eigen::Isometry3d base = sim.robot(robot).desc.base_pose;
  Eigen::VectorXd last_target = sim.world().jointTargets(wr);
  int new_targets = 0, exact = 0;
  // runs after the task's controller, before the physics step
  sim.addController([&](Simulation& s) {
    const Eigen::VectorXd& target = s.world().jointTargets(wr);
    if (target == last_target) return;
    last_target = target;
    ++new_targets;
    if (s.world().q(wr) == target) ++exact;
  });
  std::vector<Eigen::Isometry3d> fk;
  double worst = 0;
  int on_wrist = 0;
  for (int l = 0; l < int(model.links.size()); ++l)
    on_wrist += sim.world().bodyType(sim.world().linkBody(wr, l)) == BodyType::kDynamic;
  EXPECT_EQ(on_wrist, 3);  // the handle, the pad and the cloth
  for (int step = 0; step < 8000 && !session.done(); ++step) {
    sim.step();
    forwardKinematics(model, sim.world().q(wr), fk);
    for (int l = 0; l < int(model.links.size()); ++l) {
      if (sim.world().bodyType(sim.world().linkBody(wr, l)) == BodyType::kDynamic) continue;
      const Eigen::Isometry3d expect = base * fk[size_t(l)];
      worst = std::max(worst, (sim.world().linkPose(wr, l).translation() - expect.translation()).norm());
    }
  }
  EXPECT_GT(new_targets, 500);
  EXPECT_EQ(exact, new_targets);
  // m: placed at FK every 10 ms, ODE moves the links on in straight lines in between
  EXPECT_LT(worst, 1e-4);
}

TEST(BedBathingPreview, BadPhysicsNamesThePlace) {
  try {
    ParseBedBathingPhysics("quick", "run.json", "driver.physics");
    FAIL() << "accepted 'quick'";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("run.json: driver.physics"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("full or preview"), std::string::npos) << e.what();
  }
  SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
  desc.workflow.tool_link.clear();
  EXPECT_THROW(ApplyBedBathingPhysics(BedBathingPhysics::kPreview, desc), UserError);
}

}  // namespace
}  // namespace tb
