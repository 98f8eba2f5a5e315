#include "ui/widgets/plot.h"

#include <algorithm>
#include <cstdio>

namespace tb {

const ImU32 kPlotColours[6] = {IM_COL32(90, 170, 255, 255), IM_COL32(255, 170, 60, 255),
                               IM_COL32(120, 220, 120, 255), IM_COL32(230, 100, 200, 255),
                               IM_COL32(240, 230, 90, 255),  IM_COL32(160, 160, 160, 255)};

namespace {
const ImU32 kAxisText = IM_COL32(170, 170, 170, 255);
}  // namespace

void Plot(const char* id, const std::vector<PlotSeries>& series, const PlotOptions& o) {
  ImGui::PushID(id);
  // legend
  bool first = true;
  for (const PlotSeries& s : series) {
    if (!s.label || !*s.label) continue;
    if (!first) ImGui::SameLine(0, 12);
    // a legend that does not fit goes on the next line
    if (!first && ImGui::GetContentRegionAvail().x < ImGui::CalcTextSize(s.label).x + 20) ImGui::NewLine();
    first = false;
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(s.colour), "- %s", s.label);
  }
  float lo = INFINITY, hi = -INFINITY;
  size_t n_max = 0;
  for (const PlotSeries& s : series)
    for (float v : *s.values) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      n_max = std::max(n_max, s.values->size());
    }
  if (o.from_zero) {
    lo = std::min(std::isfinite(lo) ? lo : 0.0f, 0.0f);
    hi = std::max(std::isfinite(hi) ? hi : 1e-6f, 1e-6f);
  }
  if (!std::isnan(o.limit)) {
    if (!std::isfinite(lo)) lo = 0.0f;
    hi = std::max(std::isfinite(hi) ? hi : o.limit, o.limit * 1.2f);
  }
  if (!(hi > lo)) {
    lo = std::isfinite(lo) ? lo - 0.5f : 0.0f;
    hi = lo + 1.0f;
  }
  if (!o.from_zero && std::isnan(o.limit)) {
    const float pad = 0.06f * (hi - lo);
    lo -= pad;
    hi += pad;
  }
  // the y values at the left, right-aligned in a column as wide as the widest
  char top[32], bottom[32];
  std::snprintf(top, sizeof top, "%.3g", hi);
  std::snprintf(bottom, sizeof bottom, "%.3g", lo);
  const float axis_w = std::max(ImGui::CalcTextSize(top).x, ImGui::CalcTextSize(bottom).x) + 6;
  const float w = std::max(40.0f, ImGui::GetContentRegionAvail().x - axis_w);
  const float height = o.height;
  const ImVec2 c0 = ImGui::GetCursorScreenPos();
  const ImVec2 p0(c0.x + axis_w, c0.y);
  ImGui::InvisibleButton("plot", ImVec2(w + axis_w, height));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + height), IM_COL32(28, 30, 34, 255));
  dl->AddRect(p0, ImVec2(p0.x + w, p0.y + height), IM_COL32(80, 84, 90, 255));
  const float line_h = ImGui::GetTextLineHeight();
  dl->AddText(ImVec2(p0.x - 4 - ImGui::CalcTextSize(top).x, p0.y), kAxisText, top);
  if (height >= 2 * line_h)
    dl->AddText(ImVec2(p0.x - 4 - ImGui::CalcTextSize(bottom).x, p0.y + height - line_h), kAxisText, bottom);
  auto y = [&](float v) { return p0.y + height - (v - lo) / (hi - lo) * (height - 2) - 1; };
  if (lo < 0 && hi > 0) dl->AddLine(ImVec2(p0.x, y(0)), ImVec2(p0.x + w, y(0)), IM_COL32(70, 72, 78, 255));
  if (!std::isnan(o.limit)) dl->AddLine(ImVec2(p0.x, y(o.limit)), ImVec2(p0.x + w, y(o.limit)), IM_COL32(230, 80, 60, 255));
  if (o.marks)
    for (float f : *o.marks) {
      const float x = p0.x + w * std::clamp(f, 0.0f, 1.0f);
      dl->AddLine(ImVec2(x, p0.y), ImVec2(x, p0.y + height), IM_COL32(230, 120, 230, 200));
    }
  if (o.x_slots > 0) n_max = o.x_slots;
  dl->PushClipRect(p0, ImVec2(p0.x + w, p0.y + height), true);
  for (const PlotSeries& s : series) {
    const std::vector<float>& v = *s.values;
    const float den = float(std::max<size_t>(1, n_max - 1));
    for (size_t i = 1; i < v.size(); ++i) {
      if (!std::isfinite(v[i - 1]) || !std::isfinite(v[i])) continue;
      dl->AddLine(ImVec2(p0.x + w * float(i - 1) / den, y(v[i - 1])), ImVec2(p0.x + w * float(i) / den, y(v[i])),
                  s.colour, 1.5f);
    }
  }
  dl->PopClipRect();
  if (ImGui::IsItemHovered() && n_max > 1) {
    // the values under the cursor
    const float fx = std::clamp((ImGui::GetIO().MousePos.x - p0.x) / w, 0.0f, 1.0f);
    const size_t i = size_t(std::lround(fx * float(n_max - 1)));
    ImGui::BeginTooltip();
    ImGui::Text("sample %zu of %zu", i, n_max);
    for (const PlotSeries& s : series)
      if (i < s.values->size())
        ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(s.colour), "%s%s%.4g", s.label ? s.label : "",
                           s.label && *s.label ? ": " : "", (*s.values)[i]);
    ImGui::EndTooltip();
  }
  if (o.x_label && *o.x_label) {
    ImGui::SetCursorScreenPos(ImVec2(p0.x, ImGui::GetCursorScreenPos().y));
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", o.x_label);
    ImGui::PopTextWrapPos();
  }
  ImGui::PopID();
}

void PlotMulti(const char* id, const std::vector<const std::vector<float>*>& series, float height, float limit,
               const ImU32* colours, const char* x_label) {
  std::vector<PlotSeries> s;
  for (size_t k = 0; k < series.size(); ++k) s.push_back({series[k], colours[k % 6], nullptr});
  PlotOptions o;
  o.height = height;
  o.limit = limit;
  o.from_zero = true;
  o.x_label = x_label;
  Plot(id, s, o);
}

}  // namespace tb
