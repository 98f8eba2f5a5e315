#include "ui/widgets/gizmo.h"

#include <cmath>

#include <imgui.h>

namespace tb {

bool PointGizmos::update(Workbench& wb, const std::vector<Eigen::Vector3d>& points,
                         const std::vector<std::string>& tips, int* which, Eigen::Vector3d* moved) {
  ImGuiIO& io = ImGui::GetIO();
  double vx, vy, vw, vh;
  wb.viewRect(&vx, &vy, &vw, &vh);
  const double mx = io.MousePos.x, my = io.MousePos.y;
  if (dragging_ >= int(points.size())) dragging_ = -1;
  if (dragging_ < 0) {
    const bool inside = mx >= vx && mx < vx + vw && my >= vy && my < vy + vh;
    if (!inside || ImGui::IsWindowHovered(ImGuiHoveredFlags_AnyWindow) || ImGui::IsAnyItemActive()) return false;
    double best = 12.0;  // px
    int best_i = -1;
    for (size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector2d px;
      if (!wb.camera().project(points[i], vw, vh, &px)) continue;
      const double d = std::hypot(px.x() + vx - mx, px.y() + vy - my);
      if (d < best) {
        best = d;
        best_i = int(i);
      }
    }
    if (best_i < 0) return false;
    ImGui::CaptureMouseFromApp(true);  // the gizmo, not the camera, owns this press
    if (size_t(best_i) < tips.size()) ImGui::SetTooltip("%s", tips[size_t(best_i)].c_str());
    if (ImGui::IsMouseClicked(0) && !wb.pressClosedPopup()) {
      dragging_ = best_i;
      plane_point_ = points[size_t(best_i)];
    }
    return false;
  }
  ImGui::CaptureMouseFromApp(true);
  if (!io.MouseDown[0]) {
    dragging_ = -1;
    return false;
  }
  const Ray ray = wb.camera().rayThroughPixel(mx - vx, my - vy, vw, vh);
  const Eigen::Vector3d n = (wb.camera().target() - wb.camera().eye()).normalized();
  const double denom = ray.direction.dot(n);
  if (std::abs(denom) < 1e-9) return false;
  const double t = (plane_point_ - ray.origin).dot(n) / denom;
  if (t <= 0) return false;
  const Eigen::Vector3d p = ray.origin + t * ray.direction;
  if ((points[size_t(dragging_)] - p).norm() < 1e-6) return false;
  *which = dragging_;
  *moved = p;
  return true;
}

void AddCross(DrawList& dl, const Eigen::Vector3d& p, double s, const Eigen::Vector4f& c) {
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = s;
    dl.overlay_lines.push_back({(p - d).cast<float>(), (p + d).cast<float>(), c});
  }
}

}  // namespace tb
