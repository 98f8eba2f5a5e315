#include "engine/workflows/ami/gru_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/learning/backend.h"
#include "engine/learning/model_files.h"
#include "engine/motion/sodtw.h"
#include "engine/workflows/ami/multijoint.h"
#include "engine/workflows/ami/people.h"

namespace tb {

namespace {

constexpr const char* kFormat = "teachbench-ami-gru";

std::string SubjectLabel(int subject, FistBumpSpeed speed, const std::string& variation) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "s%02d %s %s", subject, FistBumpSpeedName(speed), variation.c_str());
  return buf;
}

// Mean and standard deviation per column (a floor keeps a constant column finite).
void Standardise(const Eigen::MatrixXd& x, Eigen::VectorXd& mean, Eigen::VectorXd& scale) {
  mean = x.colwise().mean().transpose();
  scale.resize(x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const double var = (x.col(c).array() - mean[c]).square().mean();
    scale[c] = std::max(std::sqrt(var), 1e-6);
  }
}

nlohmann::json Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// splitmix64: the mini-batch order, the same on every platform.
unsigned long long Next(unsigned long long& s) {
  unsigned long long z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<int> ParseSubjectList(const std::string& text, const std::string& place) {
  std::vector<int> out;
  if (text == "all") {
    for (int k = 1; k <= kFistBumpSubjects; ++k) out.push_back(k);
    return out;
  }
  std::stringstream ss(text);
  std::string item;
  auto number = [&](const std::string& s) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < 1 || v > kFistBumpSubjects)
      ThrowUserError(place, "", "expected subject numbers 1.." + std::to_string(kFistBumpSubjects) +
                                    " as '1-10' or '1,3,5' or 'all', got '" + text + "'");
    return static_cast<int>(v);
  };
  while (std::getline(ss, item, ',')) {
    const size_t dash = item.find('-');
    if (dash == std::string::npos) {
      out.push_back(number(item));
    } else {
      const int a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
      if (b < a) ThrowUserError(place, "", "range '" + item + "' runs backwards");
      for (int k = a; k <= b; ++k) out.push_back(k);
    }
  }
  if (out.empty()) ThrowUserError(place, "", "no subjects in '" + text + "'");
  return out;
}

AmiGruDataset FistBumpTrainingSet(const std::vector<int>& subjects_in, unsigned long long seed) {
  std::vector<int> subjects = subjects_in;
  if (subjects.empty())
    for (int k = 1; k <= kFistBumpTrainSubjects; ++k) subjects.push_back(k);
  const std::vector<FistBumpSubject> all = FistBumpSubjects(seed);
  const std::vector<MotionVariation> grid = TrainingVariations();
  AmiGruDataset d;
  d.joints = kZenoArmJoints;
  d.phase_joint = 3;  // elbow_gamma: the widest joint of the fist bump
  const int J = static_cast<int>(d.joints.size());
  std::vector<Eigen::VectorXd> rows;
  for (int k : subjects) {
    if (k < 1 || k > kFistBumpSubjects) ThrowUserError("--subjects", "", "no subject " + std::to_string(k));
    for (int m = 0; m < 3; ++m) {
      const FistBumpSpeed speed = static_cast<FistBumpSpeed>(m);
      const JointRecording rec = GenerateFistBump(all[static_cast<size_t>(k - 1)], speed);
      for (const MotionVariation& v : grid) {
        Eigen::MatrixXd y = ResampleMotion(rec.angles, v.frequency, v.amplitude, kFistBumpSamples);
        rows.push_back(GruInputFeatures(y, d.phase_joint, SubjectLabel(k, speed, v.name)));
        d.targets.push_back(std::move(y));
        d.labels.push_back(SubjectLabel(k, speed, v.name));
      }
    }
  }
  d.inputs.resize(static_cast<Eigen::Index>(rows.size()), GruFeatureCount(J));
  for (size_t i = 0; i < rows.size(); ++i) d.inputs.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return d;
}

// ---- the generator -------------------------------------------------------------------

