// tb_learning without libtorch (TB_WITH_TORCH=OFF): the same symbols as
// torch_networks.cc and torch_io.cc, every entry point throwing
// UserError(NoTorchMessage()). No object can be built, so the other methods are
// unreachable; they exist so that everything links.
#include "engine/core/error.h"
#include "engine/learning/backend.h"
#include "engine/learning/ddpg.h"
#include "engine/learning/gaussian_policy.h"
#include "engine/learning/gru_regressor.h"
#include "engine/learning/mlp.h"
#include "engine/learning/model_io.h"
#include "engine/learning/ppo.h"
#include "engine/learning/vae.h"

namespace tb {

bool TorchAvailable() { return false; }
void UseOneTorchThread() {}

namespace {
[[noreturn]] void NoTorch() { throw UserError(NoTorchMessage()); }
}  // namespace

struct Mlp::Impl {};
Mlp::Mlp(const MlpSpec&, std::uint64_t) { NoTorch(); }
Mlp::~Mlp() = default;
Mlp::Mlp(const Mlp&) { NoTorch(); }
Mlp& Mlp::operator=(const Mlp&) { NoTorch(); }
Mlp::Mlp(Mlp&&) noexcept = default;
Mlp& Mlp::operator=(Mlp&&) noexcept = default;
const MlpSpec& Mlp::spec() const { NoTorch(); }
Eigen::MatrixXd Mlp::forward(const Eigen::MatrixXd&) const { NoTorch(); }
std::vector<NamedTensor> Mlp::parameters() const { NoTorch(); }
void Mlp::setParameters(const std::vector<NamedTensor>&, const std::string&) { NoTorch(); }

struct Adam::Impl {};
Adam::Adam(const AdamOptions&) { NoTorch(); }
Adam::~Adam() = default;
Adam::Adam(const Adam&) { NoTorch(); }
Adam& Adam::operator=(const Adam&) { NoTorch(); }
Adam::Adam(Adam&&) noexcept = default;
Adam& Adam::operator=(Adam&&) noexcept = default;
const AdamOptions& Adam::options() const { NoTorch(); }
int Adam::steps() const { NoTorch(); }
double Adam::stepMse(Mlp&, const Eigen::MatrixXd&, const Eigen::MatrixXd&) { NoTorch(); }
void Adam::stepOutputGradient(Mlp&, const Eigen::MatrixXd&, const Eigen::MatrixXd&) { NoTorch(); }

struct GaussianPolicy::Impl {};
GaussianPolicy::GaussianPolicy(const GaussianPolicySpec&, std::uint64_t) { NoTorch(); }
GaussianPolicy::~GaussianPolicy() = default;
GaussianPolicy::GaussianPolicy(const GaussianPolicy&) { NoTorch(); }
GaussianPolicy& GaussianPolicy::operator=(const GaussianPolicy&) { NoTorch(); }
GaussianPolicy::GaussianPolicy(GaussianPolicy&&) noexcept = default;
GaussianPolicy& GaussianPolicy::operator=(GaussianPolicy&&) noexcept = default;
const GaussianPolicySpec& GaussianPolicy::spec() const { NoTorch(); }
Eigen::VectorXd GaussianPolicy::act(const Eigen::VectorXd&) const { NoTorch(); }
Eigen::MatrixXd GaussianPolicy::actBatch(const Eigen::MatrixXd&) const { NoTorch(); }
Eigen::VectorXd GaussianPolicy::sample(const Eigen::VectorXd&, std::uint64_t) const { NoTorch(); }
Eigen::MatrixXd GaussianPolicy::sampleBatch(const Eigen::MatrixXd&, std::uint64_t) const { NoTorch(); }
Eigen::VectorXd GaussianPolicy::valueBatch(const Eigen::MatrixXd&) const { NoTorch(); }
Eigen::VectorXd GaussianPolicy::logProbBatch(const Eigen::MatrixXd&, const Eigen::MatrixXd&) const { NoTorch(); }
Eigen::VectorXd GaussianPolicy::logStd() const { NoTorch(); }
std::vector<NamedTensor> GaussianPolicy::parameters() const { NoTorch(); }
void GaussianPolicy::setParameters(const std::vector<NamedTensor>&, const std::string&) { NoTorch(); }

struct PpoTrainer::Impl {};
PpoTrainer::PpoTrainer(GaussianPolicy, const PpoOptions&, std::uint64_t) { NoTorch(); }
PpoTrainer::~PpoTrainer() = default;
PpoTrainer::PpoTrainer(const PpoTrainer&) { NoTorch(); }
PpoTrainer& PpoTrainer::operator=(const PpoTrainer&) { NoTorch(); }
PpoTrainer::PpoTrainer(PpoTrainer&&) noexcept = default;
PpoTrainer& PpoTrainer::operator=(PpoTrainer&&) noexcept = default;
const GaussianPolicy& PpoTrainer::policy() const { NoTorch(); }
const PpoOptions& PpoTrainer::options() const { NoTorch(); }
Eigen::MatrixXd PpoTrainer::sample(const Eigen::MatrixXd&) { NoTorch(); }
PpoStats PpoTrainer::update(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::VectorXd&) { NoTorch(); }
PpoStats PpoTrainer::sampleAndUpdate(const Eigen::MatrixXd&, const PpoReward&, int) { NoTorch(); }

struct Vae::Impl {};
Vae::Vae(const VaeSpec&, std::uint64_t) { NoTorch(); }
Vae::~Vae() = default;
Vae::Vae(const Vae&) { NoTorch(); }
Vae& Vae::operator=(const Vae&) { NoTorch(); }
Vae::Vae(Vae&&) noexcept = default;
Vae& Vae::operator=(Vae&&) noexcept = default;
const VaeSpec& Vae::spec() const { NoTorch(); }
Eigen::MatrixXd Vae::encode(const Eigen::MatrixXd&) const { NoTorch(); }
Eigen::MatrixXd Vae::encodeLogVar(const Eigen::MatrixXd&) const { NoTorch(); }
Eigen::MatrixXd Vae::decode(const Eigen::MatrixXd&) const { NoTorch(); }
Eigen::MatrixXd Vae::reconstruct(const Eigen::MatrixXd&) const { NoTorch(); }
std::vector<NamedTensor> Vae::parameters() const { NoTorch(); }
void Vae::setParameters(const std::vector<NamedTensor>&, const std::string&) { NoTorch(); }

struct VaeTrainer::Impl {};
VaeTrainer::VaeTrainer(Vae, const VaeTrainOptions&, std::uint64_t) { NoTorch(); }
VaeTrainer::~VaeTrainer() = default;
VaeTrainer::VaeTrainer(const VaeTrainer&) { NoTorch(); }
VaeTrainer& VaeTrainer::operator=(const VaeTrainer&) { NoTorch(); }
VaeTrainer::VaeTrainer(VaeTrainer&&) noexcept = default;
VaeTrainer& VaeTrainer::operator=(VaeTrainer&&) noexcept = default;
const Vae& VaeTrainer::vae() const { NoTorch(); }
const VaeTrainOptions& VaeTrainer::options() const { NoTorch(); }
VaeStats VaeTrainer::step(const Eigen::MatrixXd&) { NoTorch(); }
VaeStats VaeTrainer::trainEpoch(const Eigen::MatrixXd&) { NoTorch(); }

void SaveStateDict(const std::string&, const std::vector<NamedTensor>&) { NoTorch(); }
std::vector<NamedTensor> LoadStateDict(const std::string&) { NoTorch(); }

struct TorchScriptModule::Impl {};
TorchScriptModule TorchScriptModule::Load(const std::string&) { NoTorch(); }
TorchScriptModule::TorchScriptModule(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TorchScriptModule::~TorchScriptModule() = default;
TorchScriptModule::TorchScriptModule(const TorchScriptModule&) { NoTorch(); }
TorchScriptModule& TorchScriptModule::operator=(const TorchScriptModule&) { NoTorch(); }
TorchScriptModule::TorchScriptModule(TorchScriptModule&&) noexcept = default;
TorchScriptModule& TorchScriptModule::operator=(TorchScriptModule&&) noexcept = default;
std::vector<NamedTensor> TorchScriptModule::parameters() const { NoTorch(); }
void TorchScriptModule::setParameters(const std::vector<NamedTensor>&, const std::string&) { NoTorch(); }
Eigen::MatrixXd TorchScriptModule::forward(const Eigen::MatrixXd&) const { NoTorch(); }
void TorchScriptModule::save(const std::string&) const { NoTorch(); }

struct DdpgAgent::Impl {};
DdpgAgent::DdpgAgent(const DdpgSpec&, const DdpgOptions&, std::uint64_t) { NoTorch(); }
DdpgAgent::~DdpgAgent() = default;
DdpgAgent::DdpgAgent(const DdpgAgent&) { NoTorch(); }
DdpgAgent& DdpgAgent::operator=(const DdpgAgent&) { NoTorch(); }
DdpgAgent::DdpgAgent(DdpgAgent&&) noexcept = default;
DdpgAgent& DdpgAgent::operator=(DdpgAgent&&) noexcept = default;
const DdpgSpec& DdpgAgent::spec() const { NoTorch(); }
const DdpgOptions& DdpgAgent::options() const { NoTorch(); }
Eigen::VectorXd DdpgAgent::act(const Eigen::VectorXd&) const { NoTorch(); }
Eigen::MatrixXd DdpgAgent::actBatch(const Eigen::MatrixXd&) const { NoTorch(); }
Eigen::VectorXd DdpgAgent::explore(const Eigen::VectorXd&) { NoTorch(); }
void DdpgAgent::resetNoise() { NoTorch(); }
void DdpgAgent::observe(const Eigen::VectorXd&, const Eigen::VectorXd&, double, const Eigen::VectorXd&, bool) { NoTorch(); }
int DdpgAgent::bufferSize() const { NoTorch(); }
DdpgStats DdpgAgent::update() { NoTorch(); }
double DdpgAgent::q(const Eigen::VectorXd&, const Eigen::VectorXd&) const { NoTorch(); }
std::vector<NamedTensor> DdpgAgent::parameters() const { NoTorch(); }
void DdpgAgent::setParameters(const std::vector<NamedTensor>&, const std::string&) { NoTorch(); }

struct GruRegressor::Impl {};
GruRegressor::GruRegressor(const GruSpec&, std::uint64_t) { NoTorch(); }
GruRegressor::~GruRegressor() = default;
GruRegressor::GruRegressor(const GruRegressor&) { NoTorch(); }
GruRegressor& GruRegressor::operator=(const GruRegressor&) { NoTorch(); }
GruRegressor::GruRegressor(GruRegressor&&) noexcept = default;
GruRegressor& GruRegressor::operator=(GruRegressor&&) noexcept = default;
const GruSpec& GruRegressor::spec() const { NoTorch(); }
Eigen::MatrixXd GruRegressor::generate(const Eigen::VectorXd&, int) const { NoTorch(); }
std::vector<NamedTensor> GruRegressor::parameters() const { NoTorch(); }
void GruRegressor::setParameters(const std::vector<NamedTensor>&, const std::string&) { NoTorch(); }

struct GruTrainer::Impl {};
GruTrainer::GruTrainer(GruRegressor, const GruTrainOptions&) { NoTorch(); }
GruTrainer::~GruTrainer() = default;
GruTrainer::GruTrainer(const GruTrainer&) { NoTorch(); }
GruTrainer& GruTrainer::operator=(const GruTrainer&) { NoTorch(); }
GruTrainer::GruTrainer(GruTrainer&&) noexcept = default;
GruTrainer& GruTrainer::operator=(GruTrainer&&) noexcept = default;
const GruRegressor& GruTrainer::model() const { NoTorch(); }
const GruTrainOptions& GruTrainer::options() const { NoTorch(); }
GruLoss GruTrainer::step(const Eigen::MatrixXd&, const std::vector<Eigen::MatrixXd>&) { NoTorch(); }

}  // namespace tb
