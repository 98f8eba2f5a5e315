#include "engine/workflows/ami/ddpg_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/core/error.h"
#include "engine/learning/ddpg.h"

namespace tb {
namespace {

constexpr int kStateDim = 5;

}  // namespace

FactorRollout::FactorRollout(const FourierSeries& series, const SafeRange& range)
    : series_(&series), range_(range), extremes_(FindShapeExtremes(series)) {
  amplitude_ = std::max({std::abs(extremes_.g_min), std::abs(extremes_.g_max), 1e-6});
}

double FactorRollout::boundAlpha(double alpha, double w) const {
  double lo = 0.0, hi = 0.0;
  range_.alphaBounds(series_->a0, extremes_, w, lo, hi);
  if (hi < lo) return std::max(0.0, hi);
  return std::clamp(alpha, lo, hi);
}

double FactorRollout::step(double alpha, double w, double* alpha_used) {
  theta_ += w;
  const double a = boundAlpha(alpha, w);
  if (alpha_used) *alpha_used = a;
  return series_->a0 + a * series_->bracket(theta_);
}

struct DdpgFactorLearner::Impl {
  FourierSeries series;
  Eigen::VectorXd person;
  SafeRange range;
  FactorRollout rollout;
  double amplitude = 1.0;  // max |g|: the scale of F_m and of the critic's rewards
  DdpgLearnerOptions options;
  DdpgAgent agent;
  int episodes = 0;
  Eigen::VectorXd s, s2;  // reused per step

  static DdpgSpec Spec(const SafeRange& r, const DdpgLearnerOptions& o) {
    DdpgSpec spec;
    spec.state_dim = kStateDim;
    spec.action_low = {r.alpha_min, r.w_min};
    spec.action_high = {r.alpha_max, r.w_max};
    spec.actor_hidden = o.hidden;
    spec.critic_hidden = o.hidden;
    return spec;
  }
  static DdpgOptions Agent(const DdpgLearnerOptions& o) {
    DdpgOptions a;  // gamma 0.99, tau 0.005 (Taghavi et al., n.d.)
    a.actor_lr = o.actor_lr;
    a.critic_lr = o.critic_lr;
    a.batch_size = o.batch_size;
    a.warmup = o.batch_size;
    a.noise.sigma = o.noise_sigma;
    return a;
  }

  Impl(const FourierSeries& fs, const Eigen::Ref<const Eigen::VectorXd>& p, const SafeRange& r,
       const DdpgLearnerOptions& o, std::uint64_t seed)
      : series(fs), person(p), range(r), rollout(series, r), amplitude(rollout.amplitude()), options(o),
        agent(Spec(r, o), Agent(o), seed), s(kStateDim), s2(kStateDim) {}

  int n() const { return static_cast<int>(person.size()); }

  void state(double fm, int i, double theta, Eigen::VectorXd& out) const {
    out[0] = (fm - series.a0) / amplitude;
    out[1] = 2.0 * i / n() - 1.0;
    out[2] = std::cos(theta);
    out[3] = std::sin(theta);
    out[4] = i + 1 < n() ? (person[i + 1] - series.a0) / amplitude : 0.0;
  }

