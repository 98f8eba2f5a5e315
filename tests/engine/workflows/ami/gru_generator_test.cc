#include "engine/workflows/ami/gru_generator.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/workflows/ami/multijoint.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

// A small generator so training takes seconds: 2 GRU layers of 16 (the
// 5-layer default is the CLI's), subject 1's 27 sequences.
AmiGruTrainOptions Small(int epochs) {
  AmiGruTrainOptions o;
  o.epochs = epochs;
  o.batch = 27;
  o.lr = 1e-2;
  o.gru_layers = 2;
  o.gru_hidden = 16;
  o.dense_hidden = 16;
  o.input_noise = 0.0;  // these tests measure the fit to the training set itself
  return o;
}

double Rmse(const AmiGruGenerator& g, const AmiGruDataset& d) {
  double sum = 0.0, n = 0.0;
  for (int i = 0; i < d.size(); ++i) {
    const Eigen::MatrixXd y = g.generate(d.inputs.row(i).transpose(), kFistBumpSamples);
    sum += (y - d.targets[size_t(i)]).squaredNorm();
    n += double(d.targets[size_t(i)].size());
  }
  return std::sqrt(sum / n);
}

bool SameWeights(const AmiGruGenerator& a, const AmiGruGenerator& b) {
  const auto pa = a.network().parameters(), pb = b.network().parameters();
  if (pa.size() != pb.size()) return false;
  for (size_t i = 0; i < pa.size(); ++i)
    if (pa[i].values != pb[i].values) return false;
  return true;
}

TEST(FistBumpTrainingSet, TenSubjectsThreeSpeedsNineResamplings) {
  const AmiGruDataset d = FistBumpTrainingSet();
  EXPECT_EQ(d.size(), 10 * 3 * 9);
  EXPECT_EQ(d.inputs.cols(), 13);  // 2 amplitudes x 4 joints, w, 4 ranges
  EXPECT_EQ(d.targets[0].rows(), 180);
  EXPECT_EQ(d.targets[0].cols(), 4);
  EXPECT_EQ(d.labels[0], "s01 slow a0.80_f0.80");
  // the resampled frequency is the recording's times the factor: rows 0..8 are
  // subject 1 slow at f 0.8 (a 0.8, 1, 1.2), 1 and 1.25
  const double w08 = FeatureFrequency(d.inputs.row(0).transpose(), 4), w1 = FeatureFrequency(d.inputs.row(3).transpose(), 4);
  EXPECT_NEAR(w08 / w1, 0.8, 0.01);
  // the range of gamma scales with the amplitude factor
  EXPECT_NEAR(d.inputs(5, 12) / d.inputs(4, 12), 1.2, 0.01);
  EXPECT_EQ(ParseSubjectList("1-3,7", "--subjects"), (std::vector<int>{1, 2, 3, 7}));
  EXPECT_THROW(ParseSubjectList("0-4", "--subjects"), UserError);
  EXPECT_THROW(ParseSubjectList("x", "--subjects"), UserError);
}

// Trained on one subject's 27 sequences (3 speeds x 9 resamplings), the
// generator reproduces them: the RMSE over all joints falls from 0.19 rad
// (the mean motion's) to under 0.04 rad (the targets hold 0.01-0.025 rad of
// noise of their own). The GRU sits on a plateau for ~100 epochs before it
// finds the oscillation (measured here: 0.18 rad at 100, 0.033 at 200, 0.030
// at 250), hence 250 epochs.
TEST(AmiGru, LearnsOneSubjectsFistBumps) {
  TB_SKIP_WITHOUT_TORCH();
  const AmiGruDataset d = FistBumpTrainingSet({1});
  AmiGruTraining t(d, Small(0));
  const double before = Rmse(t.generator(), d);
  for (int e = 0; e < 250; ++e) t.epoch();
  const double after = Rmse(t.generator(), d);
  EXPECT_GT(before, 0.15);
  EXPECT_LT(after, 0.04) << "RMSE (rad) over the 27 training sequences, all joints";
  EXPECT_LT(t.losses().back(), 0.25 * t.losses().front());
}

