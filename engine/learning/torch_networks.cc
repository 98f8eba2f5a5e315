// All of engine/learning's networks on libtorch: the MLP and Adam, the Gaussian
// policy and PPO, the VAE, DDPG and the GRU regressor, as the implementations of
// the interfaces in torch_backend.h. Part of the module libtb_learning_torch.so, not
// of tb_learning. They share the tensor-level pieces below (Linear stacks, Adam,
// conversions), and torch headers may not appear in our headers, so they live in
// this one translation unit: the torch headers are compiled once.
#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <torch/types.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/core/error.h"
#include "engine/learning/exploration_noise.h"
#include "engine/learning/replay_buffer.h"
#include "engine/learning/torch_module.h"

namespace tb {

// One intra-op and one inter-op thread: torch's kernels then run serially in a
// fixed order, so results are bit-identical run to run. OpenMP's thread count is
// per calling thread, hence the thread_local (worker threads set it too).
void TorchUseOneThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    try {
      at::set_num_interop_threads(1);
    } catch (const std::exception&) {
      // Someone already started the inter-op pool; intra-op is what matters here.
    }
  });
  thread_local bool set = false;
  if (!set) {
    at::set_num_threads(1);
    set = true;
  }
}

namespace {

using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

at::Generator MakeGenerator(std::uint64_t seed) {
  return at::make_generator<at::CPUGeneratorImpl>(seed);
}

void RequireColumns(const Eigen::MatrixXd& m, int cols, const char* what) {
  if (m.cols() != cols)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(cols) +
                                " columns, got " + std::to_string(m.cols()));
}

at::Tensor ToTensor(const Eigen::MatrixXd& m) {
  at::Tensor t = at::empty({m.rows(), m.cols()}, at::kFloat);
  if (m.size() > 0) Eigen::Map<RowMajorF>(t.data_ptr<float>(), m.rows(), m.cols()) = m.cast<float>();
  return t;
}

at::Tensor ToTensor(const Eigen::VectorXd& v) {
  at::Tensor t = at::empty({v.size()}, at::kFloat);
  if (v.size() > 0) Eigen::Map<Eigen::VectorXf>(t.data_ptr<float>(), v.size()) = v.cast<float>();
  return t;
}

// A 2-D (or 1-D, as one column) float tensor as a double matrix.
Eigen::MatrixXd ToEigen(const at::Tensor& t) {
  at::Tensor c = t.detach().to(at::kFloat).contiguous();
  const Eigen::Index rows = c.size(0);
  const Eigen::Index cols = c.dim() == 2 ? c.size(1) : 1;
  if (rows * cols == 0) return Eigen::MatrixXd(rows, cols);
  return Eigen::Map<const RowMajorF>(c.data_ptr<float>(), rows, cols).cast<double>();
}

Eigen::VectorXd ToEigenVector(const at::Tensor& t) {
  at::Tensor c = t.detach().to(at::kFloat).contiguous().view({-1});
  if (c.numel() == 0) return Eigen::VectorXd(0);
  return Eigen::Map<const Eigen::VectorXf>(c.data_ptr<float>(), c.numel()).cast<double>();
}

NamedTensor ToNamed(const std::string& name, const at::Tensor& t) {
  at::Tensor c = t.detach().contiguous();
  NamedTensor n;
  n.name = name;
  n.shape.assign(c.sizes().begin(), c.sizes().end());
  n.values.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return n;
}

void CopyFromNamed(at::Tensor& dst, const NamedTensor& src) {
  at::NoGradGuard no_grad;
  at::Tensor from = at::from_blob(const_cast<float*>(src.values.data()), src.shape, at::kFloat);
  dst.copy_(from);
}

// A parameter as a fresh leaf that requires grad (deep copy).
at::Tensor CloneParameter(const at::Tensor& t) { return t.detach().clone().requires_grad_(true); }

at::Tensor Activate(const at::Tensor& x, Activation a) {
  switch (a) {
    case Activation::kRelu: return at::relu(x);
    case Activation::kTanh: return at::tanh(x);
    case Activation::kIdentity: break;
  }
  return x;
}

// One nn.Linear ("PREFIX.weight" outputs x inputs, "PREFIX.bias") with PyTorch's
// default initialisation: weight and bias uniform in +-1/sqrt(inputs).
struct LinearLayer {
  at::Tensor weight, bias;

  LinearLayer() = default;
  LinearLayer(int in, int out, at::Generator& gen) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    weight = at::empty({out, in}, at::kFloat).uniform_(-bound, bound, gen).requires_grad_();
    bias = at::empty({out}, at::kFloat).uniform_(-bound, bound, gen).requires_grad_();
  }
  LinearLayer(const LinearLayer& o) : weight(CloneParameter(o.weight)), bias(CloneParameter(o.bias)) {}
  LinearLayer& operator=(const LinearLayer& o) {
    if (this != &o) *this = LinearLayer(o);
    return *this;
  }
  LinearLayer(LinearLayer&&) = default;
  LinearLayer& operator=(LinearLayer&&) = default;

  at::Tensor forward(const at::Tensor& x) const { return at::linear(x, weight, bias); }

  template <class F>
  void forEach(const std::string& prefix, F&& f) {
    f(prefix + "weight", weight);
    f(prefix + "bias", bias);
  }
};

// Linear layers "PREFIX.layers.i", each followed by its activation (an MlpSpec).
struct LinearStack {
  std::vector<LinearLayer> layers;
  std::vector<Activation> activation;

  LinearStack() = default;
  LinearStack(const MlpSpec& spec, at::Generator& gen) : activation(spec.activations) {
    for (int i = 0; i < spec.layers(); ++i) layers.emplace_back(spec.sizes[i], spec.sizes[i + 1], gen);
  }

  at::Tensor forward(at::Tensor x) const {
    for (std::size_t i = 0; i < layers.size(); ++i) x = Activate(layers[i].forward(x), activation[i]);
    return x;
  }

  // f(name, tensor&) over the parameters in state-dict order.
  template <class F>
  void forEach(const std::string& prefix, F&& f) {
    for (std::size_t i = 0; i < layers.size(); ++i)
      layers[i].forEach(prefix + "layers." + std::to_string(i) + ".", f);
  }
  template <class F>
  void forEach(F&& f) { forEach("", f); }
};

