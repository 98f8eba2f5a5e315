// FCL distance queries between the washcloth and the person: the closest point
// of the washed arm (shoulder, upper arm, forearm) for the compliance approach
// and the touch-speed limit, and of any body part for the reward's distance
// term. The person's parts are fixed; only the cloth moves.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "engine/collision/distance.h"
#include "engine/scene/person.h"

namespace tb {

class PersonProximity {
 public:
  // `cloth_size`: the cloth box's full extents (m).
  PersonProximity(const PersonBody& person, const Eigen::Vector3d& cloth_size);
  // The closest washed-arm part to the cloth at `cloth_pose` (world); the
  // same pose as the last call returns the last answer without a query.
  ClosestResult closestToArm(const Eigen::Isometry3d& cloth_pose);
  // The closest part of the whole person.
  ClosestResult closestToPerson(const Eigen::Isometry3d& cloth_pose);

 private:
  DistanceQuery query_;
  int cloth_ = -1;
  std::vector<int> arm_, person_;
  bool have_arm_ = false;
  Eigen::Isometry3d last_arm_pose_ = Eigen::Isometry3d::Identity();
  ClosestResult last_arm_;
};

}  // namespace tb
