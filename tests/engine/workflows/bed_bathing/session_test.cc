// DMP session files: a round trip keeps every field, bad files name the key,
// relative paths resolve against the file's folder, and `dmp run --session`
// (RunBedBathing with a session) gives exactly the run of the same options.
#include "engine/workflows/bed_bathing/session.h"
#include "engine/workflows/bed_bathing/task.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "tests/common/line_of.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

BedBathingSession Example() {
  BedBathingSession s;
  s.scene = "bed_bathing";
  const WipePairsFile pairs = LoadWipePairs(BundledWipePairsPath());
  s.descending = pairs.descending;
  s.ascending = pairs.ascending;
  s.plan.tau_scale = 1.5;
  s.plan.dmp.K = 150;
  s.plan.dmp.D = 22;
  s.plan.dmp.bases = 7;
  s.plan.dmp.width_scale = 1.5;
  s.plan.dmp.forcing = ForcingMode::kRosLinear;
  s.plan.orientation = OrientationMode::kComponents;
  s.plan.align_demo = false;
  s.compliance.force_limit_N = 12;
  s.compliance.approach = false;
  s.compliance.retreat_step_m = 0.004;
  s.motions = pairs.straight;
  s.motions[0].segments[0].goal[2] += 0.01;  // an edited goal
  s.zones = LoadAvoidZones(std::string(TB_ASSETS_DIR) + "/zones/elbow_10cm.json");
  return s;
}

TEST(BedBathingSession, RoundTripKeepsEveryField) {
  TempDir tmp;
  const BedBathingSession a = Example();
  SaveBedBathingSession(tmp / "s.json", a);
  const BedBathingSession b = LoadBedBathingSession(tmp / "s.json");
  EXPECT_EQ(b.scene, "bed_bathing");
  EXPECT_EQ(b.demo_path, "");
  EXPECT_DOUBLE_EQ(b.plan.tau_scale, 1.5);
  EXPECT_DOUBLE_EQ(b.plan.dmp.K, 150);
  EXPECT_DOUBLE_EQ(b.plan.dmp.D, 22);
  EXPECT_EQ(b.plan.dmp.bases, 7);
  EXPECT_DOUBLE_EQ(b.plan.dmp.width_scale, 1.5);
  EXPECT_EQ(b.plan.dmp.forcing, ForcingMode::kRosLinear);
  EXPECT_EQ(b.plan.orientation, OrientationMode::kComponents);
  EXPECT_FALSE(b.plan.align_demo);
  EXPECT_EQ(b.physics, BedBathingPhysics::kFull);
  {
    BedBathingSession p = Example();
    p.physics = BedBathingPhysics::kPreview;
    EXPECT_EQ(BedBathingSessionFromJson(BedBathingSessionToJson(p), "p.json").physics, BedBathingPhysics::kPreview);
  }
  EXPECT_DOUBLE_EQ(b.compliance.force_limit_N, 12);
  EXPECT_FALSE(b.compliance.approach);
  EXPECT_DOUBLE_EQ(b.compliance.retreat_step_m, 0.004);
  ASSERT_EQ(b.motions.size(), 4u);
  EXPECT_EQ(b.motions[0].segments[0].goal, a.motions[0].segments[0].goal);
  EXPECT_EQ(b.motions[3].name, "ascending 2");
  ASSERT_EQ(b.zones.size(), 1u);
  EXPECT_DOUBLE_EQ(b.zones[0].radius_m, 0.10);
  EXPECT_DOUBLE_EQ(b.descending.t_elbow, a.descending.t_elbow);
  // and the file says what it is
  EXPECT_NE(ReadFile(tmp / "s.json").find("\"format\": \"teachbench-dmp-session\""), std::string::npos);
}

TEST(BedBathingSession, BadFilesNameTheKey) {
  const std::string good = BedBathingSessionToJson(Example());
  auto error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      BedBathingSessionFromJson(text, "s.json");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("\"forcing\": \"ros\"", "\"forcing\": \"fourier\"").find("s.json: " + LineOf(good, "\"forcing\": \"ros\"") + ": learn.forcing"),
            std::string::npos);
  EXPECT_NE(error("\"tau\": 1.5", "\"tau\": -2").find("s.json: " + LineOf(good, "\"tau\": 1.5") + ": tau: must be in"),
            std::string::npos);
  EXPECT_NE(error("\"version\": 1", "\"version\": 7").find("newer"), std::string::npos);
  EXPECT_NE(error("\"physics\": \"full\"", "\"physics\": \"warp\"").find("s.json: " + LineOf(good, "\"physics\"") + ": physics: expected full or preview"),
            std::string::npos);
  // issue 24: "stepper" (optional, auto), read back; an unknown one is refused where it stands
  EXPECT_EQ(BedBathingSessionFromJson(good, "s.json").stepper, Stepper::kAuto);
  {
    std::string text = good;
    text.replace(text.find("\"physics\": \"full\""), 17, "\"physics\": \"full\", \"stepper\": \"ode\"");
    const BedBathingSession s2 = BedBathingSessionFromJson(text, "s.json");
    EXPECT_EQ(s2.stepper, Stepper::kOde);
    EXPECT_NE(BedBathingSessionToJson(s2).find("\"stepper\": \"ode\""), std::string::npos);
  }
  EXPECT_NE(error("\"physics\": \"full\"", "\"physics\": \"full\", \"stepper\": \"warp\"")
                .find("s.json: " + LineOf(good, "\"physics\"") + ": stepper: unknown stepper 'warp'"),
            std::string::npos);
  EXPECT_NE(error("\"tau\": 1.5", "\"tua\": 1.5").find("s.json: " + LineOf(good, "\"tau\": 1.5") + ": tua: unknown key"),
            std::string::npos);
  EXPECT_NE(error("\"radius_m\": 0.1", "\"radius_m\": \"big\"").find("zones[0].radius_m"), std::string::npos);
  EXPECT_NE(error("\"stroke\": \"descending\"", "\"stroke\": \"sideways\"").find("motions[0].segments[0].stroke"),
            std::string::npos);
  EXPECT_NE(error("\"demo\": \"bundled\"", "\"demo\": \"mine.csv\"").find("no error"), std::string::npos);
  // Found by hostile-input testing: a goal of 1e308 ended in an Eigen index assertion
  {
    BedBathingSession far = Example();
    far.motions[0].segments[0].goal[1] = 1e308;
    try {
      BedBathingSessionFromJson(BedBathingSessionToJson(far), "s.json");
      ADD_FAILURE() << "a 1e308 m goal was accepted";
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find("motions[0].segments[0].goal[1]: position must be within +-100 m"),
                std::string::npos)
          << e.what();
    }
  }
  // values inside the motions and zones lists name their line in the session file
  EXPECT_EQ(error("\"stroke\": \"descending\"", "\"stroke\": \"sideways\""),
            "s.json: " + LineOf(good, "\"stroke\": \"descending\"") +
                ": motions[0].segments[0].stroke: expected descending or ascending, got 'sideways'");
  EXPECT_EQ(error("\"radius_m\": 0.1", "\"radius_m\": \"big\""),
            "s.json: " + LineOf(good, "\"radius_m\": 0.1") + ": zones[0].radius_m: expected a positive number (m)");
}

