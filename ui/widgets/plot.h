// Small ImGui plots shared by the panels: several series in one frame, with
// an optional horizontal limit line (the force limit).
#pragma once

#include <cmath>
#include <vector>

#include <imgui.h>

namespace tb {

// Six distinguishable line colours, cycled by series index.
extern const ImU32 kPlotColours[6];

// Series drawn left to right over the same x range (the longest series'
// length); y range from 0 (or the smallest value) to the largest value (or
// 1.2 x the limit). `height` in px; the plot takes the available width.
void PlotMulti(const char* id, const std::vector<const std::vector<float>*>& series, float height,
               float limit = NAN, const ImU32* colours = kPlotColours);

}  // namespace tb
