// Execution in the bed-bathing scene on small constructed motions: compliance
// (force limit, soft-contact approach) and avoid zones, checked on the
// physics' own contact forces.
#include "engine/workflows/bed_bathing/executor.h"
#include "engine/workflows/bed_bathing/report.h"
#include "engine/workflows/bed_bathing/task.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/recording/recording.h"
#include "engine/scene/scene.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

// A plan run through the workflow's Task and the one runner, as every run is:
// until the task finishes or `max_s` of simulated time.
class TaskRun {
 public:
  TaskRun(Simulation& sim, BedBathingPlan plan, BedBathingSettings settings = {}) {
    auto task = std::make_unique<BedBathingTask>(std::move(plan), std::move(settings));
    task_ = task.get();
    session_ = std::make_unique<TaskSession>(sim, std::move(task));
  }
  void until(double max_s) {
    while (!session_->done() && session_->elapsed() < max_s) session_->simulation().step();
  }
  const BedBathingExecutor& ex() const { return *task_->executor(); }

 private:
  BedBathingTask* task_ = nullptr;
  std::unique_ptr<TaskSession> session_;
};

// A straight 7-D demo from pose a to pose b (orientation slerped), min-jerk timing.
Trajectory LineDemo(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double duration) {
  const int n = 101;
  Trajectory t;
  t.times.resize(n);
  t.positions.resize(n, 7);
  Eigen::Quaterniond qa(a[3], a[4], a[5], a[6]), qb(b[3], b[4], b[5], b[6]);
  for (int k = 0; k < n; ++k) {
    double x = double(k) / (n - 1), s = x * x * x * (10 - 15 * x + 6 * x * x);
    t.times[k] = duration * x;
    Eigen::Quaterniond q = qa.slerp(s, qb);
    t.positions.row(k) << ((1 - s) * a.head<3>() + s * b.head<3>()).transpose(), q.w(), q.x(), q.y(), q.z();
  }
  return t;
}

BedBathingPlan OneMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double duration) {
  BedBathingSegment seg;
  seg.stroke = "test";
  seg.part = "full";
  seg.dmp = LearnPoseDmp(LineDemo(a, b, duration), DmpLearnOptions(), OrientationMode::kQuaternion);
  seg.start = a;
  seg.goal = b;
  seg.tau_s = duration;
  return {BedBathingMotion{"test", {seg}}};
}

struct Fixture {
  Fixture() : sim(LoadScene(ResolveScenePath("bed_bathing"))), arm(RightArmAxis(sim.scene().person())) {
    settings.approach_joint_time_s = 1.5;
    settings.approach_lift_m = 0.05;
    settings.settle_s = 0.2;
  }
  const PersonBody& person() { return sim.scene().person(); }
  Simulation sim;
  ArmAxis arm;
  BedBathingSettings settings;
};

// motion samples only
// "t=.. F=.. z=.." around the largest force sample, for failure messages
std::string AroundMax(const std::vector<BedBathingSample>& s) {
  size_t k = 0;
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i].force_N > s[k].force_N) k = i;
  std::string out;
  for (size_t i = k >= 5 ? k - 5 : 0; i < std::min(s.size(), k + 5); ++i)
    out += "t=" + std::to_string(s[i].t) + " F=" + std::to_string(s[i].force_N) + " z=" + std::to_string(s[i].actual.z()) +
           " cmd_z=" + std::to_string(s[i].commanded.z()) + " off_z=" + std::to_string(s[i].offset.z()) + "\n";
  return out;
}

std::vector<BedBathingSample> MotionSamples(const BedBathingExecutor& ex) {
  std::vector<BedBathingSample> out;
  for (const BedBathingSample& s : ex.samples())
    if (s.motion >= 0) out.push_back(s);
  return out;
}

TEST(BedBathingCompliance, PressingIntoTheForearmStaysNearTheLimit) {
  Fixture f;
  const double u = f.arm.upperLength() + 0.08;
  // 3 cm above the skin down to 2 cm into it, 5 cm along the forearm, in 2 s
  Eigen::VectorXd a = WipePose(f.person(), u, 0, -0.03), b = WipePose(f.person(), u + 0.05, 0, 0.02);
  f.settings.compliance.approach = false;
  TaskRun run(f.sim, OneMotion(a, b, 2.0), f.settings);
  run.until(30);
  const BedBathingExecutor& ex = run.ex();
  ASSERT_EQ(ex.phase(), BedBathingPhase::kDone) << ex.failure();
  std::vector<BedBathingSample> s = MotionSamples(ex);
  auto first = std::find_if(s.begin(), s.end(), [](const BedBathingSample& x) { return x.contact; });
  ASSERT_NE(first, s.end()) << "the press never touched the arm";
  double max_after = 0;
  int contact = 0;
  for (auto it = first; it != s.end(); ++it) {
    max_after = std::max(max_after, it->force_N);
    contact += it->contact ? 1 : 0;
  }
  // stated margin: at most 50 % above the 10 N limit (one 10 ms control period
  // of overshoot at the 5 cm/s retreat rate on a stiff servo)
  EXPECT_LE(max_after, 15.0);
  EXPECT_GT(contact, int(s.end() - first) / 2) << "the retreat should hold a contact, not lose it";
}

