// The AMI panel driven headless with synthetic clicks: load a generated fast
// subject and adapt (fast), train DDPG in a background job (curves), replay
// on Zeno with the R_m rule (switches recorded, the same streams as
// `teachbench ami replay`), export the adapted motion and the run.
#include "ui/panels/ami_panel.h"

#include <unistd.h>

#include <cstdlib>
#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/learning/backend.h"
#include "engine/motion/fourier.h"
#include "engine/recording/recording.h"
#include "engine/workflows/ami/fuzzy.h"
#include "engine/workflows/ami/gru_generator.h"
#include "tests/common/read_counter.h"
#include "ui/headless.h"
#include "ui/widgets/layout_check.h"
#include "ui/image.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

class AmiPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::temp_directory_path() / ("tb_amipanel_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    fs::create_directories(root_);
    Workbench::Options opt;
    opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/zeno_ami.json";
    opt.config_dir = root_ + "/config";
    opt.load_fonts = false;
    hw_ = std::make_unique<HeadlessWorkbench>(1100, 2600, opt);  // tall: the whole panel is on screen
    auto p = std::make_unique<AmiPanel>(hw_->workbench());
    panel_ = p.get();
    hw_->workbench().addPanel(std::move(p));
    hw_->moveMouse(-1, -1);
    hw_->moveMouse(-1, -1);
  }
  void TearDown() override {
    hw_.reset();
    fs::remove_all(root_);
  }
  void clickItem(const std::string& name) { clickAt(name, [&] { return panel_->itemRect(name); }); }
  // A widget of the multi-joint sub-tab.
  void clickMultiJointItem(const std::string& name) {
    clickAt(name, [&] { return panel_->multiJoint().itemRect(name); });
  }
  // Clicks the rect `rect()` gives after a frame with the current layout.
  template <typename RectOf>
  void clickAt(const std::string& name, RectOf rect) {
    hw_->moveMouse(-1, -1);  // a frame with the current layout
    UiRect r = rect();
    ASSERT_TRUE(r.valid()) << name;
    ASSERT_LT(r.y + r.h, hw_->height()) << name << " is off screen";
    hw_->click(r.cx(), r.cy());
    hw_->moveMouse(-1, -1);
  }
  void loadSubject(const std::string& id) {
    panel_->selectSubject(id);
    clickItem("load_subject");
    std::string messages;
    for (const Message& m : hw_->workbench().messages()) messages += m.text + "\n";
    ASSERT_TRUE(panel_->loaded()) << id << "; messages:\n" << messages;
    ASSERT_EQ(panel_->personSource(), id);
  }
  std::string root_;
  std::unique_ptr<HeadlessWorkbench> hw_;
  AmiPanel* panel_ = nullptr;
};

TEST_F(AmiPanelTest, TheTabOpensForAnAmiScene) {
  EXPECT_EQ(hw_->workbench().selectedTab(), "AMI");
  EXPECT_EQ(panel_->subjects().size(), 24u);
}

TEST_F(AmiPanelTest, AFastSubjectAdaptsFastWithTheDtwDecrease) {
  loadSubject("fast_01");
  EXPECT_EQ(panel_->input()->joint, "elbow_gamma");  // the scene's workflow joint
  EXPECT_EQ(panel_->input()->person.size(), 171);
  clickItem("adapt_fast");
  const AdaptationResult* r = panel_->fastResult();
  ASSERT_NE(r, nullptr);
  // the generator's S1 moves at 0.31 rad/sample, holding its start pose a
  // few samples (the fit's constant w' comes out a little lower)
  EXPECT_NEAR(r->estimate.w, 0.31, 0.03);
  EXPECT_GT(r->quality.decrease_percent, 40.0);
  EXPECT_NEAR(r->quality.decrease_percent, 100 * (r->quality.dtw_default - r->quality.dtw_adapted) / r->quality.dtw_default,
              1e-9);
  EXPECT_EQ(panel_->ddpgResult(), nullptr);
}