// Anything with forEach(f): its parameters as NamedTensors, set from them, as a list.
template <class Net>
std::vector<NamedTensor> NamedParameters(const Net& net) {
  std::vector<NamedTensor> out;
  const_cast<Net&>(net).forEach([&](const std::string& n, at::Tensor& t) { out.push_back(ToNamed(n, t)); });
  return out;
}

template <class Net>
void SetNamedParameters(Net& net, const std::vector<NamedTensor>& given, const std::string& source) {
  CheckTensorsMatch(NamedParameters(net), given, source);
  net.forEach([&](const std::string& n, at::Tensor& t) { CopyFromNamed(t, *FindTensor(given, n)); });
}

template <class Net>
std::vector<at::Tensor> ParameterList(Net& net) {
  std::vector<at::Tensor> out;
  net.forEach([&](const std::string&, at::Tensor& t) { out.push_back(t); });
  return out;
}

void ZeroGrad(const std::vector<at::Tensor>& params) {
  for (const at::Tensor& p : params) const_cast<at::Tensor&>(p).mutable_grad() = at::Tensor();
}

// torch.nn.utils.clip_grad_norm_ (L2 over all gradients). Returns the norm before.
double ClipGradNorm(const std::vector<at::Tensor>& params, double max_norm) {
  at::NoGradGuard no_grad;
  double sum = 0.0;
  for (const at::Tensor& p : params)
    if (p.grad().defined()) sum += p.grad().pow(2).sum().item<double>();
  const double norm = std::sqrt(sum);
  if (max_norm > 0.0) {
    const double coef = max_norm / (norm + 1e-6);
    if (coef < 1.0)
      for (const at::Tensor& p : params)
        if (p.grad().defined()) const_cast<at::Tensor&>(p).mutable_grad().mul_(coef);
  }
  return norm;
}

// torch.optim.Adam's single-tensor update, moments sized on the first step.
struct AdamCore {
  AdamOptions options;
  std::int64_t steps = 0;
  std::vector<at::Tensor> m, v;

  AdamCore() = default;
  explicit AdamCore(const AdamOptions& o) : options(o) {}
  AdamCore(const AdamCore& o) : options(o.options), steps(o.steps) {
    for (const at::Tensor& t : o.m) m.push_back(t.clone());
    for (const at::Tensor& t : o.v) v.push_back(t.clone());
  }
  AdamCore& operator=(const AdamCore& o) {
    if (this != &o) *this = AdamCore(o);
    return *this;
  }
  AdamCore(AdamCore&&) = default;
  AdamCore& operator=(AdamCore&&) = default;

  void step(const std::vector<at::Tensor>& params) {
    at::NoGradGuard no_grad;
    if (m.empty()) {
      for (const at::Tensor& p : params) {
        m.push_back(at::zeros_like(p));
        v.push_back(at::zeros_like(p));
      }
    } else {
      bool same = m.size() == params.size();
      for (std::size_t i = 0; same && i < params.size(); ++i) same = m[i].sizes() == params[i].sizes();
      if (!same) throw std::invalid_argument("Adam: used with a network of other shapes; use one Adam per network");
    }
    ++steps;
    const double bc1 = 1.0 - std::pow(options.beta1, static_cast<double>(steps));
    const double bc2 = 1.0 - std::pow(options.beta2, static_cast<double>(steps));
    const double step_size = options.lr / bc1;
    const double bc2_sqrt = std::sqrt(bc2);
    for (std::size_t i = 0; i < params.size(); ++i) {
      at::Tensor p = params[i];
      if (!p.grad().defined()) continue;
      at::Tensor g = p.grad();
      if (options.weight_decay != 0.0) g = g.add(p, options.weight_decay);
      m[i].mul_(options.beta1).add_(g, 1.0 - options.beta1);
      v[i].mul_(options.beta2).addcmul_(g, g, 1.0 - options.beta2);
      at::Tensor denom = (v[i].sqrt() / bc2_sqrt).add_(options.eps);
      p.addcdiv_(m[i], denom, -step_size);
    }
  }
};

void ValidateAdam(const AdamOptions& o) {
  if (!(o.lr > 0.0) || !std::isfinite(o.lr)) throw std::invalid_argument("Adam: lr must be positive");
  if (!(o.weight_decay >= 0.0)) throw std::invalid_argument("Adam: weight_decay must be >= 0");
  if (!(o.beta1 >= 0.0 && o.beta1 < 1.0) || !(o.beta2 >= 0.0 && o.beta2 < 1.0))
    throw std::invalid_argument("Adam: betas must be in [0, 1)");
  if (!(o.eps > 0.0)) throw std::invalid_argument("Adam: eps must be positive");
}

}  // namespace

// ---------------------------------------------------------------------------
// Mlp and Adam

namespace {

struct TorchMlp final : Mlp::Impl {
  MlpSpec spec_;
  LinearStack net;

  TorchMlp(const MlpSpec& s, LinearStack n) : spec_(s), net(std::move(n)) {}

  template <class F>
  void forEach(F&& f) { net.forEach("", f); }

  std::unique_ptr<Mlp::Impl> clone() const override { return std::make_unique<TorchMlp>(*this); }
  const MlpSpec& spec() const override { return spec_; }

  Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs) const override {
    RequireColumns(inputs, spec_.inputs(), "Mlp::forward inputs");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return ToEigen(net.forward(ToTensor(inputs)));
  }

  std::vector<NamedTensor> parameters() const override { return NamedParameters(*this); }
  void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) override {
    SetNamedParameters(*this, tensors, source);
  }
};

// Every Impl the library is handed was made by this module.
TorchMlp& AsTorch(Mlp::Impl& net) { return static_cast<TorchMlp&>(net); }

struct TorchAdam final : Adam::Impl {
  AdamCore core;

  explicit TorchAdam(const AdamOptions& options) : core(options) {}

  std::unique_ptr<Adam::Impl> clone() const override { return std::make_unique<TorchAdam>(*this); }
  const AdamOptions& options() const override { return core.options; }
  int steps() const override { return static_cast<int>(core.steps); }

