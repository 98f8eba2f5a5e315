// A sampled trajectory (times + positions) and the finite differences DMP
// learning uses to get velocities and accelerations from demonstration samples.
#pragma once

#include <string>

#include <Eigen/Core>

namespace tb {

// Samples of an N-D trajectory. Rows of `positions` are samples, columns are
// dimensions (the CSV layout). Times in seconds, strictly increasing.
struct Trajectory {
  Eigen::VectorXd times;      // s
  Eigen::MatrixXd positions;  // samples x dims

  Eigen::Index samples() const { return times.size(); }
  Eigen::Index dims() const { return positions.cols(); }
};

// Checks a demonstration: at least `min_samples` samples, rows match times,
// finite values, strictly increasing times. Throws UserError
// "SOURCE: sample N (t=...): ..." naming the first bad sample (0-based).
void validateTrajectory(const Trajectory& trajectory, const std::string& source,
                        Eigen::Index min_samples = 2);

// d values / d t by second-order central differences on a possibly uneven grid
// (numpy.gradient's formula): interior sample k uses
// (h_prev * r_next + h_next * r_prev) / (h_prev + h_next) with r the slopes of
// the neighbouring intervals; the two end samples use one-sided slopes.
// `out` must be sized like `values` (samples x dims); needs >= 2 samples.
void centralDifference(const Eigen::VectorXd& times, const Eigen::MatrixXd& values,
                       Eigen::Ref<Eigen::MatrixXd> out);

// Backward differences as the ROS `dmp` package computes them:
// out[0] = 0, out[k] = (values[k] - values[k-1]) / (t[k] - t[k-1]).
void backwardDifference(const Eigen::VectorXd& times, const Eigen::MatrixXd& values,
                        Eigen::Ref<Eigen::MatrixXd> out);

}  // namespace tb