AmiGruGenerator::AmiGruGenerator(GruRegressor network, std::vector<std::string> joints, int phase_joint,
                                 Eigen::VectorXd input_mean, Eigen::VectorXd input_scale, Eigen::VectorXd output_mean,
                                 Eigen::VectorXd output_scale, Eigen::VectorXd kappa)
    : network_(std::move(network)),
      joints_(std::move(joints)),
      phase_joint_(phase_joint),
      input_mean_(std::move(input_mean)),
      input_scale_(std::move(input_scale)),
      output_mean_(std::move(output_mean)),
      output_scale_(std::move(output_scale)),
      kappa_(std::move(kappa)) {}

Eigen::MatrixXd AmiGruGenerator::generate(const Eigen::Ref<const Eigen::VectorXd>& f, int steps) const {
  if (f.size() != input_mean_.size())
    ThrowUserError("gru generate", "", "expected " + std::to_string(input_mean_.size()) + " inputs, got " +
                                           std::to_string(f.size()));
  if (!f.allFinite()) ThrowUserError("gru generate", "", "the inputs must be finite");
  if (steps < 1 || steps > 100000) ThrowUserError("gru generate", "", "steps must be in 1..100000");
  const Eigen::VectorXd x = ((f - input_mean_).array() / input_scale_.array()).matrix();
  Eigen::MatrixXd y = network_.generate(x, steps);
  for (Eigen::Index c = 0; c < y.cols(); ++c) y.col(c) = (y.col(c).array() * output_scale_[c] + output_mean_[c]).matrix();
  return y;
}

Eigen::VectorXd AmiGruGenerator::features(const Eigen::Ref<const Eigen::MatrixXd>& motion,
                                          const std::string& source) const {
  if (motion.cols() != static_cast<Eigen::Index>(joints_.size()))
    ThrowUserError(source, "", "expected " + std::to_string(joints_.size()) + " joint columns, got " +
                                   std::to_string(motion.cols()));
  return GruInputFeatures(motion, phase_joint_, source);
}

void AmiGruGenerator::save(const std::string& stem) const {
  SaveModel(stem, network_);
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kAmiGruFileVersion;
  j["joints"] = joints_;
  j["phase_joint"] = phase_joint_;
  j["samples"] = kFistBumpSamples;
  j["input_layout"] = "per joint the two largest Fourier amplitudes (rad), then w (rad/sample), then per joint the range (rad)";
  j["input_mean"] = Vec(input_mean_);
  j["input_scale"] = Vec(input_scale_);
  j["output_mean"] = Vec(output_mean_);
  j["output_scale"] = Vec(output_scale_);
  j["kappa"] = Vec(kappa_);
  j["training"] = {{"epochs", training_loss.size()}, {"loss", training_loss}, {"subjects", training_subjects},
                   {"seed", training_seed}};
  if (!training_lr_schedule.empty()) j["training"]["lr_schedule"] = training_lr_schedule;
  if (training_input_noise > 0.0) j["training"]["input_noise"] = training_input_noise;
  WriteFileAtomic(stem + ".generator.json", j.dump(1) + "\n");
}

