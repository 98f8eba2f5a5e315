// The AMI replay Task (Taghavi et al., n.d., §IV) through the one runner: R_m only rises,
// switches never jump the joint command, commands go out every 22 ms, the
// fast method's episodes are the person's windows, and the command, a
// one-run script and the same driver settings record the same bytes.
#include "engine/workflows/ami/task.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/learning/backend.h"
#include "engine/recording/recording.h"
#include "engine/workflows/ami/adaptation.h"
#include "engine/workflows/ami/people.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kAmi = std::string(TB_ASSETS_DIR) + "/ami/";

FourierSeries Elbow() {
  for (const FourierJoint& j : DefaultHammering().joints)
    if (j.name == kHammerJoint) return j.series;
  return {};
}

AmiReplayRunOptions Options(const std::string& person, const std::string& dir) {
  AmiReplayRunOptions o;
  o.scene = "zeno_ami";
  o.default_path = kAmi + "default_hammering.json";
  o.person_path = kAmi + person;
  o.r_m = -100.0;  // the paper's first trial
  o.seconds = 8.0;
  o.episodes_per_second = 5.0;
  o.recording_dir = dir;
  return o;
}

class AmiReplayDdpg : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!TorchAvailable()) return;
    // one replay for the suite (no test is current here: a folder of its own)
    tmp_ = new std::string((fs::temp_directory_path() / ("tb_ami_replay_ddpg_" + std::to_string(::getpid()))).string());
    fs::remove_all(*tmp_);
    const AmiReplayRunOptions o = Options("fast_01.csv", *tmp_ + "/run");
    result_ = new AmiReplayRunResult(RunAmiReplay(o));
    summary_ = new json(json::parse(result_->summary_json));
    rec_ = new Recording(Recording::Open(result_->dir));
  }
  static void TearDownTestSuite() {
    delete rec_;
    delete summary_;
    delete result_;
    if (tmp_) fs::remove_all(*tmp_);
    delete tmp_;
  }
  void SetUp() override {
    if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
    ASSERT_TRUE(result_->status.ok()) << result_->status.text();
  }
  static std::string* tmp_;
  static AmiReplayRunResult* result_;
  static json* summary_;
  static Recording* rec_;
};
std::string* AmiReplayDdpg::tmp_ = nullptr;
AmiReplayRunResult* AmiReplayDdpg::result_ = nullptr;
json* AmiReplayDdpg::summary_ = nullptr;
Recording* AmiReplayDdpg::rec_ = nullptr;

TEST_F(AmiReplayDdpg, RmOnlyRisesToTheRewardsThatBeatIt) {
  const StreamData& ep = rec_->data("ami_episodes");  // t, episode, reward, alpha_ave, w_ave, r_m, switched
  // 5 episodes per simulated second, episode k at the first 22 ms sample at
  // or after k / 5 s; the last sample of 8 s goes out at 363 x 22 ms = 7.986 s
  ASSERT_EQ(ep.rows(), 39);
  EXPECT_EQ((*summary_)["episodes"], 39);
  // Independent reference: R_m after episode k is the running maximum of
  // -100 and the rewards so far, and a switch happens exactly when a reward
  // exceeds the R_m before it.
  double r_m = -100.0, prev = -1e300;
  int switches = 0;
  for (Eigen::Index k = 0; k < ep.rows(); ++k) {
    EXPECT_EQ(ep(k, 1), double(k + 1));
    EXPECT_NEAR(ep(k, 0), 0.022 * std::ceil((k + 1) / 5.0 / 0.022 - 1e-9), 1e-9) << "episode " << k + 1;
    const bool beats = ep(k, 2) > r_m;
    EXPECT_EQ(ep(k, 6), beats ? 1.0 : 0.0) << "episode " << k + 1;
    r_m = std::max(r_m, ep(k, 2));
    EXPECT_EQ(ep(k, 5), r_m);
    EXPECT_GE(ep(k, 5), prev);
    prev = ep(k, 5);
    switches += beats;
  }
  EXPECT_GE(switches, 2) << "DDPG's rewards rise from about -60 within 39 episodes";
  const StreamData& sw = rec_->data("ami_switches");
  ASSERT_EQ(sw.rows(), switches);
  ASSERT_EQ((*summary_)["switches"].size(), size_t(switches));
  for (Eigen::Index k = 1; k < sw.rows(); ++k) EXPECT_GT(sw(k, 2), sw(k - 1, 2));
  EXPECT_EQ((*summary_)["r_m"].get<double>(), r_m);
  const json& last = (*summary_)["switches"].back();
  EXPECT_EQ(last["reward"].get<double>(), r_m);
  // the last switch brings the robot near the person's speed (fast_01: 0.31)
  EXPECT_GT(last["w"].get<double>(), 0.25);
}

