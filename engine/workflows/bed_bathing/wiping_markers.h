// Wiping targets as Assistive Gym's BedBathing places them: rings of markers
// every 0.03 m along the right upper arm and forearm capsules (util.capsule_points;
// 81 + 48 = 129 for the 50th-percentile male arm), wiped when a cloth contact on
// that limb lands within 0.025 m.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/scene/person.h"

namespace tb {

// Assistive Gym's capsule_points(p1, p2, radius, distance_between_points):
// int(|p2 - p1| / spacing) sections at (p2 - p1) * (i + 1) / (sections + 1), each
// a ring of int(2 pi radius / spacing) points spaced `spacing` of arc apart,
// starting at `ring_start` (made orthogonal to the axis; we use world up so a
// line of markers runs along the top of the arm).
std::vector<Eigen::Vector3d> CapsuleMarkerPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, double radius,
                                                 double spacing, const Eigen::Vector3d& ring_start);

enum class MarkerLimb { kUpperArm = 0, kForearm = 1 };

struct WipeMarker {
  Eigen::Vector3d position;  // m, world
  MarkerLimb limb;
  bool wiped = false;
};

class WipingMarkers {
 public:
  WipingMarkers() = default;
  // Markers on the person's right upper arm and forearm capsules.
  explicit WipingMarkers(const PersonBody& person, double spacing_m = 0.03, double wipe_radius_m = 0.025);
  // Markers given directly (tests, other limbs).
  WipingMarkers(std::vector<WipeMarker> markers, double wipe_radius_m);

  // A cloth contact at `point` (world) on `limb`: wipes every unwiped marker of
  // that limb within the wipe radius; returns how many. No allocation.
  int wipe(MarkerLimb limb, const Eigen::Vector3d& point);
  void reset();

  int size() const { return int(markers_.size()); }
  int wiped() const { return wiped_; }
  double wipedPercent() const { return markers_.empty() ? 0.0 : 100.0 * wiped_ / double(markers_.size()); }
  const std::vector<WipeMarker>& markers() const { return markers_; }
  double wipeRadius() const { return wipe_radius_; }

 private:
  std::vector<WipeMarker> markers_;
  double wipe_radius_ = 0.025;
  int wiped_ = 0;
};

}  // namespace tb
