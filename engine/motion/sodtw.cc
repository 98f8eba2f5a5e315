#include "engine/motion/sodtw.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.28318530717958647692;

}  // namespace

Eigen::VectorXd RangeWeights(const Eigen::Ref<const Eigen::MatrixXd>& motion, double threshold) {
  const Eigen::Index J = motion.cols();
  Eigen::VectorXd range(J);
  for (Eigen::Index x = 0; x < J; ++x)
    range[x] = motion.rows() ? motion.col(x).maxCoeff() - motion.col(x).minCoeff() : 0.0;
  const double total = range.sum();
  if (!(total > 0.0)) return Eigen::VectorXd::Constant(J, J ? 1.0 / static_cast<double>(J) : 0.0);
  Eigen::VectorXd kappa = range / total;
  Eigen::Index widest = 0;
  kappa.maxCoeff(&widest);
  for (Eigen::Index x = 0; x < J; ++x)
    if (kappa[x] < threshold) kappa[x] = 0.0;
  if (!(kappa.sum() > 0.0)) kappa[widest] = 1.0;
  return kappa / kappa.sum();
}

SodtwTracker::SodtwTracker(const Eigen::Ref<const Eigen::MatrixXd>& reference,
                           const Eigen::Ref<const Eigen::VectorXd>& weights, double reference_phase,
                           const SodtwOptions& options)
    : options_(options) {
  if (reference.rows() < 1 || reference.cols() < 1) throw std::invalid_argument("SodtwTracker: empty reference");
  if (weights.size() != reference.cols()) throw std::invalid_argument("SodtwTracker: one weight per joint");
  joints_ = static_cast<int>(reference.cols());
  weights_.assign(weights.data(), weights.data() + weights.size());
  last_joint_.assign(static_cast<size_t>(joints_), 0.0);
  setReference(reference, reference_phase);
  startSegment();
}

void SodtwTracker::setPersonPhase(double w, double phase) {
  if (!(w > 0.0) || !std::isfinite(w) || !std::isfinite(phase))
    throw std::invalid_argument("SodtwTracker: the person's frequency must be > 0 and finite");
  person_w_ = w;
  person_phase_ = phase;
  have_phase_ = true;
  // The open segment's next boundary under the new model.
  const double start_phase = w * seg_start_ + phase;
  const double k = std::ceil((start_phase + options_.min_segment_phase - ref_phase_) / kTwoPi);
  next_boundary_ = ref_phase_ + kTwoPi * k;
}

void SodtwTracker::setReference(const Eigen::Ref<const Eigen::MatrixXd>& reference, double reference_phase) {
  if (reference.rows() < 1 || reference.cols() != joints_)
    throw std::invalid_argument("SodtwTracker: the reference needs >= 1 sample and the same joints");
  pending_m_ = static_cast<int>(reference.rows());
  pending_ref_.resize(static_cast<size_t>(pending_m_) * joints_);
  for (int i = 0; i < pending_m_; ++i)
    for (int x = 0; x < joints_; ++x) pending_ref_[static_cast<size_t>(i) * joints_ + x] = reference(i, x);
  pending_phase_ = reference_phase;
  have_pending_ = true;
}

void SodtwTracker::startSegment() {
  if (have_pending_) {
    std::swap(ref_, pending_ref_);
    m_ = pending_m_;
    ref_phase_ = pending_phase_;
    have_pending_ = false;
    const size_t need = static_cast<size_t>(m_ + 1) * joints_;
    if (prev_.size() < need) {
      prev_.resize(need);
      cur_.resize(need);
    }
  }
  // Column 0: the virtual start D[0][0] = 0, D[i][0] = inf.
  for (int x = 0; x < joints_; ++x) prev_[static_cast<size_t>(x)] = 0.0;
  std::fill(prev_.begin() + joints_, prev_.begin() + static_cast<long>(m_ + 1) * joints_, kInf);
  seg_start_ = pushed_;
  seg_len_ = 0;
  if (have_phase_) setPersonPhase(person_w_, person_phase_);
}

double SodtwTracker::jointCost(const std::vector<double>& column, int x) const {
  return column[static_cast<size_t>(m_) * joints_ + x];
}

double SodtwTracker::openJointCost(int x) const { return seg_len_ ? jointCost(prev_, x) : 0.0; }

SodtwSegment SodtwTracker::open() const {
  SodtwSegment s;
  s.start = seg_start_;
  s.length = seg_len_;
  for (int x = 0; x < joints_; ++x)
    if (weights_[static_cast<size_t>(x)] != 0.0) s.cost += weights_[static_cast<size_t>(x)] * openJointCost(x);
  return s;
}

bool SodtwTracker::push(const double* y) {
  if (!have_phase_) throw std::logic_error("SodtwTracker: setPersonPhase before push");
  bool closed = false;
  if (seg_len_ > 0 && person_w_ * pushed_ + person_phase_ >= next_boundary_) {
    last_ = open();
    last_.complete = true;
    for (int x = 0; x < joints_; ++x) last_joint_[static_cast<size_t>(x)] = openJointCost(x);
    startSegment();
    closed = true;
  }
  const int J = joints_;
  const bool squared = options_.cost == DtwCost::kSquared;
  double* cur = cur_.data();
  const double* prev = prev_.data();
  const double* ref = ref_.data();
  for (int x = 0; x < J; ++x) cur[x] = kInf;  // D[0][j] = inf for j >= 1
  for (int i = 1; i <= m_; ++i) {
    double* c = cur + static_cast<size_t>(i) * J;
    const double* p = prev + static_cast<size_t>(i) * J;
    const double* r = ref + static_cast<size_t>(i - 1) * J;
    for (int x = 0; x < J; ++x) {
      const double d = r[x] - y[x];
      const double local = squared ? d * d : std::fabs(d);
      // (i-1, j-1), (i, j-1), (i-1, j)
      c[x] = local + std::min(std::min(p[x - J], p[x]), c[x - J]);
    }
  }
  std::swap(prev_, cur_);
  ++seg_len_;
  ++pushed_;
  return closed;
}

}  // namespace tb