  double stepMse(Mlp::Impl& net_impl, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets) override {
    TorchMlp& net = AsTorch(net_impl);
    RequireColumns(inputs, net.spec_.inputs(), "Adam::stepMse inputs");
    RequireColumns(targets, net.spec_.outputs(), "Adam::stepMse targets");
    if (targets.rows() != inputs.rows() || inputs.rows() == 0)
      throw std::invalid_argument("Adam::stepMse: inputs and targets need the same, positive row count");
    TorchUseOneThread();
    const std::vector<at::Tensor> params = ParameterList(net);
    ZeroGrad(params);
    at::Tensor loss = at::mse_loss(net.net.forward(ToTensor(inputs)), ToTensor(targets));
    loss.backward();
    core.step(params);
    return loss.item<double>();
  }

  void stepOutputGradient(Mlp::Impl& net_impl, const Eigen::MatrixXd& inputs,
                          const Eigen::MatrixXd& output_gradient) override {
    TorchMlp& net = AsTorch(net_impl);
    RequireColumns(inputs, net.spec_.inputs(), "Adam::stepOutputGradient inputs");
    RequireColumns(output_gradient, net.spec_.outputs(), "Adam::stepOutputGradient output_gradient");
    if (output_gradient.rows() != inputs.rows() || inputs.rows() == 0)
      throw std::invalid_argument("Adam::stepOutputGradient: inputs and gradient need the same, positive row count");
    TorchUseOneThread();
    const std::vector<at::Tensor> params = ParameterList(net);
    ZeroGrad(params);
    net.net.forward(ToTensor(inputs)).backward(ToTensor(output_gradient));
    core.step(params);
  }
};

}  // namespace

std::unique_ptr<Mlp::Impl> MakeTorchMlp(const MlpSpec& spec, std::uint64_t seed) {
  Validate(spec);
  TorchUseOneThread();
  at::Generator gen = MakeGenerator(seed);
  return std::make_unique<TorchMlp>(spec, LinearStack(spec, gen));
}

std::unique_ptr<Adam::Impl> MakeTorchAdam(const AdamOptions& options) {
  ValidateAdam(options);
  return std::make_unique<TorchAdam>(options);
}

// ---------------------------------------------------------------------------
// GaussianPolicy and PpoTrainer

namespace {
constexpr double kLog2Pi = 1.8378770664093454836;  // ln(2 pi)

struct TorchPolicy final : GaussianPolicy::Impl {
  GaussianPolicySpec spec_;
  LinearStack actor, critic;
  at::Tensor log_std;  // [action_dim], a leaf that requires grad

  TorchPolicy(const GaussianPolicySpec& s, at::Generator& gen)
      : spec_(s), actor(s.actor(), gen), critic(s.critic(), gen) {
    log_std = at::full({s.action_dim}, s.initial_log_std, at::kFloat).requires_grad_();
  }
  TorchPolicy(const TorchPolicy& o)
      : spec_(o.spec_), actor(o.actor), critic(o.critic), log_std(CloneParameter(o.log_std)) {}

  template <class F>
  void forEach(F&& f) {
    actor.forEach("actor.", f);
    critic.forEach("critic.", f);
    f("log_std", log_std);
  }

  // Sum over action dimensions of the Gaussian log density.
  at::Tensor logProb(const at::Tensor& mean, const at::Tensor& actions) const {
    const at::Tensor z = (actions - mean) * at::exp(-log_std);
    return -0.5 * z.pow(2).sum(1) - log_std.sum() - 0.5 * spec_.action_dim * kLog2Pi;
  }
  at::Tensor entropy() const { return log_std.sum() + 0.5 * spec_.action_dim * (1.0 + kLog2Pi); }

  at::Tensor sample(const at::Tensor& states, at::Generator& gen) const {
    at::NoGradGuard no_grad;
    const at::Tensor mean = actor.forward(states);
    const at::Tensor noise = at::randn(mean.sizes(), gen, at::TensorOptions().dtype(at::kFloat));
    return mean + at::exp(log_std) * noise;
  }

  std::unique_ptr<GaussianPolicy::Impl> clone() const override { return std::make_unique<TorchPolicy>(*this); }
  const GaussianPolicySpec& spec() const override { return spec_; }

  Eigen::MatrixXd actBatch(const Eigen::MatrixXd& states) const override {
    RequireColumns(states, spec_.state_dim, "GaussianPolicy states");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return ToEigen(actor.forward(ToTensor(states)));
  }

  Eigen::MatrixXd sampleBatch(const Eigen::MatrixXd& states, std::uint64_t seed) const override {
    RequireColumns(states, spec_.state_dim, "GaussianPolicy states");
    TorchUseOneThread();
    at::Generator gen = MakeGenerator(seed);
    return ToEigen(sample(ToTensor(states), gen));
  }

  Eigen::VectorXd valueBatch(const Eigen::MatrixXd& states) const override {
    RequireColumns(states, spec_.state_dim, "GaussianPolicy states");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return ToEigenVector(critic.forward(ToTensor(states)));
  }

  Eigen::VectorXd logProbBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const override {
    RequireColumns(states, spec_.state_dim, "GaussianPolicy states");
    RequireColumns(actions, spec_.action_dim, "GaussianPolicy actions");
    if (states.rows() != actions.rows())
      throw std::invalid_argument("GaussianPolicy::logProbBatch: states and actions need the same row count");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return ToEigenVector(logProb(actor.forward(ToTensor(states)), ToTensor(actions)));
  }

  Eigen::VectorXd logStd() const override { return ToEigenVector(log_std); }

  std::vector<NamedTensor> parameters() const override { return NamedParameters(*this); }
  void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) override {
    SetNamedParameters(*this, tensors, source);
  }
};

TorchPolicy& AsTorch(GaussianPolicy::Impl& policy) { return static_cast<TorchPolicy&>(policy); }

void ValidatePpo(const PpoOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("PpoOptions: " + what); };
  if (!(o.clip > 0.0 && o.clip < 1.0)) bad("clip must be in (0, 1)");
  if (!(o.entropy_coef >= 0.0) || !(o.value_coef >= 0.0)) bad("coefficients must be >= 0");
  if (o.epochs < 1 || o.minibatch_size < 1) bad("epochs and minibatch_size must be >= 1");
  if (!(o.max_grad_norm >= 0.0)) bad("max_grad_norm must be >= 0");
  ValidateAdam(AdamOptions{o.lr, o.weight_decay});
}

