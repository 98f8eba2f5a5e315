// The Teach tab driven headless with synthetic input: drag the right
// forearm, twist the wrist, press Enter -> the journal holds the pose the robot
// shows and the next frame is loaded; 64 confirms start a policy update while
// frames keep being taken and journalled; paused IK drags reach the hands of
// generated teacher poses within 1 cm; the camera cannot orbit below the floor.
#include "ui/panels/teach_panel.h"

#include <unistd.h>

#include <cstdlib>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "engine/learning/backend.h"
#include "engine/model/kinematics.h"
#include "engine/model/urdf_loader.h"
#include "engine/workflows/teachme/taught_frames.h"
#include "engine/workflows/teachme/teaching.h"
#include "tests/engine/workflows/teachme/session_test_util.h"
#include "ui/headless.h"
#include "ui/image.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

class TeachPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
    root_ = (fs::temp_directory_path() / ("tb_teachpanel_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    fs::create_directories(root_);
    nao_ = std::make_unique<RobotModel>(LoadUrdf(NaoUrdfPath()));
    SaveTeachMeModels(TeachMeModels::Fresh(7), root_ + "/models", false);
    WriteSessionTestClip(*nao_, root_ + "/wave.skeleton", 120);
    Workbench::Options opt;
    opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/nao_teaching.json";
    opt.config_dir = root_ + "/config";
    opt.load_fonts = false;
    hw_ = std::make_unique<HeadlessWorkbench>(1280, 1400, opt);
    auto p = std::make_unique<TeachPanel>(hw_->workbench());
    panel_ = p.get();
    hw_->workbench().addPanel(std::move(p));
    hw_->workbench().selectTab("Teach");
    hw_->moveMouse(-1, -1);
    hw_->moveMouse(-1, -1);
  }
  void TearDown() override {
    hw_.reset();
    if (!root_.empty()) fs::remove_all(root_);
  }
  void openSession() {
    panel_->setPaths(root_ + "/wave.skeleton", root_ + "/models", root_ + "/session");
    panel_->setEvalFrames(50);
    hw_->moveMouse(-1, -1);
    UiRect r = panel_->itemRect("new_session");
    ASSERT_TRUE(r.valid());
    hw_->click(r.cx(), r.cy());
    hw_->moveMouse(-1, -1);
    ASSERT_NE(panel_->session(), nullptr) << Messages();
  }
  std::string Messages() {
    std::string m;
    for (const Message& x : hw_->workbench().messages()) m += x.text + "\n";
    return m;
  }
  // One frame with `key` down, then one with it up (mouse at x, y).
  void pressKey(int key, double x = 200, double y = 300, bool ctrl = false) {
    InputFrame in;
    in.mouse_x = x;
    in.mouse_y = y;
    in.keys_down[key] = true;
    in.ctrl = ctrl;
    hw_->frame(in);
    in.keys_down[key] = false;
    hw_->frame(in);
  }
  Eigen::Vector2d LinkPixel(const std::string& link) {
    Workbench& wb = hw_->workbench();
    Simulation* sim = wb.simulation();
    const int l = sim->robot(0).model.linkIndex(link);
    const Eigen::Vector3d p = sim->world().linkPose(sim->robot(0).world_index, l).translation();
    double vx, vy, vw, vh;
    wb.viewRect(&vx, &vy, &vw, &vh);
    Eigen::Vector2d px;
    EXPECT_TRUE(wb.camera().project(p, vw, vh, &px));
    return px + Eigen::Vector2d(vx, vy);
  }
  std::string root_;
  std::unique_ptr<RobotModel> nao_;
  std::unique_ptr<HeadlessWorkbench> hw_;
  TeachPanel* panel_ = nullptr;
};