TEST(BedBathingCompliance, WithoutComplianceThePressExceedsTheLimit) {
  Fixture f;
  const double u = f.arm.upperLength() + 0.08;
  Eigen::VectorXd a = WipePose(f.person(), u, 0, -0.03), b = WipePose(f.person(), u + 0.05, 0, 0.02);
  f.settings.compliance.retreat = f.settings.compliance.approach = false;
  TaskRun run(f.sim, OneMotion(a, b, 2.0), f.settings);
  run.until(30);
  const BedBathingExecutor& ex = run.ex();
  ASSERT_EQ(ex.phase(), BedBathingPhase::kDone) << ex.failure();
  ASSERT_EQ(ex.metrics().size(), 1u);
  EXPECT_GT(ex.metrics()[0].max_force_N, 20.0);  // the control case: the test above is not vacuous
}

TEST(BedBathingCompliance, NoContactRuleBringsTheClothDown) {
  for (bool approach : {false, true}) {
    Fixture f;
    const double u0 = f.arm.upperLength() + 0.03;
    // glide 3 cm above the forearm, never touching it by itself
    Eigen::VectorXd a = WipePose(f.person(), u0, 0, -0.03), b = WipePose(f.person(), u0 + 0.15, 0, -0.03);
    f.settings.compliance.approach = approach;
    TaskRun run(f.sim, OneMotion(a, b, 3.0), f.settings);
    run.until(30);
    const BedBathingExecutor& ex = run.ex();
    ASSERT_EQ(ex.phase(), BedBathingPhase::kDone) << ex.failure();
    std::vector<BedBathingSample> s = MotionSamples(ex);
    int contact_late = 0;
    for (size_t i = s.size() / 2; i < s.size(); ++i) contact_late += s[i].contact ? 1 : 0;
    if (!approach) {
      EXPECT_EQ(ex.metrics()[0].contact_samples, 0);
    } else {
      // 3 cm at 10 cm/s: in contact well before half way, and mostly kept
      EXPECT_GT(contact_late, int(s.size() / 2) * 6 / 10);
      EXPECT_LE(ex.metrics()[0].max_force_N, 15.0) << AroundMax(s);
    }
  }
}

TEST(BedBathingAvoidZones, NoForceInsideAndContactRegainedAfter) {
  Fixture f;
  const double ue = f.arm.upperLength();
  Eigen::VectorXd a = WipePose(f.person(), ue + 0.02, 0, 0.001), b = WipePose(f.person(), ue + 0.25, 0, 0.001);
  AvoidZone z;
  z.part = "right_forearm";
  Eigen::VectorXd c = WipePose(f.person(), ue + 0.07, 0, 0.0);
  Eigen::Quaterniond q(c[3], c[4], c[5], c[6]);
  z.normal = -(q.toRotationMatrix().col(2));
  z.center = c.head<3>() - 0.0025 * z.normal;  // on the skin under the cloth centre
  z.radius_m = 0.02;
  f.settings.zones = {z};
  TaskRun run(f.sim, OneMotion(a, b, 4.0), f.settings);
  run.until(40);
  const BedBathingExecutor& ex = run.ex();
  ASSERT_EQ(ex.phase(), BedBathingPhase::kDone) << ex.failure();
  EXPECT_EQ(ex.metrics()[0].zone_max_force_N, 0.0);
  std::vector<BedBathingSample> s = MotionSamples(ex);
  // lifted somewhere
  double max_lift = 0;
  for (const BedBathingSample& x : s) max_lift = std::max(max_lift, x.lift_m);
  EXPECT_GT(max_lift, 0.09);
  // back down after the zone: once the lift has ramped out the cloth touches
  // and stays in contact to the end of the motion (0.1 s at least)
  size_t lift_end = 0;
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i].lift_m > 1e-4) lift_end = i;
  size_t touch = lift_end;
  while (touch < s.size() && !s[touch].contact) ++touch;
  ASSERT_LT(touch, s.size()) << "no contact after the zone";
  int in_contact = 0;
  for (size_t i = touch; i < s.size(); ++i) in_contact += s[i].contact ? 1 : 0;
  EXPECT_EQ(in_contact, int(s.size() - touch));
  EXPECT_GE(in_contact, 10);
  // regaining contact is progressive: no spike above the limit after the lift
  double after = 0;
  for (size_t i = lift_end; i < s.size(); ++i) after = std::max(after, s[i].force_N);
  EXPECT_LE(after, 15.0) << AroundMax(s);
}