AmiGruGeneratorFile AmiGruGeneratorFileFromJson(const std::string& text, const std::string& source) {
  const JsonDocument doc = JsonDocument::Parse(text, source);
  const JsonValue j = doc.root();
  CheckFormatVersion(j, kFormat, kAmiGruFileVersion);
  AmiGruGeneratorFile f;
  f.joints = j.strings("joints");
  const size_t J = f.joints.size();
  if (J < 1 || J > 64) j.get("joints").fail("expected 1 to 64 joint names");
  f.phase_joint = static_cast<int>(j.integer("phase_joint", 0, 0, static_cast<int64_t>(J) - 1));
  j.integer("samples", kFistBumpSamples, 1, 100000);
  j.string("input_layout", "");
  const Eigen::Index F = GruFeatureCount(static_cast<int>(J));
  auto vec = [&](const char* key, Eigen::Index n, bool positive) {
    const JsonValue v = j.get(key);
    Eigen::VectorXd x = v.asVector(n);
    if (positive)
      for (Eigen::Index i = 0; i < n; ++i)
        if (!(x[i] > 0)) v.fail("every value must be > 0");
    return x;
  };
  f.input_mean = vec("input_mean", F, false);
  f.input_scale = vec("input_scale", F, true);
  f.output_mean = vec("output_mean", static_cast<Eigen::Index>(J), false);
  f.output_scale = vec("output_scale", static_cast<Eigen::Index>(J), true);
  f.kappa = vec("kappa", static_cast<Eigen::Index>(J), false);
  if (const JsonValue t = j.find("training")) {
    t.integer("epochs", 0, 0, INT32_MAX);
    f.training_loss = t.numbers("loss");
    for (const JsonValue& s : t.get("subjects").elements())  // whole numbers: an int cast of 1e300 is undefined
      f.training_subjects.push_back(static_cast<int>(s.asInteger(1, kFistBumpSubjects)));
    f.training_seed = t.has("seed") ? t.get("seed").asUnsigned() : 0;
    f.training_lr_schedule = t.string("lr_schedule", "");
    f.training_input_noise = t.number("input_noise", 0.0, 0.0, 10.0);
    t.finish();
  }
  j.finish();
  return f;
}

AmiGruGenerator AmiGruGenerator::Load(const std::string& stem) {
  const std::string path = stem + ".generator.json";
  AmiGruGeneratorFile f = AmiGruGeneratorFileFromJson(ReadFile(path), path);
  const Eigen::Index F = GruFeatureCount(static_cast<int>(f.joints.size()));
  const int J = static_cast<int>(f.joints.size());
  GruRegressor net = LoadGruRegressor(stem);
  if (net.spec().input_dim != F || net.spec().output_dim != J)
    ThrowUserError(stem + ".json", "input_dim", "the network's " + std::to_string(net.spec().input_dim) + " inputs and " +
                                                    std::to_string(net.spec().output_dim) + " outputs do not fit " +
                                                    path + " (" + std::to_string(F) + " and " + std::to_string(J) + ")");
  AmiGruGenerator g(std::move(net), std::move(f.joints), f.phase_joint, f.input_mean, f.input_scale, f.output_mean,
                    f.output_scale, f.kappa);
  g.training_loss = f.training_loss;
  g.training_subjects = f.training_subjects;
  g.training_seed = f.training_seed;
  g.training_lr_schedule = f.training_lr_schedule;
  g.training_input_noise = f.training_input_noise;
  return g;
}

// ---- training --------------------------------------------------------------------------

