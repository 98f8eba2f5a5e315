// The GUI shell driven headless with synthetic mouse and keyboard input.
#include "ui/workbench.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "ui/headless.h"
#include "ui/widgets/layout_check.h"
#include <imgui.h>

namespace tb {
namespace {

namespace fs = std::filesystem;

class WorkbenchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = fs::temp_directory_path() / ("tb_wb_test_" + std::to_string(::getpid()));
    fs::remove_all(config_);
    Workbench::Options opt;
    opt.scene_path = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
    opt.config_dir = config_.string();
    hw_ = std::make_unique<HeadlessWorkbench>(800, 600, opt);
    hw_->moveMouse(-1, -1);
    hw_->moveMouse(-1, -1);
  }
  void TearDown() override {
    hw_.reset();
    fs::remove_all(config_);
  }
  fs::path config_;
  std::unique_ptr<HeadlessWorkbench> hw_;
};

TEST_F(WorkbenchTest, LoadsSceneAndRemembersItAsRecent) {
  Workbench& wb = hw_->workbench();
  ASSERT_NE(wb.scene(), nullptr);
  EXPECT_EQ(wb.scene()->desc().name, "golden");
  ASSERT_EQ(wb.recentFiles().size(), 1u);
  EXPECT_TRUE(fs::exists(config_ / "settings.json"));
}

TEST_F(WorkbenchTest, ClickingFileOpensTheMenu) {
  // "File" is the first item of the main menu bar, at its left end
  hw_->moveMouse(20, 8);
  hw_->moveMouse(20, 8, true);
  EXPECT_EQ(hw_->workbench().openMenu(), "File");
  hw_->moveMouse(20, 8, false);
  hw_->moveMouse(20, 8, false);
  EXPECT_EQ(hw_->workbench().openMenu(), "File");
  // a click in the empty 3D view closes it
  hw_->click(200, 400);
  hw_->moveMouse(200, 400);
  EXPECT_EQ(hw_->workbench().openMenu(), "");
}

TEST_F(WorkbenchTest, LeftDragInTheViewOrbitsTheCamera) {
  Workbench& wb = hw_->workbench();
  double yaw0 = wb.camera().yawDeg(), pitch0 = wb.camera().pitchDeg();
  Eigen::Vector3d target0 = wb.camera().target();
  hw_->drag(150, 300, 250, 330, 10, 0);
  // OrbitCamera::rotate: 0.3 deg per pixel, yaw decreases with +x, pitch rises with +y
  EXPECT_NEAR(wb.camera().yawDeg(), yaw0 - 0.3 * 100, 1e-6);
  EXPECT_NEAR(wb.camera().pitchDeg(), pitch0 + 0.3 * 30, 1e-6);
  EXPECT_TRUE(wb.camera().target().isApprox(target0));
}

TEST_F(WorkbenchTest, RightDragPansAndWheelZooms) {
  Workbench& wb = hw_->workbench();
  Eigen::Vector3d t0 = wb.camera().target();
  double d0 = wb.camera().distance();
  hw_->drag(150, 300, 200, 300, 5, 1);
  EXPECT_GT((wb.camera().target() - t0).norm(), 0.01);
  EXPECT_NEAR(wb.camera().distance(), d0, 1e-9);
  InputFrame in;
  in.mouse_x = 200;
  in.mouse_y = 300;
  in.wheel = 2;
  hw_->frame(in);
  EXPECT_NEAR(wb.camera().distance(), d0 * 0.81, 1e-9);
}

TEST_F(WorkbenchTest, ClickSelectsTheObjectUnderTheCursor) {
  Workbench& wb = hw_->workbench();
  double vx, vy, vw, vh;
  wb.viewRect(&vx, &vy, &vw, &vh);
  Eigen::Vector2d px;
  ASSERT_TRUE(wb.camera().project({0, 0.35, 0.2}, vw, vh, &px));  // green sphere centre
  hw_->click(vx + px.x(), vy + px.y());
  ASSERT_GE(wb.selectedPick(), 0);
  EXPECT_EQ(wb.scene()->pickable(wb.selectedPick())->name, "green_sphere");
}