struct TorchPpoCore final : PpoTrainerCore {
  PpoOptions options_;
  AdamCore adam;
  at::Generator gen;

  TorchPpoCore(const PpoOptions& o, std::uint64_t seed)
      : options_(o), adam(AdamOptions{o.lr, o.weight_decay}), gen(MakeGenerator(seed)) {}
  TorchPpoCore(const TorchPpoCore& o) : options_(o.options_), adam(o.adam), gen(o.gen.clone()) {}

  std::unique_ptr<PpoTrainerCore> clone() const override { return std::make_unique<TorchPpoCore>(*this); }
  const PpoOptions& options() const override { return options_; }

  Eigen::MatrixXd sample(GaussianPolicy::Impl& policy, const Eigen::MatrixXd& states) override {
    TorchPolicy& pi = AsTorch(policy);
    RequireColumns(states, pi.spec_.state_dim, "PpoTrainer states");
    TorchUseOneThread();
    return ToEigen(pi.sample(ToTensor(states), gen));
  }

  PpoStats update(GaussianPolicy::Impl& policy, const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                  const Eigen::VectorXd& rewards) override {
    TorchPolicy& pi = AsTorch(policy);
    const GaussianPolicySpec& spec = pi.spec_;
    RequireColumns(states, spec.state_dim, "PpoTrainer::update states");
    RequireColumns(actions, spec.action_dim, "PpoTrainer::update actions");
    const Eigen::Index n = states.rows();
    if (n == 0 || actions.rows() != n || rewards.size() != n)
      throw std::invalid_argument("PpoTrainer::update: states, actions and rewards need the same, positive row count");
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isfinite(rewards[i]))
        throw std::invalid_argument("PpoTrainer::update: reward " + std::to_string(i) + " is not finite");
    TorchUseOneThread();
    const PpoOptions& o = options_;
    const at::Tensor s = ToTensor(states), a = ToTensor(actions), r = ToTensor(rewards);

    at::Tensor old_logp, adv;
    {
      at::NoGradGuard no_grad;
      old_logp = pi.logProb(pi.actor.forward(s), a);
      adv = r - pi.critic.forward(s).view({-1});
      if (o.normalize_advantages && n >= 2) adv = (adv - adv.mean()) / (adv.std() + 1e-8);
    }

    const std::vector<at::Tensor> params = ParameterList(pi);
    PpoStats stats;
    stats.samples = static_cast<int>(n);
    stats.mean_reward = rewards.mean();
    std::int64_t clipped_last_epoch = 0;
    for (int epoch = 0; epoch < o.epochs; ++epoch) {
      const at::Tensor perm = at::randperm(n, gen, at::TensorOptions().dtype(at::kLong));
      std::int64_t clipped = 0;
      for (std::int64_t start = 0; start < n; start += o.minibatch_size) {
        const at::Tensor idx = perm.slice(0, start, std::min<std::int64_t>(start + o.minibatch_size, n));
        const at::Tensor sb = s.index_select(0, idx), ab = a.index_select(0, idx);
        const at::Tensor rb = r.index_select(0, idx), advb = adv.index_select(0, idx);
        const at::Tensor ratio = at::exp(pi.logProb(pi.actor.forward(sb), ab) - old_logp.index_select(0, idx));
        const at::Tensor surrogate =
            at::min(ratio * advb, at::clamp(ratio, 1.0 - o.clip, 1.0 + o.clip) * advb);
        const at::Tensor policy_loss = -surrogate.mean();
        const at::Tensor value_loss = (pi.critic.forward(sb).view({-1}) - rb).pow(2).mean();
        const at::Tensor loss = policy_loss + o.value_coef * value_loss - o.entropy_coef * pi.entropy();
        ZeroGrad(params);
        loss.backward();
        ClipGradNorm(params, o.max_grad_norm);
        adam.step(params);
        stats.policy_loss += policy_loss.item<double>();
        stats.value_loss += value_loss.item<double>();
        ++stats.gradient_steps;
        at::NoGradGuard no_grad;
        clipped += ((ratio - 1.0).abs() > o.clip).sum().item<std::int64_t>();
      }
      clipped_last_epoch = clipped;
    }
    stats.policy_loss /= stats.gradient_steps;
    stats.value_loss /= stats.gradient_steps;
    stats.clip_fraction = static_cast<double>(clipped_last_epoch) / static_cast<double>(n);
    at::NoGradGuard no_grad;
    stats.entropy = pi.entropy().item<double>();
    stats.approx_kl = (old_logp - pi.logProb(pi.actor.forward(s), a)).mean().item<double>();
    return stats;
  }
};

}  // namespace

std::unique_ptr<GaussianPolicy::Impl> MakeTorchGaussianPolicy(const GaussianPolicySpec& spec, std::uint64_t seed) {
  Validate(spec);
  TorchUseOneThread();
  at::Generator gen = MakeGenerator(seed);
  return std::make_unique<TorchPolicy>(spec, gen);
}

std::unique_ptr<PpoTrainerCore> MakeTorchPpoTrainer(const PpoOptions& options, std::uint64_t seed) {
  ValidatePpo(options);
  TorchUseOneThread();
  return std::make_unique<TorchPpoCore>(options, seed);
}

// ---------------------------------------------------------------------------
// Vae and VaeTrainer

namespace {

struct TorchVae final : Vae::Impl {
  VaeSpec spec_;
  LinearStack encoder;
  LinearLayer mean_head, log_var_head;
  LinearStack decoder;

  TorchVae(const VaeSpec& s, at::Generator& gen)
      : spec_(s), encoder(s.encoder(), gen), mean_head(s.encoder().outputs(), s.latent_dim, gen),
        log_var_head(s.encoder().outputs(), s.latent_dim, gen), decoder(s.decoder(), gen) {}

  template <class F>
  void forEach(F&& f) {
    encoder.forEach("encoder.", f);
    mean_head.forEach("mean_head.", f);
    log_var_head.forEach("log_var_head.", f);
    decoder.forEach("decoder.", f);
  }