AmiGruTraining::AmiGruTraining(const AmiGruDataset& data, const AmiGruTrainOptions& o)
    : data_(data), options_(o), noise_draws_(o.seed * 0x9E3779B97F4A7C15ULL + 7) {
  if (data.size() < 1) ThrowUserError("gru train", "", "no training sequences");
  if (!(o.input_noise >= 0.0 && o.input_noise <= 10.0))
    ThrowUserError("gru train", "input_noise", "must be from 0 to 10 (standard deviations of the standardised inputs)");
  if (o.epochs < 0 || o.batch < 1 || !(o.lr > 0) || !std::isfinite(o.lr) || !(o.velocity_weight >= 0) ||
      o.gru_layers < 1 || o.gru_hidden < 1 || o.dense_hidden < 1)
    ThrowUserError("gru train", "", "epochs >= 0, batch >= 1, lr > 0, velocity weight >= 0 and layer sizes >= 1");
  if (o.lr_schedule != "constant" && o.lr_schedule != "cosine" && o.lr_schedule != "step")
    ThrowUserError("gru train", "lr_schedule", "expected constant, cosine or step, got '" + o.lr_schedule + "'");
  if (!(o.lr_final > 0) || !(o.lr_final <= 1))
    ThrowUserError("gru train", "lr_final", "must be in (0, 1]: the last epoch's share of lr");
  UseOneTorchThread();
  const int J = static_cast<int>(data.joints.size());
  const Eigen::Index steps = data.targets[0].rows();
  Standardise(data.inputs, in_mean_, in_scale_);
  Eigen::MatrixXd all(steps * data.size(), J);
  for (int i = 0; i < data.size(); ++i) {
    if (data.targets[static_cast<size_t>(i)].rows() != steps || data.targets[static_cast<size_t>(i)].cols() != J)
      ThrowUserError("gru train", data.labels.empty() ? "" : data.labels[static_cast<size_t>(i)],
                     "every target needs the same samples and joints");
    all.middleRows(i * steps, steps) = data.targets[static_cast<size_t>(i)];
  }
  Standardise(all, out_mean_, out_scale_);
  // eq. (4)'s kappa: each joint's share of the motion's range (no threshold:
  // every joint is generated, the small ones weigh little)
  kappa_ = RangeWeights(all, 0.0);
  inputs_ = (data.inputs.rowwise() - in_mean_.transpose()).array().rowwise() / in_scale_.transpose().array();
  for (const Eigen::MatrixXd& t : data.targets) {
    Eigen::MatrixXd s = t;
    for (int c = 0; c < J; ++c) s.col(c) = ((t.col(c).array() - out_mean_[c]) / out_scale_[c]).matrix();
    targets_.push_back(std::move(s));
  }
  GruSpec spec;
  spec.input_dim = static_cast<int>(inputs_.cols());
  spec.output_dim = J;
  spec.gru_layers = o.gru_layers;
  spec.gru_hidden = o.gru_hidden;
  spec.dense_hidden = std::vector<int>(4, o.dense_hidden);
  GruTrainOptions to;
  to.lr = o.lr;
  to.velocity_weight = o.velocity_weight;
  to.joint_weights.assign(kappa_.data(), kappa_.data() + kappa_.size());
  trainer_.emplace(GruRegressor(spec, o.seed), to);
  order_.resize(static_cast<size_t>(data.size()));
  for (int i = 0; i < data.size(); ++i) order_[static_cast<size_t>(i)] = i;
  shuffle_state_ = o.seed * 0x2545F4914F6CDD1DULL + 1;
}

AmiGruTraining::~AmiGruTraining() = default;

void AddGruInputNoise(Eigen::Ref<Eigen::MatrixXd> inputs, int exact_column, double sigma, AmiDraws& draws) {
  if (sigma == 0.0) return;
  for (Eigen::Index r = 0; r < inputs.rows(); ++r)
    for (Eigen::Index c = 0; c < inputs.cols(); ++c)
      if (c != exact_column) inputs(r, c) += sigma * draws.normal();
}

double AmiGruLearningRate(const AmiGruTrainOptions& o, int epoch) {
  const int n = std::max(1, o.epochs);
  const double x = n > 1 ? std::clamp(double(epoch) / double(n - 1), 0.0, 1.0) : 0.0;
  if (o.lr_schedule == "cosine") return o.lr * (o.lr_final + (1.0 - o.lr_final) * 0.5 * (1.0 + std::cos(3.14159265358979323846 * x)));
  if (o.lr_schedule == "step") {
    const double e = double(epoch);
    return o.lr * (e >= 0.9 * n ? o.lr_final : e >= 0.75 * n ? 0.25 : e >= 0.5 * n ? 0.5 : 1.0);
  }
  return o.lr;
}

double AmiGruTraining::epoch() {
  if (options_.lr_schedule != "constant") trainer_->setLearningRate(AmiGruLearningRate(options_, epochs_));
  // Fisher-Yates with splitmix64
  for (size_t i = order_.size(); i > 1; --i) std::swap(order_[i - 1], order_[Next(shuffle_state_) % i]);
  double sum = 0.0;
  int batches = 0;
  const int n = static_cast<int>(order_.size()), B = std::min(options_.batch, n);
  std::vector<Eigen::MatrixXd> targets;
  for (int start = 0; start + B <= n; start += B) {  // whole batches (the rest waits for the next order)
    Eigen::MatrixXd in(B, inputs_.cols());
    targets.clear();
    for (int b = 0; b < B; ++b) {
      const int k = order_[static_cast<size_t>(start + b)];
      in.row(b) = inputs_.row(k);
      targets.push_back(targets_[static_cast<size_t>(k)]);
    }
    AddGruInputNoise(in, 2 * static_cast<int>(data_.joints.size()), options_.input_noise, noise_draws_);
    sum += trainer_->step(in, targets).total;
    ++batches;
  }
  ++epochs_;
  const double loss = sum / std::max(1, batches);
  losses_.push_back(loss);
  return loss;
}