// A first-time user has no model folder: the tab says so and pretrains one
// (phases 1-2) in a background job; a session then opens on it.
TEST_F(TeachPanelTest, WithoutAModelFolderPretrainHereMakesOne) {
  const std::string models = root_ + "/not/yet/there/first_models";  // its folders are made as needed
  panel_->setPaths(root_ + "/wave.skeleton", models, root_ + "/session");
  panel_->setPretrainFrames(4096);
  panel_->setEvalFrames(50);
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  UiRect r = panel_->itemRect("pretrain");
  ASSERT_TRUE(r.valid()) << "no Pretrain button without a model folder";
  hw_->click(r.cx(), r.cy());
  EXPECT_EQ(hw_->workbench().jobCount(), 1);
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  ASSERT_TRUE(fs::exists(models + "/teachme.json")) << Messages();
  EXPECT_NE(Messages().find("pretrained the TeachMe models into " + models), std::string::npos) << Messages();
  hw_->moveMouse(-1, -1);
  r = panel_->itemRect("new_session");
  ASSERT_TRUE(r.valid());
  hw_->click(r.cx(), r.cy());
  hw_->moveMouse(-1, -1);
  EXPECT_NE(panel_->session(), nullptr) << Messages();
}

// A cancelled pretraining writes no model folder (nothing that looks like a
// model) and says where it stopped; no error.
TEST_F(TeachPanelTest, ACancelledPretrainWritesNoModelFolder) {
  const std::string models = root_ + "/cancelled_models";
  panel_->setPaths(root_ + "/wave.skeleton", models, root_ + "/session");
  panel_->setPretrainFrames(500000);
  hw_->moveMouse(-1, -1);
  UiRect r = panel_->itemRect("pretrain");
  ASSERT_TRUE(r.valid());
  hw_->click(r.cx(), r.cy());
  ASSERT_EQ(hw_->workbench().jobCount(), 1);
  hw_->moveMouse(-1, -1);
  const UiRect c = hw_->workbench().shellItem("job_cancel");
  ASSERT_TRUE(c.valid());
  hw_->click(c.cx(), c.cy());
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  EXPECT_FALSE(fs::exists(models + "/teachme.json"));
  for (const Message& m : hw_->workbench().messages()) EXPECT_NE(m.level, Message::kError) << m.text;
  ASSERT_NE(hw_->workbench().statusMessage(), nullptr);
  const std::string text = hw_->workbench().statusMessage()->text;
  EXPECT_EQ(text.rfind("TeachMe pretrain cancelled (", 0), 0u) << text;
  EXPECT_NE(text.find("no model folder written at " + models), std::string::npos) << text;
}

// A bug in a queued command (the std::invalid_argument teaching code throws
// for bad input) is reported; the session stays open, teaching goes on, and
// its journal on disk holds every confirm.
TEST_F(TeachPanelTest, ACommandThatThrowsKeepsTheSessionAndItsJournal) {
  openSession();
  pressKey(kKeyEnter);
  pressKey(kKeyEnter);
  hw_->workbench().enqueue([] { throw std::invalid_argument("TeachingSession::confirm: non-finite values"); });
  hw_->moveMouse(-1, -1);
  bool reported = false;
  for (const Message& m : hw_->workbench().messages())
    reported |= m.text.find("internal error in a queued command: TeachingSession::confirm") != std::string::npos;
  EXPECT_TRUE(reported) << Messages();
  ASSERT_NE(panel_->session(), nullptr);
  // the error popup takes the keyboard until it is closed
  hw_->moveMouse(-1, -1);
  panel_->confirm();
  EXPECT_EQ(panel_->session()->taughtCount(), 3);
  TeachJournal disk(root_ + "/session/journal.tbj", false);
  EXPECT_EQ(disk.records().size(), 3u);
}