  // Table 1: s_0 from phi(0); step t = 0..n-2 picks a_t, the phase advances
  // by w'_t and the robot's next sample is F_m(t+1) = a0 + alpha_t g(theta_{t+1}),
  // rewarded -|phi(t+1) - F_m(t+1)|.
  template <class Policy>
  AmiEpisode run(Policy&& policy, bool learn) {
    AmiEpisode e;
    double sum_a = 0.0, sum_w = 0.0, reward = 0.0;
    const int steps = n() - 1;
    rollout.reset();
    state(person[0], 0, 0.0, s);
    for (int t = 0; t < steps; ++t) {
      const Eigen::VectorXd a = policy(s);
      double alpha = 0.0;
      const double fm = rollout.step(a[0], a[1], &alpha);
      const double r = -std::abs(person[t + 1] - fm);
      state(fm, t + 1, rollout.theta(), s2);
      if (learn) {
        agent.observe(s, a, r / amplitude, s2, t == steps - 1);
        for (int u = 0; u < options.updates_per_step; ++u) agent.update();
      }
      reward += r;
      sum_a += alpha;
      sum_w += a[1];
      s.swap(s2);
    }
    e.reward = reward;
    e.alpha_ave = sum_a / steps;
    e.w_ave = sum_w / steps;
    return e;
  }
};

DdpgFactorLearner::DdpgFactorLearner(const FourierSeries& default_series,
                                     const Eigen::Ref<const Eigen::VectorXd>& person, const SafeRange& range,
                                     const DdpgLearnerOptions& options, std::uint64_t seed) {
  if (person.size() < 2) throw std::invalid_argument("DdpgFactorLearner: need at least 2 samples");
  if (!person.allFinite()) throw std::invalid_argument("DdpgFactorLearner: a NaN or infinite sample");
  range.validate("safe range");
  impl_ = std::make_unique<Impl>(default_series, person, range, options, seed);
}
DdpgFactorLearner::~DdpgFactorLearner() = default;
DdpgFactorLearner::DdpgFactorLearner(DdpgFactorLearner&&) noexcept = default;
DdpgFactorLearner& DdpgFactorLearner::operator=(DdpgFactorLearner&&) noexcept = default;

AmiEpisode DdpgFactorLearner::trainEpisode() {
  Impl& m = *impl_;
  m.agent.resetNoise();
  AmiEpisode e = m.run([&](const Eigen::VectorXd& s) { return m.agent.explore(s); }, true);
  e.episode = ++m.episodes;
  return e;
}

AmiEpisode DdpgFactorLearner::greedyEpisode() const {
  Impl& m = *impl_;
  AmiEpisode e = m.run([&](const Eigen::VectorXd& s) { return m.agent.act(s); }, false);
  e.episode = m.episodes;
  return e;
}

int DdpgFactorLearner::episodes() const { return impl_->episodes; }

Factors DdpgFactorLearner::boundedFactors(const AmiEpisode& e) const {
  const Impl& m = *impl_;
  Factors f;
  f.w = std::clamp(e.w_ave, m.range.w_min, m.range.w_max);
  f.alpha = m.rollout.boundAlpha(e.alpha_ave, f.w);
  return f;
}

DdpgEstimator::DdpgEstimator(const EstimatorSettings& settings, DdpgLearnerOptions options)
    : settings_(settings), options_(std::move(options)) {}

FactorEstimate DdpgEstimator::estimate(const FourierSeries& default_series,
                                       const Eigen::Ref<const Eigen::VectorXd>& person, const SafeRange& range) {
  if (settings_.episodes < 1) ThrowUserError("--episodes", "", "must be >= 1");
  DdpgFactorLearner learner(default_series, person, range, options_, settings_.seed);
  FactorEstimate out;
  out.method = name();
  for (int k = 0; k < settings_.episodes; ++k) {
    if (cancel && cancel->load()) break;
    const AmiEpisode e = learner.trainEpisode();
    out.curve_reward.push_back(e.reward);
    out.curve_alpha.push_back(e.alpha_ave);
    out.curve_w.push_back(e.w_ave);
    if (on_episode) on_episode(e);
    if (settings_.on_episode) settings_.on_episode(k + 1, settings_.episodes);
  }
  const Factors f = learner.boundedFactors(learner.greedyEpisode());
  out.alpha = f.alpha;
  out.w = f.w;
  out.episodic_reward = -AbsImitationLoss(default_series, person, f.alpha, f.w);
  return out;
}

void RegisterDdpgEstimator() {
  RegisterFactorEstimator("ddpg", [](const EstimatorSettings& s) { return std::make_unique<DdpgEstimator>(s); });
}

}  // namespace tb