TEST(AmiGru, SameSeedSameWeightsAndFilesRoundTrip) {
  TB_SKIP_WITHOUT_TORCH();
  const AmiGruDataset d = FistBumpTrainingSet({2});
  auto run = [&](unsigned long long seed) {
    AmiGruTrainOptions o = Small(3);
    o.batch = 9;
    o.seed = seed;
    return TrainAmiGru(d, o);
  };
  const AmiGruGenerator a = run(4), b = run(4), c = run(5);
  EXPECT_TRUE(SameWeights(a, b));
  EXPECT_FALSE(SameWeights(a, c));
  EXPECT_EQ(a.training_loss, b.training_loss);
  TempDir tmp;
  const std::string stem = tmp / "g";
  a.save(stem);
  const AmiGruGenerator l = AmiGruGenerator::Load(stem);
  const Eigen::VectorXd f = d.inputs.row(4).transpose();
  EXPECT_EQ(l.generate(f), a.generate(f));
  EXPECT_EQ(l.training_loss, a.training_loss);
  EXPECT_EQ(l.kappa(), a.kappa());
}

// The training's input noise (AmiGruTrainOptions::input_noise): N(0, sigma)
// on every feature but w, which stays exact; sigma 0 changes and draws nothing.
TEST(AmiGru, InputNoiseHasTheAskedSpreadAndLeavesWExact) {
  const int rows = 4000, cols = 13, w = 8;
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(rows, cols, 2.0);
  AmiDraws draws(3), fresh(3);
  AddGruInputNoise(x, w, 0.0, draws);
  EXPECT_TRUE((x.array() == 2.0).all());
  EXPECT_EQ(draws.uniform(), fresh.uniform());  // nothing drawn
  AddGruInputNoise(x, w, 0.3, draws);
  for (int c = 0; c < cols; ++c) {
    const Eigen::ArrayXd d = x.col(c).array() - 2.0;
    const double mean = d.mean(), sd = std::sqrt((d - mean).square().sum() / (rows - 1));
    if (c == w) {
      EXPECT_TRUE((d == 0.0).all());
      continue;
    }
    // 4000 draws: the mean's standard error 0.0047, the sd's 0.0034
    EXPECT_NEAR(mean, 0.0, 0.02) << c;
    EXPECT_NEAR(sd, 0.3, 0.015) << c;
  }
  // training with it: deterministic, not the noiseless weights, recorded in the file
  TB_SKIP_WITHOUT_TORCH();
  const AmiGruDataset d = FistBumpTrainingSet({2});
  auto run = [&](double noise) {
    AmiGruTrainOptions o = Small(3);
    o.batch = 9;
    o.input_noise = noise;
    return TrainAmiGru(d, o);
  };
  const AmiGruGenerator a = run(0.3), b = run(0.3), c = run(0.0);
  EXPECT_TRUE(SameWeights(a, b));
  EXPECT_FALSE(SameWeights(a, c));
  TempDir tmp;
  a.save(tmp / "a");
  EXPECT_EQ(AmiGruGenerator::Load(tmp / "a").training_input_noise, 0.3);
  c.save(tmp / "c");
  EXPECT_EQ(ReadFile(tmp / "c.generator.json").find("input_noise"), std::string::npos);  // files as before
  AmiGruTrainOptions bad = Small(1);
  bad.input_noise = std::nan("");
  try {
    TrainAmiGru(d, bad);
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("input_noise"), std::string::npos) << e.what();
  }
}

