#include "engine/workflows/ami/multijoint.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/motion/fourier.h"

namespace tb {

MultiJointCost MultiJointSodtw(const Eigen::Ref<const Eigen::MatrixXd>& reference,
                               const Eigen::Ref<const Eigen::MatrixXd>& person,
                               const Eigen::Ref<const Eigen::VectorXd>& kappa, const std::string& source,
                               DtwCost cost) {
  if (reference.cols() != person.cols() || kappa.size() != reference.cols() || reference.cols() < 1)
    ThrowUserError(source, "", "the reference, the person and the weights need the same joints");
  MultiJointCost out;
  Eigen::Index dominant = 0;
  kappa.maxCoeff(&dominant);
  out.phase_joint = static_cast<int>(dominant);
  const FourierFit rf = FitFourier(reference.col(dominant), {}, source + ": reference");
  const FourierFit pf = FitFourier(person.col(dominant), {}, source + ": person");
  const int M = rf.series.cycleSamples();
  if (reference.rows() < M)
    ThrowUserError(source, "", "the reference's " + std::to_string(reference.rows()) +
                                   " samples are shorter than its cycle (" + std::to_string(M) + ")");
  out.reference_samples = M;
  out.reference_w = rf.series.w;
  out.person_w = pf.series.w;
  SodtwOptions so;
  so.cost = cost;
  SodtwTracker t(reference.topRows(M), kappa, rf.series.fundamentalPhase(), so);
  t.setPersonPhase(pf.series.w, pf.series.fundamentalPhase());
  Eigen::VectorXd y(person.cols());
  double sum = 0.0;
  for (Eigen::Index j = 0; j < person.rows(); ++j) {
    y = person.row(j).transpose();
    if (t.push(y)) {
      out.segments.push_back(t.lastClosed());
      sum += t.lastClosed().cost;
    }
  }
  out.open = t.open();
  out.cost = out.segments.empty() ? out.open.cost : sum / static_cast<double>(out.segments.size());
  return out;
}

int GruFeatureCount(int joints) { return 3 * joints + 1; }

Eigen::VectorXd GruInputFeatures(const Eigen::Ref<const Eigen::MatrixXd>& motion, int phase_joint,
                                 const std::string& source) {
  const int J = static_cast<int>(motion.cols());
  if (phase_joint < 0 || phase_joint >= J) ThrowUserError(source, "", "no column " + std::to_string(phase_joint));
  const FourierFit fit = FitFourier(motion.col(phase_joint), {}, source);
  const double w = fit.series.w;
  Eigen::VectorXd f(GruFeatureCount(J));
  for (int j = 0; j < J; ++j) {
    FourierSeries s;
    const Eigen::VectorXd col = motion.col(j);
    if (!col.allFinite()) ThrowUserError(source, "column " + std::to_string(j + 1), "not finite");
    FitHarmonicsAt(col, w, 3, s);
    double c[3];
    for (int k = 0; k < 3; ++k) c[k] = std::hypot(s.a[k], s.b[k]);
    std::sort(c, c + 3, [](double a, double b) { return a > b; });
    f[2 * j] = c[0];
    f[2 * j + 1] = c[1];
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i < 720; ++i) {
      const double v = s.bracket(2.0 * 3.14159265358979323846 * i / 720.0);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    f[2 * J + 1 + j] = hi - lo;
  }
  f[2 * J] = w;
  return f;
}

Eigen::VectorXd ApplyFactorsToFeatures(const Eigen::Ref<const Eigen::VectorXd>& features, int J, double amplitude,
                                       double frequency) {
  Eigen::VectorXd f = features;
  f.head(2 * J) *= amplitude;
  f[2 * J] *= frequency;
  f.tail(J) *= amplitude;
  return f;
}

}  // namespace tb
