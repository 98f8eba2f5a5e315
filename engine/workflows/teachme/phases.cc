#include "engine/workflows/teachme/phases.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/learning/model_files.h"

namespace tb {

using nlohmann::json;

namespace {

std::uint64_t SplitMix(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Fisher-Yates with our own stream: the same order on every platform.
void Shuffle(std::vector<int>& v, std::uint64_t& state) {
  for (size_t i = v.size(); i > 1; --i) {
    const size_t j = size_t(SplitMix(state) % i);
    std::swap(v[i - 1], v[j]);
  }
}

std::string Format(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0, double e = 0,
                   double f = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d, e, f);
  return buf;
}

}  // namespace

// ---- phase 1 -------------------------------------------------------------------

VaePhaseResult TrainVaePhase(Vae& vae, const Eigen::MatrixXd& data, const VaePhaseOptions& o, std::uint64_t seed,
                             const std::function<void(int, const VaeStats&)>& on_epoch) {
  if (data.rows() < 1) throw std::invalid_argument("TrainVaePhase: no data");
  VaeTrainer trainer(vae, o.train, seed);
  VaePhaseResult r;
  for (int e = 0; e < o.epochs; ++e) {
    r.last_epoch = trainer.trainEpoch(data);
    r.steps += r.last_epoch.batches;
    ++r.epochs;
    if (on_epoch) on_epoch(e, r.last_epoch);
  }
  vae = trainer.vae();
  // reconstruction of the training data through the means, in chunks
  double sq = 0.0;
  for (Eigen::Index start = 0; start < data.rows(); start += 4096) {
    const Eigen::Index n = std::min<Eigen::Index>(4096, data.rows() - start);
    const Eigen::MatrixXd x = data.middleRows(start, n);
    sq += (vae.reconstruct(x) - x).squaredNorm();
  }
  r.reconstruction_rms = std::sqrt(sq / double(data.size()));
  return r;
}

// ---- phase 2 -------------------------------------------------------------------

PpoOptions Phase2PpoOptions() {
  PpoOptions o;  // the learning layer's defaults are the paper's phase 2
  o.clip = 0.2;
  o.entropy_coef = 0.005;
  o.epochs = 10;
  o.lr = 1e-4;
  o.weight_decay = 1e-5;
  return o;
}

Phase2Trainer::Phase2Trainer(const RobotModel& nao, const Vae& nao_vae, GaussianPolicy policy, Eigen::MatrixXd z_s,
                             std::vector<SkeletonJoints> calibrated, const PpoOptions& options, int batch,
                             std::uint64_t seed)
    : reward_(nao),
      nao_vae_(nao_vae),
      trainer_(std::move(policy), options, seed),
      z_s_(std::move(z_s)),
      calibrated_(std::move(calibrated)),
      batch_(batch),
      shuffle_state_(seed ^ 0x5EED0F2A5ull),
      clamp_counts_(kNaoArmJointCount, 0),
      states_(batch, z_s_.cols()),
      rows_(size_t(batch)) {
  if (batch < 1) throw std::invalid_argument("Phase2Trainer: batch must be >= 1");
  if (z_s_.rows() < 1 || z_s_.rows() != Eigen::Index(calibrated_.size()))
    throw std::invalid_argument("Phase2Trainer: z_s and the skeletons need the same, positive row count");
  order_.resize(calibrated_.size());
  for (size_t i = 0; i < order_.size(); ++i) order_[i] = int(i);
  Shuffle(order_, shuffle_state_);
}

Phase2BatchStats Phase2Trainer::step() {
  for (int i = 0; i < batch_; ++i) {
    if (next_ == order_.size()) {
      Shuffle(order_, shuffle_state_);
      next_ = 0;
    }
    rows_[size_t(i)] = order_[next_++];
    states_.row(i) = z_s_.row(rows_[size_t(i)]);
  }
  const Eigen::MatrixXd actions = trainer_.sample(states_);
  const Eigen::MatrixXd poses = nao_vae_.decode(actions);
  Eigen::VectorXd rewards(batch_);
  Eigen::VectorXd q(kNaoArmJointCount);
  int clamped = 0;
  for (int i = 0; i < batch_; ++i) {
    q = poses.row(i).transpose();
    const Lp2Result r = reward_.evaluate(calibrated_[size_t(rows_[size_t(i)])], q);
    rewards[i] = r.L_p2;
    if (r.clamped_joints) {
      ++clamped;
      for (int j = 0; j < kNaoArmJointCount; ++j)
        if (r.clamped_joints & (1u << j)) ++clamp_counts_[size_t(j)];
    }
  }
  Phase2BatchStats s;
  const Eigen::MatrixXd mean_poses = nao_vae_.decode(trainer_.policy().actBatch(states_));
  double mean_sum = 0.0;
  for (int i = 0; i < batch_; ++i) {
    q = mean_poses.row(i).transpose();
    mean_sum += reward_.evaluate(calibrated_[size_t(rows_[size_t(i)])], q).L_p2;
  }
  s.mean_L_p2_of_mean = mean_sum / batch_;
  s.ppo = trainer_.update(states_, actions, rewards);
  frames_ += batch_;
  s.frames = frames_;
  s.mean_L_p2 = rewards.mean();
  s.clamped_fraction = double(clamped) / batch_;
  return s;
}

// ---- phase 3 -------------------------------------------------------------------

PpoOptions Phase3PpoOptions() {
  PpoOptions o = Phase2PpoOptions();
  o.lr = 1e-3;
  o.epochs = 2;
  return o;
}

namespace {

double MeanLp3(const Eigen::MatrixXd& poses, const Eigen::MatrixXd& x_gt) {
  return (-2.0 * (poses - x_gt).rowwise().norm().array()).exp().mean();
}

}  // namespace

namespace {

GaussianPolicy WithExploration(GaussianPolicy policy, double std) {
  if (!(std > 0.0)) return policy;
  std::vector<NamedTensor> p = policy.parameters();
  for (NamedTensor& t : p)
    if (t.name == "log_std") std::fill(t.values.begin(), t.values.end(), float(std::log(std)));
  policy.setParameters(p, "phase 3 exploration");
  return policy;
}

}  // namespace

Phase3Trainer::Phase3Trainer(const Vae& nao_vae, GaussianPolicy policy, const Phase3Options& options,
                             std::uint64_t seed)
    : nao_vae_(nao_vae),
      options_(options),
      trainer_(WithExploration(std::move(policy), options.initial_std), options.ppo, seed) {
  if (options.actions_per_frame < 1) throw std::invalid_argument("Phase3Trainer: actions_per_frame must be >= 1");
}

Phase3UpdateStats Phase3Trainer::update(const Eigen::MatrixXd& z_s, const Eigen::MatrixXd& x_gt) {
  if (z_s.rows() < 1 || z_s.rows() != x_gt.rows() || x_gt.cols() != kNaoArmJointCount)
    throw std::invalid_argument("Phase3Trainer::update: z_s and x_gt need the same, positive row count, x_gt 10 columns");
  Phase3UpdateStats s;
  s.frames = int(z_s.rows());
  s.samples = s.frames * options_.actions_per_frame;
  s.mean_L_p3_before = MeanLp3(nao_vae_.decode(trainer_.policy().actBatch(z_s)), x_gt);
  const Vae& decoder = nao_vae_;
  double sampled_sum = 0.0;
  s.ppo = trainer_.sampleAndUpdate(
      z_s,
      [&](const Eigen::MatrixXd& actions, const std::vector<int>& rows) {
        const Eigen::MatrixXd poses = decoder.decode(actions);
        Eigen::VectorXd r(actions.rows());
        for (Eigen::Index i = 0; i < actions.rows(); ++i)
          r[i] = std::exp(-2.0 * (poses.row(i) - x_gt.row(rows[size_t(i)])).norm());
        sampled_sum += r.sum();
        return r;
      },
      options_.actions_per_frame);
  s.mean_L_p3_sampled = sampled_sum / s.samples;
  s.mean_L_p3_after = MeanLp3(nao_vae_.decode(trainer_.policy().actBatch(z_s)), x_gt);
  return s;
}

AsyncUpdate<Phase3UpdateResult> Phase3Trainer::updateAsync(const Eigen::MatrixXd& z_s,
                                                           const Eigen::MatrixXd& x_gt) const {
  return StartAsync([copy = *this, z_s, x_gt]() mutable {
    Phase3UpdateStats stats = copy.update(z_s, x_gt);
    return Phase3UpdateResult{std::move(copy), stats};
  });
}

// ---- pretraining -----------------------------------------------------------------

PretrainOptions::PretrainOptions() {
  // l2 + beta KL. beta sets how sharp the decoder is (like a Gaussian decoder of
  // variance beta / 2 per value): the skeleton's coordinates are metres with ~1 cm
  // jitter, the NAO joints radians with 0.03 rad augmentation noise.
  skeleton_vae.epochs = 8;
  skeleton_vae.train.beta = 1e-3;
  nao_vae.epochs = 40;
  nao_vae.train.beta = 1e-2;
}

PretrainOptions PretrainOptionsForFrames(long frames, std::uint64_t seed) {
  PretrainOptions o;
  if (frames < 1) ThrowUserError("--frames", "", "expected at least 1 phase-2 frame");
  o.seed = seed;
  o.nao_reference.seed = seed;
  o.phase2_frames = frames;
  const double s = std::min(1.0, double(frames) / 500000.0);
  if (s < 1.0) {
    o.skeleton_waving_frames = std::max(1000, int(std::lround(40000 * s)));
    o.skeleton_saluting_frames = std::max(800, int(std::lround(32000 * s)));
    o.nao_reference.waving_frames = std::max(2000, int(std::lround(20000 * s)));
    o.nao_reference.saluting_frames = std::max(1000, int(std::lround(10000 * s)));
    // fewer gradient steps than the full run, but not as few as the data
    // shrinks: sqrt(s) of the full run's steps keeps the VAEs usable
    auto epochs_for = [s](int full_epochs, int full_rows, int rows) {
      const double full_steps = double(full_epochs) * std::ceil(full_rows / 128.0);
      const int steps_per_epoch = std::max(1, (rows + 127) / 128);
      const int wanted = int(std::ceil(full_steps * std::sqrt(s) / steps_per_epoch));
      return std::clamp(wanted, 2, 8 * full_epochs);
    };
    o.skeleton_vae.epochs =
        epochs_for(o.skeleton_vae.epochs, 72000, o.skeleton_waving_frames + o.skeleton_saluting_frames);
    o.nao_vae.epochs =
        epochs_for(o.nao_vae.epochs, 30000, o.nao_reference.waving_frames + o.nao_reference.saluting_frames);
  }
  return o;
}

namespace {

void Append(SkeletonFrameSet& to, const SkeletonFrameSet& from) {
  const int clip_offset = int(to.clips.size());
  to.clips.insert(to.clips.end(), from.clips.begin(), from.clips.end());
  for (int i = 0; i < from.rows(); ++i) {
    const Eigen::VectorXd t = from.teacher.row(i).transpose();
    to.add(from.calibrated[size_t(i)], from.hasTeacher() ? &t : nullptr, from.motion[size_t(i)],
           from.clip[size_t(i)] + clip_offset, from.frame[size_t(i)]);
  }
  to.features.conservativeResize(to.rows(), kSkeletonFeatureCount);
  if (to.hasTeacher()) to.teacher.conservativeResize(to.rows(), kNaoArmJointCount);
}

json VaeJson(const VaePhaseOptions& o, const VaePhaseResult& r, std::uint64_t seed, long rows, const char* units) {
  return {{"epochs", o.epochs},
          {"batch", o.train.batch_size},
          {"beta", o.train.beta},
          {"lr", o.train.lr},
          {"seed", seed},
          {"training_rows", rows},
          {"steps", r.steps},
          {"last_epoch", {{"loss", r.last_epoch.loss}, {"reconstruction", r.last_epoch.reconstruction}, {"kl", r.last_epoch.kl}}},
          {"reconstruction_rms", r.reconstruction_rms},
          {"reconstruction_units", units}};
}

json PpoJson(const PpoOptions& o, int batch) {
  return {{"batch", batch},       {"epochs", o.epochs},         {"minibatch", o.minibatch_size},
          {"clip", o.clip},       {"entropy_coef", o.entropy_coef}, {"value_coef", o.value_coef},
          {"lr", o.lr},           {"weight_decay", o.weight_decay}, {"max_grad_norm", o.max_grad_norm}};
}

}  // namespace

TeachMeModels Pretrain(const RobotModel& nao_model, const PretrainOptions& o,
                       const std::function<void(const PretrainEvent&)>& on_event) {
  auto emit = [&](const std::string& stage, double fraction, const std::string& line) {
    if (on_event) on_event(PretrainEvent{stage, fraction, line});
  };
  if (o.phase2_frames < 1) ThrowUserError("--frames", "", "expected at least 1 phase-2 frame");
  TeachMeModels models = TeachMeModels::Fresh(o.seed);
  const NaoArmKinematics nao(nao_model);

  // data: skeleton frames of the training subjects, NAO reference motions
  emit("data", 0.0, "");
  GeneratedFrameSetOptions g;
  g.first_subject = TeachMeSubjects::kTrainFirst;
  g.subjects = TeachMeSubjects::kTrainCount;
  g.clip_frames = o.train_clip_frames;
  g.seed = o.seed * 1000 + 11;
  g.motions = {SkeletonMotion::kWaving};
  g.frames_per_class = o.skeleton_waving_frames;
  SkeletonFrameSet train = GenerateFrameSet(nao_model, g);
  emit("data", 0.4, "");
  g.motions = {SkeletonMotion::kSaluting};
  g.frames_per_class = o.skeleton_saluting_frames;
  Append(train, GenerateFrameSet(nao_model, g));
  emit("data", 0.8, "");
  const NaoReferenceSet reference = GenerateNaoReferenceMotions(nao, o.nao_reference);
  emit("data", 1.0,
       Format("data: %.0f skeleton frames (%.0f waving, %.0f saluting) from %.0f clips of subjects 1-40; %.0f NAO "
              "reference frames (6 patterns)",
              train.rows(), o.skeleton_waving_frames, o.skeleton_saluting_frames, double(train.clips.size()),
              double(reference.poses.rows())));

  // phase 1
  const std::uint64_t sk_seed = o.seed * 7 + 1, nao_seed = o.seed * 7 + 2, ppo_seed = o.seed * 7 + 3;
  const VaePhaseResult sk = TrainVaePhase(
      models.skeleton_vae, train.features, o.skeleton_vae, sk_seed, [&](int e, const VaeStats& st) {
        emit("skeleton_vae", double(e + 1) / o.skeleton_vae.epochs,
             Format("phase 1 skeleton VAE: epoch %.0f/%.0f  loss %.5f  reconstruction %.5f m^2  KL %.3f", e + 1,
                    o.skeleton_vae.epochs, st.loss, st.reconstruction, st.kl));
      });
  const VaePhaseResult nv = TrainVaePhase(
      models.nao_vae, reference.poses, o.nao_vae, nao_seed, [&](int e, const VaeStats& st) {
        emit("nao_vae", double(e + 1) / o.nao_vae.epochs,
             Format("phase 1 NAO VAE: epoch %.0f/%.0f  loss %.5f  reconstruction %.5f rad^2  KL %.3f", e + 1,
                    o.nao_vae.epochs, st.loss, st.reconstruction, st.kl));
      });
  emit("nao_vae", 1.0,
       Format("phase 1 done: reconstruction RMS skeleton %.4f m, NAO %.4f rad", sk.reconstruction_rms,
              nv.reconstruction_rms));

  // phase 2
  Eigen::MatrixXd z_s = models.encodeSkeletons(train.features);
  Phase2Trainer p2(nao_model, models.nao_vae, models.policy, std::move(z_s), train.calibrated, o.phase2, o.phase2_batch,
                   ppo_seed);
  const long updates = std::max<long>(1, (o.phase2_frames + o.phase2_batch - 1) / o.phase2_batch);
  const long report_every = std::max<long>(1, updates / 20);
  Phase2BatchStats last;
  double first_mean = 0.0;
  for (long u = 0; u < updates; ++u) {
    last = p2.step();
    if (u == 0) first_mean = last.mean_L_p2_of_mean;
    const bool report = (u + 1) % report_every == 0 || u + 1 == updates;
    emit("phase2", double(u + 1) / updates,
         report ? Format("phase 2: %.0f/%.0f frames  L_p2 sampled %.4f  of the mean action %.4f  entropy %.3f  "
                         "clamped %.1f%%",
                         double(last.frames), double(updates * o.phase2_batch), last.mean_L_p2, last.mean_L_p2_of_mean,
                         last.ppo.entropy, 100.0 * last.clamped_fraction)
                : std::string());
  }
  models.policy = p2.policy();

  TeachMeManifest& mf = models.manifest;
  mf.phase = 2;
  mf.seed = o.seed;
  json data;
  data["skeleton"] = {{"source", "teachbench skeleton generator (engine/skeleton/generator.h), NTU format, read, "
                                  "filtered and calibrated like real files"},
                      {"subjects", {TeachMeSubjects::kTrainFirst, TeachMeSubjects::kTrainFirst + TeachMeSubjects::kTrainCount - 1}},
                      {"clip_frames", o.train_clip_frames},
                      {"clips", train.clips.size()},
                      {"frames", {{"waving", o.skeleton_waving_frames}, {"saluting", o.skeleton_saluting_frames}}},
                      {"seed", g.seed}};
  std::vector<std::string> patterns;
  for (int p = 0; p < kNaoReferencePatternCount; ++p) patterns.emplace_back(NaoReferencePatternName(NaoReferencePattern(p)));
  data["nao_reference"] = {{"patterns", patterns},
                           {"frames", {{"waving", o.nao_reference.waving_frames}, {"saluting", o.nao_reference.saluting_frames}}},
                           {"frames_per_repetition", o.nao_reference.frames_per_repetition},
                           {"noise_rad", o.nao_reference.noise_rad},
                           {"seed", o.nao_reference.seed}};
  data["taught"] = json::array();
  mf.data_json = data.dump();
  mf.phase1_json = json{{"skeleton_vae", VaeJson(o.skeleton_vae, sk, sk_seed, train.rows(), "m")},
                        {"nao_vae", VaeJson(o.nao_vae, nv, nao_seed, reference.poses.rows(), "rad")}}
                       .dump();
  json clamps = json::object();
  for (int j = 0; j < kNaoArmJointCount; ++j) clamps[kNaoArmJointNames[size_t(j)]] = p2.clampCounts()[size_t(j)];
  mf.phase2_json = json{{"frames", p2.frames()},
                        {"updates", updates},
                        {"ppo", PpoJson(o.phase2, o.phase2_batch)},
                        {"seed", ppo_seed},
                        {"reward", "L_p2 (TeachMe, n.d., eqs. 1-2), FK of psi_r(z_r) clamped to the NAO limits"},
                        {"first_L_p2_of_mean", first_mean},
                        {"last_batch", {{"L_p2_sampled", last.mean_L_p2},
                                        {"L_p2_of_mean", last.mean_L_p2_of_mean},
                                        {"entropy", last.ppo.entropy},
                                        {"clamped_fraction", last.clamped_fraction}}},
                        {"clamped_samples_per_joint", clamps}}
                       .dump();
  return models;
}

}  // namespace tb
