#include "engine/workflows/bed_bathing/proximity.h"

namespace tb {
namespace {

Shape ShapeOf(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kSphere: return SphereShape(g.size.x());
    case GeometryType::kCapsule: return CapsuleShape(g.size.x(), g.size.y());
    case GeometryType::kCylinder: return CylinderShape(g.size.x(), g.size.y());
    default: return BoxShape(g.size);
  }
}

}  // namespace

PersonProximity::PersonProximity(const PersonBody& person, const Eigen::Vector3d& cloth_size) {
  cloth_ = query_.add("cloth", BoxShape(cloth_size));
  const PersonBody::ArmParts& arm = person.right_arm;
  for (const PersonPart& p : person.parts) {
    const int id = query_.add(p.name, ShapeOf(p.geometry), p.geometry.origin);
    person_.push_back(id);
    if (p.name == arm.shoulder || p.name == arm.upper_arm || p.name == arm.forearm) arm_.push_back(id);
  }
}

ClosestResult PersonProximity::closestToArm(const Eigen::Isometry3d& cloth_pose) {
  // the compliance asks twice per control step for the same command pose
  if (have_arm_ && cloth_pose.matrix() == last_arm_pose_.matrix()) return last_arm_;
  query_.setPose(cloth_, cloth_pose);
  last_arm_ = query_.closest(cloth_, arm_);
  last_arm_pose_ = cloth_pose;
  have_arm_ = true;
  return last_arm_;
}

ClosestResult PersonProximity::closestToPerson(const Eigen::Isometry3d& cloth_pose) {
  query_.setPose(cloth_, cloth_pose);
  return query_.closest(cloth_, person_);
}

}  // namespace tb
