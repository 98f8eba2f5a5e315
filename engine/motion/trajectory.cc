#include "engine/motion/trajectory.h"

#include <cmath>
#include <cstdio>

#include "engine/core/error.h"

namespace tb {

void validateTrajectory(const Trajectory& trajectory, const std::string& source,
                        Eigen::Index min_samples) {
  const Eigen::Index n = trajectory.samples();
  if (trajectory.positions.rows() != n) {
    ThrowUserError(source, "", std::to_string(n) + " times but " +
                                   std::to_string(trajectory.positions.rows()) + " position rows");
  }
  if (n < min_samples) {
    ThrowUserError(source, "", "need at least " + std::to_string(min_samples) +
                                   " samples, got " + std::to_string(n));
  }
  if (trajectory.dims() < 1) ThrowUserError(source, "", "no position columns");
  for (Eigen::Index k = 0; k < n; ++k) {
    char place[64];
    std::snprintf(place, sizeof(place), "sample %ld (t=%g)", static_cast<long>(k),
                  trajectory.times[k]);
    if (!std::isfinite(trajectory.times[k])) ThrowUserError(source, place, "time is not finite");
    if (!trajectory.positions.row(k).allFinite()) {
      ThrowUserError(source, place, "position is not finite");
    }
    if (k > 0 && !(trajectory.times[k] > trajectory.times[k - 1])) {
      ThrowUserError(source, place, "times must increase strictly (previous sample t=" +
                                        std::to_string(trajectory.times[k - 1]) + ")");
    }
  }
}

void centralDifference(const Eigen::VectorXd& times, const Eigen::MatrixXd& values,
                       Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index n = times.size();
  if (n < 2) {
    out.setZero();
    return;
  }
  out.row(0) = (values.row(1) - values.row(0)) / (times[1] - times[0]);
  out.row(n - 1) = (values.row(n - 1) - values.row(n - 2)) / (times[n - 1] - times[n - 2]);
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    const double hp = times[k] - times[k - 1];
    const double hn = times[k + 1] - times[k];
    out.row(k) = (hp * (values.row(k + 1) - values.row(k)) / hn +
                  hn * (values.row(k) - values.row(k - 1)) / hp) /
                 (hp + hn);
  }
}

void backwardDifference(const Eigen::VectorXd& times, const Eigen::MatrixXd& values,
                        Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index n = times.size();
  if (n == 0) return;
  out.row(0).setZero();
  for (Eigen::Index k = 1; k < n; ++k) {
    out.row(k) = (values.row(k) - values.row(k - 1)) / (times[k] - times[k - 1]);
  }
}

}  // namespace tb
