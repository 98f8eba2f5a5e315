#include "ui/widgets/plot.h"

#include <algorithm>

namespace tb {

const ImU32 kPlotColours[6] = {IM_COL32(90, 170, 255, 255), IM_COL32(255, 170, 60, 255),
                               IM_COL32(120, 220, 120, 255), IM_COL32(230, 100, 200, 255),
                               IM_COL32(240, 230, 90, 255),  IM_COL32(160, 160, 160, 255)};

void PlotMulti(const char* id, const std::vector<const std::vector<float>*>& series, float height, float limit,
               const ImU32* colours) {
  ImGui::PushID(id);
  const float w = ImGui::GetContentRegionAvail().x;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("plot", ImVec2(w, height));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + height), IM_COL32(30, 32, 36, 255));
  float lo = 0, hi = 1e-6f;
  size_t n_max = 0;
  for (const auto* s : series)
    for (float v : *s) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      n_max = std::max(n_max, s->size());
    }
  if (!std::isnan(limit)) hi = std::max(hi, limit * 1.2f);
  auto y = [&](float v) { return p0.y + height - (v - lo) / (hi - lo) * (height - 2) - 1; };
  if (!std::isnan(limit))
    dl->AddLine(ImVec2(p0.x, y(limit)), ImVec2(p0.x + w, y(limit)), IM_COL32(230, 80, 60, 255));
  for (size_t k = 0; k < series.size(); ++k) {
    const std::vector<float>& s = *series[k];
    for (size_t i = 1; i < s.size(); ++i) {
      float x0 = p0.x + w * float(i - 1) / float(std::max<size_t>(1, n_max - 1));
      float x1 = p0.x + w * float(i) / float(std::max<size_t>(1, n_max - 1));
      dl->AddLine(ImVec2(x0, y(s[i - 1])), ImVec2(x1, y(s[i])), colours[k % 6]);
    }
  }
  ImGui::PopID();
}

}  // namespace tb
