// tb_learning without libtorch (TB_WITH_TORCH=OFF): the same symbols as
// torch_networks.cc and torch_io.cc, every entry point throwing
// UserError(NoTorchMessage()). No object can be built, so the other methods are
// unreachable; they exist so that everything links.
#include "engine/core/error.h"
#include "engine/learning/backend.h"
#include "engine/learning/mlp.h"

namespace tb {

bool TorchAvailable() { return false; }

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

}  // namespace tb