TEST_F(WorkbenchTest, BadSceneShowsAVisibleError) {
  Workbench& wb = hw_->workbench();
  EXPECT_FALSE(wb.openScene("/nonexistent/scene.json"));
  ASSERT_FALSE(wb.messages().empty());
  EXPECT_EQ(wb.messages().back().level, Message::kError);
  EXPECT_NE(wb.messages().back().text.find("/nonexistent/scene.json"), std::string::npos);
  EXPECT_EQ(wb.scene()->desc().name, "golden");  // the old scene stays
  // the error popup is drawn: red text pixels appear in the middle of the screen
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  Image img = hw_->capture();
  int reddish = 0;
  for (int y = 200; y < 400; ++y)
    for (int x = 140; x < 660; ++x) {
      const uint8_t* c = &img.rgba[size_t(y * img.width + x) * 4];
      if (c[0] > 200 && c[1] < 170 && c[2] < 170) ++reddish;
    }
  EXPECT_GT(reddish, 50);
}

TEST_F(WorkbenchTest, ScreenshotIsWrittenAtTheEndOfTheFrame) {
  std::string path = (config_ / "shot.png").string();
  hw_->workbench().saveScreenshot(path);
  hw_->moveMouse(-1, -1);
  ASSERT_TRUE(fs::exists(path));
  Image img = ReadPng(path);
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 600);
}

TEST_F(WorkbenchTest, FrameAllKeepsEverythingInView) {
  Workbench& wb = hw_->workbench();
  wb.camera().zoom(-30);  // far away
  InputFrame in;
  in.keys_down['F'] = true;
  in.mouse_x = 200;
  in.mouse_y = 300;
  hw_->frame(in);
  in.keys_down['F'] = false;
  hw_->frame(in);
  double vx, vy, vw, vh;
  wb.viewRect(&vx, &vy, &vw, &vh);
  for (Eigen::Vector3d p : {Eigen::Vector3d(0, -0.35, 0.2), Eigen::Vector3d(0, 0.35, 0.2), Eigen::Vector3d(-0.45, 0.05, 0.08)}) {
    Eigen::Vector2d px;
    ASSERT_TRUE(wb.camera().project(p, vw, vh, &px));
    EXPECT_GT(px.x(), 0);
    EXPECT_LT(px.x(), vw);
    EXPECT_GT(px.y(), 0);
    EXPECT_LT(px.y(), vh);
  }
  EXPECT_LT(wb.camera().distance(), 5.0);
}

