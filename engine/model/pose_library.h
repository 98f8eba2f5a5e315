// Named joint poses of one robot, kept in a small versioned JSON file per
// robot (the GUI's "Save pose"):
//   {"format": "teachbench-poses", "version": 1, "robot": "nao",
//    "joints": ["LShoulderPitch", ...], "poses": {"wave": [0.1, ...], ...}}
// Saved atomically; a pose whose joint list does not match the robot is
// skipped with a note, never applied to the wrong joints.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace tb {

inline constexpr int kPoseLibraryVersion = 1;

struct PoseLibrary {
  std::string robot;
  std::vector<std::string> joints;  // dof order
  std::vector<std::pair<std::string, std::vector<double>>> poses;

  // Adds or replaces a pose (values in dof order).
  void set(const std::string& name, const std::vector<double>& values);
};

// "<config_dir>/poses_<robot>.json"
std::string PoseLibraryPath(const std::string& config_dir, const std::string& robot);
void SavePoseLibrary(const std::string& path, const PoseLibrary& library);  // atomic; throws UserError
// Reads the file for a robot with `joints` (dof order). A missing file gives
// an empty library. Throws UserError "FILE: KEY: what to fix" for a broken or
// newer file; poses of another joint list are dropped and named in `*skipped`.
PoseLibrary LoadPoseLibrary(const std::string& path, const std::string& robot, const std::vector<std::string>& joints,
                            std::vector<std::string>* skipped = nullptr);
// The same for the file's text (`path` names it in messages).
PoseLibrary PoseLibraryFromJson(const std::string& text, const std::string& path, const std::string& robot,
                                const std::vector<std::string>& joints, std::vector<std::string>* skipped = nullptr);

}  // namespace tb