// The learning-rate schedules per epoch, and a cosine run: deterministic,
// not the constant rate's weights, the schedule kept in the file.
TEST(AmiGru, LearningRateSchedules) {
  AmiGruTrainOptions o;
  o.epochs = 150;
  o.lr = 3e-3;
  EXPECT_EQ(o.lr_schedule, "cosine");  // the default
  o.lr_schedule = "constant";
  for (int e : {0, 70, 149}) EXPECT_EQ(AmiGruLearningRate(o, e), 3e-3);
  o.lr_schedule = "cosine";
  EXPECT_DOUBLE_EQ(AmiGruLearningRate(o, 0), 3e-3);
  EXPECT_DOUBLE_EQ(AmiGruLearningRate(o, 149), 3e-3 * 0.02);
  EXPECT_NEAR(AmiGruLearningRate(o, 74), 3e-3 * (0.02 + 0.98 * 0.5 * (1 + std::cos(M_PI * 74 / 149))), 1e-15);
  for (int e = 1; e < 150; ++e) EXPECT_LT(AmiGruLearningRate(o, e), AmiGruLearningRate(o, e - 1)) << e;
  o.lr_schedule = "step";
  EXPECT_EQ(AmiGruLearningRate(o, 74), 3e-3);
  EXPECT_EQ(AmiGruLearningRate(o, 75), 1.5e-3);
  EXPECT_EQ(AmiGruLearningRate(o, 113), 0.75e-3);
  EXPECT_EQ(AmiGruLearningRate(o, 135), 3e-3 * 0.02);
  TB_SKIP_WITHOUT_TORCH();
  const AmiGruDataset d = FistBumpTrainingSet({2});
  auto run = [&](const std::string& schedule) {
    AmiGruTrainOptions t = Small(3);
    t.batch = 9;
    t.lr_schedule = schedule;
    return TrainAmiGru(d, t);
  };
  const AmiGruGenerator a = run("cosine"), b = run("cosine"), c = run("constant");
  EXPECT_TRUE(SameWeights(a, b));
  EXPECT_FALSE(SameWeights(a, c));
  EXPECT_EQ(a.training_loss[0], c.training_loss[0]);  // the first epoch runs at lr in both
  TempDir tmp;
  a.save(tmp / "g");
  EXPECT_EQ(AmiGruGenerator::Load(tmp / "g").training_lr_schedule, "cosine");
  c.save(tmp / "c");
  EXPECT_EQ(ReadFile(tmp / "c.generator.json").find("lr_schedule"), std::string::npos);  // files as before
  AmiGruTrainOptions bad = Small(1);
  bad.lr_schedule = "linear";
  try {
    TrainAmiGru(d, bad);
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("lr_schedule"), std::string::npos) << e.what();
  }
}

