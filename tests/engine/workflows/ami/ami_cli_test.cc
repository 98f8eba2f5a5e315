// `teachbench ami ...` through the real executable: the JSON shapes fixed by
// the issue, the bundled subjects, and bad input as one line with exit code 2.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/common/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RunResult {
  int code;
  std::string out, err;
};

RunResult Exec(const std::string& args) {
  const std::string err_path = (fs::temp_directory_path() / ("tb_ami_cli_err_" + std::to_string(::getpid()))).string();
  std::string cmd = std::string(TB_TEACHBENCH_EXE) + " " + args + " 2>" + err_path;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = pclose(p);
  std::string err;
  if (FILE* e = fopen(err_path.c_str(), "r")) {
    while (size_t n = fread(buf, 1, sizeof buf, e)) err.append(buf, n);
    fclose(e);
  }
  fs::remove(err_path);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err};
}

const std::string kAmi = std::string(TB_ASSETS_DIR) + "/ami/";

std::string Write(const tb::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string p = dir / name;
  std::ofstream(p) << text;
  return p;
}

// One line on stderr naming the place, exit 2.
void ExpectUserError(const RunResult& r, const std::string& needle) {
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(AmiCli, FitJsonShapeOnTheBundledDefault) {
  RunResult r = Exec("ami fit " + kAmi + "default_hammering.csv --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"w", "a0", "a", "b", "harmonics", "rms_residual"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["joint"], "elbow_gamma");  // the widest column
  EXPECT_NEAR(j["w"].get<double>(), 0.11, 1e-8);
  EXPECT_EQ(j["harmonics"], 3);
  EXPECT_NEAR(j["a"][0].get<double>(), 0.40, 1e-7);  // people.cc: elbow a1
  EXPECT_NEAR(j["b"][1].get<double>(), -0.04, 1e-7);
  r = Exec("ami fit " + kAmi + "default_hammering.csv --joint shoulder_alpha --harmonics 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["harmonics"], 1);
}

TEST(AmiCli, DtwPublishedVectors) {
  tb::TempDir dir;
  const std::string a = Write(dir, "a.csv", "x\n0\n0\n1\n2\n1\n0\n1\n0\n0\n");
  const std::string b = Write(dir, "b.csv", "t,x\n0,0\n1,1\n2,2\n3,0\n4,0\n5,0\n6,0\n7,0\n8,0\n");
  RunResult r = Exec("ami dtw " + a + " " + b + " --cost squared --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_NEAR(j["cost"].get<double>(), std::sqrt(2.0), 1e-12);  // dtaidistance
  EXPECT_GE(j["path_length"].get<int>(), 9);
  r = Exec("ami dtw " + a + " " + b + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json::parse(r.out)["cost"].get<double>(), 2.0, 1e-12);
  const std::string f1 = Write(dir, "f1.csv", "v\n1\n2\n3\n4\n5\n"), f2 = Write(dir, "f2.csv", "v\n2\n3\n4\n");
  r = Exec("ami dtw " + f1 + " " + f2 + " --cost abs --window 0 --json");  // fastdtw: 2
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json::parse(r.out)["cost"].get<double>(), 2.0, 1e-12);
  ExpectUserError(Exec("ami dtw " + kAmi + "slow_01.csv " + f2), "slow_01.csv: line 1: 4 data columns");
  ExpectUserError(Exec("ami dtw " + f1 + " " + f2 + " --cost cosine"), "--cost: expected abs or squared");
  ExpectUserError(Exec("ami dtw " + f1 + " " + f2 + " --column w"), "f1.csv: --column: no column 'w'");
}

TEST(AmiCli, AdaptJsonShapeAndOutputs) {
  tb::TempDir dir;
  RunResult r = Exec("ami adapt --default " + kAmi + "default_hammering.json --person " + kAmi +
                     "fast_01.csv --method fast --json --out " + dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"alpha", "w", "episodic_reward", "dtw_default", "dtw_adapted", "decrease_percent"})
    EXPECT_TRUE(j[k].is_number()) << k;
  EXPECT_FALSE(j.contains("curves"));  // only with ddpg
  EXPECT_GT(j["w"].get<double>(), 0.25);  // a fast subject
  EXPECT_LT(j["dtw_adapted"].get<double>(), j["dtw_default"].get<double>());
  EXPECT_NEAR(j["decrease_percent"].get<double>(),
              100 * (1 - j["dtw_adapted"].get<double>() / j["dtw_default"].get<double>()), 1e-9);
  EXPECT_LT(j["episodic_reward"].get<double>(), 0.0);
  for (const char* f : {"adapted.csv", "adapted.json", "result.json"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  // The adapted motion's Fourier file is the adapted motion.
  r = Exec("ami fit " + (dir / "adapted.csv") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json::parse(r.out)["w"].get<double>(), j["w"].get<double>(), 1e-6);

  r = Exec("ami adapt --default " + kAmi + "default_hammering.csv --person " + kAmi +
           "weighted_03.csv --mode instructor --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json i = json::parse(r.out);
  ASSERT_TRUE(i["instructor"].is_object());
  EXPECT_EQ(i["instructor"]["assessments"].size(), 3u);
  EXPECT_EQ(i["mode"], "instructor");
}

TEST(AmiCli, AdaptDdpgHasTheTrainingCurves) {
  // Taghavi et al., n.d., Tables 1-2 through engine/learning's DdpgAgent (a few episodes)
  RunResult r = Exec("ami adapt --default " + kAmi + "default_hammering.json --person " + kAmi +
                     "fast_01.csv --method ddpg --episodes 3 --seed 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["method"], "ddpg");
  ASSERT_TRUE(j["curves"].is_object());
  for (const char* k : {"episodic_reward", "alpha_ave", "w_ave"}) EXPECT_EQ(j["curves"][k].size(), 3u) << k;
  for (const char* k : {"alpha", "w", "episodic_reward", "dtw_default", "dtw_adapted", "decrease_percent"})
    EXPECT_TRUE(j[k].is_number()) << k;
  // seeded: the same command twice gives the same answer
  EXPECT_EQ(Exec("ami adapt --default " + kAmi + "default_hammering.json --person " + kAmi +
                 "fast_01.csv --method ddpg --episodes 3 --seed 2 --json").out,
            r.out);
}

TEST(AmiCli, ReplayJsonShapeAndRecording) {
  tb::TempDir dir;
  RunResult r = Exec("ami replay --scene zeno_ami --default " + kAmi + "default_hammering.json --person " + kAmi +
                     "slow_02.csv --method fast --r-m -100 --seconds 4 --json --out " + (dir / "run"));
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j["switches"].is_array());
  ASSERT_FALSE(j["switches"].empty());
  for (const char* k : {"t", "episode", "reward", "alpha", "w"}) EXPECT_TRUE(j["switches"][0][k].is_number()) << k;
  EXPECT_TRUE(j["rms_tracking_error_rad"].is_number());
  EXPECT_EQ(j["robot_joint"], "elbow_gamma");
  EXPECT_TRUE(fs::exists(dir / "run/meta.json"));
  EXPECT_TRUE(fs::exists(dir / "run/ami_switches.bin"));
  // a recording the exporters read
  r = Exec("export " + (dir / "run") + " --format csv --out " + (dir / "csv"));
  EXPECT_EQ(r.code, 0) << r.err;
  // --out refuses an existing recording without --overwrite
  ExpectUserError(Exec("ami replay --default " + kAmi + "default_hammering.json --person " + kAmi +
                       "slow_02.csv --method fast --seconds 1 --out " + (dir / "run")),
                  "run");
  ExpectUserError(Exec("ami replay --default " + kAmi + "default_hammering.json --person " + kAmi +
                       "slow_02.csv --method sgd"),
                  "--method: expected ddpg or fast");
  ExpectUserError(Exec("ami replay --default " + kAmi + "default_hammering.json --person " + kAmi +
                       "slow_02.csv --scene nowhere"),
                  "nowhere");
}

TEST(AmiCli, AdaptASkeletonClipRetargetedOntoTheRobot) {
  // a person waving (teachbench's NTU generator), 4 s, its right arm onto
  // Zeno's; the 0.6 s rest ramps trimmed
  tb::TempDir dir;
  for (const char* s : {"4", "6"}) {
    RunResult g = Exec(std::string("skeleton generate --motion waving --frames 150 --subject ") + s + " --seed " + s +
                       " --out " + (dir / (std::string("s") + s + ".skeleton")));
    ASSERT_EQ(g.code, 0) << g.err;
  }
  RunResult r = Exec("ami adapt --scene zeno_ami --default " + (dir / "s4.skeleton") + " --person " +
                     (dir / "s6.skeleton") + " --skeleton-trim 0.7 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["joint"], "elbow_gamma");  // the scene's workflow joint
  // waving at 1.6-2.6 Hz: 0.22-0.36 rad/sample at 22 ms
  EXPECT_GT(j["w"].get<double>(), 0.2);
  EXPECT_LT(j["w"].get<double>(), 0.4);
  EXPECT_GT(j["default"]["w"].get<double>(), 0.2);
  ASSERT_TRUE(j["notes"].is_array());
  EXPECT_NE(j["notes"][0].get<std::string>().find("retargeted onto 'zeno_arm'"), std::string::npos);
  ExpectUserError(Exec("ami adapt --default " + (dir / "s4.skeleton") + " --person " + kAmi + "fast_01.csv --scene zeno_ami --person-arm middle"),
                  "expected right or left");
}

TEST(AmiCli, AdaptBadInput) {
  tb::TempDir dir;
  const std::string d = kAmi + "default_hammering.csv";
  ExpectUserError(Exec("ami adapt --default " + d + " --person " + kAmi + "slow_01.csv --method ddpg --episodes 0"),
                  "--episodes: must be >= 1");
  ExpectUserError(Exec("ami adapt --default " + d + " --person " + kAmi + "slow_01.csv --mode teacher"),
                  "--mode: expected adaptive or instructor");
  ExpectUserError(Exec("ami adapt --default " + d + " --person " + kAmi + "slow_01.csv --joint knee"), "--joint: no column 'knee'");
  const std::string back = Write(dir, "back.csv", "t,e\n0,1\n0.022,1.1\n0.044,1.2\n0.03,1.3\n");
  ExpectUserError(Exec("ami adapt --default " + d + " --person " + back + " --joint e"), "back.csv: line 5: t = 0.03 s");
  const std::string nan = Write(dir, "nan.csv", "t,elbow_gamma\n0,1\n0.022,NaN\n");
  ExpectUserError(Exec("ami adapt --default " + d + " --person " + nan), "nan.csv: line 3, column 2 ('elbow_gamma')");
  const std::string flat = Write(dir, "flat.csv", "t,elbow_gamma\n0,1\n0.022,1\n0.044,1\n0.066,1\n0.088,1\n0.11,1\n0.132,1\n0.154,1\n");
  ExpectUserError(Exec("ami fit " + flat), "flat.csv: column 'elbow_gamma': the samples are constant");
  ExpectUserError(Exec("ami adapt --default " + flat + " --person " + kAmi + "slow_01.csv --joint elbow_gamma"),
                  "constant");
  const std::string short_rec = Write(dir, "short.csv", "t,elbow_gamma\n0,1\n0.022,1.1\n0.044,1.3\n0.066,1.2\n0.088,1\n0.11,0.9\n0.132,0.95\n0.154,1\n0.176,1.1\n");
  ExpectUserError(Exec("ami adapt --default " + d + " --person " + short_rec), "short.csv: 9 samples are shorter than one default cycle");
  ExpectUserError(Exec("ami adapt --default " + d + " --person " + kAmi + "slow_01.csv --alpha-range 2,1"),
                  "alpha: need 0 <= alpha_min <= alpha_max");
  const std::string bad_json = Write(dir, "bad.json", "{\"format\": \"teachbench-fourier\", \"version\": 1}");
  ExpectUserError(Exec("ami adapt --default " + bad_json + " --person " + kAmi + "slow_01.csv"), "bad.json: line 1: sample_period_s: missing");
}

TEST(AmiCli, GenerateWritesTheBundle) {
  tb::TempDir dir;
  RunResult r = Exec("ami generate --out " + dir.path() + " --seed 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "subjects.json"));
  EXPECT_TRUE(fs::exists(dir / "weighted_07.csv"));
  std::ifstream a(dir / "slow_05.csv"), b(kAmi + "slow_05.csv");
  std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_TRUE(sa == sb);
}

TEST(AmiCli, TableHasThePapersNumbersBesideOurs) {
  RunResult r = Exec("ami table --group slow --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_EQ(j["subjects"].size(), 11u);
  EXPECT_DOUBLE_EQ(j["subjects"][0]["paper_decrease_percent"].get<double>(), 92.4);  // Table 3, subject 1
  EXPECT_NEAR(j["paper_mean_decrease_percent"].get<double>(), 809.2 / 11, 1e-9);
  EXPECT_DOUBLE_EQ(j["paper_text_mean_decrease_percent"].get<double>(), 78.0);
  for (const json& s : j["subjects"]) {
    EXPECT_GT(s["decrease_percent"].get<double>(), 0.0);
    EXPECT_LT(s["w"].get<double>(), 0.11);  // slower than the default
  }
  r = Exec("ami table --group fast --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  ASSERT_EQ(j["subjects"].size(), 6u);
  EXPECT_DOUBLE_EQ(j["subjects"][3]["paper_decrease_percent"].get<double>(), 44.1);  // Table 4, subject 4
  r = Exec("ami table --group weighted");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("weighted_07"), std::string::npos);
  ExpectUserError(Exec("ami table --group medium"), "--group: expected slow, fast or weighted");
}

TEST(AmiCli, SodtwSegmentsAndWeights) {
  RunResult r = Exec("ami sodtw " + kAmi + "default_hammering.csv " + kAmi + "fast_02.csv --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j["segments"].is_array());
  EXPECT_GE(j["segments"].size(), 5u);  // a fast person: many cycles in 171 samples
  EXPECT_EQ(j["segments"][0]["start"], 0);
  int next = 0;
  double sum = 0.0;
  int complete = 0;
  for (const json& s : j["segments"]) {
    EXPECT_EQ(s["start"].get<int>(), next);  // segments tile the recording
    next += s["length"].get<int>();
    // eq. (2): the segment cost is the weighted sum of the joint costs.
    double d = 0.0;
    for (auto& [name, k] : j["weights"].items()) d += k.get<double>() * s["joint_costs"][name].get<double>();
    EXPECT_NEAR(s["cost"].get<double>(), d, 1e-9);
    if (s["complete"].get<bool>()) {
      sum += s["cost"].get<double>();
      ++complete;
    }
  }
  EXPECT_EQ(next, 171);
  EXPECT_NEAR(j["cost"].get<double>(), sum / complete, 1e-9);
  // Range weights: the hammering elbow dominates, the small joints are left out.
  EXPECT_GT(j["weights"]["elbow_gamma"].get<double>(), 0.5);
  EXPECT_EQ(j["weights"]["shoulder_beta"].get<double>(), 0.0);

  r = Exec("ami sodtw " + kAmi + "default_hammering.csv " + kAmi + "fast_02.csv --joints elbow_gamma,shoulder_alpha --weights 0.7,0.3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_DOUBLE_EQ(json::parse(r.out)["weights"]["shoulder_alpha"].get<double>(), 0.3);
  ExpectUserError(Exec("ami sodtw " + kAmi + "default_hammering.csv " + kAmi + "fast_02.csv --joints knee"),
                  "default_hammering.csv: --joints: no column 'knee'");
  ExpectUserError(Exec("ami sodtw " + kAmi + "default_hammering.csv " + kAmi + "fast_02.csv --weights 1,2"),
                  "--weights: expected 4 comma-separated numbers");
}

TEST(AmiCli, FuzzyPapersExample) {
  RunResult r = Exec("ami fuzzy --cost 25.8 --range 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_NEAR(j["amplitude"].get<double>(), 1.15, 0.02);  // Multi-Joint AMI, n.d.: x1.15
  EXPECT_NEAR(j["frequency"].get<double>(), 0.8, 0.02);   // and x0.8
  r = Exec("ami fuzzy --cost 45 --range 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_LT(j["amplitude"].get<double>(), 1.0);
  EXPECT_GT(j["frequency"].get<double>(), 1.0);
  tb::TempDir dir;
  const std::string bad = Write(dir, "rules.json", "{\"format\": \"teachbench-fuzzy-rules\", \"version\": 1, \"inputs\": 3}");
  ExpectUserError(Exec("ami fuzzy --cost 1 --range 1 --rules " + bad), "rules.json: line 1: inputs: expected an array");
  ExpectUserError(Exec("ami fuzzy --cost -1 --range 1"), "--cost: must be a finite number >= 0");
}

}  // namespace

namespace {

// Multi-Joint AMI's commands: Table II, a small GRU trained, generated, tabled and
// run in the loop; bad input one line, exit 2.
TEST(AmiCli, CostsJsonIsTableTwoOrdered) {
  const RunResult r = Exec("ami costs --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["modes"].size(), 3u);
  EXPECT_EQ(j["modes"][0]["mode"], "slow");
  EXPECT_EQ(j["modes"][1]["paper_mean"], 32.46);
  EXPECT_GT(j["modes"][0]["mean"].get<double>(), j["modes"][1]["mean"].get<double>());
  EXPECT_GT(j["modes"][1]["mean"].get<double>(), j["modes"][2]["mean"].get<double>());
  EXPECT_EQ(j["weights"]["shoulder_beta"], 0.0);
}

TEST(AmiCli, GruTrainGenerateTableAndTheLoop) {
  tb::TempDir tmp;
  const std::string model = tmp / "m";
  RunResult r =
      Exec("ami gru train --out " + model + " --subjects 1 --epochs 2 --hidden 8 --batch 27 --input-noise 0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["epochs"], 2);
  EXPECT_EQ(j["sequences"], 27);
  EXPECT_EQ(j["loss"].size(), 2u);
  EXPECT_NE(r.err.find("epoch 2/2"), std::string::npos) << r.err;  // the progress bar
  EXPECT_TRUE(fs::exists(model + ".pt") && fs::exists(model + ".json") && fs::exists(model + ".generator.json"));
  std::ifstream gen(model + ".generator.json");
  EXPECT_EQ(json::parse(gen)["training"]["input_noise"], 0.2);
  r = Exec("ami fist-bump --out " + (tmp / "fb"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string person = tmp / "fb/subject_12_normal.csv";
  r = Exec("ami gru generate --model " + model + " --inputs " + person + " --amplitude 1.15 --frequency 0.8 --out " +
           (tmp / "ref.csv") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_EQ(j["samples"], 180);
  EXPECT_EQ(j["inputs"].size(), 13u);
  std::ifstream ref(tmp / "ref.csv");
  std::string header;
  std::getline(ref, header);
  EXPECT_EQ(header, "t,shoulder_alpha,shoulder_beta,elbow_theta,elbow_gamma");
  r = Exec("ami gru table --model " + model + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 5u);
  EXPECT_EQ(j["rows"][4]["variation"], "higher_range_slower");
  EXPECT_EQ(j["rows"][0]["paper"][1], 0.06);
  r = Exec("ami multijoint --model " + model + " --person " + person + " --seconds 3 --json --out " + (tmp / "run"));
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_GE(j["segments"].size(), 1u);
  EXPECT_TRUE(fs::exists(tmp / "run/ami_segments.bin"));
  // a skeleton person, retargeted onto Zeno's arm (a waver: far from a fist bump, so easier)
  r = Exec("skeleton generate --motion waving --frames 240 --subject 4 --seed 4 --out " + (tmp / "s4.skeleton"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = Exec("ami multijoint --person " + (tmp / "s4.skeleton") + " --skeleton-trim 0.7 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  ASSERT_GE(j["segments"].size(), 1u);
  EXPECT_LT(j["final"]["amplitude"].get<double>(), 1.0);
  // bad input
  ExpectUserError(Exec("ami gru train --out " + model + " --epochs 0"), "--epochs: must be");
  ExpectUserError(Exec("ami gru train --out " + model + " --subjects 0-3"), "--subjects");
  ExpectUserError(Exec("ami gru train --out " + model + " --lr-schedule linear"), "--lr-schedule");
  ExpectUserError(Exec("ami gru train --out " + model + " --input-noise -1"), "--input-noise: must be from 0 to 10");
  ExpectUserError(Exec("ami gru train --out " + model + " --input-noise nan"), "--input-noise");
  ExpectUserError(Exec("ami gru generate --model " + (tmp / "none") + " --inputs 1,2 --out x.csv"), "none.generator.json");
  ExpectUserError(Exec("ami gru generate --model " + model + " --inputs 1,2 --out x.csv"), "--inputs");
  ExpectUserError(Exec("ami gru table --model " + model + " --subjects x"), "--subjects");
  const std::string bad = Write(tmp, "bad.csv", "t,shoulder_alpha\n0,1\n0.022,nan\n");
  ExpectUserError(Exec("ami multijoint --model " + model + " --person " + bad), "bad.csv: line 3");
  ExpectUserError(Exec("ami multijoint --model " + model + " --person " + person + " --patience 0"), "--patience");
}

// The bundled multi-joint script as docs/replay.md runs it: nine runs (three
// test subjects at each speed) in two worker processes. Each run's first
// person cycle is measured against the same start reference (the GRU's normal
// bump), so the class means of its cost order as Table II does: fast < normal <
// slow; every compounded factor stays in [0.5, 1.6].
TEST(AmiCli, TheMultiJointScriptSweepsTheClassesInTwoWorkers) {
  tb::TempDir tmp;
  const std::string out = tmp / "mj";
  const RunResult r = Exec("replay " + std::string(TB_ASSETS_DIR) + "/scripts/ami_multijoint.json --out " + out + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const json sweep = json::parse(std::ifstream(out + "/summary.json"));
  ASSERT_EQ(sweep["count"], 9);
  ASSERT_EQ(sweep["ok"], 9);
  std::map<std::string, std::vector<double>> first;  // class -> first-cycle costs
  std::map<std::string, std::map<std::string, double>> by_subject;  // subject -> class -> first cost
  for (const json& run : sweep["runs"]) {
    ASSERT_EQ(run["status"], "ok") << run.dump();
    const std::string sw = run["sweep"].get<std::string>();  // driver.person = "../ami/fist_bump/subject_11_slow.csv"
    const size_t at = sw.find("subject_");
    ASSERT_NE(at, std::string::npos) << sw;
    const std::string subject = sw.substr(at + 8, 2);
    const std::string cls = sw.substr(at + 11, sw.find(".csv") - at - 11);
    const json& segs = run["driver"]["segments"];
    ASSERT_GE(segs.size(), 3u) << sw;
    for (const json& g : segs) {
      EXPECT_GT(g["cost"].get<double>(), 0.0) << sw;
      for (const char* k : {"amplitude_total", "frequency_total"}) {
        EXPECT_GE(g[k].get<double>(), 0.5) << sw << " " << k;
        EXPECT_LE(g[k].get<double>(), 1.6) << sw << " " << k;
      }
    }
    EXPECT_GE(run["driver"]["references"].get<int>(), 2) << sw;
    EXPECT_TRUE(fs::exists(run["dir"].get<std::string>() + "/ami_segments.bin")) << sw;
    first[cls].push_back(segs[0]["cost"].get<double>());
    by_subject[subject][cls] = segs[0]["cost"].get<double>();
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / double(v.size());
  };
  ASSERT_EQ(first["slow"].size(), 3u);
  ASSERT_EQ(first["normal"].size(), 3u);
  ASSERT_EQ(first["fast"].size(), 3u);
  EXPECT_LT(mean(first["fast"]), mean(first["normal"]));
  EXPECT_LT(mean(first["normal"]), mean(first["slow"]));
  for (auto& [subject, c] : by_subject) {  // slow is the hardest for each of them
    EXPECT_GT(c["slow"], c["normal"]) << "subject " << subject;
    EXPECT_GT(c["slow"], c["fast"]) << "subject " << subject;
  }
}

}  // namespace