// Distance from p to the right arm's axis (upper arm and forearm segments), m.
double AxisDistance(const ArmAxis& arm, const Eigen::Vector3d& p) {
  auto seg = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + s * ab)).norm();
  };
  return std::min(seg(arm.upper_a, arm.upper_b), seg(arm.fore_a, arm.fore_b));
}

// The bundled demo and pairs at tau 2, both arm poses: every motion keeps its
// largest 10 ms force within the compliance test's stated margin (limit + 50 %,
// the thesis's Tables 5 and 6 peak at 5.6-18.8 N) and the cloth stays on the
// limb: its centre within the skin radius + 2.5 cm of the arm's axis. The
// flexed arm's demo parts are turned onto their pairs (align_demo); learned
// as they are, the forearm strokes leave the limb by ~6 cm (checked below).
TEST(BedBathingRun, BundledMotionsStayOnTheLimbNearTheLimit) {
  for (const char* arm_pose : {"straight", "flexed"}) {
    for (bool align : {true, false}) {
      if (!align && std::string(arm_pose) == "straight") continue;
      SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
      desc.person.arm_pose = arm_pose;
      Simulation sim(desc);
      const WipePairsFile pairs = LoadWipePairs(BundledWipePairsPath());
      const WipeDemo demo = LoadWipeDemo(BundledWipeDemoPath(), pairs);
      BedBathingPlanOptions po;
      po.tau_scale = 2.0;
      po.align_demo = align;
      const bool flexed = std::string(arm_pose) == "flexed";
      TaskRun run(sim, MakeBedBathingPlan(demo, MakeWipeMotions(sim.scene().person(), flexed), po));
      run.until(run.ex().plannedDuration() * 2);
      const BedBathingExecutor& ex = run.ex();
      ASSERT_EQ(ex.phase(), BedBathingPhase::kDone) << arm_pose << ": " << ex.failure();
      ASSERT_EQ(ex.metrics().size(), 4u);
      const ArmAxis axis = RightArmAxis(sim.scene().person());
      const double radius = std::max(axis.upper_radius, axis.fore_radius);
      double off_limb = 0;
      for (const BedBathingSample& smp : MotionSamples(ex)) off_limb = std::max(off_limb, AxisDistance(axis, smp.actual) - radius);
      const std::string what = std::string(arm_pose) + (align ? " aligned" : " unaligned");
      if (!align) {
        EXPECT_GT(off_limb, 0.04) << what;  // the swerve the alignment removes
        continue;
      }
      EXPECT_LE(off_limb, 0.025) << what;
      // approach and transitions land softly too (on a rigid arm they hit at ~100 N)
      EXPECT_LE(ex.maxForceBetweenMotions(), 15.0) << what;
      for (const MotionMetrics& m : ex.metrics()) {
        EXPECT_LE(m.max_force_N, 15.0) << what << " " << m.name;
        EXPECT_GT(m.contact_samples, m.samples / 2) << what << " " << m.name;  // mostly in contact
      }
    }
  }
}