TEST(AmiGru, BadFilesAndInputsAreOneLineErrors) {
  TB_SKIP_WITHOUT_TORCH();
  const AmiGruDataset d = FistBumpTrainingSet({3});
  const AmiGruGenerator g = TrainAmiGru(d, Small(1));
  TempDir tmp;
  const std::string stem = tmp / "g";
  g.save(stem);
  const std::string text = ReadFile(stem + ".generator.json");
  auto expectError = [&](const std::string& edited, const std::string& part) {
    WriteFileAtomic(stem + ".generator.json", edited);
    try {
      AmiGruGenerator::Load(stem);
      ADD_FAILURE() << "no error; expected " << part;
    } catch (const UserError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(part), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = text;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  expectError(replaced("\"version\": 1", "\"version\": 9"), "g.generator.json: line");
  expectError(replaced("\"input_scale\": [", "\"input_scale\": [0, "), "input_scale");
  expectError(text.substr(0, text.size() / 2), "g.generator.json");
  expectError(replaced("\"teachbench-ami-gru\"", "\"teachbench-dmp\""), "format");
  WriteFileAtomic(stem + ".generator.json", text);
  EXPECT_THROW(g.generate(Eigen::VectorXd::Zero(5)), UserError);
  EXPECT_THROW(g.generate(Eigen::VectorXd::Constant(13, NAN)), UserError);
  EXPECT_THROW(AmiGruGenerator::Load(tmp / "missing"), UserError);
}

// The Python twin (python/ami_gru.py over Debian's python3-torch) loads the
// files and generates the same angles to 1e-6 rad.
TEST(AmiGru, PythonTwinGeneratesTheSameAngles) {
  TB_SKIP_WITHOUT_TORCH();
  if (std::string(TB_PYTHON3_TORCH).empty()) GTEST_SKIP() << "no python3 with torch found at configure time";
  const AmiGruDataset d = FistBumpTrainingSet({4});
  AmiGruTrainOptions o = Small(2);
  o.gru_layers = 5;  // the paper's depth: 5 GRU + 5 dense layers
  const AmiGruGenerator g = TrainAmiGru(d, o);
  TempDir tmp;
  g.save(tmp / "g");
  const Eigen::VectorXd f = d.inputs.row(7).transpose();
  std::ostringstream in;
  in.precision(17);
  for (int i = 0; i < f.size(); ++i) in << f[i] << (i + 1 < f.size() ? "," : "\n");
  WriteFileAtomic(tmp / "in.csv", in.str());
  WriteFileAtomic(tmp / "script.py", R"(
import torch, ami_gru
torch.set_num_threads(1)
g = ami_gru.load('g')
f = torch.tensor([float(v) for v in open('in.csv').read().split(',')], dtype=torch.float64)
y = g.generate(f, 180)
with open('out.csv', 'w') as o:
    for row in y.tolist():
        o.write(','.join(repr(v) for v in row) + '\n')
)");
  const std::string cmd = "cd '" + tmp.path() + "' && PYTHONPATH='" + std::string(TB_SOURCE_DIR) + "/python' '" +
                          TB_PYTHON3_TORCH + "' script.py > python.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(tmp / "python.log");
  const Eigen::MatrixXd ours = g.generate(f, 180);
  std::istringstream out(ReadFile(tmp / "out.csv"));
  int r = 0;
  double worst = 0.0;
  for (std::string line; std::getline(out, line); ++r) {
    std::istringstream cells(line);
    int c = 0;
    for (std::string cell; std::getline(cells, cell, ','); ++c) worst = std::max(worst, std::abs(std::stod(cell) - ours(r, c)));
    EXPECT_EQ(c, 4);
  }
  EXPECT_EQ(r, 180);
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

// The bundled generator (assets/ami/models/fist_bump, `ami gru train` with the
// defaults: 150 epochs, the cosine learning-rate schedule, input noise 0.3)
// on Multi-Joint AMI, n.d., Table III's variations, against two independent
// baselines and the paper:
// - "unadapted": the robot's normal fist bump played unchanged (what the
//   GRU's adaptation replaces). The GRU must follow every variation more
//   closely on both dominant joints.
// - "template": what the GRU's inputs allow at best, worked out without a
//   network: the robot's own fist-bump series at the recording's w, scaled to
//   the recording's range per joint, with the training subjects' mean lag and
//   mean offset (a subject's own lag and offset are not in the inputs). The
//   GRU's mean RMSE must stay within 1.5 times the template's.
// - the paper's RMSEs span 0.02-0.07: every one of ours must be under 0.07.
// Each bound is broken by the generator trained without input noise (its
// slower row: 0.089, 0.083).
TEST(AmiGru, BundledGeneratorOnTableThree) {
  TB_SKIP_WITHOUT_TORCH();
  const AmiGruGenerator g = AmiGruGenerator::Load(std::string(TB_ASSETS_DIR) + "/ami/models/fist_bump");
  const AmiGruTable t = AmiGruTableThree(g);
  EXPECT_EQ(t.first_joint, "elbow_gamma");
  EXPECT_EQ(t.second_joint, "shoulder_alpha");
  const FourierMotion ref = FistBumpReference(FistBumpSpeed::kNormal, kFistBumpSamples);
  const Eigen::MatrixXd normal = ref.sample();
  const std::vector<FistBumpSubject> subjects = FistBumpSubjects();
  const int normal_mode = static_cast<int>(FistBumpSpeed::kNormal);
  double lag = 0.0;
  Eigen::Vector4d offset = Eigen::Vector4d::Zero();
  for (int k = 1; k <= kFistBumpTrainSubjects; ++k) {
    lag += subjects[size_t(k - 1)].lag_rad[normal_mode] / kFistBumpTrainSubjects;
    offset += subjects[size_t(k - 1)].offset / kFistBumpTrainSubjects;
  }
  auto template_motion = [&](const Eigen::MatrixXd& recording) {
    const Eigen::VectorXd f = g.features(recording, "recording");
    const double w = FeatureFrequency(f, 4);
    Eigen::MatrixXd out(kFistBumpSamples, 4);
    for (int j = 0; j < 4; ++j) {
      const FourierSeries& s = ref.joints[size_t(j)].series;
      const double range = normal.col(j).maxCoeff() - normal.col(j).minCoeff();
      for (int i = 0; i < kFistBumpSamples; ++i)
        out(i, j) = s.a0 + offset[j] + f[9 + j] / range * s.bracket(w * i - lag);
    }
    return out;
  };
  auto rmse = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int j) {
    return std::sqrt((a.col(j) - b.col(j)).squaredNorm() / kFistBumpSamples);
  };
  ASSERT_EQ(t.rows.size(), 5u);
  double mean = 0.0, template_mean = 0.0;
  for (const AmiGruTableRow& row : t.rows) {
    double base_first = 0.0, base_second = 0.0, tmpl_first = 0.0, tmpl_second = 0.0;
    for (int k = 11; k <= 15; ++k) {
      const JointRecording r = GenerateFistBump(subjects[size_t(k - 1)], FistBumpSpeed::kNormal, row.amplitude, row.frequency,
                                                kFistBumpSamples);
      const Eigen::MatrixXd tm = template_motion(r.angles);
      base_first += rmse(normal, r.angles, 3) / 5;
      base_second += rmse(normal, r.angles, 0) / 5;
      tmpl_first += rmse(tm, r.angles, 3) / 5;
      tmpl_second += rmse(tm, r.angles, 0) / 5;
    }
    std::printf("%-20s gru %.3f %.3f  template %.3f %.3f  unadapted %.3f %.3f  paper %.2f %.2f\n", row.variation.c_str(),
                row.rmse_first, row.rmse_second, tmpl_first, tmpl_second, base_first, base_second, row.paper_first,
                row.paper_second);
    EXPECT_LT(row.rmse_first, base_first) << row.variation;
    EXPECT_LT(row.rmse_second, base_second) << row.variation;
    EXPECT_LT(row.rmse_first, 0.07) << row.variation;
    EXPECT_LT(row.rmse_second, 0.07) << row.variation;
    mean += (row.rmse_first + row.rmse_second) / 10;
    template_mean += (tmpl_first + tmpl_second) / 10;
  }
  std::printf("mean of the ten: gru %.4f, template %.4f\n", mean, template_mean);
  EXPECT_LT(mean, 1.5 * template_mean);
  EXPECT_EQ(g.training_lr_schedule, "cosine");
  EXPECT_EQ(g.training_input_noise, 0.3);
  EXPECT_EQ(g.training_loss.size(), 150u);
}

// The generator file alone (no torch): a training subject of 1e300 was cast to
// int, undefined behaviour (UBSan's report on a mutated fist_bump.generator.json).
TEST(AmiGru, GeneratorFileSubjectsAreWholeNumbers) {
  const std::string path = std::string(TB_ASSETS_DIR) + "/ami/models/fist_bump.generator.json";
  const std::string text = ReadFile(path);
  const AmiGruGeneratorFile f = AmiGruGeneratorFileFromJson(text, "g.generator.json");
  EXPECT_EQ(f.joints.size(), 4u);
  nlohmann::json j = nlohmann::json::parse(text);
  for (const char* bad : {"1e300", "2.5", "0"}) {
    j["training"]["subjects"] = nlohmann::json::parse(std::string("[") + bad + "]");
    try {
      AmiGruGeneratorFileFromJson(j.dump(1), "g.generator.json");
      ADD_FAILURE() << "no error for subject " << bad;
    } catch (const UserError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("g.generator.json: line ", 0), 0u) << m;
      EXPECT_NE(m.find("training.subjects[0]"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace tb
