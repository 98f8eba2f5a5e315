// The robot panel (a shell tab): per robot, teach mode (servo off, gravity
// compensated), a slider and a number field per joint within its limits, a
// reset per joint, and named poses kept in the robot's pose library
// (engine/model/pose_library.h) under the workbench's config folder.
#pragma once

#include <memory>
#include <vector>

#include "engine/model/pose_library.h"
#include "ui/workbench.h"

namespace tb {

class RobotPanel : public Panel {
 public:
  explicit RobotPanel(Workbench& wb);
  const char* title() const override { return "Robot"; }
  void draw() override;
  // The named poses of robot `r` of the current scene.
  const PoseLibrary& poses(int r) const { return libraries_[size_t(r)]; }
  void savePose(int robot, const std::string& name);

 private:
  void rebind();
  void drawRobot(Simulation& sim, int robot);

  Workbench& wb_;
  std::vector<PoseLibrary> libraries_;  // per robot of the scene
  char pose_name_buf_[64] = "pose1";
};

std::unique_ptr<Panel> MakeRobotPanel(Workbench& workbench);

}  // namespace tb
