// The clipped-text check: every tab of every bundled scene, at the default
// window size (1280 x 720) and at 1024 x 640, with the GUI's own font, draws
// no text or button past the edge of its panel (ImGui's item extents against
// the window's work rectangle, and table cells against their column). Also
// the tabs in the states where long lines appear: zones painted, a replay, a
// teaching session and the multi-joint loop running.
#include "ui/widgets/layout_check.h"

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <imgui.h>

#include "engine/core/atomic_file.h"
#include "engine/learning/backend.h"
#include "engine/model/urdf_loader.h"
#include "engine/workflows/teachme/models.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/workflows/teachme/session_test_util.h"
#include "ui/headless.h"
#include "ui/panels/ami_panel.h"
#include "ui/panels/dmp_panel.h"
#include "ui/panels/panels.h"
#include "ui/panels/teach_panel.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

struct Size {
  int w, h;
};
const Size kSizes[] = {{1280, 720}, {1024, 640}};

std::vector<std::string> BundledScenes() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(std::string(TB_ASSETS_DIR) + "/scenes"))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A workbench with every panel, the GUI's font, its config and outputs in `dir`.
struct Bench {
  Bench(const TempDir& dir, Size size, const std::string& scene) {
    fs::create_directories(dir / "config");
    WriteFileAtomic(dir / "config/settings.json",
                    "{\"format\": \"teachbench-gui-settings\", \"version\": 1, \"output_dir\": \"" + (dir / "out") + "\"}");
    Workbench::Options o;
    o.scene_path = scene;
    o.config_dir = dir / "config";
    o.load_fonts = true;  // the widths a user sees
    hw = std::make_unique<HeadlessWorkbench>(size.w, size.h, o);
    Workbench& wb = hw->workbench();
    wb.addPanel(MakeRobotPanel(wb));
    wb.addPanel(MakeRecordingPanel(wb));
    auto dmp_p = std::make_unique<DmpPanel>(wb);
    dmp = dmp_p.get();
    dmp->setLivePreview(false);
    wb.addPanel(std::move(dmp_p));
    auto teach_p = std::make_unique<TeachPanel>(wb);
    teach = teach_p.get();
    wb.addPanel(std::move(teach_p));
    auto ami_p = std::make_unique<AmiPanel>(wb);
    ami = ami_p.get();
    wb.addPanel(std::move(ami_p));
  }
  void frames(int n = 3) {
    for (int i = 0; i < n; ++i) hw->moveMouse(-1, -1);
  }
  // The clipped items of the tab `tab` (after a few frames to settle), each described.
  std::vector<std::string> clipped(const std::string& tab, const std::string& where) {
    hw->workbench().selectTab(tab);
    frames();
    std::vector<std::string> out;
    for (const ClippedItem& c : FindClippedItems()) out.push_back(where + ", tab " + tab + ": " + Describe(c));
    return out;
  }
  std::unique_ptr<HeadlessWorkbench> hw;
  DmpPanel* dmp = nullptr;
  TeachPanel* teach = nullptr;
  AmiPanel* ami = nullptr;
};

std::string Lines(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += "  " + x + "\n";
  return s;
}

const char* const kTabs[] = {"Scene", "Robot", "Recording", "DMP", "Teach", "AMI"};

TEST(ClippedText, NoTabOfABundledSceneDrawsPastItsPanel) {
  std::vector<std::string> bad;
  for (const Size size : kSizes)
    for (const std::string& scene : BundledScenes()) {
      TempDir dir;
      Bench b(dir, size, scene);
      const std::string where = scene + " at " + std::to_string(size.w) + "x" + std::to_string(size.h);
      for (const char* tab : kTabs) {
        const std::vector<std::string> c = b.clipped(tab, where);
        bad.insert(bad.end(), c.begin(), c.end());
      }
      b.ami->showMultiJoint();
      const std::vector<std::string> c = b.clipped("AMI", where + " (Multi-joint)");
      bad.insert(bad.end(), c.begin(), c.end());
    }
  EXPECT_TRUE(bad.empty()) << bad.size() << " items past their panel's edge:\n" << Lines(bad);
}

