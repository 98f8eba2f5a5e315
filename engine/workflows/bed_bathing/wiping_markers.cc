#include "engine/workflows/bed_bathing/wiping_markers.h"

#include <cmath>
#include <stdexcept>

#include "engine/workflows/bed_bathing/wipe_demo.h"

namespace tb {

std::vector<Eigen::Vector3d> CapsuleMarkerPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, double radius,
                                                 double spacing, const Eigen::Vector3d& ring_start) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d axis = (p2 - p1).normalized();
  Eigen::Vector3d ortho = ring_start - ring_start.dot(axis) * axis;
  if (ortho.norm() < 1e-9) ortho = axis.unitOrthogonal();
  ortho.normalize();
  const Eigen::Vector3d normal = axis.cross(ortho);
  const int sections = int((p2 - p1).norm() / spacing);
  const double theta_dist = spacing / radius;
  const int per_ring = int(2 * M_PI * radius / spacing);
  for (int i = 0; i < sections; ++i) {
    const Eigen::Vector3d section = (p2 - p1) / double(sections + 1) * double(i + 1);
    for (int j = 0; j < per_ring; ++j) {
      const double theta = theta_dist * j;
      points.push_back(p1 + section + radius * std::cos(theta) * ortho + radius * std::sin(theta) * normal);
    }
  }
  return points;
}

WipingMarkers::WipingMarkers(const PersonBody& person, double spacing_m, double wipe_radius_m)
    : wipe_radius_(wipe_radius_m) {
  const ArmAxis arm = RightArmAxis(person);
  for (const Eigen::Vector3d& p :
       CapsuleMarkerPoints(arm.upper_a, arm.upper_b, arm.upper_radius, spacing_m, Eigen::Vector3d::UnitZ()))
    markers_.push_back({p, MarkerLimb::kUpperArm, false});
  for (const Eigen::Vector3d& p :
       CapsuleMarkerPoints(arm.fore_a, arm.fore_b, arm.fore_radius, spacing_m, Eigen::Vector3d::UnitZ()))
    markers_.push_back({p, MarkerLimb::kForearm, false});
}

WipingMarkers::WipingMarkers(std::vector<WipeMarker> markers, double wipe_radius_m)
    : markers_(std::move(markers)), wipe_radius_(wipe_radius_m) {
  for (const WipeMarker& m : markers_) wiped_ += m.wiped ? 1 : 0;
}

int WipingMarkers::wipe(MarkerLimb limb, const Eigen::Vector3d& point) {
  int n = 0;
  const double r2 = wipe_radius_ * wipe_radius_;
  for (WipeMarker& m : markers_) {
    if (m.wiped || m.limb != limb) continue;
    // strictly closer than the radius, as Assistive Gym's `< 0.025`
    if ((m.position - point).squaredNorm() < r2) {
      m.wiped = true;
      ++n;
    }
  }
  wiped_ += n;
  return n;
}

void WipingMarkers::reset() {
  for (WipeMarker& m : markers_) m.wiped = false;
  wiped_ = 0;
}

}  // namespace tb