TEST_F(AmiReplayDdpg, CommandsGoOutEvery22ms) {
  const StreamData& c = rec_->data("ami_commands");  // t, sample, command
  // samples k = 0 .. floor(8 / 0.022) = 363
  ASSERT_EQ(c.rows(), 364);
  for (Eigen::Index k = 0; k < c.rows(); ++k) {
    EXPECT_NEAR(c(k, 0), 0.022 * k, 1e-9);
    EXPECT_EQ(c(k, 1), double(k));
  }
  // The servo target of the elbow (joint_targets.zeno, dof 3) holds each
  // command until the next 22 ms sample: it changes only at those times.
  const StreamData& t = rec_->data("time");
  const StreamData& q = rec_->data("joint_targets.zeno");
  ASSERT_EQ(t.rows(), q.rows());
  int changes = 0;
  for (Eigen::Index r = 1; r < q.rows(); ++r) {
    if (q(r, 3) == q(r - 1, 3)) continue;
    ++changes;
    // recorded every 2 steps after the step: a new sample is first seen
    // within 2 ms after it went out
    const double since = std::fmod(t(r, 0) + 1e-9, 0.022);
    EXPECT_LT(since, 0.0021) << "target changed at t = " << t(r, 0);
  }
  EXPECT_GT(changes, 300);
  EXPECT_EQ((*summary_)["samples"], 364);
}

TEST_F(AmiReplayDdpg, NoSwitchJumpsTheJointCommand) {
  // The bound, from eq. (2) and the published switches alone: between two
  // samples F_m = a0 + alpha g(theta) moves by at most alpha w' max|g'| (mean
  // value theorem); over a switch's ramp (0.22 s: the 10 samples from the
  // switch's own) alpha and w' go linearly from the old factors to the new,
  // adding |d alpha| / 10 max|g| a sample. Each step is held to the bound of
  // the factors in force then (the default's before the first switch).
  const FourierSeries s = Elbow();
  const ShapeExtremes e = FindShapeExtremes(s);
  const double g_max = std::max(std::abs(e.g_min), std::abs(e.g_max));
  struct Switch {
    long sample;
    double alpha, w;
  };
  std::vector<Switch> sw = {{-1000, 1.0, s.w}};
  for (const json& j : (*summary_)["switches"])
    sw.push_back({std::lround(j["t"].get<double>() / 0.022), j["alpha"].get<double>(), j["w"].get<double>()});
  ASSERT_GE(sw.size(), 3u);
  const StreamData& c = rec_->data("ami_commands");
  double worst_ratio = 0.0, worst = 0.0;
  for (Eigen::Index k = 1; k < c.rows(); ++k) {
    size_t i = 0;
    while (i + 1 < sw.size() && sw[i + 1].sample <= k) ++i;
    double bound = sw[i].alpha * sw[i].w * e.slope_max;
    if (i > 0 && k < sw[i].sample + 10) {  // on the ramp from sw[i - 1] to sw[i]
      bound = std::max(sw[i - 1].alpha, sw[i].alpha) * std::max(sw[i - 1].w, sw[i].w) * e.slope_max +
              std::abs(sw[i].alpha - sw[i - 1].alpha) / 10.0 * g_max;
    }
    const double step = std::abs(c(k, 2) - c(k - 1, 2));
    EXPECT_LE(step, bound + 1e-9) << "sample " << k;
    worst_ratio = std::max(worst_ratio, step / bound);
    worst = std::max(worst, step);
  }
  EXPECT_NEAR((*summary_)["max_command_step_rad"].get<double>(), worst, 1e-12);
  // and the motion does move: the bound is not vacuous
  EXPECT_GT(worst_ratio, 0.5);
  // the elbow follows: PD tracking within a few hundredths of a radian
  EXPECT_LT((*summary_)["rms_tracking_error_rad"].get<double>(), 0.1);
  EXPECT_GT((*summary_)["rms_tracking_error_rad"].get<double>(), 0.0);
}

