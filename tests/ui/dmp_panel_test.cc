// The DMP panel driven headless with synthetic mouse input: drag the tau
// slider (the rollout gets longer), paint an avoid zone by clicking on the
// forearm (zone list and saved file), run the four motions (metrics appear)
// and save the run as a recording.
#include "ui/panels/dmp_panel.h"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/motion/dmp_io.h"
#include "engine/recording/recording.h"
#include "ui/headless.h"
#include "ui/widgets/layout_check.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

class DmpPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::temp_directory_path() / ("tb_dmppanel_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    fs::create_directories(root_);
    Workbench::Options opt;
    opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json";
    opt.config_dir = root_ + "/config";
    opt.load_fonts = false;
    hw_ = std::make_unique<HeadlessWorkbench>(1100, 2400, opt);  // tall: the panel is on screen
    auto p = std::make_unique<DmpPanel>(hw_->workbench());
    panel_ = p.get();
    hw_->workbench().addPanel(std::move(p));
    hw_->moveMouse(-1, -1);
    hw_->moveMouse(-1, -1);
  }
  void TearDown() override {
    hw_.reset();
    fs::remove_all(root_);
  }
  void clickItem(const std::string& name) {
    hw_->moveMouse(-1, -1);  // a frame with the current layout
    UiRect r = panel_->itemRect(name);
    ASSERT_TRUE(r.valid()) << name;
    ASSERT_LT(r.y + r.h, hw_->height()) << name << " is off screen";
    hw_->click(r.cx(), r.cy());
    hw_->moveMouse(-1, -1);
  }
  // A pixel of the 3D view whose pick ray hits the named pickable.
  bool findPixel(const std::string& pickable, double* px, double* py) {
    Workbench& wb = hw_->workbench();
    double vx, vy, vw, vh;
    wb.viewRect(&vx, &vy, &vw, &vh);
    for (double y = vy + 4; y < vy + vh; y += 6)
      for (double x = vx + 4; x < vx + vw; x += 6) {
        Ray ray = wb.camera().rayThroughPixel(x - vx, y - vy, vw, vh);
        PickHit hit = PickRay(wb.drawList(), wb.scene()->meshes(), ray.origin, ray.direction);
        const Pickable* p = hit.pick_id >= 0 ? wb.scene()->pickable(hit.pick_id) : nullptr;
        if (p && p->name == pickable) {
          *px = x;
          *py = y;
          return true;
        }
      }
    return false;
  }
  std::string root_;
  std::unique_ptr<HeadlessWorkbench> hw_;
  DmpPanel* panel_ = nullptr;
};

TEST_F(DmpPanelTest, DraggingTauSliderReRollsOutLive) {
  const double d0 = panel_->rolloutDuration();
  const int relearns0 = panel_->relearnCount();
  // descending demo 2.4 s x tau 2
  EXPECT_NEAR(d0, 2.0 * 2.4, 0.011);
  UiRect r = panel_->itemRect("tau");
  ASSERT_TRUE(r.valid());
  hw_->drag(r.cx(), r.cy(), r.x + r.w * 0.9, r.cy(), 8);
  EXPECT_GT(panel_->tauScale(), 2.5);
  EXPECT_GT(panel_->rolloutDuration(), d0 + 1.0);
  EXPECT_NEAR(panel_->rolloutDuration(), panel_->tauScale() * 2.4, 0.011);
  EXPECT_GE(panel_->relearnCount() - relearns0, 3) << "the path should follow the slider while it moves";
}