TEST_F(AmiPanelTest, DdpgTrainsInAJobWithItsCurves) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  loadSubject("slow_02");
  panel_->setTrainingEpisodes(12);
  clickItem("train_ddpg");
  EXPECT_TRUE(panel_->training());
  EXPECT_EQ(hw_->workbench().jobCount(), 1);
  hw_->workbench().waitForJobs();
  EXPECT_FALSE(panel_->training());
  EXPECT_EQ(panel_->curveReward().size(), 12u);
  EXPECT_EQ(panel_->curveAlpha().size(), 12u);
  EXPECT_EQ(panel_->curveW().size(), 12u);
  const AdaptationResult* r = panel_->ddpgResult();
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->estimate.method, "ddpg");
  EXPECT_EQ(r->estimate.curve_reward.size(), 12u);
  EXPECT_FLOAT_EQ(panel_->curveReward().back(), float(r->estimate.curve_reward.back()));
}

// Cancel in the status bar never installs a half-trained answer: DDPG's
// stays what it was, the GRU model stays the one in the field, and the status
// says where the training stopped.
TEST_F(AmiPanelTest, CancelledTrainingsLeaveTheResultsUnchanged) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  Workbench& wb = hw_->workbench();
  auto cancel_when = [&](const std::function<bool()>& ready) {
    for (int i = 0; i < 4000 && !ready(); ++i) {
      hw_->moveMouse(-1, -1);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_TRUE(ready());
    const UiRect c = wb.shellItem("job_cancel");
    ASSERT_TRUE(c.valid());
    hw_->click(c.cx(), c.cy());
    wb.waitForJobs();
    hw_->moveMouse(-1, -1);
  };
  loadSubject("slow_02");
  panel_->setTrainingEpisodes(3000);
  clickItem("train_ddpg");
  cancel_when([&] { return panel_->curveReward().size() >= 2; });
  EXPECT_FALSE(panel_->training());
  EXPECT_EQ(panel_->ddpgResult(), nullptr);
  ASSERT_NE(wb.statusMessage(), nullptr);
  EXPECT_NE(wb.statusMessage()->text.find(" of 3000; the DDPG result is unchanged"), std::string::npos)
      << wb.statusMessage()->text;
  EXPECT_EQ(wb.statusMessage()->text.rfind("DDPG training cancelled at episode ", 0), 0u) << wb.statusMessage()->text;

  panel_->showMultiJoint();
  hw_->moveMouse(-1, -1);
  AmiMultiJointSection& mj = panel_->multiJoint();
  const std::string before = mj.modelPath();
  const auto models = [&] {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(wb.outputPath("models"), ec)) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
  };
  const std::vector<std::string> files_before = models();
  mj.setTrainingEpochs(1000);
  mj.setTrainingSubjects("1");
  mj.setTrainingHidden(8);
  clickMultiJointItem("mj_train");
  cancel_when([&] { return mj.trainingCurve().size() >= 1; });
  EXPECT_FALSE(mj.training());
  EXPECT_EQ(mj.modelPath(), before);
  ASSERT_NE(wb.statusMessage(), nullptr);
  EXPECT_NE(wb.statusMessage()->text.find(" of 1000; model unchanged"), std::string::npos) << wb.statusMessage()->text;
  EXPECT_EQ(models(), files_before);  // no model file written
}

// On Zeno a fast subject's adapted motion is faster than the elbow may go: the
// replay plays a smaller alpha than the estimators found, and says which
// limit holds it.
TEST_F(AmiPanelTest, TheReplaySaysWhichLimitHoldsAlphaBelowTheEstimate) {
  loadSubject("fast_01");
  clickItem("adapt_fast");
  ASSERT_NE(panel_->fastResult(), nullptr);
  panel_->setReplayMethod("fast");
  panel_->setReplaySeconds(8.0);
  clickItem("deterministic");
  clickItem("run_to_end");
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  hw_->moveMouse(-1, -1);
  ASSERT_NE(panel_->replayTask(), nullptr);
  const double played = panel_->replayTask()->factors().alpha;
  ASSERT_LT(played, panel_->fastResult()->estimate.alpha - 0.05) << "no limit in play for this check";
  EXPECT_TRUE(TextIsDrawn("alpha is held below the fast estimate")) << played;
  EXPECT_TRUE(TextIsDrawn("rad/s velocity limit allows alpha <="));
}

