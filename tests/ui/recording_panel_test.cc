// The Recording panel driven headless with synthetic clicks: record 0.5 s and
// stop, the folder reads back complete; open it, scrub the timeline, and the
// robot shows the recorded joint positions; rename, delete, run a script.
#include "ui/panels/recording_panel.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/recording/recording.h"
#include "ui/headless.h"
#include "ui/panels/panels.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

class RecordingPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::temp_directory_path() / ("tb_recpanel_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    Workbench::Options opt;
    opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json";
    opt.config_dir = root_ + "/config";
    opt.load_fonts = false;
    // tall, so the panel below the scene and robot headers is on screen
    hw_ = std::make_unique<HeadlessWorkbench>(1100, 2000, opt);
    auto p = std::make_unique<RecordingPanel>(hw_->workbench());
    panel_ = p.get();
    panel_->setRecordingsRoot(root_ + "/recordings");
    hw_->workbench().addPanel(std::move(p));
    hw_->workbench().selectTab(panel_->title());  // the user opens the Recording tab
    hw_->moveMouse(-1, -1);
    hw_->moveMouse(-1, -1);
  }
  void TearDown() override {
    hw_.reset();
    fs::remove_all(root_);
  }
  // Clicks the middle of a widget the panel drew last frame (at fraction fx of its width).
  void clickWidget(const std::string& label, double fx = 0.5) {
    float x0, y0, x1, y1;
    ASSERT_TRUE(panel_->widgetRect(label, &x0, &y0, &x1, &y1)) << label;
    ASSERT_LT(y1, hw_->height()) << label << " is off screen";
    hw_->click(x0 + fx * (x1 - x0), 0.5 * (y0 + y1));
    hw_->moveMouse(-1, -1);
  }
  Simulation& sim() { return *hw_->workbench().simulation(); }

  std::string root_;
  std::unique_ptr<HeadlessWorkbench> hw_;
  RecordingPanel* panel_ = nullptr;
};

TEST_F(RecordingPanelTest, RecordStopThenScrubShowsTheRecordedPose) {
  // move the arm so the recording is not constant
  Eigen::VectorXd target = sim().world().q(0);
  target[0] += 0.3;
  target[5] -= 0.3;
  sim().world().setJointTargets(0, target);

  clickWidget("Record");
  ASSERT_TRUE(panel_->isRecording());
  // frames of 1/60 s wall at real-time speed: run until 0.5 s are recorded
  for (int i = 0; i < 200 && sim().world().time() < 0.6; ++i) hw_->moveMouse(-1, -1);
  clickWidget("Stop");
  ASSERT_FALSE(panel_->isRecording());
  const std::string dir = panel_->lastRecordingDir();
  Recording rec = Recording::Open(dir);
  EXPECT_TRUE(rec.isComplete());
  const StreamData& t = rec.data("time");
  ASSERT_GE(t.rows(), 500);
  EXPECT_GE(t(t.rows() - 1, 0) - t(0, 0), 0.499);
  ASSERT_EQ(panel_->entries().size(), 1u);
  EXPECT_TRUE(panel_->entries()[0].complete);
  EXPECT_NEAR(panel_->entries()[0].duration_s, double(t.rows()) / 1000.0, 1e-9);

  // open it from the browser and scrub
  clickWidget("item:" + fs::path(dir).filename().string());
  EXPECT_EQ(panel_->selected(), 0);
  clickWidget("Open");
  ASSERT_NE(panel_->opened(), nullptr);
  EXPECT_TRUE(sim().control().paused());
  const StreamData& q = rec.data("joint_positions.sawyer");
  for (double fx : {0.8, 0.25, 0.6}) {
    clickWidget("timeline", fx);
    const long row = panel_->playheadRow();
    ASSERT_GE(row, 0);
    ASSERT_LT(row, q.rows());
    // the slider maps x linearly onto [t0, t1]: the row near that time
    const double want_t = t(0, 0) + fx * (t(t.rows() - 1, 0) - t(0, 0));
    EXPECT_NEAR(t(row, 0), want_t, 0.05) << fx;
    const Eigen::VectorXd& now = sim().world().q(0);
    for (int j = 0; j < 7; ++j) EXPECT_NEAR(now[j], q(row, j), 1e-9) << "joint " << j << " at row " << row;
  }
  // the scrubbed poses differ: the arm really moved during the recording
  EXPECT_GT(std::abs(q(q.rows() - 1, 0) - q(0, 0)), 0.01);

  // play runs the playhead forward
  const double before = panel_->playhead();
  clickWidget("Play");
  EXPECT_TRUE(panel_->playing());
  for (int i = 0; i < 5; ++i) hw_->moveMouse(-1, -1);
  EXPECT_GT(panel_->playhead(), before);
}