// The live physics preview: the bundled plan is previewed once the panel
// opens; while the tau slider is held nothing new starts; on release the
// whole run is re-simulated in the preview physics with the new plan (the same
// numbers as running that plan in the preview physics directly).
TEST_F(DmpPanelTest, LivePreviewReSimulatesWhenTheSliderIsReleased) {
  panel_->waitForPreview();
  ASSERT_EQ(panel_->previewRuns(), 1);
  ASSERT_NE(panel_->previewResult(), nullptr);
  const BedBathingPlanRun first = *panel_->previewResult();
  EXPECT_TRUE(first.outcome.ok()) << first.outcome.text();
  ASSERT_EQ(first.motions.size(), 4u);
  EXPECT_GT(first.markers_wiped, 0);
  UiRect r = panel_->itemRect("tau");
  ASSERT_TRUE(r.valid());
  hw_->moveMouse(r.cx(), r.cy());
  for (int i = 0; i <= 6; ++i) hw_->moveMouse(r.cx() + i * r.w * 0.05, r.cy(), true);
  EXPECT_GT(panel_->tauScale(), 2.2);
  EXPECT_TRUE(panel_->previewPending());  // wanted, waiting for the release
  EXPECT_EQ(panel_->previewRuns(), 1);
  hw_->moveMouse(r.cx() + 6 * r.w * 0.05, r.cy(), false);
  panel_->waitForPreview();
  ASSERT_EQ(panel_->previewRuns(), 2);
  const BedBathingPlanRun& second = *panel_->previewResult();
  ASSERT_EQ(second.motions.size(), 4u);
  // the DMPs run tau x their demo: a longer tau, a longer run
  EXPECT_GT(second.sim_time_s, first.sim_time_s + 1.0);
  const BedBathingPlanRun direct = RunBedBathingPlan(hw_->workbench().simulation()->scene().desc(), panel_->plan(),
                                                     BedBathingSettings{}, BedBathingPhysics::kPreview);
  for (size_t m = 0; m < 4; ++m) {
    EXPECT_EQ(second.motions[m].max_force_N, direct.motions[m].max_force_N) << m;
    EXPECT_EQ(second.motions[m].mean_force_N, direct.motions[m].mean_force_N) << m;
  }
  // switched off, an edit previews nothing
  clickItem("live_preview");
  hw_->drag(r.cx(), r.cy(), r.x + r.w * 0.3, r.cy(), 4);
  hw_->moveMouse(-1, -1);
  panel_->waitForPreview();
  EXPECT_EQ(panel_->previewRuns(), 2);
}

TEST_F(DmpPanelTest, PaintingOnTheForearmAddsAZoneAndSavesIt) {
  clickItem("paint");
  ASSERT_TRUE(panel_->painting());
  double x = 0, y = 0;
  ASSERT_TRUE(findPixel("person/right_forearm", &x, &y));
  const double yaw = hw_->workbench().camera().desc().yaw_deg;
  hw_->click(x, y);
  hw_->moveMouse(-1, -1);
  ASSERT_EQ(panel_->zones().size(), 1u);
  const AvoidZone& z = panel_->zones()[0];
  EXPECT_EQ(z.part, "right_forearm");
  EXPECT_EQ(hw_->workbench().camera().desc().yaw_deg, yaw) << "painting must not orbit the camera";
  // the disc centre is on the forearm skin: radius 0.033 m from its axis
  ArmAxis arm = RightArmAxis(hw_->workbench().scene()->person());
  Eigen::Vector3d d = (arm.fore_b - arm.fore_a).normalized();
  Eigen::Vector3d r = z.center - arm.fore_a;
  EXPECT_NEAR((r - r.dot(d) * d).norm(), 0.033, 0.003);
  // save through the panel's file field and button
  const std::string path = root_ + "/zones.json";
  panel_->setZonesPath(path);
  clickItem("save_zones");
  ASSERT_TRUE(fs::exists(path));
  std::vector<AvoidZone> back = LoadAvoidZones(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].center, z.center);
  EXPECT_EQ(back[0].part, "right_forearm");
}

