#include "engine/workflows/bed_bathing/avoid_zones.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/control/profiles.h"
#include "engine/core/error.h"

namespace tb {
namespace {

using json = nlohmann::json;

Eigen::Vector3d vec3(const json& z, const char* key, const std::string& src, const std::string& place) {
  if (!z.contains(key)) ThrowUserError(src, place, std::string("missing key '") + key + "'");
  const json& v = z.at(key);
  if (!v.is_array() || v.size() != 3) ThrowUserError(src, place + "." + key, "expected 3 numbers (m, world)");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[size_t(i)].is_number() || !std::isfinite(v[size_t(i)].get<double>()))
      ThrowUserError(src, place + "." + key + "[" + std::to_string(i) + "]", "not a finite number");
    out[i] = v[size_t(i)].get<double>();
  }
  return out;
}

}  // namespace

std::string AvoidZonesToJson(const std::vector<AvoidZone>& zones) {
  json list = json::array();
  for (const AvoidZone& z : zones)
    list.push_back({{"part", z.part},
                    {"center", {z.center.x(), z.center.y(), z.center.z()}},
                    {"normal", {z.normal.x(), z.normal.y(), z.normal.z()}},
                    {"radius_m", z.radius_m},
                    {"strength", z.strength}});
  json j = {{"format", "teachbench-avoid-zones"}, {"version", kAvoidZonesVersion}, {"zones", list}};
  return j.dump(2) + "\n";
}

std::vector<AvoidZone> AvoidZonesFromJson(const std::string& text, const std::string& src) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    ThrowUserError(src, "", std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object()) ThrowUserError(src, "", "expected a JSON object with \"zones\"");
  if (j.value("format", "") != "teachbench-avoid-zones")
    ThrowUserError(src, "format", "expected \"teachbench-avoid-zones\"");
  if (!j.contains("version") || !j["version"].is_number_integer())
    ThrowUserError(src, "version", "missing or not an integer");
  int version = j["version"].get<int>();
  if (version > kAvoidZonesVersion)
    ThrowUserError(src, "version", "file version " + std::to_string(version) +
                                       " is newer than this program's (" + std::to_string(kAvoidZonesVersion) +
                                       "); update teachbench");
  if (!j.contains("zones") || !j["zones"].is_array()) ThrowUserError(src, "zones", "expected a list");
  std::vector<AvoidZone> zones;
  for (size_t i = 0; i < j["zones"].size(); ++i) {
    const json& z = j["zones"][i];
    const std::string place = "zones[" + std::to_string(i) + "]";
    if (!z.is_object()) ThrowUserError(src, place, "expected an object");
    AvoidZone zone;
    if (z.contains("part")) {
      if (!z["part"].is_string() || z["part"].get<std::string>().empty())
        ThrowUserError(src, place + ".part", "expected a person part name such as \"right_forearm\"");
      zone.part = z["part"].get<std::string>();
    }
    zone.center = vec3(z, "center", src, place);
    if (z.contains("normal")) zone.normal = vec3(z, "normal", src, place);
    if (zone.normal.norm() < 1e-9) ThrowUserError(src, place + ".normal", "must not be zero");
    zone.normal.normalize();
    if (!z.contains("radius_m") || !z["radius_m"].is_number() || !(z["radius_m"].get<double>() > 0))
      ThrowUserError(src, place + ".radius_m", "expected a positive number (m)");
    zone.radius_m = z["radius_m"].get<double>();
    if (z.contains("strength")) {
      if (!z["strength"].is_number() || z["strength"].get<double>() < 0 || z["strength"].get<double>() > 1)
        ThrowUserError(src, place + ".strength", "expected a number in [0, 1]");
      zone.strength = z["strength"].get<double>();
    }
    zones.push_back(zone);
  }
  return zones;
}

void SaveAvoidZones(const std::string& path, const std::vector<AvoidZone>& zones) {
  WriteFileAtomic(path, AvoidZonesToJson(zones));
}

std::vector<AvoidZone> LoadAvoidZones(const std::string& path) { return AvoidZonesFromJson(ReadFile(path), path); }

bool InsideZone(const AvoidZone& zone, const Eigen::Vector3d& point) {
  return (point - zone.center).norm() <= zone.radius_m;
}

double TargetZoneLift(const std::vector<AvoidZone>& zones, const AvoidSettings& a, const Eigen::Vector3d& nominal,
                      Eigen::Vector3d* dir) {
  double target = 0;
  for (const AvoidZone& z : zones) {
    const Eigen::Vector3d d = a.along_normal ? z.normal : Eigen::Vector3d::UnitZ();
    Eigen::Vector3d r = nominal - z.center;
    r -= r.dot(d) * d;
    const double inner = z.radius_m + a.footprint_m;
    const double w = Smoothstep(1.0 - (r.norm() - inner) / a.band_m);
    const double lift = w * z.strength * a.lift_height_m;
    if (lift > target) {
      target = lift;
      *dir = d;
    }
  }
  return target;
}

double StepZoneLift(const AvoidSettings& a, double lift, double target, double period) {
  if (target > lift) return std::min(target, lift + a.rise_speed_m_s * period);
  const double v = std::clamp(a.descend_gain_1_s * lift + a.descend_min_m_s, 0.0, a.descend_max_m_s);
  return std::max(target, lift - v * period);
}

}  // namespace tb
