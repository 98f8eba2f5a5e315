// The public network and trainer classes of engine/learning: thin forwarders to the
// implementations in the libtorch module (torch_backend.h), which Torch() loads on
// the first constructor. No torch here; what runs on Eigen alone (a single row as a
// batch of one, reconstruct = decode o encode, PPO's sample-and-score loop) stays.
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/learning/torch_backend.h"

namespace tb {

namespace {
void RequireColumns(const Eigen::MatrixXd& m, int cols, const char* what) {
  if (m.cols() != cols)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(cols) +
                                " columns, got " + std::to_string(m.cols()));
}
}  // namespace

// ---------------------------------------------------------------------------
// Mlp and Adam

Mlp::Mlp(const MlpSpec& spec, std::uint64_t seed) : impl_(Torch().makeMlp(spec, seed)) {}
Mlp::~Mlp() = default;
Mlp::Mlp(const Mlp& other) : impl_(other.impl_->clone()) {}
Mlp& Mlp::operator=(const Mlp& other) {
  if (this != &other) impl_ = other.impl_->clone();
  return *this;
}
Mlp::Mlp(Mlp&& other) noexcept = default;
Mlp& Mlp::operator=(Mlp&& other) noexcept = default;

const MlpSpec& Mlp::spec() const { return impl_->spec(); }
Eigen::MatrixXd Mlp::forward(const Eigen::MatrixXd& inputs) const { return impl_->forward(inputs); }
std::vector<NamedTensor> Mlp::parameters() const { return impl_->parameters(); }
void Mlp::setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) {
  impl_->setParameters(tensors, source);
}

Adam::Adam(const AdamOptions& options) : impl_(Torch().makeAdam(options)) {}
Adam::~Adam() = default;
Adam::Adam(const Adam& other) : impl_(other.impl_->clone()) {}
Adam& Adam::operator=(const Adam& other) {
  if (this != &other) impl_ = other.impl_->clone();
  return *this;
}
Adam::Adam(Adam&& other) noexcept = default;
Adam& Adam::operator=(Adam&& other) noexcept = default;

const AdamOptions& Adam::options() const { return impl_->options(); }
int Adam::steps() const { return impl_->steps(); }

double Adam::stepMse(Mlp& net, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets) {
  return impl_->stepMse(*net.impl_, inputs, targets);
}

void Adam::stepOutputGradient(Mlp& net, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& output_gradient) {
  impl_->stepOutputGradient(*net.impl_, inputs, output_gradient);
}

// ---------------------------------------------------------------------------
// GaussianPolicy and PpoTrainer

GaussianPolicy::GaussianPolicy(const GaussianPolicySpec& spec, std::uint64_t seed)
    : impl_(Torch().makeGaussianPolicy(spec, seed)) {}
GaussianPolicy::~GaussianPolicy() = default;
GaussianPolicy::GaussianPolicy(const GaussianPolicy& other) : impl_(other.impl_->clone()) {}
GaussianPolicy& GaussianPolicy::operator=(const GaussianPolicy& other) {
  if (this != &other) impl_ = other.impl_->clone();
  return *this;
}
GaussianPolicy::GaussianPolicy(GaussianPolicy&& other) noexcept = default;
GaussianPolicy& GaussianPolicy::operator=(GaussianPolicy&& other) noexcept = default;

const GaussianPolicySpec& GaussianPolicy::spec() const { return impl_->spec(); }

Eigen::MatrixXd GaussianPolicy::actBatch(const Eigen::MatrixXd& states) const { return impl_->actBatch(states); }
Eigen::VectorXd GaussianPolicy::act(const Eigen::VectorXd& state) const {
  return actBatch(state.transpose()).row(0).transpose();
}

Eigen::MatrixXd GaussianPolicy::sampleBatch(const Eigen::MatrixXd& states, std::uint64_t seed) const {
  return impl_->sampleBatch(states, seed);
}
Eigen::VectorXd GaussianPolicy::sample(const Eigen::VectorXd& state, std::uint64_t seed) const {
  return sampleBatch(state.transpose(), seed).row(0).transpose();
}

