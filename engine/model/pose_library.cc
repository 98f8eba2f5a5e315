#include "engine/model/pose_library.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"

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
  if (!Exists(path)) return lib;
  return PoseLibraryFromJson(ReadFile(path), path, robot, joints, skipped);
}

PoseLibrary PoseLibraryFromJson(const std::string& text, const std::string& path, const std::string& robot,
                                const std::vector<std::string>& joints, std::vector<std::string>* skipped) {
  PoseLibrary lib;
  lib.robot = robot;
  lib.joints = joints;
  JsonParseOptions options;
  options.hint = "delete the file or fix it (it holds the saved poses of " + robot + ")";
  const JsonDocument doc = JsonDocument::Parse(text, path, options);
  const JsonValue j = doc.root();
  CheckFormatVersion(j, "teachbench-poses", kPoseLibraryVersion, FormatKey::kOptional);
  j.string("robot", "");  // whose poses (the file name says it too)
  std::vector<std::string> file_joints = joints;
  if (JsonValue names = j.find("joints")) file_joints = names.asStrings();
  const JsonValue poses = j.find("poses");
  if (!poses.isObject()) j.fail("poses", "missing; expected {\"name\": [values]}");
  for (const JsonValue& p : poses.members()) {
    if (!p.isArray()) p.fail("expected an array of joint values (rad or m), got " + p.shown());
    std::vector<double> v = p.asNumbers();
    if (file_joints != joints || v.size() != joints.size()) {
      if (skipped) skipped->push_back(p.key());
      continue;
    }
    lib.poses.emplace_back(p.key(), std::move(v));
  }
  j.finishAll();
  return lib;
}

}  // namespace tb
