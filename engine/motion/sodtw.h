// Segment online DTW (SODTW, Multi-Joint AMI, n.d., eq. (1)-(2)): how closely a person
// follows a robot's cyclic motion, measured while the person's samples arrive.
//
// Definition (Multi-Joint AMI, n.d., names it but does not spell it out; this is ours):
// - The reference segment is one cycle of the robot's motion, M samples x J
//   joints (M = round(2 pi / w) from its fundamental frequency).
// - The person's samples arrive one at a time. Each new sample y_j updates one
//   column of each joint's DTW cost matrix against the reference segment,
//     D^x[i][j] = |r^x_i - y^x_j| + min(D^x[i-1][j-1], D^x[i-1][j], D^x[i][j-1]),
//   i = 1..M (eq. (1) with the index typo fixed: ||x_i - y_j||), in O(M J) time
//   and memory: two columns per joint, no allocation.
// - The person's segment ends when the person's own next cycle starts: the
//   person's phase theta_p(j) = w_p j + phi_p (their fundamental frequency and
//   phase, e.g. from a Fourier fit, updatable at any time) reaches the
//   reference segment's start phase phi_r plus a multiple of 2 pi, at least
//   `min_segment_phase` after the segment's own start (so a recording that
//   starts just before a boundary does not open with a sliver). The sample at
//   which that happens starts the next segment.
// - At that moment the closed segment's cost D^x[M][N] (N its samples) is
//   final; the multi-joint cost is eq. (2), D_o = sum_x kappa_x D^x. The open
//   segment's running cost, the same expression at N so far, is available
//   after every sample.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/motion/dtw.h"

namespace tb {

// Multi-Joint AMI, n.d., Table I's idea: kappa_x from each joint's share of the motion's
// range (max - min per column of `motion`, samples x joints). Joints whose
// share is below `threshold` get 0 (the paper leaves out beta and theta of
// the fist bump); the others are renormalised to sum to 1 (eq. (2) is a
// convex combination). All zero ranges give equal weights.
Eigen::VectorXd RangeWeights(const Eigen::Ref<const Eigen::MatrixXd>& motion, double threshold = 0.1);

struct SodtwOptions {
  DtwCost cost = DtwCost::kAbs;  // kSquared sums (r - y)^2 (no root: a running cost)
  double min_segment_phase = 3.14159265358979323846;  // rad of the person's phase before a boundary
};

// A finished (or the open) segment of the person's samples.
struct SodtwSegment {
  int start = 0;        // index of its first person sample
  int length = 0;       // person samples in it
  double cost = 0.0;    // D_o = sum_x kappa_x D^x[M][length]
  bool complete = false;  // ended by the next cycle (false: the open one)
};

class SodtwTracker {
 public:
  // `reference` holds one cycle, M x J (M >= 1); `weights` J values (kappa,
  // zero to leave a joint out). `reference_phase` phi_r: the fundamental's
  // phase at the reference segment's first sample.
  SodtwTracker(const Eigen::Ref<const Eigen::MatrixXd>& reference, const Eigen::Ref<const Eigen::VectorXd>& weights,
               double reference_phase, const SodtwOptions& options = {});

  // The person's phase model theta_p(j) = w j + phase, j counted from the
  // first sample pushed. Must be set before push(); may change any time.
  void setPersonPhase(double w, double phase);
  // A new reference cycle (same joints; any length up to the first one's, or
  // longer with one allocation), used from the next segment on.
  void setReference(const Eigen::Ref<const Eigen::MatrixXd>& reference, double reference_phase);

  // One person sample (J values). Returns true when it started a new segment:
  // lastClosed() is then the finished one. O(M J), allocation-free.
  bool push(const double* sample);
  bool push(const Eigen::Ref<const Eigen::VectorXd>& sample) { return push(sample.data()); }

  SodtwSegment open() const;             // the running segment (complete = false)
  double openJointCost(int joint) const;  // D^x of the open segment so far
  const SodtwSegment& lastClosed() const { return last_; }
  double lastClosedJointCost(int joint) const { return last_joint_[static_cast<size_t>(joint)]; }
  int samples() const { return pushed_; }
  int referenceSamples() const { return m_; }
  int joints() const { return joints_; }
  // Doubles held for the cost columns: 2 (M + 1) J, whatever the samples pushed.
  size_t columnDoubles() const { return prev_.size() + cur_.size(); }

 private:
  void startSegment();
  double jointCost(const std::vector<double>& column, int joint) const;

  SodtwOptions options_;
  int joints_ = 0, m_ = 0;
  std::vector<double> ref_, pending_ref_;  // M x J, sample-major
  int pending_m_ = 0;
  double ref_phase_ = 0.0, pending_phase_ = 0.0;
  bool have_pending_ = false;
  std::vector<double> weights_;
  std::vector<double> prev_, cur_;  // (M + 1) x J columns, row 0 the virtual start
  std::vector<double> last_joint_;
  double person_w_ = 0.0, person_phase_ = 0.0;
  bool have_phase_ = false;
  int pushed_ = 0, seg_start_ = 0, seg_len_ = 0;
  double next_boundary_ = 0.0;  // person phase (rad) at which the next segment starts
  SodtwSegment last_;
};

}  // namespace tb