TEST_F(AmiPanelTest, ReplayRecordsTheSwitchesAndSavesTheRun) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  loadSubject("fast_02");
  panel_->setReplaySeconds(4.0);
  panel_->setInitialRm(-100.0);
  panel_->setEpisodesPerSecond(5.0);
  clickItem("deterministic");
  ASSERT_TRUE(panel_->deterministic());
  clickItem("run_to_end");
  EXPECT_TRUE(panel_->runningInBackground());
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  const AmiReplayTask* t = panel_->replayTask();
  ASSERT_NE(t, nullptr);
  EXPECT_FALSE(panel_->replayRunning());
  EXPECT_EQ(t->episodes().size(), 19u);  // 5 a second, the last sample at 3.982 s
  ASSERT_GE(t->switches().size(), 1u);
  double r_m = -100;
  for (const AmiSwitch& s : t->switches()) {
    EXPECT_GT(s.reward, r_m);
    r_m = s.reward;
  }
  EXPECT_EQ(t->rM(), r_m);
  EXPECT_EQ(t->samplesSent(), 182);  // every 22 ms for 4 s
  // the tab as a researcher sees it (TB_AMI_SCREENSHOT=path.png to look at it)
  if (const char* shot = std::getenv("TB_AMI_SCREENSHOT")) {
    clickItem("adapt_fast");
    panel_->setTrainingEpisodes(40);
    clickItem("train_ddpg");
    hw_->workbench().waitForJobs();
    hw_->moveMouse(-1, -1);
    WritePng(shot, hw_->capture());
  }
  panel_->setRecordingPath(root_ + "/run");
  clickItem("save_run");
  Recording rec = Recording::Open(root_ + "/run");
  EXPECT_TRUE(rec.isComplete());
  EXPECT_EQ(rec.data("ami_switches").rows(), int64_t(t->switches().size()));
  EXPECT_EQ(rec.data("ami_commands").rows(), 182);
}

// With headless pacing the GUI's recording of a replay is the one
// `teachbench ami replay --out` writes with the same settings, byte for byte.
TEST_F(AmiPanelTest, GuiReplayRecordsTheSameStreamsAsAmiReplay) {
  loadSubject("weighted_04");
  panel_->setReplaySeconds(3.0);
  panel_->setInitialRm(-80.0);
  panel_->setReplayMethod("fast");
  clickItem("deterministic");
  clickItem("run_to_end");
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  ASSERT_NE(panel_->replayTask(), nullptr);
  const std::string gui = panel_->runRecording();
  AmiReplayRunOptions o;
  o.scene = "zeno_ami";
  o.default_path = std::string(TB_ASSETS_DIR) + "/ami/default_hammering.json";
  o.person_path = std::string(TB_ASSETS_DIR) + "/ami/weighted_04.csv";
  o.joint = "elbow_gamma";
  o.method = "fast";
  o.r_m = -80.0;
  o.seconds = 3.0;
  o.recording_dir = root_ + "/cli";
  const AmiReplayRunResult cli = RunAmiReplay(o);
  ASSERT_TRUE(cli.status.ok()) << cli.status.text();
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(gui))
    if (e.path().filename() != "meta.json") files.push_back(e.path().filename().string());
  EXPECT_GE(files.size(), 8u);
  for (const std::string& f : files) EXPECT_EQ(ReadFile(gui + "/" + f), ReadFile(root_ + "/cli/" + f)) << f;
}

// The replay plays what the panel loaded and adapted: its task reads neither
// file again (it read and adapted both a second time) and still records the
// same streams as `ami replay` (the test above).
TEST_F(AmiPanelTest, TheReplayReadsNoInputAgain) {
  loadSubject("weighted_04");
  panel_->setReplaySeconds(1.0);
  panel_->setReplayMethod("fast");
  clickItem("deterministic");
  const std::string person = std::string(TB_ASSETS_DIR) + "/ami/weighted_04.csv";
  const std::string default_motion = std::string(TB_ASSETS_DIR) + "/ami/default_hammering.json";
  ASSERT_TRUE(fs::exists(person));
  ReadCounter reads;
  clickItem("run_to_end");
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  ASSERT_NE(panel_->replayTask(), nullptr);
  EXPECT_GT(panel_->replayTask()->samplesSent(), 0);
  EXPECT_EQ(panel_->replayTask()->joint(), panel_->input()->joint);
  EXPECT_EQ(reads.of(person), 0);
  EXPECT_EQ(reads.of(default_motion), 0);
}

