#include "engine/runner/link_path_recorder.h"

#include <Eigen/Geometry>

namespace tb {

LinkPathRecorder::LinkPathRecorder(Simulation& sim, int robot, int link, double period_s)
    : sim_(sim), robot_(robot), link_(link), period_(period_s) {
  times_.reserve(4096);
  poses_.reserve(4096);
  hook_ = sim_.addObserver([this](Simulation& s) {
    const double t = s.world().time();
    if (!times_.empty() && t - times_.back() < period_ - 1e-9) return;
    const Eigen::Isometry3d p = s.world().linkPose(s.robot(robot_).world_index, link_);
    const Eigen::Quaterniond q(p.linear());
    Eigen::Matrix<double, 7, 1> v;
    v << p.translation(), q.w(), q.x(), q.y(), q.z();
    if (!poses_.empty() && v.tail<4>().dot(poses_.back().tail<4>()) < 0) v.tail<4>() *= -1;  // sign continuity
    times_.push_back(t);
    poses_.push_back(v);
  });
}

LinkPathRecorder::~LinkPathRecorder() {
  if (hook_ >= 0) sim_.removeHook(hook_);
}

Trajectory LinkPathRecorder::path() const {
  Trajectory t;
  const Eigen::Index n = Eigen::Index(times_.size());
  t.times.resize(n);
  t.positions.resize(n, 7);
  for (Eigen::Index k = 0; k < n; ++k) {
    t.times[k] = times_[size_t(k)] - times_[0];
    t.positions.row(k) = poses_[size_t(k)].transpose();
  }
  return t;
}

}  // namespace tb