// A background job that steps the simulation: frames keep coming while it
// runs (each returns; the job still runs), the workbench does not step the
// simulation itself meanwhile, the job's slices see the simulation under the
// lock, and its result is applied at a frame's sync point once it ends.
TEST_F(WorkbenchTest, FramesGoOnWhileAJobStepsTheSimulation) {
  Workbench& wb = hw_->workbench();
  wb.simulation()->control().run();
  std::atomic<bool> release{false};
  std::atomic<int> slices{0};
  bool applied = false;
  Simulation* sim = wb.simulation();
  const int64_t steps0 = int64_t(sim->world().stepCount());
  wb.startJob(
      "steps",
      [&](Job::Context& ctx) {
        while (!release && !ctx.cancelled()) {
          {
            std::lock_guard<std::mutex> lock(wb.simulationMutex());
            sim->step();
            ++slices;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
      },
      [&](Job&) { applied = true; }, /*uses_simulation=*/true);
  EXPECT_TRUE(wb.simulationBusy());
  for (int i = 0; i < 5; ++i) hw_->moveMouse(-1, -1);  // five frames while the job runs
  EXPECT_EQ(wb.jobCount(), 1);
  EXPECT_FALSE(applied);
  // only the job stepped: the step count is the job's slice count
  {
    std::lock_guard<std::mutex> lock(wb.simulationMutex());
    EXPECT_EQ(int64_t(sim->world().stepCount()) - steps0, slices.load());
  }
  release = true;
  while (wb.jobCount() > 0) hw_->moveMouse(-1, -1);
  EXPECT_TRUE(applied);
  EXPECT_FALSE(wb.simulationBusy());
}

int Errors(const Workbench& wb, const std::string& text) {
  int n = 0;
  for (const Message& m : wb.messages()) n += m.level == Message::kError && m.text.find(text) != std::string::npos;
  return n;
}

// A bug in a command (anything but a UserError) is reported; the GUI goes on
// with its scene, and later commands run.
TEST_F(WorkbenchTest, ACommandThatThrowsIsReportedAndTheGuiGoesOn) {
  Workbench& wb = hw_->workbench();
  wb.enqueue([] { throw std::invalid_argument("TeachingSession::confirm: non-finite values"); });
  EXPECT_TRUE(hw_->frame(InputFrame{}));
  EXPECT_EQ(Errors(wb, "internal error in a queued command: TeachingSession::confirm: non-finite values"), 1);
  EXPECT_EQ(wb.scene()->desc().name, "golden");
  bool ran = false;
  wb.enqueue([&ran] { ran = true; });
  hw_->moveMouse(-1, -1);
  EXPECT_TRUE(ran);
  // a job's on_done too
  wb.startJob("bad job", [](Job::Context&) {}, [](Job&) { throw std::out_of_range("vector::_M_range_check"); });
  wb.waitForJobs();
  EXPECT_EQ(Errors(wb, "internal error in bad job: vector::_M_range_check"), 1);
}

// A panel whose drawing throws half-way (windows and trees left open) is
// reported once; ImGui's stacks are closed again and every frame goes on.
TEST_F(WorkbenchTest, APanelWhoseDrawThrowsIsReportedOnceAndTheFramesGoOn) {
  struct Broken : Panel {
    const char* title() const override { return "Broken"; }
    void draw() override {
      ImGui::Text("fine so far");
      if (ImGui::TreeNodeEx("open", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::BeginChild("inner", ImVec2(0, 40));
        ImGui::PushID(7);
        throw std::logic_error("a bug in the panel");
      }
    }
  };
  Workbench& wb = hw_->workbench();
  wb.addPanel(std::make_unique<Broken>());
  wb.selectTab("Broken");
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(hw_->frame(InputFrame{}));
  EXPECT_EQ(Errors(wb, "internal error in the Broken tab: a bug in the panel"), 1);
  wb.selectTab("Scene");
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(wb.selectedTab(), "Scene");  // the tab bar still works
}

// File > Open scene: the name field has the keyboard and starts empty; a
// click on a bundled name opens that scene; typing a name and Enter opens it.
TEST_F(WorkbenchTest, TheOpenDialogOpensAClickedOrTypedScene) {
  Workbench& wb = hw_->workbench();
  wb.openDialog();
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  UiRect r = wb.shellItem("open_zeno_ami");
  ASSERT_TRUE(r.valid());
  hw_->click(r.cx(), r.cy());
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(wb.scene()->desc().name, "zeno_ami");
  // typed: the field is focused and empty (no "nao_teachingbed_bathing")
  wb.openDialog();
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  InputFrame in;
  in.mouse_x = in.mouse_y = -1;
  for (char c : std::string("bed_bathing")) in.chars.push_back(unsigned(c));
  hw_->frame(in);
  in.chars.clear();
  in.keys_down[kKeyEnter] = true;
  hw_->frame(in);
  in.keys_down[kKeyEnter] = false;
  hw_->frame(in);
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(wb.scene()->desc().name, "bed_bathing") << wb.messages().back().text;
}

// The Scene tab chooses the stepper; the status bar says which runs.
TEST_F(WorkbenchTest, TheSceneTabChoosesTheStepper) {
  Workbench& wb = hw_->workbench();
  ASSERT_TRUE(wb.openScene("bed_bathing"));
  wb.selectTab("Scene");
  for (int i = 0; i < 3; ++i) hw_->moveMouse(-1, -1);
  EXPECT_TRUE(wb.simulation()->world().jointSpaceActive());
  EXPECT_TRUE(TextIsDrawn("joint space"));
  UiRect r = wb.shellItem("stepper_choice");
  ASSERT_TRUE(r.valid());
  hw_->click(r.cx(), r.cy());
  hw_->moveMouse(-1, -1);
  r = wb.shellItem("stepper_ode");
  ASSERT_TRUE(r.valid());
  hw_->click(r.cx(), r.cy());
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(wb.simulation()->stepperChoice(), Stepper::kOde);
  EXPECT_FALSE(wb.simulation()->world().jointSpaceActive());
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(wb.shellItem("stepper").w > 0, true);
  EXPECT_FALSE(TextIsDrawn("joint space"));
}

// The status bar shows a message while it is fresh: an old error does not
// stay there beside later work.
TEST_F(WorkbenchTest, AnOldErrorLeavesTheStatusBar) {
  Workbench& wb = hw_->workbench();
  wb.post(Message::kError, "something failed");
  hw_->moveMouse(-1, -1);
  ASSERT_NE(wb.statusMessage(), nullptr);
  EXPECT_EQ(wb.statusMessage()->text, "something failed");
  InputFrame in;
  in.mouse_x = in.mouse_y = -1;
  in.dt = 1.0;
  for (int i = 0; i < 21; ++i) hw_->frame(in);  // 21 s later
  EXPECT_EQ(wb.statusMessage(), nullptr);
  wb.post(Message::kInfo, "later success");
  hw_->moveMouse(-1, -1);
  ASSERT_NE(wb.statusMessage(), nullptr);
  EXPECT_EQ(wb.statusMessage()->text, "later success");
}

// At 1024 x 640 the status bar's job label and its Cancel button fit (the
// label is shortened), and Cancel cancels.
TEST(WorkbenchStatusBar, TheJobAndItsCancelButtonFitANarrowWindow) {
  const fs::path config = fs::temp_directory_path() / ("tb_wb_status_" + std::to_string(::getpid()));
  Workbench::Options opt;
  opt.config_dir = config.string();
  opt.scene_path = "bed_bathing";
  HeadlessWorkbench hw(1024, 640, opt);
  Workbench& wb = hw.workbench();
  wb.post(Message::kInfo, "a long message that would run under the job's label if the status bar did not cut it short");
  Job& job = wb.startJob("a background job with a long name", [](Job::Context& ctx) {
    while (!ctx.cancelled()) {
      ctx.progress(0.5, "phase 2: 123456/500000 frames, L_p2 0.8123, entropy 1.234");
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }, {});
  for (int i = 0; i < 3; ++i) hw.moveMouse(-1, -1);
  std::string found;
  for (const ClippedItem& c : FindClippedItems()) found += Describe(c) + "\n";
  EXPECT_EQ(found, "");
  const UiRect cancel = wb.shellItem("job_cancel");
  ASSERT_TRUE(cancel.valid());
  EXPECT_LE(cancel.x + cancel.w, 1024 - 4);
  EXPECT_GE(cancel.y, 640 - 40);
  hw.click(cancel.cx(), cancel.cy());
  EXPECT_TRUE(job.cancelRequested());
  wb.waitForJobs();
  fs::remove_all(config);
}

bool Warned(const Workbench& wb, const std::string& text) {
  for (const Message& m : wb.messages())
    if (m.level == Message::kWarning && m.text.find(text) != std::string::npos) return true;
  return false;
}

TEST(WorkbenchSettings, ANewerOrBrokenFileIsAWarningNamingTheLineAndTheDefaultsStand) {
  const fs::path config = fs::temp_directory_path() / ("tb_wb_settings_test_" + std::to_string(::getpid()));
  fs::remove_all(config);
  fs::create_directories(config);
  Workbench::Options opt;
  opt.config_dir = config.string();
  WriteFileAtomic((config / "settings.json").string(),
                  "{\"format\": \"teachbench-gui-settings\",\n  \"version\": 2,\n  \"recent_scenes\": [\"x.json\"]}\n");
  {
    HeadlessWorkbench hw(320, 240, opt);
    EXPECT_TRUE(Warned(hw.workbench(), "settings.json: line 2: version: this file is version 2, newer"));
    EXPECT_TRUE(hw.workbench().recentFiles().empty());
  }
  // a misspelt key is named, with the keys that are known there
  WriteFileAtomic((config / "settings.json").string(),
                  "{\"format\": \"teachbench-gui-settings\", \"version\": 1,\n \"window\": {\"widht\": 900}}\n");
  {
    HeadlessWorkbench hw(320, 240, opt);
    EXPECT_TRUE(Warned(hw.workbench(), "line 2: window.widht: unknown key; did you mean 'width'?")) << hw.workbench().messages().back().text;
  }
  fs::remove_all(config);
}

TEST(WorkbenchSettings, TheOlderRecentFilesListIsTakenOver) {
  const fs::path config = fs::temp_directory_path() / ("tb_wb_recent_test_" + std::to_string(::getpid()));
  fs::remove_all(config);
  fs::create_directories(config);
  WriteFileAtomic((config / "recent.json").string(), "{\"version\": 1, \"files\": [\"a.json\", \"b.json\"]}");
  Workbench::Options opt;
  opt.config_dir = config.string();
  {
    HeadlessWorkbench hw(320, 240, opt);
    EXPECT_EQ(hw.workbench().recentFiles(), (std::vector<std::string>{"a.json", "b.json"}));
  }
  EXPECT_TRUE(fs::exists(config / "settings.json"));
  fs::remove_all(config);
}

// What the GUI remembers comes back after a restart: recent scenes, the output
// folder, the window layout, panels' values.
TEST(WorkbenchSettings, SurviveARestart) {
  const fs::path config = fs::temp_directory_path() / ("tb_wb_restart_test_" + std::to_string(::getpid()));
  const fs::path out = fs::temp_directory_path() / ("tb_wb_restart_out_" + std::to_string(::getpid()));
  fs::remove_all(config);
  Workbench::Options opt;
  opt.config_dir = config.string();
  opt.scene_path = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
  opt.load_fonts = false;
  {
    HeadlessWorkbench hw(900, 700, opt);
    hw.moveMouse(-1, -1);
    hw.workbench().setOutputDir(out.string());
    hw.workbench().setSetting("teach.models", "/somewhere/models");
  }
  opt.scene_path.clear();
  {
    HeadlessWorkbench hw(640, 480, opt);
    const Workbench& wb = hw.workbench();
    EXPECT_EQ(wb.outputDir(), out.string());
    EXPECT_EQ(wb.outputPath("x.csv"), (out / "x.csv").string());
    EXPECT_EQ(wb.setting("teach.models"), "/somewhere/models");
    EXPECT_EQ(wb.setting("teach.session", "none"), "none");
    ASSERT_EQ(wb.recentFiles().size(), 1u);
    EXPECT_EQ(fs::path(wb.recentFiles()[0]).filename(), "golden_scene.json");
    EXPECT_EQ(wb.settings().window_width, 900);
    EXPECT_EQ(wb.settings().window_height, 700);
  }
  fs::remove_all(config);
}

// Without a folder picked, the defaults go into the checkout's recordings/
// (this test runs from the checkout), never the working folder.
TEST(WorkbenchSettings, TheDefaultOutputFolderIsTheCheckoutsRecordings) {
  ::unsetenv("TEACHBENCH_OUTPUT_DIR");
  EXPECT_EQ(fs::path(DefaultOutputDir()), fs::path(TB_SOURCE_DIR) / "recordings");
}

}  // namespace
}  // namespace tb
