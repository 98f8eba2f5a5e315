// Points in the 3D view that the user drags with the mouse (a DMP's start
// and goal, a target): a press within a few pixels of a point grabs it, and
// it then moves in the plane through it that faces the camera. The gizmo, not
// the camera, owns that press. Drawn as crosses.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/scene/draw_list.h"
#include "ui/workbench.h"

namespace tb {

class PointGizmos {
 public:
  // Call once per frame from a panel's draw() with the draggable points (m,
  // world) and their tooltips. Returns true when the grabbed point moved this
  // frame: `*which` its index, `*moved` its new position.
  bool update(Workbench& wb, const std::vector<Eigen::Vector3d>& points, const std::vector<std::string>& tips,
              int* which, Eigen::Vector3d* moved);
  int dragging() const { return dragging_; }  // -1 none
  void release() { dragging_ = -1; }

 private:
  int dragging_ = -1;
  Eigen::Vector3d plane_point_ = Eigen::Vector3d::Zero();
};

// A cross of three axis-aligned strokes of half length `size` (m), drawn on top.
void AddCross(DrawList& dl, const Eigen::Vector3d& p, double size, const Eigen::Vector4f& colour);

}  // namespace tb
