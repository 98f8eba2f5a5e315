// Avoid zones: discs on the person's skin the washcloth must not touch (an
// injury; the thesis avoided a 10 cm circle around the elbow, seed 003 §5.4).
// Painted in the GUI, saved as versioned JSON beside the DMP.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tb {

inline constexpr int kAvoidZonesVersion = 1;

struct AvoidZone {
  std::string part = "right_forearm";  // person part the disc lies on (e.g. "right_upper_arm")
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // m, world, on the skin
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // outward skin normal (unit)
  double radius_m = 0.05;
  double strength = 1.0;  // 0..1: fraction of the full lift height used over the zone
};

// {"format": "teachbench-avoid-zones", "version": 1, "zones": [{"part", "center",
// "normal", "radius_m", "strength"}]}
std::string AvoidZonesToJson(const std::vector<AvoidZone>& zones);
// Throws UserError "SOURCE: zones[i].KEY: what to fix".
std::vector<AvoidZone> AvoidZonesFromJson(const std::string& text, const std::string& source);
void SaveAvoidZones(const std::string& path, const std::vector<AvoidZone>& zones);
std::vector<AvoidZone> LoadAvoidZones(const std::string& path);

// Whether a world point lies on the zone's disc (within radius_m, 3-D).
bool InsideZone(const AvoidZone& zone, const Eigen::Vector3d& point);

}  // namespace tb