// The check itself finds a line that is too long (so the test above can fail).
TEST(ClippedText, TheCheckFindsALongLineAndNamesIt) {
  TempDir dir;
  Bench b(dir, kSizes[1], "bed_bathing");
  struct LongLine : Panel {
    const char* title() const override { return "Long"; }
    void draw() override { ImGui::Text("a line that is far too long for a side panel of four hundred pixels, surely"); }
  };
  b.hw->workbench().addPanel(std::make_unique<LongLine>());
  const std::vector<std::string> c = b.clipped("Long", "bed_bathing");
  ASSERT_EQ(c.size(), 1u) << Lines(c);
  EXPECT_NE(c[0].find("\"a line that is far too long for a side panel"), std::string::npos) << c[0];
}

// The tabs in the states that draw their longest lines.
TEST(ClippedText, TabsWhileTheyRunStayInside) {
  // tall windows, so every button is on screen (the side panel is 400 px wide at any window size)
  for (const Size size : {Size{1280, 2400}, Size{1024, 2400}}) {
    std::vector<std::string> bad;
    const std::string at = " at " + std::to_string(size.w) + "x" + std::to_string(size.h);
    {  // DMP: zones, a run stepped a little
      TempDir dir;
      Bench b(dir, size, "bed_bathing");
      WriteFileAtomic(dir / "zones.json",
                      "{\"format\": \"teachbench-avoid-zones\", \"version\": 1, \"zones\": [{\"part\": \"right_upper_arm\", "
                      "\"center\": [0.412345, -0.123456, 0.765432], \"normal\": [0, 0, 1], \"radius_m\": 0.1, "
                      "\"strength\": 1}]}");
      b.dmp->setZonesPath(dir / "zones.json");
      b.hw->workbench().selectTab("DMP");
      b.frames();
      const UiRect load = b.dmp->itemRect("load_zones");
      ASSERT_TRUE(load.valid());
      b.hw->click(load.cx(), load.cy());
      b.frames();
      ASSERT_EQ(b.dmp->zones().size(), 1u) << b.hw->workbench().messages().back().text;
      const UiRect step = b.dmp->itemRect("step");
      ASSERT_TRUE(step.valid());
      b.hw->click(step.cx(), step.cy());
      const std::vector<std::string> c = b.clipped("DMP", "bed_bathing (zones, a run)" + at);
      bad.insert(bad.end(), c.begin(), c.end());
    }
    {  // AMI: a subject adapted, the replay stepping
      TempDir dir;
      Bench b(dir, size, "zeno_ami");
      b.ami->selectSubject("fast_01");
      b.hw->workbench().selectTab("AMI");
      b.frames();
      for (const char* name : {"load_subject", "adapt_fast", "deterministic", "replay"}) {
        const UiRect r = b.ami->itemRect(name);
        ASSERT_TRUE(r.valid()) << name;
        b.hw->click(r.cx(), r.cy());
        b.frames(2);
      }
      b.frames(30);
      ASSERT_NE(b.ami->replayTask(), nullptr);
      const std::vector<std::string> c = b.clipped("AMI", "zeno_ami (replaying)" + at);
      bad.insert(bad.end(), c.begin(), c.end());
    }
    if (TorchAvailable()) {  // Teach: a session open on a clip
      TempDir dir;
      Bench b(dir, size, "nao_teaching");
      const RobotModel nao = LoadUrdf(NaoUrdfPath());
      SaveTeachMeModels(TeachMeModels::Fresh(7), dir / "models", false);
      WriteSessionTestClip(nao, dir / "wave.skeleton", 40);
      b.teach->setPaths(dir / "wave.skeleton", dir / "models", dir / "session");
      b.teach->setEvalFrames(20);
      ASSERT_TRUE(b.teach->newSession(dir / "wave.skeleton", dir / "models", dir / "session"));
      b.teach->confirm();
      const std::vector<std::string> c = b.clipped("Teach", "nao_teaching (a session)" + at);
      bad.insert(bad.end(), c.begin(), c.end());
    }
    EXPECT_TRUE(bad.empty()) << bad.size() << " items past their panel's edge:\n" << Lines(bad);
  }
}

}  // namespace
}  // namespace tb
