#include "engine/workflows/teachme/rewards.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace tb {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double SegmentAngle(const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  if (!(v.squaredNorm() > 0.0) || !(w.squaredNorm() > 0.0)) return kPi;
  return std::atan2(v.cross(w).norm(), v.dot(w));
}

double Lp2FromDeltas(const std::array<double, kArmSegmentCount>& delta_rad) {
  double sum = 0.0;
  for (double d : delta_rad) sum += std::exp(-2.0 * d) / 4.0;
  return sum;
}

Lp2Reward::Lp2Reward(const RobotModel& nao) : nao_(nao) {}

Lp2Result Lp2Reward::evaluate(const SkeletonJoints& calibrated, const Eigen::Ref<const Eigen::VectorXd>& q) {
  Lp2Result r;
  r.clamped_joints = nao_.armSegments(q, segments_);
  for (int s = 0; s < kArmSegmentCount; ++s) {
    const auto& joints = kArmSegmentNtuJoints[size_t(s)];
    const Eigen::Vector3d v = calibrated[size_t(NtuIndex(joints[1]))] - calibrated[size_t(NtuIndex(joints[0]))];
    if (!(v.squaredNorm() > 0.0)) r.degenerate_segments |= 1u << s;
    r.delta_rad[size_t(s)] = SegmentAngle(v, segments_[size_t(s)]);
  }
  r.L_p2 = Lp2FromDeltas(r.delta_rad);
  return r;
}

double RewardLp3(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& x_gt) {
  if (x.size() != x_gt.size())
    throw std::invalid_argument("RewardLp3: " + std::to_string(x.size()) + " joints against " +
                                std::to_string(x_gt.size()));
  return std::exp(-2.0 * (x - x_gt).norm());
}

}  // namespace tb