TEST_F(AmiPanelTest, ExportWritesTheAdaptedMotion) {
  loadSubject("slow_05");
  clickItem("adapt_fast");
  ASSERT_NE(panel_->fastResult(), nullptr);
  const std::string path = root_ + "/adapted.csv";
  panel_->setExportPath(path);
  clickItem("export_adapted");
  ASSERT_TRUE(fs::exists(path));
  // independent: a Fourier fit of the written samples finds the adapted speed
  const JointRecording rec = LoadJointRecording(path);
  ASSERT_EQ(rec.joints, std::vector<std::string>{"elbow_gamma"});
  const FourierFit fit = FitFourier(rec.angles.col(0), {}, path);
  EXPECT_NEAR(fit.series.w, panel_->fastResult()->estimate.w, 1e-6);
}

TEST_F(AmiPanelTest, ABadPersonFileIsReportedAndTheStateKept) {
  loadSubject("fast_03");
  const std::string bad = root_ + "/bad.csv";
  WriteFileAtomic(bad, "t,elbow_gamma\n0,1\n0.022,NaN\n");
  panel_->setPersonPath(bad);
  clickItem("load_person");
  EXPECT_EQ(panel_->personSource(), "fast_03");
  ASSERT_FALSE(hw_->workbench().messages().empty());
  EXPECT_NE(hw_->workbench().messages().back().text.find("bad.csv: line 3"), std::string::npos)
      << hw_->workbench().messages().back().text;
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

// Table III from the GUI: the button runs Multi-Joint AMI, n.d.'s Table III for
// the model in the field in a background job and shows the engine's numbers
// (the same as `ami gru table`) beside the paper's; another model clears them.
TEST_F(AmiPanelTest, TableThreeButtonShowsTheModelsTableBesideThePapers) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  panel_->showMultiJoint();
  hw_->moveMouse(-1, -1);
  AmiMultiJointSection& mj = panel_->multiJoint();
  const std::string bundled = std::string(TB_ASSETS_DIR) + "/ami/models/fist_bump";
  mj.setModelPath(bundled);
  EXPECT_FALSE(mj.tableThree().has_value());
  clickMultiJointItem("mj_table3");
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  ASSERT_TRUE(mj.tableThree().has_value());
  const AmiGruTable want = AmiGruTableThree(AmiGruGenerator::Load(bundled));
  const AmiGruTable& got = *mj.tableThree();
  EXPECT_EQ(got.first_joint, "elbow_gamma");
  ASSERT_EQ(got.rows.size(), want.rows.size());
  for (size_t i = 0; i < want.rows.size(); ++i) {
    EXPECT_EQ(got.rows[i].variation, want.rows[i].variation);
    EXPECT_EQ(got.rows[i].rmse_first, want.rows[i].rmse_first);
    EXPECT_EQ(got.rows[i].rmse_second, want.rows[i].rmse_second);
    EXPECT_EQ(got.rows[i].paper_first, want.rows[i].paper_first);
  }
  hw_->moveMouse(-1, -1);  // a table's columns fit their contents from its second frame on
  if (const char* shot = std::getenv("TB_AMI_TABLE3_SCREENSHOT")) WritePng(shot, hw_->capture());
  mj.setModelPath(bundled + "_other");
  EXPECT_FALSE(mj.tableThree().has_value());
  // a model that is not there: a message, no table, no crash
  clickMultiJointItem("mj_table3");
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  EXPECT_FALSE(mj.tableThree().has_value());
}