  std::unique_ptr<Vae::Impl> clone() const override { return std::make_unique<TorchVae>(*this); }
  const VaeSpec& spec() const override { return spec_; }

  Eigen::MatrixXd encode(const Eigen::MatrixXd& inputs) const override {
    RequireColumns(inputs, spec_.input_dim, "Vae inputs");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return ToEigen(mean_head.forward(encoder.forward(ToTensor(inputs))));
  }

  Eigen::MatrixXd encodeLogVar(const Eigen::MatrixXd& inputs) const override {
    RequireColumns(inputs, spec_.input_dim, "Vae inputs");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return ToEigen(log_var_head.forward(encoder.forward(ToTensor(inputs))));
  }

  Eigen::MatrixXd decode(const Eigen::MatrixXd& latents) const override {
    RequireColumns(latents, spec_.latent_dim, "Vae latents");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return ToEigen(decoder.forward(ToTensor(latents)));
  }

  std::vector<NamedTensor> parameters() const override { return NamedParameters(*this); }
  void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) override {
    SetNamedParameters(*this, tensors, source);
  }
};

TorchVae& AsTorch(Vae::Impl& vae) { return static_cast<TorchVae&>(vae); }

VaeStats PerSample(VaeStats s, double rows) {
  s.loss /= rows;
  s.reconstruction /= rows;
  s.kl /= rows;
  return s;
}

struct TorchVaeTrainerCore final : VaeTrainerCore {
  VaeTrainOptions options_;
  AdamCore adam;
  at::Generator gen;

  TorchVaeTrainerCore(const VaeTrainOptions& o, std::uint64_t seed)
      : options_(o), adam(AdamOptions{o.lr, o.weight_decay}), gen(MakeGenerator(seed)) {}
  TorchVaeTrainerCore(const TorchVaeTrainerCore& o) : options_(o.options_), adam(o.adam), gen(o.gen.clone()) {}

  std::unique_ptr<VaeTrainerCore> clone() const override { return std::make_unique<TorchVaeTrainerCore>(*this); }
  const VaeTrainOptions& options() const override { return options_; }

  // One step on rows x of the data; adds the batch's sums to `stats`.
  void stepOn(TorchVae& m, const at::Tensor& x, VaeStats& stats) {
    const at::Tensor hidden = m.encoder.forward(x);
    const at::Tensor mean = m.mean_head.forward(hidden), log_var = m.log_var_head.forward(hidden);
    const at::Tensor noise = at::randn(mean.sizes(), gen, at::TensorOptions().dtype(at::kFloat));
    const at::Tensor z = mean + at::exp(0.5 * log_var) * noise;
    const at::Tensor reconstruction = (m.decoder.forward(z) - x).pow(2).sum(1).mean();
    const at::Tensor kl = (-0.5 * (1.0 + log_var - mean.pow(2) - at::exp(log_var))).sum(1).mean();
    const at::Tensor loss = reconstruction + options_.beta * kl;
    const std::vector<at::Tensor> params = ParameterList(m);
    ZeroGrad(params);
    loss.backward();
    adam.step(params);
    const double rows = static_cast<double>(x.size(0));
    stats.batches += 1;
    stats.loss += loss.item<double>() * rows;
    stats.reconstruction += reconstruction.item<double>() * rows;
    stats.kl += kl.item<double>() * rows;
  }

  VaeStats step(Vae::Impl& vae, const Eigen::MatrixXd& batch) override {
    TorchVae& m = AsTorch(vae);
    RequireColumns(batch, m.spec_.input_dim, "VaeTrainer batch");
    if (batch.rows() == 0) throw std::invalid_argument("VaeTrainer::step: empty batch");
    TorchUseOneThread();
    VaeStats stats;
    stepOn(m, ToTensor(batch), stats);
    return PerSample(stats, static_cast<double>(batch.rows()));
  }

  VaeStats trainEpoch(Vae::Impl& vae, const Eigen::MatrixXd& data) override {
    TorchVae& m = AsTorch(vae);
    RequireColumns(data, m.spec_.input_dim, "VaeTrainer data");
    if (data.rows() == 0) throw std::invalid_argument("VaeTrainer::trainEpoch: no data");
    TorchUseOneThread();
    const at::Tensor all = ToTensor(data);
    const std::int64_t n = all.size(0);
    const at::Tensor perm = at::randperm(n, gen, at::TensorOptions().dtype(at::kLong));
    VaeStats stats;
    for (std::int64_t start = 0; start < n; start += options_.batch_size) {
      const at::Tensor idx = perm.slice(0, start, std::min<std::int64_t>(start + options_.batch_size, n));
      stepOn(m, all.index_select(0, idx), stats);
    }
    return PerSample(stats, static_cast<double>(n));
  }
};

}  // namespace

std::unique_ptr<Vae::Impl> MakeTorchVae(const VaeSpec& spec, std::uint64_t seed) {
  Validate(spec);
  TorchUseOneThread();
  at::Generator gen = MakeGenerator(seed);
  return std::make_unique<TorchVae>(spec, gen);
}

std::unique_ptr<VaeTrainerCore> MakeTorchVaeTrainer(const VaeTrainOptions& options, std::uint64_t seed) {
  if (options.batch_size < 1) throw std::invalid_argument("VaeTrainOptions: batch_size must be >= 1");
  if (!(options.beta >= 0.0)) throw std::invalid_argument("VaeTrainOptions: beta must be >= 0");
  ValidateAdam(AdamOptions{options.lr, options.weight_decay});
  TorchUseOneThread();
  return std::make_unique<TorchVaeTrainerCore>(options, seed);
}

// ---------------------------------------------------------------------------
// DdpgAgent