// The one recorder streams a run while it executes: halfway through, the
// folder already reads as an incomplete recording with the rows so far (what
// a kill would leave); closed, it is complete, with a reward row per task step
// and the motion markers.
TEST(BedBathingRecording, StreamsWhileRunning) {
  TempDir dir;
  SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
  Simulation sim(desc);
  const WipePairsFile pairs = LoadWipePairs(BundledWipePairsPath());
  const WipeDemo demo = LoadWipeDemo(BundledWipeDemoPath(), pairs);
  BedBathingPlanOptions po;
  po.tau_scale = 1.5;
  TaskRecording rec;
  rec.dir = dir / "live";
  rec.options = BedBathingRecorderOptions(sim);
  auto owned = std::make_unique<BedBathingTask>(MakeBedBathingPlan(demo, MakeWipeMotions(sim.scene().person(), false), po),
                                                BedBathingSettings());
  BedBathingTask* task = owned.get();
  TaskSession session(sim, std::move(owned), rec);
  const BedBathingExecutor& ex = *task->executor();
  while (session.elapsed() < ex.plannedDuration() / 2) sim.step();
  ASSERT_FALSE(ex.finished());
  {
    session.recorder()->writer().flush();  // what the writer's own flushes leave at most 0.5 s behind
    const Recording partial = Recording::Open(dir / "live");
    EXPECT_FALSE(partial.isComplete());
    EXPECT_EQ(partial.data("time").rows(), session.recorder()->rowsRecorded());
    EXPECT_GE(partial.markers().size(), 2u);  // "replay start", "motion started: descending 1"
  }
  session.runToEnd();
  ASSERT_EQ(ex.phase(), BedBathingPhase::kDone) << ex.failure();
  session.finish();
  const Recording live = Recording::Open(dir / "live");
  EXPECT_TRUE(live.isComplete());
  EXPECT_EQ(live.data("time").rows(), session.recorder()->rowsRecorded());
  EXPECT_EQ(live.data("reward").rows(), int64_t(ex.taskSteps().size()));
  EXPECT_EQ(live.data("bed_bathing").cols(), kBedBathingSampleColumns);
  std::vector<std::string> motion_markers;
  for (const Marker& m : live.markers())
    if (m.text.rfind("motion ", 0) == 0) motion_markers.push_back(m.text);
  ASSERT_EQ(motion_markers.size(), 8u);
  EXPECT_EQ(motion_markers[0], "motion started: descending 1");
  EXPECT_EQ(motion_markers[7], "motion finished: ascending 2");
  // an existing recording is not overwritten without asking
  EXPECT_THROW(TaskSession(sim, std::make_unique<BedBathingTask>(ex.plan(), BedBathingSettings()), rec), UserError);
}

TEST(BedBathingMetrics, JsonHasTheThesisColumns) {
  MotionMetrics m;
  m.name = "descending 1";
  m.mean_force_N = 2.5;
  std::string j = MotionMetricsToJson({m});
  for (const char* key : {"\"motions\"", "\"name\"", "\"mean_force_N\"", "\"max_force_N\"", "\"mean_speed_cm_s\"",
                          "\"reward\"", "\"cumulative_reward\"", "\"wiped_percent\"", "\"zone_max_force_N\""})
    EXPECT_NE(j.find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace tb

// A demo part along +x turned onto a pair along +y: a 90 deg turn about z, by hand.
TEST(BedBathingPlan, DemoPartIsTurnedOntoItsPair) {
  tb::Trajectory part;
  part.times = Eigen::Vector3d(0.0, 0.1, 0.2);
  part.positions.resize(3, 7);
  part.positions.row(0) << 1.0, 2.0, 0.5, 1, 0, 0, 0;
  part.positions.row(1) << 1.1, 2.0, 0.5, 1, 0, 0, 0;
  part.positions.row(2) << 1.2, 2.01, 0.5, 1, 0, 0, 0;
  Eigen::VectorXd start(7), goal(7);
  start << 0, 0, 0, 1, 0, 0, 0;
  goal << 0, 0.3, 0, 1, 0, 0, 0;
  // from = (0.2, 0.01, 0): angle to +y is 90 - atan(0.01 / 0.2) deg about +z
  const Eigen::Quaterniond turn = tb::SegmentAlignment(part, start, goal);
  const double angle = M_PI / 2 - std::atan2(0.01, 0.2);
  EXPECT_NEAR(turn.w(), std::cos(angle / 2), 1e-12);
  EXPECT_NEAR(turn.z(), std::sin(angle / 2), 1e-12);
  const tb::Trajectory out = tb::RotateTrajectory(part, turn);
  EXPECT_EQ(out.times, part.times);
  // the last sample lands on the +y ray from the first, same length
  EXPECT_NEAR(out.positions(2, 0), 1.0, 1e-12);
  EXPECT_NEAR(out.positions(2, 1), 2.0 + std::hypot(0.2, 0.01), 1e-12);
  EXPECT_NEAR(out.positions(2, 2), 0.5, 1e-12);
  // the cloth orientation turns with it (identity -> the turn itself)
  EXPECT_NEAR(out.positions(1, 3), std::cos(angle / 2), 1e-12);
  EXPECT_NEAR(out.positions(1, 6), std::sin(angle / 2), 1e-12);
  // pairs under 1 cm: no turn
  EXPECT_NEAR(tb::SegmentAlignment(part, start, start).angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
}