// A press that began anywhere but the 3D view (the status bar, a dialog that
// closed under it) paints nothing when the held button then moves over the body.
TEST_F(DmpPanelTest, AHeldPressFromOutsideTheViewNeverPaints) {
  clickItem("paint");
  ASSERT_TRUE(panel_->painting());
  double x = 0, y = 0;
  ASSERT_TRUE(findPixel("person/right_forearm", &x, &y));
  hw_->moveMouse(300, hw_->height() - 8);        // the status bar
  hw_->moveMouse(300, hw_->height() - 8, true);  // pressed there
  for (int i = 1; i <= 6; ++i) hw_->moveMouse(300 + (x - 300) * i / 6, hw_->height() - 8 + (y - hw_->height() + 8) * i / 6, true);
  hw_->moveMouse(x, y, true);
  hw_->moveMouse(x, y, false);
  EXPECT_TRUE(panel_->zones().empty());
  // a press on the body that closes the open File menu paints nothing; the next one does
  hw_->moveMouse(20, 8);
  hw_->moveMouse(20, 8, true);
  hw_->moveMouse(20, 8, false);
  ASSERT_EQ(hw_->workbench().openMenu(), "File");
  hw_->click(x, y);
  hw_->moveMouse(x, y);
  EXPECT_EQ(hw_->workbench().openMenu(), "");
  EXPECT_TRUE(panel_->zones().empty());
  hw_->click(x, y);
  hw_->moveMouse(-1, -1);
  ASSERT_EQ(panel_->zones().size(), 1u);
  panel_->clearZones();
  // the open dialog over the view: a click on a scene's name opens it and paints nothing
  hw_->workbench().openDialog();
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  const UiRect r = hw_->workbench().shellItem("open_bed_bathing_flexed");
  ASSERT_TRUE(r.valid());
  double vx, vy, vw, vh;
  hw_->workbench().viewRect(&vx, &vy, &vw, &vh);
  ASSERT_LT(r.x + 10, vx + vw) << "the name should lie over the 3D view for this check";
  hw_->click(r.x + 10, r.cy());
  hw_->moveMouse(r.x + 10, r.cy());
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(hw_->workbench().scene()->desc().name, "bed_bathing_flexed");
  EXPECT_TRUE(panel_->zones().empty());
}

// The Pause button says what it does: "Resume" for a paused run, and
// "Pause", disabled, when there is no run (after Reset, after the run ended);
// the panel says which.
TEST_F(DmpPanelTest, ThePauseButtonMatchesTheRunsState) {
  panel_->setLivePreview(false);
  panel_->waitForPreview();
  Simulation* sim = hw_->workbench().simulation();
  clickItem("step");  // a run starts, paused after one control step
  ASSERT_EQ(panel_->run().state(), TaskRun::State::kPaused) << hw_->workbench().messages().back().text;
  EXPECT_TRUE(TextIsDrawn("Resume"));
  clickItem("pause");
  EXPECT_FALSE(sim->control().paused());
  clickItem("pause");
  EXPECT_TRUE(sim->control().paused());
  clickItem("reset");
  EXPECT_EQ(panel_->run().state(), TaskRun::State::kIdle);
  EXPECT_FALSE(panel_->run().pauseEnabled());
  EXPECT_FALSE(TextIsDrawn("Resume"));
  EXPECT_TRUE(TextIsDrawn("not running"));
  clickItem("pause");  // disabled: nothing to resume
  EXPECT_TRUE(sim->control().paused());
  clickItem("run_to_end");
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(panel_->run().state(), TaskRun::State::kEnded);
  EXPECT_FALSE(TextIsDrawn("Resume"));
  EXPECT_TRUE(TextIsDrawn("ended: ok"));
  ASSERT_NE(hw_->workbench().statusMessage(), nullptr);
  EXPECT_NE(hw_->workbench().statusMessage()->text.find("DMP run finished: 4 motions"), std::string::npos)
      << hw_->workbench().statusMessage()->text;
}

TEST_F(DmpPanelTest, DraggingTheGoalGizmoMovesTheGoalInTheViewPlane) {
  Workbench& wb = hw_->workbench();
  double vx, vy, vw, vh;
  wb.viewRect(&vx, &vy, &vw, &vh);
  const Eigen::Vector3d goal0 = panel_->segmentGoal(0);
  const Eigen::Vector3d start0 = panel_->segmentStart(0);
  const int relearns0 = panel_->relearnCount();
  Eigen::Vector2d px;
  ASSERT_TRUE(wb.camera().project(goal0, vw, vh, &px));
  const double x = vx + px.x(), y = vy + px.y(), yaw = wb.camera().yawDeg();
  hw_->moveMouse(x, y);  // hover: the gizmo claims the mouse
  hw_->moveMouse(x, y);
  hw_->moveMouse(x, y, true);
  EXPECT_EQ(panel_->gizmoDragging(), 1);
  for (int i = 1; i <= 6; ++i) hw_->moveMouse(x + 5 * i, y, true);
  hw_->moveMouse(x + 30, y, false);
  hw_->moveMouse(x + 30, y, false);
  EXPECT_EQ(panel_->gizmoDragging(), -1);
  const Eigen::Vector3d goal1 = panel_->segmentGoal(0);
  // 30 px to the right at the goal's depth: moved in the plane facing the camera
  const Eigen::Vector3d fwd = (wb.camera().target() - wb.camera().eye()).normalized();
  EXPECT_GT((goal1 - goal0).norm(), 0.01);
  EXPECT_NEAR((goal1 - goal0).dot(fwd), 0.0, 1e-6);
  Eigen::Vector2d px1;
  ASSERT_TRUE(wb.camera().project(goal1, vw, vh, &px1));
  EXPECT_NEAR(px1.x() - px.x(), 30.0, 1.0);
  EXPECT_NEAR(px1.y(), px.y(), 1.0);
  EXPECT_EQ(panel_->segmentStart(0), start0);
  EXPECT_GT(panel_->relearnCount(), relearns0) << "the rollout follows the gizmo";
  EXPECT_DOUBLE_EQ(wb.camera().yawDeg(), yaw) << "dragging a gizmo must not orbit the camera";
}

