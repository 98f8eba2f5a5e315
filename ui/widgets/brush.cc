#include "ui/widgets/brush.h"

#include <cmath>

#include <imgui.h>

namespace tb {

bool SurfaceBrush::update(Workbench& wb, const Simulation& sim, const std::string& kind, double spacing,
                          BrushHit* out) {
  ImGuiIO& io = ImGui::GetIO();
  double vx, vy, vw, vh;
  wb.viewRect(&vx, &vy, &vw, &vh);
  const double mx = io.MousePos.x, my = io.MousePos.y;
  const bool inside = mx >= vx && mx < vx + vw && my >= vy && my < vy + vh;
  if (!inside || ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow) || ImGui::IsAnyItemActive()) {
    stroke_ = false;
    if (io.MouseDown[0]) pressed_here_ = false;  // held over the UI: not this brush's press
    return false;
  }
  ImGui::CaptureMouseFromApp(true);  // the brush, not the camera, owns the left button
  if (!io.MouseDown[0]) {
    stroke_ = false;
    pressed_here_ = false;
    return false;
  }
  // a stroke starts with a press over the view: a button held since a click
  // elsewhere (a slider), or the press that closed a menu or dialog, never paints
  if (ImGui::IsMouseClicked(0)) pressed_here_ = !wb.pressClosedPopup();
  if (!pressed_here_) return false;
  const Ray ray = wb.camera().rayThroughPixel(mx - vx, my - vy, vw, vh);
  const PickHit hit = PickRay(wb.drawList(), sim.scene().meshes(), ray.origin, ray.direction);
  const Pickable* what = hit.pick_id >= 0 ? sim.scene().pickable(hit.pick_id) : nullptr;
  if (!what || what->kind != kind) return false;
  if (spacing > 0 && stroke_ && (hit.point - last_).norm() < spacing) return false;
  const std::string prefix = kind + "/";
  out->point = hit.point;
  out->normal = hit.normal.normalized();
  out->part = what->name.rfind(prefix, 0) == 0 ? what->name.substr(prefix.size()) : what->name;
  last_ = hit.point;
  stroke_ = true;
  return true;
}

void AddRing(DrawList& dl, const Eigen::Vector3d& c, const Eigen::Vector3d& n, double r, const Eigen::Vector4f& col) {
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  const int kSeg = 32;
  auto f3 = [](const Eigen::Vector3d& p) { return Eigen::Vector3f(p.cast<float>()); };
  for (int i = 0; i < kSeg; ++i) {
    const double a0 = 2 * M_PI * i / kSeg, a1 = 2 * M_PI * (i + 1) / kSeg;
    const Eigen::Vector3d p0 = c + 0.002 * n + r * (std::cos(a0) * u + std::sin(a0) * v);
    const Eigen::Vector3d p1 = c + 0.002 * n + r * (std::cos(a1) * u + std::sin(a1) * v);
    dl.overlay_lines.push_back({f3(p0), f3(p1), col});
  }
  // a few spokes so the disc reads as filled
  for (int i = 0; i < 8; ++i) {
    const double a = 2 * M_PI * i / 8;
    dl.lines.push_back({f3(c + 0.002 * n), f3(c + 0.002 * n + r * (std::cos(a) * u + std::sin(a) * v)), col});
  }
}

}  // namespace tb