TEST(AmiReplay, FastMethodEpisodesAreThePersonsWindows) {
  TempDir tmp;
  AmiReplayRunOptions o = Options("slow_02.csv", "");
  o.method = "fast";
  o.seconds = 4.0;
  const AmiReplayRunResult r = RunAmiReplay(o);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const json s = json::parse(r.summary_json);
  // one default cycle round(2 pi / 0.11) = 57 samples per window; 171 samples
  // of the person make 3, complete at samples 56, 113, 170 (t = 22 ms each)
  ASSERT_EQ(s["episodes"], 3);
  const Eigen::VectorXd person = LoadJointRecording(o.person_path).angles.col(3);
  // zeno_arm.urdf's elbow_gamma: 0 .. 2.094 rad, 3 rad/s
  SafeRange range;
  range.position_lower = 0.0;
  range.position_upper = 2.094;
  range.velocity_limit_rad_s = 3.0;
  FastEstimator fast;
  double r_m = -100.0;
  size_t sw = 0;
  for (int k = 0; k < 3; ++k) {
    const FactorEstimate est = fast.estimate(Elbow(), person.segment(57 * k, 57), range);
    const double reward = est.episodic_reward * 170.0 / 57.0;
    if (reward > r_m) {
      r_m = reward;
      ASSERT_LT(sw, s["switches"].size());
      const json& j = s["switches"][sw++];
      EXPECT_EQ(j["episode"], k + 1);
      EXPECT_NEAR(j["t"].get<double>(), 0.022 * (57 * (k + 1) - 1), 1e-9);
      EXPECT_NEAR(j["reward"].get<double>(), reward, 1e-9);
      EXPECT_NEAR(j["alpha"].get<double>(), est.alpha, 1e-12);
      EXPECT_NEAR(j["w"].get<double>(), est.w, 1e-12);
    }
  }
  EXPECT_EQ(s["switches"].size(), sw);
  EXPECT_GE(sw, 1u);
  EXPECT_EQ(s["r_m"].get<double>(), r_m);
}

// Every file of a run folder but meta.json and summary.json, by name.
std::set<std::string> StreamFiles(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "meta.json" && e.path().filename() != "summary.json")
      names.insert(e.path().filename().string());
  return names;
}

TEST(AmiReplay, TheCommandAndAOneRunScriptWriteTheSameStreamFiles) {
  RegisterAmiReplayDriver();
  TempDir tmp;
  AmiReplayRunOptions o = Options("weighted_02.csv", tmp / "direct");
  o.method = "fast";
  o.seconds = 3.0;
  o.r_m = -60;
  const AmiReplayRunResult direct = RunAmiReplay(o);
  ASSERT_TRUE(direct.status.ok()) << direct.status.text();
  // a script with the same driver settings and the bundled script's layout
  const std::string script = tmp / "ami.json";
  std::ofstream(script) << R"({"version": 1, "scene": "zeno_ami", "timestep": 0.001, "duration_s": 3,
    "driver": {"type": "ami_replay", "default": ")" << o.default_path << R"(", "person": ")" << o.person_path
                        << R"(", "method": "fast", "r_m": -60},
    "record": ["time", "joint_positions", "joint_targets", "tracking_error", "markers"],
    "record_every_steps": 2})";
  const std::vector<ReplayScript> runs = LoadReplayScript(script);
  ASSERT_EQ(runs.size(), 1u);
  const ReplayResult r = RunReplay(runs[0], tmp / "replay");
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const std::set<std::string> a = StreamFiles(direct.dir), b = StreamFiles(r.dir);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(a.count("ami.bin") && a.count("ami_commands.bin") && a.count("ami_episodes.bin") &&
              a.count("ami_switches.bin") && a.count("joint_targets.zeno.bin") && a.count("markers.jsonl"));
  for (const std::string& f : a) EXPECT_EQ(ReadFile(direct.dir + "/" + f), ReadFile(r.dir + "/" + f)) << f;
  EXPECT_EQ(direct.summary_json, r.driver_summary);
  EXPECT_NE(ReadFile(direct.dir + "/meta.json").find("\"origin\": \"ami replay\""), std::string::npos);
}