namespace {
// target <- tau * online + (1 - tau) * target, parameter by parameter.
void SoftUpdate(LinearStack& target, LinearStack& online, double tau) {
  at::NoGradGuard no_grad;
  const std::vector<at::Tensor> t = ParameterList(target), o = ParameterList(online);
  for (std::size_t i = 0; i < t.size(); ++i) const_cast<at::Tensor&>(t[i]).mul_(1.0 - tau).add_(o[i], tau);
}

void ValidateDdpg(const DdpgOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("DdpgOptions: " + what); };
  if (!(o.gamma >= 0.0 && o.gamma <= 1.0)) bad("gamma must be in [0, 1]");
  if (!(o.tau > 0.0 && o.tau <= 1.0)) bad("tau must be in (0, 1]");
  if (o.batch_size < 1 || o.buffer_capacity < 1 || o.warmup < 1) bad("batch_size, buffer_capacity and warmup must be >= 1");
  ValidateAdam(AdamOptions{o.actor_lr});
  ValidateAdam(AdamOptions{o.critic_lr, o.critic_weight_decay});
}

struct TorchDdpg final : DdpgAgent::Impl {
  DdpgSpec spec_;
  DdpgOptions options_;
  LinearStack actor, critic, actor_target, critic_target;
  AdamCore actor_adam, critic_adam;
  ReplayBuffer buffer;
  ExplorationNoise noise;
  std::mt19937_64 rng;
  Eigen::VectorXd low, high, centre, half;
  TransitionBatch batch;  // reused by update()

  TorchDdpg(const DdpgSpec& s, const DdpgOptions& o, at::Generator& gen, std::uint64_t seed)
      : spec_(s), options_(o), actor(s.actor(), gen), critic(s.critic(), gen), actor_target(actor),
        critic_target(critic), actor_adam(AdamOptions{o.actor_lr}),
        critic_adam(AdamOptions{o.critic_lr, o.critic_weight_decay}),
        buffer(o.buffer_capacity, s.state_dim, s.action_dim()), noise(o.noise, s.action_dim()),
        rng(seed ^ 0x9E3779B97F4A7C15ull) {
    low = Eigen::Map<const Eigen::VectorXd>(s.action_low.data(), s.action_dim());
    high = Eigen::Map<const Eigen::VectorXd>(s.action_high.data(), s.action_dim());
    centre = 0.5 * (low + high);
    half = 0.5 * (high - low);
  }

  template <class F>
  void forEach(F&& f) {
    actor.forEach("actor.", f);
    critic.forEach("critic.", f);
    actor_target.forEach("actor_target.", f);
    critic_target.forEach("critic_target.", f);
  }

  // Box actions <-> the actor's and critic's [-1, 1] units.
  Eigen::MatrixXd toBox(const Eigen::MatrixXd& u) const {
    return (u.array().rowwise() * half.transpose().array()).rowwise() + centre.transpose().array();
  }
  Eigen::MatrixXd toUnit(const Eigen::MatrixXd& a) const {
    return (a.rowwise() - centre.transpose()).array().rowwise() / half.transpose().array();
  }
  static at::Tensor Q(const LinearStack& critic, const at::Tensor& s, const at::Tensor& u) {
    return critic.forward(at::cat({s, u}, 1)).view({-1});
  }

  std::unique_ptr<DdpgAgent::Impl> clone() const override { return std::make_unique<TorchDdpg>(*this); }
  const DdpgSpec& spec() const override { return spec_; }
  const DdpgOptions& options() const override { return options_; }

  Eigen::MatrixXd actBatch(const Eigen::MatrixXd& states) const override {
    RequireColumns(states, spec_.state_dim, "DdpgAgent states");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return toBox(ToEigen(actor.forward(ToTensor(states))));
  }

  Eigen::VectorXd explore(const Eigen::VectorXd& state) override {
    const Eigen::VectorXd a =
        Eigen::VectorXd(actBatch(state.transpose()).row(0).transpose()) + noise.sample(rng).cwiseProduct(half);
    return a.cwiseMax(low).cwiseMin(high);
  }

  void resetNoise() override { noise.reset(); }

  void observe(const Eigen::VectorXd& state, const Eigen::VectorXd& action, double reward,
               const Eigen::VectorXd& next_state, bool terminal) override {
    if (!std::isfinite(reward) || !state.allFinite() || !action.allFinite() || !next_state.allFinite())
      throw std::invalid_argument("DdpgAgent::observe: a transition with a NaN or infinite value");
    buffer.add(state, action, reward, next_state, terminal);
  }

  int bufferSize() const override { return buffer.size(); }

  DdpgStats update() override {
    TorchDdpg& m = *this;
    DdpgStats stats;
    if (m.buffer.size() < m.options_.warmup) return stats;
    TorchUseOneThread();
    m.buffer.sample(m.options_.batch_size, m.rng, m.batch);
    const at::Tensor s = ToTensor(m.batch.states), u = ToTensor(m.toUnit(m.batch.actions));
    const at::Tensor r = ToTensor(m.batch.rewards), s2 = ToTensor(m.batch.next_states);
    const at::Tensor done = ToTensor(m.batch.terminal);
    at::Tensor y;
    {
      at::NoGradGuard no_grad;
      y = r + m.options_.gamma * (1.0 - done) * Q(m.critic_target, s2, m.actor_target.forward(s2));
    }
    const std::vector<at::Tensor> critic_params = ParameterList(m.critic), actor_params = ParameterList(m.actor);
    ZeroGrad(critic_params);
    const at::Tensor critic_loss = at::mse_loss(Q(m.critic, s, u), y);
    critic_loss.backward();
    m.critic_adam.step(critic_params);

    ZeroGrad(actor_params);
    const at::Tensor actor_loss = -Q(m.critic, s, m.actor.forward(s)).mean();
    actor_loss.backward();
    m.actor_adam.step(actor_params);
    ZeroGrad(critic_params);  // the actor's pass left gradients on the critic

    SoftUpdate(m.critic_target, m.critic, m.options_.tau);
    SoftUpdate(m.actor_target, m.actor, m.options_.tau);
    stats.updated = true;
    stats.critic_loss = critic_loss.item<double>();
    stats.actor_loss = actor_loss.item<double>();
    return stats;
  }

  double q(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const override {
    RequireColumns(state.transpose(), spec_.state_dim, "DdpgAgent::q state");
    RequireColumns(action.transpose(), spec_.action_dim(), "DdpgAgent::q action");
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    return Q(critic, ToTensor(Eigen::MatrixXd(state.transpose())), ToTensor(toUnit(action.transpose())))
        .item<double>();
  }

  std::vector<NamedTensor> parameters() const override { return NamedParameters(*this); }
  void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) override {
    SetNamedParameters(*this, tensors, source);
  }
};

}  // namespace

