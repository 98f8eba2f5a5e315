#include "engine/workflows/bed_bathing/avoid_zones.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/control/profiles.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/scene/person.h"

namespace tb {
namespace {

using json = nlohmann::json;

Eigen::Vector3d Vec3(const JsonValue& z, const char* key) {
  const JsonValue v = z.find(key);
  if (!v) z.fail(std::string("missing key '") + key + "'");
  if (!v.isArray() || v.size() != 3) v.fail("expected 3 numbers (m, world)");
  return v.asVector(3);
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
  const JsonValue j = JsonDocument::Parse(text, src).root();
  CheckFormatVersion(j, "teachbench-avoid-zones", kAvoidZonesVersion);
  const JsonValue list = j.get("zones");
  if (!list.isArray()) list.fail("expected a list");
  std::vector<AvoidZone> zones = AvoidZonesFromJson(list);
  j.finishAll();
  return zones;
}

std::vector<AvoidZone> AvoidZonesFromJson(const JsonValue& list) {
  std::vector<AvoidZone> zones;
  for (const JsonValue& z : list.elements()) {
    if (!z.isObject()) z.fail("expected an object");
    z.allowKeys({"part", "center", "normal", "radius_m", "strength"});  // listed in this order by an unknown key
    AvoidZone zone;
    if (JsonValue part = z.find("part")) {
      if (!part.isString() || part.asString().empty())
        part.fail("expected a person part name such as \"right_forearm\"");
      zone.part = part.asString();
      const std::vector<std::string>& parts = PersonPartNames();
      if (std::find(parts.begin(), parts.end(), zone.part) == parts.end()) {
        std::string list;
        for (const std::string& p : parts) list += (list.empty() ? "" : ", ") + p;
        const std::string near = DidYouMean(zone.part, parts);
        part.fail("unknown body part '" + zone.part + "'; " + (near.empty() ? "" : near + " ") + "the person's parts: " + list);
      }
    }
    zone.center = Vec3(z, "center");
    if (z.has("normal")) zone.normal = Vec3(z, "normal");
    if (zone.normal.norm() < 1e-9) z.fail("normal", "must not be zero");
    zone.normal.normalize();
    const JsonValue radius = z.find("radius_m");
    if (!radius.isNumber() || !(radius.asNumber() > 0)) z.fail("radius_m", "expected a positive number (m)");
    zone.radius_m = radius.asNumber();
    if (JsonValue strength = z.find("strength")) {
      if (!strength.isNumber() || strength.asNumber() < 0 || strength.asNumber() > 1)
        strength.fail("expected a number in [0, 1]");
      zone.strength = strength.asNumber();
    }
    z.finish();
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