AmiGruGenerator AmiGruTraining::generator() const {
  AmiGruGenerator g(trainer_->model(), data_.joints, data_.phase_joint, in_mean_, in_scale_, out_mean_, out_scale_,
                    kappa_);
  g.training_loss = losses_;
  g.training_seed = options_.seed;
  g.training_lr_schedule = options_.lr_schedule == "constant" ? "" : options_.lr_schedule;  // files as before
  g.training_input_noise = options_.input_noise;
  return g;
}

AmiGruGenerator TrainAmiGru(const AmiGruDataset& data, const AmiGruTrainOptions& options,
                            const std::function<void(int, double)>& progress) {
  AmiGruTraining t(data, options);
  for (int e = 0; e < options.epochs; ++e) {
    const double loss = t.epoch();
    if (progress) progress(e + 1, loss);
  }
  return t.generator();
}

// ---- Table III -------------------------------------------------------------------------

AmiGruTable AmiGruTableThree(const AmiGruGenerator& g, const std::vector<int>& subjects_in, unsigned long long seed) {
  std::vector<int> subjects = subjects_in;
  if (subjects.empty())
    for (int k = kFistBumpTrainSubjects + 1; k <= kFistBumpSubjects; ++k) subjects.push_back(k);
  const std::vector<FistBumpSubject> all = FistBumpSubjects(seed);
  // the two dominant joints: the largest kappa first
  const Eigen::VectorXd& kappa = g.kappa();
  std::vector<int> idx(static_cast<size_t>(kappa.size()));
  for (int i = 0; i < kappa.size(); ++i) idx[static_cast<size_t>(i)] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return kappa[a] > kappa[b]; });
  const int first = idx[0], second = idx.size() > 1 ? idx[1] : idx[0];
  // the paper's rows name "first" and "second" joints; we order ours by kappa
  static const double kPaper[5][2] = {{0.05, 0.06}, {0.04, 0.05}, {0.02, 0.04}, {0.03, 0.04}, {0.06, 0.07}};
  AmiGruTable table;
  table.first_joint = g.joints()[static_cast<size_t>(first)];
  table.second_joint = g.joints()[static_cast<size_t>(second)];
  const std::vector<MotionVariation> vars = TableThreeVariations();
  for (size_t v = 0; v < vars.size(); ++v) {
    AmiGruTableRow row;
    row.variation = vars[v].name;
    row.amplitude = vars[v].amplitude;
    row.frequency = vars[v].frequency;
    row.paper_first = kPaper[v][0];
    row.paper_second = kPaper[v][1];
    for (int k : subjects) {
      if (k < 1 || k > kFistBumpSubjects) ThrowUserError("--subjects", "", "no subject " + std::to_string(k));
      const JointRecording rec = GenerateFistBump(all[static_cast<size_t>(k - 1)], FistBumpSpeed::kNormal,
                                                  vars[v].amplitude, vars[v].frequency, kFistBumpSamples);
      const Eigen::MatrixXd out = g.generate(g.features(rec.angles, rec.source), kFistBumpSamples);
      row.rmse_first += std::sqrt((out.col(first) - rec.angles.col(first)).squaredNorm() / kFistBumpSamples);
      row.rmse_second += std::sqrt((out.col(second) - rec.angles.col(second)).squaredNorm() / kFistBumpSamples);
    }
    row.rmse_first /= static_cast<double>(subjects.size());
    row.rmse_second /= static_cast<double>(subjects.size());
    table.rows.push_back(row);
  }
  return table;
}

}  // namespace tb
