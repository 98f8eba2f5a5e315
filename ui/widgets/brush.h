// A brush that paints on the scene's surfaces in the 3D view: while the left
// button is down over a pickable of the wanted kind (the person), it reports
// where the ray hits, spaced along a stroke so a drag lays a trail of dabs.
// The brush, not the camera, owns the left button while it is on.
#pragma once

#include <string>

#include <Eigen/Core>

#include "engine/scene/draw_list.h"
#include "engine/scene/simulation.h"
#include "ui/workbench.h"

namespace tb {

struct BrushHit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // m, world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // surface normal (unit)
  std::string part;                                   // the pickable's name without its kind prefix
};

class SurfaceBrush {
 public:
  // Call once per frame while painting is on. Returns true when a new dab
  // lands: the first of a stroke, then every `spacing_m` along it (0: every
  // frame the button is down over the surface, e.g. to erase).
  bool update(Workbench& wb, const Simulation& sim, const std::string& kind, double spacing_m, BrushHit* hit);
  void endStroke() { stroke_ = false; }

 private:
  bool stroke_ = false;
  bool pressed_here_ = false;  // the held button was pressed over the view
  Eigen::Vector3d last_ = Eigen::Vector3d::Constant(1e9);
};

// A disc outline of radius r (m) on the surface (normal n), with a few spokes.
void AddRing(DrawList& dl, const Eigen::Vector3d& centre, const Eigen::Vector3d& n, double r,
             const Eigen::Vector4f& colour);

}  // namespace tb