std::unique_ptr<DdpgAgent::Impl> MakeTorchDdpgAgent(const DdpgSpec& spec, const DdpgOptions& options,
                                                    std::uint64_t seed) {
  Validate(spec);
  ValidateDdpg(options);
  TorchUseOneThread();
  at::Generator gen = MakeGenerator(seed);
  return std::make_unique<TorchDdpg>(spec, options, gen, seed);
}

// ---------------------------------------------------------------------------
// GruRegressor and GruTrainer

namespace {
using MatrixF = Eigen::MatrixXf;
using VectorF = Eigen::VectorXf;

MatrixF ToEigenF(const at::Tensor& t) {
  const at::Tensor c = t.detach().contiguous();
  return Eigen::Map<const RowMajorF>(c.data_ptr<float>(), c.size(0), c.dim() == 2 ? c.size(1) : 1);
}

void ActivateInPlace(MatrixF& x, Activation a) {
  if (a == Activation::kRelu) x = x.cwiseMax(0.0f);
  if (a == Activation::kTanh) x = x.array().tanh().matrix();
}

struct TorchGru final : GruRegressor::Impl {
  GruSpec spec_;
  // Per layer: weight_ih [3H, in], weight_hh [3H, H], bias_ih [3H], bias_hh [3H].
  std::vector<at::Tensor> w_ih, w_hh, b_ih, b_hh;
  LinearStack dense;

  // Eigen copies for generate(), refreshed after every change of the weights.
  std::vector<MatrixF> e_w_ih, e_w_hh, e_dense_w;
  std::vector<VectorF> e_b_ih, e_b_hh, e_dense_b;

  TorchGru(const GruSpec& s, at::Generator& gen) : spec_(s) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(s.gru_hidden));  // nn.GRU's init
    const std::int64_t h3 = 3 * s.gru_hidden;
    auto uniform = [&](std::vector<std::int64_t> shape) {
      return at::empty(shape, at::kFloat).uniform_(-bound, bound, gen).requires_grad_();
    };
    for (int k = 0; k < s.gru_layers; ++k) {
      w_ih.push_back(uniform({h3, k == 0 ? s.input_dim : s.gru_hidden}));
      w_hh.push_back(uniform({h3, s.gru_hidden}));
      b_ih.push_back(uniform({h3}));
      b_hh.push_back(uniform({h3}));
    }
    dense = LinearStack(s.dense(), gen);
    refresh();
  }
  TorchGru(const TorchGru& o) : spec_(o.spec_), dense(o.dense) {
    for (std::size_t k = 0; k < o.w_ih.size(); ++k) {
      w_ih.push_back(CloneParameter(o.w_ih[k]));
      w_hh.push_back(CloneParameter(o.w_hh[k]));
      b_ih.push_back(CloneParameter(o.b_ih[k]));
      b_hh.push_back(CloneParameter(o.b_hh[k]));
    }
    refresh();
  }

  template <class F>
  void forEach(F&& f) {
    for (std::size_t k = 0; k < w_ih.size(); ++k) {
      const std::string l = std::to_string(k);
      f("gru.weight_ih_l" + l, w_ih[k]);
      f("gru.weight_hh_l" + l, w_hh[k]);
      f("gru.bias_ih_l" + l, b_ih[k]);
      f("gru.bias_hh_l" + l, b_hh[k]);
    }
    dense.forEach("dense.", f);
  }

  void refresh() {
    e_w_ih.clear(), e_w_hh.clear(), e_b_ih.clear(), e_b_hh.clear(), e_dense_w.clear(), e_dense_b.clear();
    for (std::size_t k = 0; k < w_ih.size(); ++k) {
      e_w_ih.push_back(ToEigenF(w_ih[k]));
      e_w_hh.push_back(ToEigenF(w_hh[k]));
      e_b_ih.push_back(ToEigenF(b_ih[k]));
      e_b_hh.push_back(ToEigenF(b_hh[k]));
    }
    for (const LinearLayer& l : dense.layers) {
      e_dense_w.push_back(ToEigenF(l.weight));
      e_dense_b.push_back(ToEigenF(l.bias));
    }
  }

  // [B, T, input] -> [B, T, output] on torch (differentiable).
  at::Tensor forward(const at::Tensor& inputs, std::int64_t steps) const {
    const std::int64_t b = inputs.size(0);
    const at::Tensor x = inputs.unsqueeze(1).expand({b, steps, inputs.size(1)});
    std::vector<at::Tensor> params;
    for (std::size_t k = 0; k < w_ih.size(); ++k) params.insert(params.end(), {w_ih[k], w_hh[k], b_ih[k], b_hh[k]});
    const at::Tensor h0 = at::zeros({spec_.gru_layers, b, spec_.gru_hidden}, at::kFloat);
    const at::Tensor top = std::get<0>(at::gru(x, h0, params, /*has_biases=*/true, spec_.gru_layers, /*dropout=*/0.0,
                                               /*train=*/false, /*bidirectional=*/false, /*batch_first=*/true));
    return dense.forward(top.reshape({b * steps, spec_.gru_hidden})).view({b, steps, spec_.output_dim});
  }

  std::unique_ptr<GruRegressor::Impl> clone() const override { return std::make_unique<TorchGru>(*this); }
  const GruSpec& spec() const override { return spec_; }

  // PyTorch's GRU cell, gates in the order r, z, n:
  //   r = sigma(Wir x + bir + Whr h + bhr), z = sigma(Wiz x + biz + Whz h + bhz),
  //   n = tanh(Win x + bin + r * (Whn h + bhn)), h' = (1 - z) n + z h.
  // Layer by layer over the whole sequence: a layer's input projections for all steps
  // are one matrix product (the first layer's is one column: the input is constant),
  // only the hidden-state products run step by step.
  Eigen::MatrixXd generate(const Eigen::VectorXd& input, int steps) const override {
    const TorchGru& m = *this;
    if (input.size() != m.spec_.input_dim)
      throw std::invalid_argument("GruRegressor::generate: expected an input of " + std::to_string(m.spec_.input_dim) +
                                  " values, got " + std::to_string(input.size()));
    if (steps < 0) throw std::invalid_argument("GruRegressor::generate: steps must be >= 0");
    const int H = m.spec_.gru_hidden, L = m.spec_.gru_layers;
    MatrixF seq(H, steps);       // the current layer's hidden states, one column per step
    MatrixF projected(3 * H, steps);
    VectorF h(H), gh(3 * H), r(H), z(H), n(H);
    const VectorF first = m.e_w_ih[0] * input.cast<float>() + m.e_b_ih[0];
    for (int k = 0; k < L; ++k) {
      if (k > 0) {
        projected.noalias() = m.e_w_ih[k] * seq;
        projected.colwise() += m.e_b_ih[k];
      }
      h.setZero();
      for (int t = 0; t < steps; ++t) {
        const Eigen::Map<const VectorF> gi(k == 0 ? first.data() : projected.col(t).data(), 3 * H);
        gh.noalias() = m.e_w_hh[k] * h;
        gh += m.e_b_hh[k];
        r = (1.0f + (-(gi.head(H) + gh.head(H))).array().exp()).inverse().matrix();
        z = (1.0f + (-(gi.segment(H, H) + gh.segment(H, H))).array().exp()).inverse().matrix();
        n = (gi.tail(H).array() + r.array() * gh.tail(H).array()).tanh().matrix();
        h = ((1.0f - z.array()) * n.array() + z.array() * h.array()).matrix();
        seq.col(t) = h;
      }
    }
    MatrixF y = seq;
    for (std::size_t i = 0; i < m.e_dense_w.size(); ++i) {
      MatrixF next = m.e_dense_w[i] * y;
      next.colwise() += m.e_dense_b[i];
      ActivateInPlace(next, m.dense.activation[i]);
      y = std::move(next);
    }
    return y.transpose().cast<double>();
  }

  std::vector<NamedTensor> parameters() const override { return NamedParameters(*this); }
  void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) override {
    SetNamedParameters(*this, tensors, source);
    refresh();
  }
};

