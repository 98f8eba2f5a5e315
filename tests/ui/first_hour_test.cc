// The first hour, as a newcomer meets it: a fresh HOME and an empty working
// folder, the README's GUI with every tab, driven headless through the real
// widgets. Open nao_teaching, "Pretrain here" (a small frame count), a new
// session on the bundled clip, drag an arm, confirm three frames; restart the
// workbench: the models folder and the session are remembered and the session
// resumes; open zeno_ami, Adapt (fast), Replay; open bed_bathing, run to end,
// export. Nothing is written into the working folder, and nothing the user did
// needed a workaround.
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "engine/learning/backend.h"
#include "tests/common/temp_dir.h"
#include "ui/headless.h"
#include "ui/panels/ami_panel.h"
#include "ui/panels/dmp_panel.h"
#include "ui/panels/panels.h"
#include "ui/panels/teach_panel.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

class FirstHour : public ::testing::Test {
 protected:
  void SetUp() override {
    // a fresh user: HOME and the working folder empty, no XDG overrides; the
    // outputs go where TEACHBENCH_OUTPUT_DIR says (a checkout's recordings/
    // otherwise: WorkbenchSettings.TheDefaultOutputFolderIsTheCheckoutsRecordings)
    home_ = dir_ / "home";
    work_ = dir_ / "work";
    out_ = dir_ / "recordings";
    fs::create_directories(home_);
    fs::create_directories(work_);
    old_cwd_ = fs::current_path();
    fs::current_path(work_);
    ::setenv("HOME", home_.c_str(), 1);
    ::unsetenv("XDG_CONFIG_HOME");
    ::unsetenv("XDG_DATA_HOME");
    ::setenv("TEACHBENCH_OUTPUT_DIR", out_.c_str(), 1);
  }
  void TearDown() override {
    hw_.reset();
    fs::current_path(old_cwd_);
    ::unsetenv("TEACHBENCH_OUTPUT_DIR");
  }
  // The GUI as `teachbench` starts it: every tab, the default config folder.
  void start(const std::string& scene) {
    hw_.reset();
    Workbench::Options o;
    o.scene_path = scene;
    o.load_fonts = false;
    hw_ = std::make_unique<HeadlessWorkbench>(1280, 2400, o);  // tall: every button on screen
    AddWorkflowPanels(hw_->workbench());
    frames(2);
  }
  Workbench& wb() { return hw_->workbench(); }
  template <class P>
  P* panel(const char* title) {
    hw_->workbench().selectTab(title);
    frames(2);
    return dynamic_cast<P*>(panelNamed(title));
  }
  Panel* panelNamed(const char* title);
  void frames(int n) {
    for (int i = 0; i < n; ++i) hw_->moveMouse(-1, -1);
  }
  // Clicks a panel's named widget where the current layout has it.
  template <class P>
  void click(P* panel, const char* name) {
    frames(1);
    const UiRect r = panel->itemRect(name);
    ASSERT_TRUE(r.valid()) << name << " is not on screen";
    ASSERT_LT(r.y + r.h, hw_->height()) << name << " is below the window";
    hw_->click(r.cx(), r.cy());
    frames(1);
  }
  std::string messages() {
    std::string m;
    for (const Message& x : wb().messages()) m += x.text + "\n";
    return m;
  }
  bool errors() {
    for (const Message& x : wb().messages())
      if (x.level == Message::kError) return true;
    return false;
  }
  Eigen::Vector2d linkPixel(const std::string& link) {
    Simulation* sim = wb().simulation();
    const int l = sim->robot(0).model.linkIndex(link);
    const Eigen::Vector3d p = sim->world().linkPose(sim->robot(0).world_index, l).translation();
    double vx, vy, vw, vh;
    wb().viewRect(&vx, &vy, &vw, &vh);
    Eigen::Vector2d px;
    EXPECT_TRUE(wb().camera().project(p, vw, vh, &px));
    return px + Eigen::Vector2d(vx, vy);
  }

  TempDir dir_;
  std::string home_, work_, out_;
  fs::path old_cwd_;
  std::unique_ptr<HeadlessWorkbench> hw_;
};

// The panels are the workbench's; the test finds them by their tabs' titles.
Panel* FirstHour::panelNamed(const char* title) { return hw_->workbench().panel(title); }