TEST_F(TeachPanelTest, DragForearmTwistWristEnterJournalsTheShownPoseAndLoadsTheNextFrame) {
  openSession();
  Simulation* sim = hw_->workbench().simulation();
  EXPECT_TRUE(sim->control().paused());
  ASSERT_EQ(panel_->frame(), 0);
  const Eigen::VectorXd start = panel_->armPose();
  // drag the right forearm up and sideways
  const Eigen::Vector2d px = 0.5 * (LinkPixel("RForeArm") + LinkPixel("r_wrist"));
  hw_->moveMouse(px.x(), px.y());
  ASSERT_GE(hw_->workbench().hoveredPick(), 0);
  ASSERT_EQ(sim->pickTarget(hw_->workbench().hoveredPick()).robot, 0);
  const double yaw0 = hw_->workbench().camera().yawDeg();
  hw_->moveMouse(px.x(), px.y(), true);
  ASSERT_TRUE(sim->dragging());
  for (int i = 1; i <= 12; ++i) hw_->moveMouse(px.x() - 2 * i, px.y() - 3 * i, true);  // ~4 cm, within reach
  EXPECT_LT((sim->dragPoint() - sim->dragTarget()).norm(), 0.01);
  // twist: the wheel while the link is held turns the wrist yaw (0.1 rad a step)
  const double wrist0 = panel_->armPose()[kRWristYaw];
  InputFrame in;
  in.mouse_x = px.x() - 24;
  in.mouse_y = px.y() - 36;
  in.mouse_down[0] = true;
  in.wheel = wrist0 > 0 ? -3 : 3;  // away from the nearer limit (+-1.82 rad)
  hw_->frame(in);
  EXPECT_EQ(sim->twistDof(), sim->robot(0).model.joints[size_t(sim->robot(0).model.jointIndex("RWristYaw"))].dof);
  hw_->moveMouse(px.x() - 24, px.y() - 36, false);
  EXPECT_FALSE(sim->dragging());
  EXPECT_NEAR(panel_->armPose()[kRWristYaw] - wrist0, wrist0 > 0 ? -0.3 : 0.3, 1e-9);
  EXPECT_DOUBLE_EQ(hw_->workbench().camera().yawDeg(), yaw0);  // the drag never orbited
  const Eigen::VectorXd shown = panel_->armPose();
  EXPECT_GT((shown - start).norm(), 0.2);
  // the live numbers are those of the pose on screen
  EXPECT_DOUBLE_EQ(panel_->liveLp3(), RewardLp3(panel_->prediction(), shown));
  pressKey(kKeyEnter);
  const TeachJournal& j = panel_->session()->journal();
  ASSERT_EQ(j.records().size(), 1u);
  EXPECT_EQ(j.records()[0].op, TeachRecord::Op::kConfirm);
  EXPECT_EQ(j.records()[0].frame, 0);
  EXPECT_EQ(j.records()[0].x_gt, shown);  // bit for bit the pose the robot showed
  EXPECT_EQ(panel_->frame(), 1);
  // on disk too: a fresh reader sees it
  TeachJournal disk(root_ + "/session/journal.tbj", false);
  ASSERT_EQ(disk.records().size(), 1u);
  EXPECT_EQ(disk.records()[0].x_gt, shown);
  // Space skips, Left goes back, Ctrl+Z undoes the confirm
  pressKey(kKeySpace);
  EXPECT_EQ(panel_->session()->status(1), TeachFrameStatus::kSkipped);
  EXPECT_EQ(panel_->frame(), 2);
  pressKey(kKeyLeft);
  EXPECT_EQ(panel_->frame(), 1);
  pressKey('Z', 200, 300, true);
  EXPECT_EQ(panel_->session()->status(0), TeachFrameStatus::kUntaught);
  EXPECT_EQ(panel_->frame(), 0);
  EXPECT_EQ(panel_->session()->journal().records().back().op, TeachRecord::Op::kUndo);
  // a picture for people (not compared): the robot, the skeleton beside it, the panel
  if (const char* out = std::getenv("TB_TEACH_SCREENSHOT")) {
    hw_->moveMouse(-1, -1);
    WritePng(out, hw_->capture());
  }
}

