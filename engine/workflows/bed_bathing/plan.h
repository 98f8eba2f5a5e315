// What a bed-bathing run executes (RL for Robotic Assisted Tasks, n.d., §4.2 and §5.2): the four
// wipe motions, each a list of DMP segments learned from the demonstration
// (one per stroke part), with the start, goal and duration each segment runs
// with. MakeBedBathingPlan learns it; the executor runs it.
//
// tau: `tau_scale` multiplies the demonstrated duration of each DMP segment
// (tau = 2 runs a stroke in twice the demo's time at half its speed, the
// thesis's convention); the DMP's own tau is that duration in seconds.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/motion/dmp_pose.h"
#include "engine/workflows/bed_bathing/wipe_demo.h"

namespace tb {

// One DMP of a motion with its run's start, goal and duration.
struct BedBathingSegment {
  std::string stroke, part;  // which demo part it was learned from
  PoseDmp dmp;
  Eigen::VectorXd start, goal;  // 7-vectors, world
  double tau_s = 1.0;
};
struct BedBathingMotion {
  std::string name;
  std::vector<BedBathingSegment> segments;
};
using BedBathingPlan = std::vector<BedBathingMotion>;

struct BedBathingPlanOptions {
  double tau_scale = 2.0;
  DmpLearnOptions dmp;
  OrientationMode orientation = OrientationMode::kQuaternion;
  // Turn each demo part onto its segment's start -> goal direction before
  // learning (see SegmentAlignment): the DMP's forcing term is in world units,
  // not rotation invariant, so the straight-arm forearm demo run along the
  // flexed forearm (80 deg off) leaves the limb by ~6 cm. Nearly a no-op
  // for the straight arm (the parts already run along their pairs to within a
  // few degrees). false: the thesis's plain split.
  bool align_demo = true;
};
// The minimal rotation taking the demo part's first -> last position onto
// start -> goal (7-vectors); identity when either is under 1 cm long.
Eigen::Quaterniond SegmentAlignment(const Trajectory& part, const Eigen::VectorXd& start, const Eigen::VectorXd& goal);
// `part` (t, x, y, z, qw, qx, qy, qz) turned by `turn` about its first position;
// orientations turned in the world frame.
Trajectory RotateTrajectory(const Trajectory& part, const Eigen::Quaterniond& turn);
// Learns one DMP per distinct (stroke, part) of `motions` from `demo` and sets
// each segment's start, goal and tau = tau_scale * its demo duration.
BedBathingPlan MakeBedBathingPlan(const WipeDemo& demo, const std::vector<WipeMotionSpec>& motions,
                                  const BedBathingPlanOptions& options);

}  // namespace tb
