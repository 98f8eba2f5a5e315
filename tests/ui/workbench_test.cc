// The GUI shell driven headless with synthetic mouse and keyboard input.
#include "ui/workbench.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "ui/headless.h"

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
  EXPECT_TRUE(fs::exists(config_ / "recent.json"));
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

TEST(WorkbenchRecentFiles, ANewerOrBrokenListIsAWarningNamingTheLine) {
  const fs::path config = fs::temp_directory_path() / ("tb_wb_recent_test_" + std::to_string(::getpid()));
  fs::remove_all(config);
  fs::create_directories(config);
  WriteFileAtomic((config / "recent.json").string(), "{\n  \"version\": 2,\n  \"files\": []\n}\n");
  Workbench::Options opt;
  opt.config_dir = config.string();
  {
    HeadlessWorkbench hw(320, 240, opt);
    bool warned = false;
    for (const Message& m : hw.workbench().messages())
      warned = warned || (m.level == Message::kWarning &&
                          m.text.find("recent.json: line 2: version: this file is version 2, newer") != std::string::npos);
    EXPECT_TRUE(warned);
    EXPECT_TRUE(hw.workbench().recentFiles().empty());
  }
  WriteFileAtomic((config / "recent.json").string(), "{\"version\": 1, \"files\": [\"a.json\", \"b.json\"]}");
  {
    HeadlessWorkbench hw(320, 240, opt);
    EXPECT_EQ(hw.workbench().recentFiles(), (std::vector<std::string>{"a.json", "b.json"}));
  }
  fs::remove_all(config);
}

// A config file edited by hand: an unknown key is refused like in any of our
// files (the warning names it and the nearest known key), the list is not used.
TEST(WorkbenchRecentFiles, AnUnknownKeyIsAWarningNamingTheKey) {
  const fs::path config = fs::temp_directory_path() / ("tb_wb_recent_key_test_" + std::to_string(::getpid()));
  fs::remove_all(config);
  fs::create_directories(config);
  WriteFileAtomic((config / "recent.json").string(), "{\"version\": 1,\n \"file\": [], \"files\": [\"a.json\"]}");
  Workbench::Options opt;
  opt.config_dir = config.string();
  {
    HeadlessWorkbench hw(320, 240, opt);
    bool warned = false;
    for (const Message& m : hw.workbench().messages())
      warned = warned || (m.level == Message::kWarning &&
                          m.text.find("recent.json: line 2: file: unknown key; did you mean 'files'?") != std::string::npos);
    EXPECT_TRUE(warned);
    EXPECT_TRUE(hw.workbench().recentFiles().empty());
  }
  fs::remove_all(config);
}

}  // namespace
}  // namespace tb
