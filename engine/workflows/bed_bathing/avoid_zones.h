// Avoid zones: discs on the person's skin the washcloth must not touch (an
// injury; the thesis avoided a 10 cm circle around the elbow, RL for Robotic Assisted Tasks, n.d., §5.4).
// Painted in the GUI, saved as versioned JSON beside the DMP.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tb {

class JsonValue;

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
// The "zones" list of such a file (or of a session file).
std::vector<AvoidZone> AvoidZonesFromJson(const JsonValue& zones);
void SaveAvoidZones(const std::string& path, const std::vector<AvoidZone>& zones);
std::vector<AvoidZone> LoadAvoidZones(const std::string& path);

// Whether a world point lies on the zone's disc (within radius_m, 3-D).
bool InsideZone(const AvoidZone& zone, const Eigen::Vector3d& point);

// How the cloth avoids the zones (RL for Robotic Assisted Tasks, n.d., §5.4): over a zone it
// lifts, and comes back down progressively after it.
struct AvoidSettings {
  double lift_height_m = 0.10;  // full lift (times the zone's strength)
  bool along_normal = false;    // lift along the zone's skin normal instead of world up
  // The lift starts when the cloth footprint (its half length, 4.5 cm) is within
  // `band_m` of the zone's edge and is full when it touches the edge (smoothstep).
  double footprint_m = 0.045;
  double band_m = 0.03;
  double rise_speed_m_s = 0.4;
  // Coming down: speed = min(max, gain * lift + min): fast when high, ~1 cm/s
  // when the cloth is about to touch again (no force spike).
  double descend_max_m_s = 0.15, descend_gain_1_s = 2.0, descend_min_m_s = 0.005;
};

// The lift (m) the zones ask for with the cloth's un-lifted position at
// `nominal` (world): the largest over the zones; `dir` becomes that zone's lift
// direction when any zone asks for one (else it is left as it is).
double TargetZoneLift(const std::vector<AvoidZone>& zones, const AvoidSettings& settings,
                      const Eigen::Vector3d& nominal, Eigen::Vector3d* dir);
// The lift after one period of `period_s` moving from `lift` towards `target`
// at the rise and descent speeds.
double StepZoneLift(const AvoidSettings& settings, double lift, double target, double period_s);

}  // namespace tb
