// The panels' plots: several series in one frame with their y range written
// at the left (the top and bottom values), an optional legend above, an
// optional x caption below, a horizontal limit line (the force limit) and
// vertical marks (the AMI replay's switches).
#pragma once

#include <cmath>
#include <vector>

#include <imgui.h>

namespace tb {

// Six distinguishable line colours, cycled by series index.
extern const ImU32 kPlotColours[6];

struct PlotSeries {
  const std::vector<float>* values = nullptr;
  ImU32 colour = 0;
  const char* label = nullptr;  // in the legend; null or "" for none
};

struct PlotOptions {
  float height = 50;                      // px of the frame
  float limit = NAN;                      // a red horizontal line (and the y range reaches 1.2 x it)
  bool from_zero = false;                 // the y range starts at 0 (or the smallest value when below)
  const char* x_label = nullptr;          // a caption under the frame ("time 0..30 s")
  const std::vector<float>* marks = nullptr;  // vertical lines at fractions of the width
  size_t x_slots = 0;                     // the x range in samples (0: the longest series)
};

// Series drawn left to right over the same x range; the plot takes the
// available width, its y values in a column at the left.
void Plot(const char* id, const std::vector<PlotSeries>& series, const PlotOptions& options);

// Series without labels in kPlotColours (or `colours`), the y range from 0
// (or the smallest value) to the largest value (or 1.2 x the limit).
void PlotMulti(const char* id, const std::vector<const std::vector<float>*>& series, float height,
               float limit = NAN, const ImU32* colours = kPlotColours, const char* x_label = nullptr);

}  // namespace tb