TEST(AmiReplay, DdpgReplaysAreReproducible) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  AmiReplayRunOptions o = Options("slow_03.csv", "");
  o.seconds = 2.0;
  o.episodes_per_second = 4.0;
  o.r_m = -200;
  const AmiReplayRunResult a = RunAmiReplay(o), b = RunAmiReplay(o);
  ASSERT_TRUE(a.status.ok()) << a.status.text();
  EXPECT_EQ(a.summary_json, b.summary_json);
  // the last sample of 2 s goes out at 90 x 22 ms = 1.98 s: floor(1.98 x 4) = 7 episodes
  EXPECT_EQ(json::parse(a.summary_json)["episodes"], 7);
}

TEST(AmiReplay, BaxterPlaysTheElbowTheSceneNames) {
  // zeno's CSV columns on baxter_ami: the scene's workflow joint left_e1
  // plays the elbow column
  AmiReplayRunOptions o = Options("fast_02.csv", "");
  o.scene = "baxter_ami";
  o.method = "fast";
  o.seconds = 1.5;
  const AmiReplayRunResult r = RunAmiReplay(o);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const json s = json::parse(r.summary_json);
  EXPECT_EQ(s["joint"], "elbow_gamma");
  EXPECT_EQ(s["robot_joint"], "left_e1");
  EXPECT_EQ(s["episodes"], 1);
}

void ExpectUserError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << part;
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(AmiReplay, BadInputNamesTheFileAndKey) {
  RegisterAmiReplayDriver();
  TempDir tmp;
  auto script = [&](const std::string& driver) {
    const std::string path = tmp / "s.json";
    std::ofstream(path) << R"({"version": 1, "scene": "zeno_ami", "duration_s": 1, "driver": {"type": "ami_replay", "default": ")"
                        << kAmi << R"(default_hammering.json", "person": ")" << kAmi << "fast_01.csv\"" << driver << "}}";
    return path;
  };
  ExpectUserError([&] { LoadReplayScript(script(R"(, "method": "sgd")")); }, "s.json: line 1: driver.method: expected ddpg or fast");
  ExpectUserError([&] { LoadReplayScript(script(R"(, "episodes_per_second": 0)")); }, "driver.episodes_per_second");
  ExpectUserError([&] { LoadReplayScript(script(R"(, "window_samples": 2.5)")); }, "driver.window_samples: must be a whole");
  ExpectUserError([&] { LoadReplayScript(script(R"(, "alpha_min": 3)")); }, "driver.alpha_min");
  ExpectUserError([&] { LoadReplayScript(script(R"(, "r_m": "high")")); }, "driver.r_m");
  ExpectUserError([&] { LoadReplayScript(script(R"(, "speed": 2)")); }, "speed");
  const std::string bad = tmp / "bad.csv";
  std::ofstream(bad) << "t,elbow_gamma\n0,1\n0.022,nan\n";
  ExpectUserError(
      [&] {
        AmiReplayRunOptions o = Options("fast_01.csv", "");
        o.person_path = bad;
        RunAmiReplay(o);
      },
      "bad.csv: line 3");
  ExpectUserError(
      [&] {
        AmiReplayRunOptions o = Options("fast_01.csv", "");
        o.joint = "knee";
        o.method = "fast";
        RunAmiReplay(o);
      },
      "--joint: no column 'knee'");
  ExpectUserError(
      [&] {
        AmiReplayRunOptions o = Options("fast_01.csv", "");
        o.r_m = NAN;
        RunAmiReplay(o);
      },
      "--r-m: must be a finite");
}

// A person's CSV with a misspelt joint column on a robot that has the others:
// the column was skipped (played by no joint) and the replay went on. A CSV of
// another robot's joints (zeno's on baxter_ami, above) is still fine.
TEST(AmiReplay, AJointColumnTheRobotDoesNotHaveIsRefused) {
  TempDir tmp;
  std::string text = ReadFile(kAmi + "fast_01.csv");
  const size_t at = text.find("elbow_theta");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "elbow_thetta");
  WriteFileAtomic(tmp / "typo.csv", text);
  AmiReplayRunOptions o = Options("fast_01.csv", "");
  o.person_path = tmp / "typo.csv";
  o.method = "fast";
  o.seconds = 0.5;
  try {
    RunAmiReplay(o);
    ADD_FAILURE() << "a misspelt joint column was played by nothing";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), tmp / "typo.csv" + ": line 1, column 4 ('elbow_thetta'): robot 'zeno' has no joint "
                                                        "'elbow_thetta'; did you mean 'elbow_theta'? (its joints without "
                                                        "a column: elbow_theta)");
  }
}

}  // namespace
}  // namespace tb