// A DMP panel session is checked as a whole: a misspelt key inside a motion,
// a segment or a zone (read by the shared pairs and zones readers) is refused
// with the key it was meant to be, not ignored.
TEST(BedBathingSession, UnknownKeysInsideItsListsAreRefused) {
  const std::string good = BedBathingSessionToJson(Example());
  auto error = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      BedBathingSessionFromJson(text, "s.json");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("\"stroke\": \"descending\"", "\"strok\": 1, \"stroke\": \"descending\""),
            "s.json: " + LineOf(good, "\"stroke\": \"descending\"") +
                ": motions[0].segments[0].strok: unknown key; did you mean 'stroke'? known keys here: stroke, part, "
                "start, goal");
  EXPECT_EQ(error("\"radius_m\": 0.1", "\"radius\": 0.1, \"radius_m\": 0.1"),
            "s.json: " + LineOf(good, "\"radius_m\": 0.1") +
                ": zones[0].radius: unknown key; did you mean 'radius_m'? known keys here: part, center, normal, "
                "radius_m, strength");
  EXPECT_NE(error("\"name\": \"descending 1\"", "\"nam\": 1, \"name\": \"descending 1\"")
                .find(": motions[0].nam: unknown key; did you mean 'name'?"),
            std::string::npos);
}

TEST(BedBathingSession, RelativeDemoPathIsTheFilesFolder) {
  TempDir tmp;
  BedBathingSession s = Example();
  s.demo_path = "demo.csv";
  std::ofstream(tmp / "s.json") << BedBathingSessionToJson(s);
  EXPECT_EQ(LoadBedBathingSession(tmp / "s.json").demo_path, tmp / "demo.csv");
}

TEST(BedBathingSession, RunWithASessionIsTheRunOfItsOptions) {
  TempDir tmp;
  BedBathingSession s = Example();
  s.motions = LoadWipePairs(BundledWipePairsPath()).straight;  // unedited pairs: the same as the default run
  s.plan.dmp.forcing = ForcingMode::kGaussian;
  s.plan.orientation = OrientationMode::kQuaternion;
  s.plan.align_demo = true;
  s.compliance = ComplianceSettings();
  s.compliance.force_limit_N = 12;
  SaveBedBathingSession(tmp / "s.json", s);
  BedBathingRunOptions with;
  with.session_path = tmp / "s.json";
  with.scene = "";
  BedBathingRunOptions plain;
  plain.tau_scale = 1.5;
  plain.force_limit_N = 12;
  plain.zones_path = std::string(TB_ASSETS_DIR) + "/zones/elbow_10cm.json";
  plain.plan.dmp.K = 150;
  plain.plan.dmp.D = 22;
  plain.plan.dmp.bases = 7;
  plain.plan.dmp.width_scale = 1.5;
  const BedBathingResult a = RunBedBathing(with), b = RunBedBathing(plain);
  ASSERT_EQ(a.motions.size(), 4u);
  ASSERT_EQ(b.motions.size(), 4u);
  EXPECT_DOUBLE_EQ(a.tau_scale, 1.5);
  for (size_t m = 0; m < 4; ++m) {
    EXPECT_DOUBLE_EQ(a.motions[m].max_force_N, b.motions[m].max_force_N) << m;
    EXPECT_DOUBLE_EQ(a.motions[m].cumulative_reward, b.motions[m].cumulative_reward) << m;
  }
  EXPECT_EQ(a.motions[0].zone_max_force_N, 0.0);
  // a session saved with the preview physics runs in it, at the preview's step
  s.physics = BedBathingPhysics::kPreview;
  SaveBedBathingSession(tmp / "p.json", s);
  with.session_path = tmp / "p.json";
  EXPECT_DOUBLE_EQ(BedBathingRunScript(with).timestep, kPreviewTimestep);
  const BedBathingResult p = RunBedBathing(with);
  EXPECT_EQ(p.physics, BedBathingPhysics::kPreview);
  EXPECT_NEAR(p.physics_steps * kPreviewTimestep, a.physics_steps * 0.001, 0.02);
}

}  // namespace
}  // namespace tb