// The multi-joint sub-tab (Multi-Joint AMI, n.d.): train a small GRU in a background job
// (its loss curve), preview the fuzzy factors (the paper's example, then an
// edited rule base), make a generated person and run the loop on Zeno.
TEST_F(AmiPanelTest, MultiJointTabTrainsPreviewsAndRunsTheLoop) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  panel_->showMultiJoint();
  hw_->moveMouse(-1, -1);
  AmiMultiJointSection& mj = panel_->multiJoint();
  auto click = [&](const std::string& name) { clickMultiJointItem(name); };
  mj.setTrainingEpochs(2);
  mj.setTrainingSubjects("1");
  mj.setTrainingHidden(8);
  EXPECT_STREQ(mj.trainingSchedule(), "cosine");  // the CLI's default
  click("mj_schedule_step");
  EXPECT_STREQ(mj.trainingSchedule(), "step");
  EXPECT_FLOAT_EQ(mj.trainingInputNoise(), 0.3f);  // the CLI's default
  click("mj_input_noise");                         // a click on the slider sets it where it lands
  const float noise = mj.trainingInputNoise();
  EXPECT_NE(noise, 0.3f);
  click("mj_train");
  hw_->workbench().waitForJobs();
  hw_->moveMouse(-1, -1);
  EXPECT_FALSE(mj.training());
  EXPECT_EQ(mj.trainingCurve().size(), 2u);
  ASSERT_TRUE(fs::exists(mj.modelPath() + ".generator.json")) << mj.modelPath();
  // the generator file says which schedule trained it
  EXPECT_EQ(nlohmann::json::parse(ReadFile(mj.modelPath() + ".generator.json"))["training"].value("lr_schedule", ""),
            "step");
  EXPECT_NEAR(nlohmann::json::parse(ReadFile(mj.modelPath() + ".generator.json"))["training"].value("input_noise", -1.0),
              noise, 1e-6);
  // Multi-Joint AMI's example with the bundled rules: cost 25.8, same range -> x1.15, x0.8
  mj.setPreview(25.8, 1.0);
  EXPECT_NEAR(mj.previewFactors().first, 1.15, 0.02);
  EXPECT_NEAR(mj.previewFactors().second, 0.8, 0.02);
  nlohmann::json rules = nlohmann::json::parse(mj.rules().toJson());
  rules["rules"][1] = "if cost is low then amplitude is much_larger and frequency is much_slower";
  mj.setRules(FuzzyEngine::FromJson(rules.dump(), "edited"));
  EXPECT_NEAR(mj.previewFactors().first, 1.3, 0.02);  // much_larger's peak
  EXPECT_NEAR(mj.previewFactors().second, 0.65, 0.02);
  mj.selectSubject(12, 1, 1.0, 1.0);
  click("mj_make_person");
  ASSERT_TRUE(fs::exists(mj.personPath()));
  click("mj_run");
  ASSERT_NE(mj.task(), nullptr);
  Simulation& sim = *hw_->workbench().simulation();
  for (int i = 0; i < 5000; ++i) sim.step();  // 5 s: three person cycles and more
  hw_->moveMouse(-1, -1);
  const AmiMultiJointTask* t = mj.task();
  EXPECT_GE(t->segments().size(), 2u);
  EXPECT_GT(t->samplesSent(), 220);
  EXPECT_EQ(t->joints().size(), 4u);
  EXPECT_EQ(t->kappa()[1], 0.0);  // beta left out, as the paper leaves it out
  EXPECT_TRUE(fs::exists(mj.runRecording() + "/ami_segments.bin")) << mj.runRecording();
  // the sub-tab as a researcher sees it (TB_AMI_MJ_SCREENSHOT=path.png to look at it)
  if (const char* shot = std::getenv("TB_AMI_MJ_SCREENSHOT")) WritePng(shot, hw_->capture());
  click("mj_stop");
  EXPECT_FALSE(mj.running());
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