// With "video" ticked the recording also gets the 3D view: a PNG frame every
// 1/30 s of simulated time (and video.mp4 when ffmpeg exists), and the GUI
// frame it draws over is not disturbed (the view still renders the scene).
TEST_F(RecordingPanelTest, RecordWithVideoWritesFramesOfTheView) {
  clickWidget("video");
  clickWidget("Record");
  ASSERT_TRUE(panel_->isRecording());
  const double t0 = sim().world().time();
  for (int i = 0; i < 400 && sim().world().time() < t0 + 0.5; ++i) hw_->moveMouse(-1, -1);
  clickWidget("Stop");
  ASSERT_FALSE(panel_->isRecording());
  std::string video_dir;
  for (const auto& e : fs::directory_iterator(root_ + "/recordings"))
    if (fs::exists(e.path() / "video")) video_dir = (e.path() / "video").string();
  ASSERT_FALSE(video_dir.empty());
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(video_dir + "/frames")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, panel_->videoFrames());
  EXPECT_GE(pngs, 14);  // 0.5 s at 30 frames per simulated second (the first at t0)
  EXPECT_LE(pngs, 18);
  if (fs::exists("/usr/bin/ffmpeg")) {
    EXPECT_GT(fs::file_size(video_dir + "/video.mp4"), 1000u);
  }
  // the GUI's own frame still shows the scene: the view's centre is not the
  // clear colour (a frame drawn into the video's framebuffer would leave it so)
  hw_->moveMouse(-1, -1);
  const Image img = hw_->capture();
  double vx, vy, vw, vh;
  hw_->workbench().viewRect(&vx, &vy, &vw, &vh);
  const size_t px = (size_t(vy + vh / 2) * size_t(img.width) + size_t(vx + vw / 2)) * 4;
  const int r = img.rgba[px], g = img.rgba[px + 1], b = img.rgba[px + 2];
  EXPECT_FALSE(std::abs(r - 20) <= 2 && std::abs(g - 23) <= 2 && std::abs(b - 26) <= 2) << r << " " << g << " " << b;
}

TEST_F(RecordingPanelTest, RenameAndDeleteWithConfirmation) {
  clickWidget("Record");
  for (int i = 0; i < 5; ++i) hw_->moveMouse(-1, -1);
  clickWidget("Stop");
  ASSERT_EQ(panel_->entries().size(), 1u);
  const std::string name = panel_->entries()[0].name;
  clickWidget("item:" + name);
  // type a new name: select all in the field, then type
  clickWidget("rename field");
  InputFrame in;
  in.mouse_x = in.mouse_y = -1;
  in.ctrl = true;
  in.keys_down['A'] = true;
  hw_->frame(in);
  in = InputFrame();
  in.mouse_x = in.mouse_y = -1;
  hw_->frame(in);
  in.keys_down[kKeyBackspace] = true;
  hw_->frame(in);
  in.keys_down[kKeyBackspace] = false;
  for (char c : std::string("demo_one")) in.chars.push_back(static_cast<unsigned>(c));
  hw_->frame(in);
  hw_->moveMouse(-1, -1);
  clickWidget("Rename");
  ASSERT_EQ(panel_->entries().size(), 1u);
  EXPECT_EQ(panel_->entries()[0].name, "demo_one");
  EXPECT_TRUE(fs::exists(root_ + "/recordings/demo_one/meta.json"));
  EXPECT_FALSE(fs::exists(root_ + "/recordings/" + name));

  clickWidget("Delete");
  EXPECT_TRUE(fs::exists(root_ + "/recordings/demo_one"));  // nothing yet: asks first
  clickWidget("Cancel");
  EXPECT_TRUE(fs::exists(root_ + "/recordings/demo_one"));
  clickWidget("Delete");
  clickWidget("Yes, delete");
  EXPECT_FALSE(fs::exists(root_ + "/recordings/demo_one"));
  EXPECT_TRUE(panel_->entries().empty());
}

TEST_F(RecordingPanelTest, RunScriptDrivesTheGuiSimulationAndRecords) {
  const std::string script = root_ + "/short.json";
  std::ofstream(script) << "{\"version\": 1, \"scene\": \"bed_bathing\", \"duration_s\": 0.3, \"driver\": "
                           "{\"type\": \"joint_trajectory\", \"robot\": \"sawyer\", \"csv\": \""
                        << TB_ASSETS_DIR << "/trajectories/sawyer_wave.csv\"}}";
  // type the path into the script field
  clickWidget("script field");
  InputFrame in;
  in.mouse_x = in.mouse_y = -1;
  in.ctrl = true;
  in.keys_down['A'] = true;
  hw_->frame(in);
  in = InputFrame();
  in.mouse_x = in.mouse_y = -1;
  in.keys_down[kKeyBackspace] = true;
  hw_->frame(in);
  in.keys_down[kKeyBackspace] = false;
  for (char c : script) in.chars.push_back(static_cast<unsigned>(c));
  hw_->frame(in);
  hw_->moveMouse(-1, -1);
  clickWidget("Run script");
  ASSERT_TRUE(panel_->scriptRunning());
  for (int i = 0; i < 200 && panel_->scriptRunning(); ++i) hw_->moveMouse(-1, -1);
  EXPECT_FALSE(panel_->scriptRunning());
  EXPECT_TRUE(sim().control().paused());
  Recording rec = Recording::Open(panel_->lastRecordingDir());
  EXPECT_TRUE(rec.isComplete());
  EXPECT_GE(rec.data("time").rows(), 300);
  EXPECT_EQ(rec.info().attributes.at("run"), "short-0");
}

}  // namespace
}  // namespace tb