TEST_F(DmpPanelTest, RunToEndShowsMetricsAndSavesTheRecording) {
  clickItem("run_to_end");
  EXPECT_EQ(panel_->backgroundRuns(), 1);  // through a job (workbench_test: frames go on meanwhile)
  hw_->workbench().waitForJobs();
  ASSERT_NE(panel_->executor(), nullptr);
  EXPECT_TRUE(panel_->executor()->finished()) << panel_->executor()->failure();
  ASSERT_EQ(panel_->executor()->metrics().size(), 4u);
  EXPECT_EQ(panel_->executor()->metrics()[3].name, "ascending 2");
  EXPECT_GT(panel_->executor()->markers().wiped(), 0);
  hw_->moveMouse(-1, -1);  // the table and the save button are drawn now
  panel_->setRecordingPath(root_ + "/run");
  clickItem("save_recording");
  Recording rec = Recording::Open(root_ + "/run");
  EXPECT_GE(rec.findStream("joint_positions.sawyer"), 0);  // the one recorder's names
}

// Save session writes the panel's state (a slider drag included); an edited
// file loaded back through Load session drives the panel: tau 3 gives a 3 x
// 2.4 s rollout, and the edited zone list appears.
TEST_F(DmpPanelTest, SessionSavesAndLoadsThePanelsState) {
  UiRect r = panel_->itemRect("tau");
  ASSERT_TRUE(r.valid());
  hw_->drag(r.cx(), r.cy(), r.x + r.w * 0.7, r.cy(), 4);
  const double tau = panel_->tauScale();
  ASSERT_GT(tau, 2.2);
  const std::string path = root_ + "/session.json";
  hw_->moveMouse(-1, -1);
  panel_->saveSession(path);  // sets the path field
  fs::remove(path);
  clickItem("save_session");  // the button writes it again
  ASSERT_TRUE(fs::exists(path));
  BedBathingSession saved = LoadBedBathingSession(path);
  EXPECT_NEAR(saved.plan.tau_scale, tau, 1e-6);
  EXPECT_EQ(saved.motions.size(), 4u);
  EXPECT_TRUE(saved.zones.empty());
  saved.plan.tau_scale = 3.0;
  AvoidZone z;
  z.center = saved.motions[0].segments[0].start.head<3>();
  z.radius_m = 0.04;
  saved.zones.push_back(z);
  SaveBedBathingSession(path, saved);
  clickItem("load_session");
  hw_->moveMouse(-1, -1);  // relearn on the next frame
  EXPECT_DOUBLE_EQ(panel_->tauScale(), 3.0);
  EXPECT_NEAR(panel_->rolloutDuration(), 3.0 * 2.4, 0.011);
  ASSERT_EQ(panel_->zones().size(), 1u);
  EXPECT_DOUBLE_EQ(panel_->zones()[0].radius_m, 0.04);
  // a broken file is refused and the state kept
  WriteFileAtomic(path, "{\"format\": \"teachbench-dmp-session\", \"version\": 1, \"tau\": \"slow\"}");
  clickItem("load_session");
  EXPECT_DOUBLE_EQ(panel_->tauScale(), 3.0);
}

