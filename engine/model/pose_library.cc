#include "engine/model/pose_library.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {

void PoseLibrary::set(const std::string& name, const std::vector<double>& values) {
  auto it = std::find_if(poses.begin(), poses.end(), [&](const auto& p) { return p.first == name; });
  if (it != poses.end()) it->second = values;
  else poses.emplace_back(name, values);
}

std::string PoseLibraryPath(const std::string& config_dir, const std::string& robot) {
  return config_dir + "/poses_" + robot + ".json";
}

void SavePoseLibrary(const std::string& path, const PoseLibrary& lib) {
  nlohmann::json j;
  j["format"] = "teachbench-poses";
  j["version"] = kPoseLibraryVersion;
  j["robot"] = lib.robot;
  j["joints"] = lib.joints;
  j["poses"] = nlohmann::json::object();
  for (const auto& [n, v] : lib.poses) j["poses"][n] = v;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  WriteFileAtomic(path, j.dump(2) + "\n");
}

PoseLibrary LoadPoseLibrary(const std::string& path, const std::string& robot, const std::vector<std::string>& joints,
                            std::vector<std::string>* skipped) {
  PoseLibrary lib;
  lib.robot = robot;
  lib.joints = joints;
  if (!std::filesystem::exists(path)) return lib;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFile(path));
  } catch (const nlohmann::json::exception&) {
    ThrowUserError(path, "", "not valid JSON; delete the file or fix it (it holds the saved poses of " + robot + ")");
  }
  if (!j.is_object()) ThrowUserError(path, "", "expected a JSON object with \"poses\"");
  if (!j.contains("version") || !j["version"].is_number_integer())
    ThrowUserError(path, "version", "missing; add \"version\": 1");
  const int version = j["version"].get<int>();
  if (version > kPoseLibraryVersion)
    ThrowUserError(path, "version", "version " + std::to_string(version) + " is newer than this teachbench reads (" +
                                        std::to_string(kPoseLibraryVersion) + "); update teachbench");
  std::vector<std::string> file_joints = joints;
  if (j.contains("joints")) {
    if (!j["joints"].is_array()) ThrowUserError(path, "joints", "expected an array of joint names");
    file_joints.clear();
    for (const auto& n : j["joints"]) {
      if (!n.is_string()) ThrowUserError(path, "joints", "expected joint names (strings)");
      file_joints.push_back(n.get<std::string>());
    }
  }
  if (!j.contains("poses") || !j["poses"].is_object()) ThrowUserError(path, "poses", "missing; expected {\"name\": [values]}");
  for (auto it = j["poses"].begin(); it != j["poses"].end(); ++it) {
    const std::string key = "poses." + it.key();
    if (!it->is_array()) ThrowUserError(path, key, "expected an array of joint values");
    std::vector<double> v;
    for (const auto& x : *it) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) ThrowUserError(path, key, "expected finite numbers (rad or m)");
      v.push_back(x.get<double>());
    }
    if (file_joints != joints || v.size() != joints.size()) {
      if (skipped) skipped->push_back(it.key());
      continue;
    }
    lib.poses.emplace_back(it.key(), std::move(v));
  }
  return lib;
}

}  // namespace tb