Eigen::VectorXd GaussianPolicy::valueBatch(const Eigen::MatrixXd& states) const { return impl_->valueBatch(states); }
Eigen::VectorXd GaussianPolicy::logProbBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
  return impl_->logProbBatch(states, actions);
}
Eigen::VectorXd GaussianPolicy::logStd() const { return impl_->logStd(); }

std::vector<NamedTensor> GaussianPolicy::parameters() const { return impl_->parameters(); }
void GaussianPolicy::setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) {
  impl_->setParameters(tensors, source);
}

struct PpoTrainer::Impl {
  GaussianPolicy policy;
  std::unique_ptr<PpoTrainerCore> core;

  Impl(GaussianPolicy p, std::unique_ptr<PpoTrainerCore> c) : policy(std::move(p)), core(std::move(c)) {}
  Impl(const Impl& o) : policy(o.policy), core(o.core->clone()) {}
};

PpoTrainer::PpoTrainer(GaussianPolicy policy, const PpoOptions& options, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(std::move(policy), Torch().makePpoTrainer(options, seed))) {}
PpoTrainer::~PpoTrainer() = default;
PpoTrainer::PpoTrainer(const PpoTrainer& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
PpoTrainer& PpoTrainer::operator=(const PpoTrainer& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
PpoTrainer::PpoTrainer(PpoTrainer&& other) noexcept = default;
PpoTrainer& PpoTrainer::operator=(PpoTrainer&& other) noexcept = default;

const GaussianPolicy& PpoTrainer::policy() const { return impl_->policy; }
const PpoOptions& PpoTrainer::options() const { return impl_->core->options(); }

Eigen::MatrixXd PpoTrainer::sample(const Eigen::MatrixXd& states) {
  return impl_->core->sample(*impl_->policy.impl_, states);
}

PpoStats PpoTrainer::update(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                            const Eigen::VectorXd& rewards) {
  return impl_->core->update(*impl_->policy.impl_, states, actions, rewards);
}

PpoStats PpoTrainer::sampleAndUpdate(const Eigen::MatrixXd& states, const PpoReward& reward,
                                     int actions_per_state) {
  if (actions_per_state < 1) throw std::invalid_argument("PpoTrainer::sampleAndUpdate: actions_per_state must be >= 1");
  RequireColumns(states, impl_->policy.spec().state_dim, "PpoTrainer states");
  const Eigen::Index n = states.rows() * actions_per_state;
  Eigen::MatrixXd repeated(n, states.cols());
  std::vector<int> rows(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    rows[static_cast<std::size_t>(i)] = static_cast<int>(i / actions_per_state);
    repeated.row(i) = states.row(i / actions_per_state);
  }
  const Eigen::MatrixXd actions = sample(repeated);
  const Eigen::VectorXd r = reward(actions, rows);
  if (r.size() != n)
    throw std::invalid_argument("PpoTrainer::sampleAndUpdate: the reward returned " + std::to_string(r.size()) +
                                " values for " + std::to_string(n) + " actions");
  return update(repeated, actions, r);
}

// ---------------------------------------------------------------------------
// Vae and VaeTrainer

Vae::Vae(const VaeSpec& spec, std::uint64_t seed) : impl_(Torch().makeVae(spec, seed)) {}
Vae::~Vae() = default;
Vae::Vae(const Vae& other) : impl_(other.impl_->clone()) {}
Vae& Vae::operator=(const Vae& other) {
  if (this != &other) impl_ = other.impl_->clone();
  return *this;
}
Vae::Vae(Vae&& other) noexcept = default;
Vae& Vae::operator=(Vae&& other) noexcept = default;

const VaeSpec& Vae::spec() const { return impl_->spec(); }
Eigen::MatrixXd Vae::encode(const Eigen::MatrixXd& inputs) const { return impl_->encode(inputs); }
Eigen::MatrixXd Vae::encodeLogVar(const Eigen::MatrixXd& inputs) const { return impl_->encodeLogVar(inputs); }
Eigen::MatrixXd Vae::decode(const Eigen::MatrixXd& latents) const { return impl_->decode(latents); }
Eigen::MatrixXd Vae::reconstruct(const Eigen::MatrixXd& inputs) const { return decode(encode(inputs)); }

std::vector<NamedTensor> Vae::parameters() const { return impl_->parameters(); }
void Vae::setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) {
  impl_->setParameters(tensors, source);
}

struct VaeTrainer::Impl {
  Vae vae;
  std::unique_ptr<VaeTrainerCore> core;

  Impl(Vae v, std::unique_ptr<VaeTrainerCore> c) : vae(std::move(v)), core(std::move(c)) {}
  Impl(const Impl& o) : vae(o.vae), core(o.core->clone()) {}
};

VaeTrainer::VaeTrainer(Vae vae, const VaeTrainOptions& options, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(std::move(vae), Torch().makeVaeTrainer(options, seed))) {}
VaeTrainer::~VaeTrainer() = default;
VaeTrainer::VaeTrainer(const VaeTrainer& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
VaeTrainer& VaeTrainer::operator=(const VaeTrainer& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
VaeTrainer::VaeTrainer(VaeTrainer&& other) noexcept = default;
VaeTrainer& VaeTrainer::operator=(VaeTrainer&& other) noexcept = default;

const Vae& VaeTrainer::vae() const { return impl_->vae; }
const VaeTrainOptions& VaeTrainer::options() const { return impl_->core->options(); }

VaeStats VaeTrainer::step(const Eigen::MatrixXd& batch) { return impl_->core->step(*impl_->vae.impl_, batch); }
VaeStats VaeTrainer::trainEpoch(const Eigen::MatrixXd& data) {
  return impl_->core->trainEpoch(*impl_->vae.impl_, data);
}

// ---------------------------------------------------------------------------
// DdpgAgent

DdpgAgent::DdpgAgent(const DdpgSpec& spec, const DdpgOptions& options, std::uint64_t seed)
    : impl_(Torch().makeDdpgAgent(spec, options, seed)) {}
DdpgAgent::~DdpgAgent() = default;
DdpgAgent::DdpgAgent(const DdpgAgent& other) : impl_(other.impl_->clone()) {}
DdpgAgent& DdpgAgent::operator=(const DdpgAgent& other) {
  if (this != &other) impl_ = other.impl_->clone();
  return *this;
}
DdpgAgent::DdpgAgent(DdpgAgent&& other) noexcept = default;
DdpgAgent& DdpgAgent::operator=(DdpgAgent&& other) noexcept = default;

const DdpgSpec& DdpgAgent::spec() const { return impl_->spec(); }
const DdpgOptions& DdpgAgent::options() const { return impl_->options(); }

Eigen::MatrixXd DdpgAgent::actBatch(const Eigen::MatrixXd& states) const { return impl_->actBatch(states); }
Eigen::VectorXd DdpgAgent::act(const Eigen::VectorXd& state) const {
  return actBatch(state.transpose()).row(0).transpose();
}
Eigen::VectorXd DdpgAgent::explore(const Eigen::VectorXd& state) { return impl_->explore(state); }
void DdpgAgent::resetNoise() { impl_->resetNoise(); }

void DdpgAgent::observe(const Eigen::VectorXd& state, const Eigen::VectorXd& action, double reward,
                        const Eigen::VectorXd& next_state, bool terminal) {
  impl_->observe(state, action, reward, next_state, terminal);
}
int DdpgAgent::bufferSize() const { return impl_->bufferSize(); }
DdpgStats DdpgAgent::update() { return impl_->update(); }
double DdpgAgent::q(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const {
  return impl_->q(state, action);
}

std::vector<NamedTensor> DdpgAgent::parameters() const { return impl_->parameters(); }
void DdpgAgent::setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) {
  impl_->setParameters(tensors, source);
}

// ---------------------------------------------------------------------------
// GruRegressor and GruTrainer

GruRegressor::GruRegressor(const GruSpec& spec, std::uint64_t seed) : impl_(Torch().makeGruRegressor(spec, seed)) {}
GruRegressor::~GruRegressor() = default;
GruRegressor::GruRegressor(const GruRegressor& other) : impl_(other.impl_->clone()) {}
GruRegressor& GruRegressor::operator=(const GruRegressor& other) {
  if (this != &other) impl_ = other.impl_->clone();
  return *this;
}
GruRegressor::GruRegressor(GruRegressor&& other) noexcept = default;
GruRegressor& GruRegressor::operator=(GruRegressor&& other) noexcept = default;

const GruSpec& GruRegressor::spec() const { return impl_->spec(); }
Eigen::MatrixXd GruRegressor::generate(const Eigen::VectorXd& input, int steps) const {
  return impl_->generate(input, steps);
}
std::vector<NamedTensor> GruRegressor::parameters() const { return impl_->parameters(); }
void GruRegressor::setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) {
  impl_->setParameters(tensors, source);
}

struct GruTrainer::Impl {
  GruRegressor model;
  std::unique_ptr<GruTrainerCore> core;

  Impl(GruRegressor m, std::unique_ptr<GruTrainerCore> c) : model(std::move(m)), core(std::move(c)) {}
  Impl(const Impl& o) : model(o.model), core(o.core->clone()) {}
};

GruTrainer::GruTrainer(GruRegressor model, const GruTrainOptions& options) {
  std::unique_ptr<GruTrainerCore> core = Torch().makeGruTrainer(model.spec(), options);
  impl_ = std::make_unique<Impl>(std::move(model), std::move(core));
}
GruTrainer::~GruTrainer() = default;
GruTrainer::GruTrainer(const GruTrainer& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
GruTrainer& GruTrainer::operator=(const GruTrainer& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
GruTrainer::GruTrainer(GruTrainer&& other) noexcept = default;
GruTrainer& GruTrainer::operator=(GruTrainer&& other) noexcept = default;

const GruRegressor& GruTrainer::model() const { return impl_->model; }
const GruTrainOptions& GruTrainer::options() const { return impl_->core->options(); }
void GruTrainer::setLearningRate(double lr) { impl_->core->setLearningRate(lr); }

GruLoss GruTrainer::step(const Eigen::MatrixXd& inputs, const std::vector<Eigen::MatrixXd>& targets) {
  return impl_->core->step(*impl_->model.impl_, inputs, targets);
}

// ---------------------------------------------------------------------------
// State dicts and TorchScript

void SaveStateDict(const std::string& path, const std::vector<NamedTensor>& tensors) {
  Torch().saveStateDict(path, tensors);
}

std::vector<NamedTensor> LoadStateDict(const std::string& path) { return Torch().loadStateDict(path); }

TorchScriptModule::TorchScriptModule(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TorchScriptModule::~TorchScriptModule() = default;
TorchScriptModule::TorchScriptModule(const TorchScriptModule& other)
    : impl_(other.impl_->clone()), path_(other.path_) {}
TorchScriptModule& TorchScriptModule::operator=(const TorchScriptModule& other) {
  if (this != &other) {
    impl_ = other.impl_->clone();
    path_ = other.path_;
  }
  return *this;
}
TorchScriptModule::TorchScriptModule(TorchScriptModule&& other) noexcept = default;
TorchScriptModule& TorchScriptModule::operator=(TorchScriptModule&& other) noexcept = default;

TorchScriptModule TorchScriptModule::Load(const std::string& path) {
  TorchScriptModule m(Torch().loadTorchScript(path));
  m.path_ = path;
  return m;
}

std::vector<NamedTensor> TorchScriptModule::parameters() const { return impl_->parameters(); }
void TorchScriptModule::setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) {
  impl_->setParameters(tensors, source);
}
Eigen::MatrixXd TorchScriptModule::forward(const Eigen::MatrixXd& inputs) const {
  return impl_->forward(inputs, path_);
}
void TorchScriptModule::save(const std::string& path) const { impl_->save(path); }

}  // namespace tb