// Cancel in the status bar on a running policy update: the policy stays, the
// journal says so, the 64 frames go into the next update (with the frames
// taught meanwhile), and reopening the session replays to the same state.
TEST_F(TeachPanelTest, CancellingAnUpdateKeepsThePolicyAndTheFramesGoIntoTheNextOne) {
  openSession();
  std::atomic<bool> release{false};
  panel_->setBeforeUpdateWork([&release] {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  TeachMeSession* s = panel_->session();
  const Eigen::VectorXd before = s->predict(3);
  for (int i = 0; i < 64; ++i) pressKey(kKeyEnter);
  ASSERT_TRUE(s->updating());
  EXPECT_EQ(s->teaching().runningUpdate(), 1);
  hw_->moveMouse(-1, -1);
  const UiRect c = hw_->workbench().shellItem("job_cancel");
  ASSERT_TRUE(c.valid());
  hw_->click(c.cx(), c.cy());
  release = true;
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  EXPECT_FALSE(s->updating());
  EXPECT_EQ(s->curve().size(), 1u);       // nothing swapped in
  EXPECT_EQ(s->predict(3), before);       // the policy is the one before, bit for bit
  ASSERT_NE(hw_->workbench().statusMessage(), nullptr);
  EXPECT_NE(hw_->workbench().statusMessage()->text.find("phase-3 update 1 cancelled; the policy is unchanged"),
            std::string::npos) << hw_->workbench().statusMessage()->text;
  int cancels = 0;
  const TeachJournal journal(root_ + "/session/journal.tbj", false);
  for (const TeachRecord& r : journal.records())
    cancels += r.op == TeachRecord::Op::kCancelUpdate && r.update == 1;
  EXPECT_EQ(cancels, 1);
  // the next confirm closes a batch of all 65 waiting frames
  pressKey(kKeyEnter);
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  ASSERT_EQ(s->curve().size(), 2u);
  EXPECT_EQ(s->curve()[1].taught, 65);
  const Eigen::VectorXd after = s->predict(3);
  EXPECT_NE(after, before);
  // replayed from the journal: the same update at the same frames, the same policy
  auto reopened = TeachMeSession::Open(root_ + "/session", /*read_only=*/true, /*async=*/false);
  ASSERT_EQ(reopened->curve().size(), 2u);
  EXPECT_EQ(reopened->curve()[1].taught, 65);
  EXPECT_EQ(reopened->predict(3), after);
}

TEST_F(TeachPanelTest, SixtyFourConfirmsStartAnUpdateWhileFramesKeepBeingJournalled) {
  openSession();
  for (int i = 0; i < 64; ++i) pressKey(kKeyEnter);
  TeachMeSession* s = panel_->session();
  ASSERT_EQ(s->teaching().taught(), 64);
  // the update started at the 64th confirm (it may have ended by now)
  EXPECT_TRUE(s->updating() || s->curve().size() == 2u);
  for (int i = 0; i < 5; ++i) pressKey(kKeyEnter);
  EXPECT_EQ(panel_->frame(), 69);
  // the update showed as a workbench job (status bar); it ends with the update
  EXPECT_EQ(panel_->updateJobs(), 1);
  hw_->workbench().waitForJobs();
  EXPECT_EQ(hw_->workbench().jobCount(), 0);
  s->wait();
  ASSERT_EQ(s->curve().size(), 2u);
  int confirms = 0, updates = 0;
  const TeachJournal disk(root_ + "/session/journal.tbj", false);
  for (const TeachRecord& r : disk.records()) {
    confirms += r.op == TeachRecord::Op::kConfirm;
    updates += r.op == TeachRecord::Op::kUpdate;
  }
  EXPECT_EQ(confirms, 69);
  EXPECT_EQ(updates, 1);
  // after the update the predictions for the taught frames are closer to x_gt
  const Phase3UpdateStats& u = s->teaching().updates()[1].stats;
  EXPECT_GT(u.mean_L_p3_after, u.mean_L_p3_before);
  EXPECT_TRUE(fs::exists(root_ + "/session/snapshots/policy_001.pt"));
  // the panel's exports: TAUGHT.csv for finetune, the model folder with the updated policy
  EXPECT_TRUE(panel_->exportTaught(root_ + "/TAUGHT.csv"));
  EXPECT_EQ(ReadTaughtCsv(root_ + "/TAUGHT.csv").size(), 69u);
  EXPECT_TRUE(panel_->saveModels(root_ + "/models2"));
  const TeachMeModels saved = LoadTeachMeModels(root_ + "/models2");
  EXPECT_EQ(saved.manifest.phase, 3);
  EXPECT_EQ(saved.policy.parameters()[0].values, s->teaching().policy().parameters()[0].values);
}

TEST_F(TeachPanelTest, PausedDragsReachTheHandsOfGeneratedTeacherPoses) {
  Simulation* sim = hw_->workbench().simulation();
  sim->control().pause();
  const SkeletonFrameSet frames = MakeTeachingFrames(*nao_, 12, 3);
  NaoArmKinematics fk(sim->robot(0).model);
  const Eigen::VectorXd rest = sim->world().q(sim->robot(0).world_index);
  const Eigen::Isometry3d base = sim->world().linkPose(sim->robot(0).world_index, 0);
  int worst_frame = -1;
  double worst = 0;
  for (int i = 0; i < frames.rows(); ++i) {
    for (const char* hand : {"r_wrist", "l_wrist"}) {
      sim->setJointPositions(0, rest);
      // the teacher's hand, world frame
      Eigen::VectorXd q = rest;
      const Eigen::VectorXd teacher = frames.teacher.row(i).transpose();
      for (int k = 0; k < kNaoArmJointCount; ++k) q[fk.dofs()[size_t(k)]] = teacher[k];
      const int link = sim->robot(0).model.linkIndex(hand);
      std::vector<Eigen::Isometry3d> poses;
      forwardKinematics(sim->robot(0).model, q, poses);
      const Eigen::Vector3d goal = base * poses[size_t(link)].translation();
      const Eigen::Vector3d from = sim->world().linkPose(sim->robot(0).world_index, link).translation();
      ASSERT_TRUE(sim->beginDrag(sim->robot(0).link_pick[size_t(link)], from));
      for (int s = 1; s <= 30; ++s) sim->dragTo(from + (goal - from) * (s / 30.0));  // a mouse gesture
      const double miss = (sim->dragPoint() - goal).norm();
      sim->endDrag();
      if (miss > worst) worst = miss, worst_frame = i;
    }
  }
  EXPECT_LT(worst, 0.01) << "frame " << worst_frame;
}

// The new user's try from the issue: grab the upper arm and pull it up over
// the shoulder. ShoulderPitch must not run to its +2.086 limit and stall there.
TEST_F(TeachPanelTest, DraggingTheUpperArmUpDoesNotStallAtAJointLimit) {
  Simulation* sim = hw_->workbench().simulation();
  sim->control().pause();
  const RobotModel& m = sim->robot(0).model;
  const int wi = sim->robot(0).world_index;
  for (const char* link : {"RBicep", "RElbow", "RForeArm", "r_wrist"}) {
    sim->reset();
    sim->control().pause();
    const int l = m.linkIndex(link);
    const Eigen::Vector3d shoulder = sim->world().linkPose(wi, m.linkIndex("RShoulder")).translation();
    const Eigen::Vector3d from = sim->world().linkPose(wi, l).translation();
    const double reach = (from - shoulder).norm();
    // straight up over the shoulder, at the same distance from it (reachable)
    const Eigen::Vector3d goal = shoulder + Eigen::Vector3d(0.0, -0.02, 1.0).normalized() * reach;
    ASSERT_TRUE(sim->beginDrag(sim->robot(0).link_pick[size_t(l)], from));
    for (int s = 1; s <= 40; ++s) sim->dragTo(from + (goal - from) * (s / 40.0));
    EXPECT_LT((sim->dragPoint() - goal).norm(), 0.01) << link;
    sim->endDrag();
  }
}

TEST_F(TeachPanelTest, GuiDragOfTheArmUpwardsRaisesItInFront) {
  Simulation* sim = hw_->workbench().simulation();
  sim->control().pause();
  const RobotModel& m = sim->robot(0).model;
  const int wi = sim->robot(0).world_index;
  for (const char* link : {"RElbow", "RForeArm"}) {
    sim->reset();
    sim->control().pause();
    hw_->moveMouse(-1, -1);
    const Eigen::Vector2d px = LinkPixel(link);
    hw_->moveMouse(px.x() + 2, px.y() + 2);
    ASSERT_GE(hw_->workbench().hoveredPick(), 0) << link;
    hw_->moveMouse(px.x() + 2, px.y() + 2, true);
    ASSERT_TRUE(sim->dragging()) << link;
    for (int i = 1; i <= 30; ++i) hw_->moveMouse(px.x() + 2, px.y() + 2 - 6 * i, true);
    // the arm swings up in front (ShoulderPitch < 0), not to the +2.086 limit
    const double pitch = sim->world().q(wi)[m.joints[size_t(m.jointIndex("RShoulderPitch"))].dof];
    EXPECT_LT(pitch, -0.5) << link;
    EXPECT_GT(sim->dragPoint().z(), sim->world().linkPose(wi, m.linkIndex("RShoulder")).translation().z() - 0.03)
        << link;
    hw_->moveMouse(px.x(), px.y() - 180, false);
  }
}

TEST_F(TeachPanelTest, CameraCannotOrbitBelowTheFloor) {
  OrbitCamera& cam = hw_->workbench().camera();
  for (int i = 0; i < 40; ++i) cam.rotate(0, -50);  // drag far "up": the eye goes down
  EXPECT_GE(cam.eye().z(), 0.02 - 1e-9);
  hw_->drag(300, 300, 300, 900, 20);  // and through the GUI
  EXPECT_GE(hw_->workbench().camera().eye().z(), 0.02 - 1e-9);
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

// A picture for people, with a trained model folder (not run by default):
// TB_TEACH_SHOT_MODELS=DIR TB_TEACH_SHOT=out.png tb_teach_ui_tests --gtest_filter=*Picture*
TEST(TeachPanelPicture, BundledWavingClipWithTrainedModels) {
  const char* models = std::getenv("TB_TEACH_SHOT_MODELS");
  const char* out = std::getenv("TB_TEACH_SHOT");
  if (!models || !out || !TorchAvailable()) GTEST_SKIP() << "set TB_TEACH_SHOT_MODELS and TB_TEACH_SHOT";
  const std::string root = (fs::temp_directory_path() / ("tb_teachshot_" + std::to_string(::getpid()))).string();
  fs::remove_all(root);
  Workbench::Options opt;
  opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/nao_teaching.json";
  opt.config_dir = root + "/config";
  HeadlessWorkbench hw(1280, 720, opt);
  auto p = std::make_unique<TeachPanel>(hw.workbench());
  TeachPanel* panel = p.get();
  hw.workbench().addPanel(std::move(p));
  hw.moveMouse(-1, -1);
  panel->setEvalFrames(200);
  ASSERT_TRUE(panel->newSession(std::string(TB_ASSETS_DIR) + "/skeletons/waving_s01.skeleton", models, root + "/s"));
  for (int i = 0; i < 6; ++i) panel->confirm();
  panel->jump(std::getenv("TB_TEACH_SHOT_FRAME") ? std::atoi(std::getenv("TB_TEACH_SHOT_FRAME")) : 30);
  for (int i = 0; i < 3; ++i) hw.moveMouse(-1, -1);
  WritePng(out, hw.capture());
  fs::remove_all(root);
}

}  // namespace
}  // namespace tb