TorchGru& AsTorch(GruRegressor::Impl& model) { return static_cast<TorchGru&>(model); }

struct TorchGruTrainerCore final : GruTrainerCore {
  GruTrainOptions options_;
  AdamCore adam;
  at::Tensor kappa;  // [outputs]

  TorchGruTrainerCore(const GruTrainOptions& o, at::Tensor k)
      : options_(o), adam(AdamOptions{o.lr, o.weight_decay}), kappa(std::move(k)) {}

  std::unique_ptr<GruTrainerCore> clone() const override { return std::make_unique<TorchGruTrainerCore>(*this); }
  const GruTrainOptions& options() const override { return options_; }
  void setLearningRate(double lr) override {
    ValidateAdam(AdamOptions{lr, options_.weight_decay});
    options_.lr = lr;
    adam.options.lr = lr;
  }

  GruLoss step(GruRegressor::Impl& model, const Eigen::MatrixXd& inputs,
               const std::vector<Eigen::MatrixXd>& targets) override {
    TorchGru& m = AsTorch(model);
    RequireColumns(inputs, m.spec_.input_dim, "GruTrainer inputs");
    if (inputs.rows() == 0 || static_cast<std::size_t>(inputs.rows()) != targets.size())
      throw std::invalid_argument("GruTrainer::step: one target sequence per input row, at least one");
    const Eigen::Index steps = targets[0].rows();
    if (steps < 2) throw std::invalid_argument("GruTrainer::step: target sequences need at least 2 steps");
    for (const Eigen::MatrixXd& y : targets) {
      RequireColumns(y, m.spec_.output_dim, "GruTrainer targets");
      if (y.rows() != steps) throw std::invalid_argument("GruTrainer::step: target sequences of different lengths");
    }
    TorchUseOneThread();
    const std::int64_t b = inputs.rows();
    at::Tensor y = at::empty({b, steps, m.spec_.output_dim}, at::kFloat);
    for (std::int64_t i = 0; i < b; ++i) y[i].copy_(ToTensor(targets[static_cast<std::size_t>(i)]));
    const at::Tensor diff = m.forward(ToTensor(inputs), steps) - y;
    const at::Tensor shape = diff.pow(2).mean(at::IntArrayRef{0, 1});
    const at::Tensor velocity = (diff.slice(1, 1) - diff.slice(1, 0, steps - 1)).pow(2).mean(at::IntArrayRef{0, 1});
    const at::Tensor shape_total = (kappa * shape).sum(), velocity_total = (kappa * velocity).sum();
    const at::Tensor loss = shape_total + options_.velocity_weight * velocity_total;
    const std::vector<at::Tensor> params = ParameterList(m);
    ZeroGrad(params);
    loss.backward();
    adam.step(params);
    m.refresh();
    return GruLoss{loss.item<double>(), shape_total.item<double>(), velocity_total.item<double>()};
  }
};

}  // namespace

std::unique_ptr<GruRegressor::Impl> MakeTorchGruRegressor(const GruSpec& spec, std::uint64_t seed) {
  Validate(spec);
  TorchUseOneThread();
  at::Generator gen = MakeGenerator(seed);
  return std::make_unique<TorchGru>(spec, gen);
}

std::unique_ptr<GruTrainerCore> MakeTorchGruTrainer(const GruSpec& model, const GruTrainOptions& options) {
  ValidateAdam(AdamOptions{options.lr, options.weight_decay});
  const int outputs = model.output_dim;
  if (!options.joint_weights.empty() && static_cast<int>(options.joint_weights.size()) != outputs)
    throw std::invalid_argument("GruTrainOptions: joint_weights needs one weight per output (" + std::to_string(outputs) + ")");
  if (!(options.velocity_weight >= 0.0)) throw std::invalid_argument("GruTrainOptions: velocity_weight must be >= 0");
  TorchUseOneThread();
  Eigen::VectorXd kappa = options.joint_weights.empty()
                              ? Eigen::VectorXd::Ones(outputs)
                              : Eigen::Map<const Eigen::VectorXd>(options.joint_weights.data(), outputs).eval();
  return std::make_unique<TorchGruTrainerCore>(options, ToTensor(kappa));
}

}  // namespace tb
