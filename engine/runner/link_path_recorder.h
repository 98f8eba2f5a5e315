// Records the path of one robot link while the simulation runs: an observer
// that samples the link's pose (x y z qw qx qy qz, world) every `period_s` of
// simulated time, with the quaternion sign kept continuous. Kinesthetic
// demonstrations (dragging the tool in teach mode) are recorded with it, on
// simulation time, whatever the GUI's frame rate.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/motion/trajectory.h"
#include "engine/scene/simulation.h"

namespace tb {

class LinkPathRecorder {
 public:
  // Starts observing `sim` (robot and link indices of the simulation).
  LinkPathRecorder(Simulation& sim, int robot, int link, double period_s = 0.02);
  ~LinkPathRecorder();  // stops observing
  LinkPathRecorder(const LinkPathRecorder&) = delete;
  LinkPathRecorder& operator=(const LinkPathRecorder&) = delete;

  int samples() const { return int(times_.size()); }
  // The path so far, times from 0 (t, then the 7 pose columns).
  Trajectory path() const;
  // The simulation was destroyed: forget it without touching it.
  void orphan() { hook_ = -1; }

 private:
  Simulation& sim_;
  int robot_, link_;
  double period_;
  int hook_ = -1;
  std::vector<double> times_;
  std::vector<Eigen::Matrix<double, 7, 1>> poses_;
};

}  // namespace tb