// Editing a rule in the sub-tab's editor while the loop runs: typed into the
// rule's field and applied with the button, the new rule base reaches the task
// at the frame's sync point, and from then on every closed person cycle's
// factors are the edited rules' inference at its inputs (the engine on its own
// here), which differ from the bundled rules' at the same inputs; the cycles
// before the edit keep the bundled rules' factors.
TEST_F(AmiPanelTest, EditingARuleChangesTheRunningLoop) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  panel_->showMultiJoint();
  hw_->moveMouse(-1, -1);
  AmiMultiJointSection& mj = panel_->multiJoint();
  ASSERT_TRUE(fs::exists(mj.modelPath() + ".generator.json")) << "the bundled generator: " << mj.modelPath();
  auto click = [&](const std::string& name) { clickMultiJointItem(name); };
  const FuzzyEngine bundled = FuzzyEngine::Load(std::string(TB_ASSETS_DIR) + "/ami/fuzzy_rules.json");
  ASSERT_EQ(bundled.rules().size(), 7u);
  ASSERT_EQ(bundled.rules()[5].text, "if range is small then amplitude is smaller");
  mj.selectSubject(12, 1, 1.0, 1.0);
  click("mj_make_person");
  click("mj_rules");  // open the editor
  ASSERT_TRUE(mj.itemRect("mj_rule_5").valid());
  click("mj_run");
  ASSERT_TRUE(mj.running());
  const AmiMultiJointTask* t = mj.task();
  ASSERT_NE(t, nullptr);
  Simulation& sim = *hw_->workbench().simulation();
  for (int i = 0; i < 8000 && t->segments().size() < 2; ++i) sim.step();
  ASSERT_EQ(t->segments().size(), 2u);
  const size_t before = t->segments().size();

  // type the new rule into rule 5's field (select all, delete, type), then Apply
  const std::string edited_rule = "if range is matched then amplitude is much_larger and frequency is much_slower";
  click("mj_rule_5");
  InputFrame in;
  in.ctrl = true;
  in.keys_down['A'] = true;
  hw_->frame(in);
  in = InputFrame();
  in.keys_down[kKeyBackspace] = true;
  hw_->frame(in);
  in.keys_down[kKeyBackspace] = false;
  for (char c : edited_rule) in.chars.push_back(static_cast<unsigned>(c));
  hw_->frame(in);
  hw_->moveMouse(-1, -1);
  EXPECT_EQ(t->fuzzy().toJson(), bundled.toJson());  // typed, not applied
  click("mj_apply_rules");
  ASSERT_EQ(mj.rules().rules()[5].text, edited_rule);
  EXPECT_EQ(t->fuzzy().toJson(), mj.rules().toJson());  // at the click's sync point
  const size_t applied = t->segments().size();
  EXPECT_LE(applied, before + 1);  // the frames of the typing and the click

  // the rules the test expects, built from the bundled file on their own
  nlohmann::json j = nlohmann::json::parse(ReadFile(std::string(TB_ASSETS_DIR) + "/ami/fuzzy_rules.json"));
  j["rules"][5] = edited_rule;
  const FuzzyEngine edited = FuzzyEngine::FromJson(j.dump(), "the test's edited rules");

  for (int i = 0; i < 8000 && t->segments().size() < applied + 3; ++i) sim.step();
  hw_->moveMouse(-1, -1);
  ASSERT_GE(t->segments().size(), applied + 3);
  EXPECT_TRUE(mj.running());
  int differ = 0;
  for (size_t i = 0; i < t->segments().size(); ++i) {
    const AmiSegmentStep& s = t->segments()[i];
    const std::vector<double> old_out = bundled.infer({s.fuzzy_cost, s.range_ratio});
    const std::vector<double> new_out = edited.infer({s.fuzzy_cost, s.range_ratio});
    if (i < before) {
      EXPECT_NEAR(s.amplitude, old_out[0], 1e-12) << "cycle " << i;
      EXPECT_NEAR(s.frequency, old_out[1], 1e-12) << "cycle " << i;
    } else if (i >= applied) {
      EXPECT_NEAR(s.amplitude, new_out[0], 1e-12) << "cycle " << i;
      EXPECT_NEAR(s.frequency, new_out[1], 1e-12) << "cycle " << i;
      EXPECT_GE(s.amplitude_total, 0.5);
      EXPECT_LE(s.amplitude_total, 1.6);
      if (std::abs(new_out[0] - old_out[0]) > 0.02 || std::abs(new_out[1] - old_out[1]) > 0.02) ++differ;
    }
  }
  EXPECT_GE(differ, 2);  // the edit is visible in the factors, not only in the text
  click("mj_stop");
  EXPECT_FALSE(mj.running());
}

}  // namespace
}  // namespace tb
