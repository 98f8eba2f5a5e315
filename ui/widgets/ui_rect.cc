#include "ui/widgets/ui_rect.h"

#include <imgui.h>

namespace tb {

void ItemRects::rememberLastItem(const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  rects_[name] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

}  // namespace tb