TEST_F(FirstHour, TeachAdaptAndWipeWithoutAWorkaround) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  // ---- workflow A: the Teach tab on a fresh checkout
  start("nao_teaching");
  ASSERT_EQ(wb().selectedTab(), "Teach");
  TeachPanel* teach = panel<TeachPanel>("Teach");
  ASSERT_NE(teach, nullptr);
  const std::string models = teach->modelsPath();
  EXPECT_EQ(models, out_ + "/models/teachme");  // under the output folder, not the working folder
  teach->setPretrainFrames(4096);
  teach->setEvalFrames(40);
  frames(1);
  click(teach, "pretrain");
  wb().waitForJobs();
  frames(2);
  ASSERT_TRUE(fs::exists(models + "/teachme.json")) << messages();
  EXPECT_FALSE(errors()) << messages();
  // a new session on the bundled clip, its folder under the output folder too
  EXPECT_EQ(teach->sessionPath(), out_ + "/teach_session");
  click(teach, "new_session");
  ASSERT_NE(teach->session(), nullptr) << messages();
  // drag the right forearm a little, then confirm; twice more without dragging
  const Eigen::VectorXd before = teach->armPose();
  const Eigen::Vector2d px = 0.5 * (linkPixel("RForeArm") + linkPixel("r_wrist"));
  hw_->moveMouse(px.x(), px.y());
  hw_->moveMouse(px.x(), px.y(), true);
  for (int i = 1; i <= 10; ++i) hw_->moveMouse(px.x() - 2 * i, px.y() - 3 * i, true);
  hw_->moveMouse(px.x() - 20, px.y() - 30, false);
  EXPECT_GT((teach->armPose() - before).norm(), 0.05);
  for (int k = 0; k < 3; ++k) click(teach, "confirm");
  ASSERT_EQ(teach->session()->taughtCount(), 3);
  // the status bar follows the confirms (no stale "0 of N")
  ASSERT_NE(wb().statusMessage(), nullptr);
  EXPECT_NE(wb().statusMessage()->text.find("3 of " + std::to_string(teach->session()->frames()) + " frames taught"),
            std::string::npos)
      << wb().statusMessage()->text;

  // ---- a restart: the models folder and the session are remembered, the session resumes
  start("nao_teaching");
  teach = panel<TeachPanel>("Teach");
  EXPECT_EQ(teach->modelsPath(), models);
  EXPECT_EQ(teach->sessionPath(), out_ + "/teach_session");
  click(teach, "open_session");
  ASSERT_NE(teach->session(), nullptr) << messages();
  EXPECT_EQ(teach->session()->taughtCount(), 3);
  EXPECT_EQ(teach->frame(), 3);  // the first untaught frame

  // ---- workflow C: zeno_ami, Adapt (fast), Replay
  wb().openScene("zeno_ami");
  frames(2);
  ASSERT_EQ(wb().selectedTab(), "AMI");
  AmiPanel* ami = panel<AmiPanel>("AMI");
  ASSERT_NE(ami, nullptr);
  click(ami, "load_subject");
  click(ami, "adapt_fast");
  ASSERT_NE(ami->fastResult(), nullptr) << messages();
  ami->setReplaySeconds(3);
  click(ami, "replay");
  ASSERT_TRUE(ami->replayRunning()) << messages();
  click(ami, "run_to_end");
  wb().waitForJobs();
  frames(2);
  EXPECT_FALSE(ami->replayRunning()) << messages();
  EXPECT_EQ(ami->run().endStatus(), "ok") << messages();

  // ---- workflow B: bed_bathing, run to end, export
  wb().openScene("bed_bathing");
  frames(2);
  ASSERT_EQ(wb().selectedTab(), "DMP");
  DmpPanel* dmp = panel<DmpPanel>("DMP");
  ASSERT_NE(dmp, nullptr);
  dmp->setLivePreview(false);
  dmp->waitForPreview();
  click(dmp, "run_to_end");
  wb().waitForJobs();
  frames(2);
  EXPECT_EQ(dmp->run().endStatus(), "ok") << messages();
  click(dmp, "save_recording");
  EXPECT_TRUE(fs::exists(out_ + "/dmp_run_recording/meta.json")) << messages();
  click(dmp, "export");
  EXPECT_TRUE(fs::exists(out_ + "/dmp_run_export.h5")) << messages();
  EXPECT_FALSE(errors()) << messages();

  // nothing landed in the working folder; the settings are in HOME's config folder
  hw_.reset();
  EXPECT_TRUE(fs::is_empty(work_)) << fs::directory_iterator(work_)->path();
  EXPECT_TRUE(fs::exists(home_ + "/.config/teachbench/settings.json"));
}

}  // namespace
}  // namespace tb
