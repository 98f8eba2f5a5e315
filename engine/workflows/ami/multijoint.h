// The Multi-Joint AMI paper's multi-joint pieces between a recording and the GRU: the
// multi-joint SODTW cost of a whole recording against a reference (sodtw.h run
// sample by sample), and the GRU's input vector (the two most significant
// Fourier amplitude components per joint, the fundamental frequency, the range
// of motion per joint) with the fuzzy factors applied to it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/sodtw.h"

namespace tb {

struct MultiJointCost {
  std::vector<SodtwSegment> segments;  // the complete ones, in order
  SodtwSegment open;                   // the segment still open at the end
  double cost = 0.0;   // mean D_o of the complete segments (the open one's if none)
  int reference_samples = 0;  // M, one reference cycle
  double reference_w = 0.0, person_w = 0.0;  // rad/sample, from Fourier fits
  int phase_joint = 0;  // the column whose fits give both phases (the largest weight)
};

// `reference` and `person`: samples x joints (the same joints, rad). The
// reference segment is the reference's first cycle, round(2 pi / w) of the
// Fourier fit of the largest-weight column; the person's phase comes from a
// fit of the same column of `person`. Throws UserError naming `source` when a
// fit fails or the reference is shorter than its cycle.
MultiJointCost MultiJointSodtw(const Eigen::Ref<const Eigen::MatrixXd>& reference,
                               const Eigen::Ref<const Eigen::MatrixXd>& person,
                               const Eigen::Ref<const Eigen::VectorXd>& kappa, const std::string& source,
                               DtwCost cost = DtwCost::kAbs);

// The GRU input vector of a motion (samples x J, >= one cycle), 3 J + 1 values:
//   [c1_0, c2_0, c1_1, c2_1, .., w, range_0, .., range_{J-1}]
// w the fundamental (rad/sample) of the Fourier fit of column `phase_joint`;
// per joint, a_k, b_k of its 3 harmonics at that w (linear least squares) and
// c1 >= c2 the two largest amplitudes sqrt(a_k^2 + b_k^2) (rad); range_j the
// fitted series' max - min over a cycle (rad: the noise-free range of motion).
int GruFeatureCount(int joints);
Eigen::VectorXd GruInputFeatures(const Eigen::Ref<const Eigen::MatrixXd>& motion, int phase_joint,
                                 const std::string& source);
// The fuzzy engine's factors on an input vector: amplitudes and ranges times
// `amplitude`, w times `frequency` (Multi-Joint AMI, n.d.: "modifying the input frequency
// coefficients according to the subject's SODTW cost").
Eigen::VectorXd ApplyFactorsToFeatures(const Eigen::Ref<const Eigen::VectorXd>& features, int joints,
                                       double amplitude, double frequency);
// The fundamental frequency entry (index 2 J) of an input vector.
inline double FeatureFrequency(const Eigen::Ref<const Eigen::VectorXd>& f, int joints) { return f[2 * joints]; }

}  // namespace tb