// Save DMP writes the selected segment's DMP with its edited run: loaded back
// (as `dmp rollout` does) it starts at the edited start, ends at the goal and
// lasts tau x the demo's 2.4 s.
TEST_F(DmpPanelTest, SaveDmpWritesTheEditedSegment) {
  UiRect r = panel_->itemRect("tau");
  ASSERT_TRUE(r.valid());
  hw_->drag(r.cx(), r.cy(), r.x + r.w * 0.8, r.cy(), 4);
  hw_->moveMouse(-1, -1);
  const double tau = panel_->tauScale();
  const std::string path = root_ + "/segment.json";
  panel_->saveSelectedDmp(path);  // sets the path field
  fs::remove(path);
  clickItem("save_dmp");
  const DmpFile f = LoadDmpFile(path);
  ASSERT_TRUE(f.isPose());
  EXPECT_EQ(f.columns.size(), 7u);
  EXPECT_EQ(f.columns[0], "x");
  EXPECT_NEAR(f.pose().tau(), tau * 2.4, 1e-6);
  EXPECT_TRUE(f.pose().start().head<3>().isApprox(panel_->segmentStart(0), 1e-12));
  EXPECT_TRUE(f.pose().goal().head<3>().isApprox(panel_->segmentGoal(0), 1e-12));
  DmpRolloutOptions ro;
  ro.dt = 0.01;
  ro.duration = 3 * f.pose().tau();  // long enough to settle on the goal
  const Trajectory t = f.pose().rollout(ro);
  EXPECT_LT((t.positions.row(0).head<3>().transpose() - panel_->segmentStart(0)).norm(), 1e-9);
  EXPECT_LT((t.positions.row(t.samples() - 1).head<3>().transpose() - panel_->segmentGoal(0)).norm(), 2e-3);
}

// "record while running": each run streams into a new folder (the path, then
// _2), complete once the run ends; the old one is kept.
TEST_F(DmpPanelTest, RecordWhileRunningStreamsEachRunIntoANewFolder) {
  panel_->setRecordingPath(root_ + "/live");
  clickItem("record_live");
  for (int run = 0; run < 2; ++run) {
    clickItem("run_to_end");
    hw_->workbench().waitForJobs();  // the job's end closes the recording
    ASSERT_NE(panel_->executor(), nullptr);
    EXPECT_TRUE(panel_->executor()->finished());
    EXPECT_FALSE(panel_->recordingLive());
  }
  EXPECT_EQ(panel_->recordingPath(), root_ + "/live_2");
  for (const char* dir : {"/live", "/live_2"}) {
    Recording rec = Recording::Open(root_ + dir);
    EXPECT_TRUE(rec.isComplete()) << dir;
    // the recorder samples after every 10th physics step, the executor at the
    // control step before it, plus its first one at t = 0
    EXPECT_EQ(rec.data("time").rows(), int64_t(panel_->executor()->samples().size()) - 1) << dir;
    int motion_markers = 0;
    for (const Marker& m : rec.markers()) motion_markers += m.text.rfind("motion ", 0) == 0;
    EXPECT_EQ(motion_markers, 8) << dir;
  }
}

// The GUI's recording of a run is the one `teachbench dmp run --out` writes
// with the same settings: the same stream files, byte for byte (only meta.json
// differs, in its times and origin).
TEST_F(DmpPanelTest, GuiRunRecordsTheSameStreamsAsDmpRun) {
  panel_->setRecordingPath(root_ + "/gui");
  clickItem("record_live");
  clickItem("run_to_end");
  hw_->workbench().waitForJobs();
  ASSERT_TRUE(panel_->executor() && panel_->executor()->finished());
  BedBathingRunOptions o;  // dmp run's defaults: bed_bathing, tau 2, the panel's defaults
  o.recording_dir = root_ + "/cli";
  ASSERT_TRUE(RunBedBathing(o).outcome.ok());
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(root_ + "/gui"))
    if (e.path().filename() != "meta.json") files.push_back(e.path().filename().string());
  EXPECT_GE(files.size(), 8u);
  for (const std::string& f : files)
    EXPECT_EQ(ReadFile(root_ + "/gui/" + f), ReadFile(root_ + "/cli/" + f)) << f;
}

}  // namespace
}  // namespace tb
