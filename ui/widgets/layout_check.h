// Finds text and widgets that the last frame drew past the right edge of
// their window (or of their table column), where ImGui clips them: a label
// cut in half, a button half off the panel. ImGui's own bookkeeping says it:
// every item extends its window's content extent (DC.CursorMaxPos) and a
// table column's content extent, which are compared here with the window's
// work rectangle and the column's clip rectangle. The visible glyphs nearest
// the edge are read back from the draw list to name the text.
//
// Used by the clipped-text test (tests/ui/layout_check_test.cc) on every tab
// of every bundled scene; call right after a frame was drawn.
#pragma once

#include <string>
#include <vector>

namespace tb {

struct ClippedItem {
  std::string window;  // ImGui's window name ("##side/##tab_body_...", "##status")
  std::string table;   // the table's id for a column overflow ("" otherwise)
  int column = -1;
  float overflow_px = 0;  // how far past the edge
  std::string text;       // the visible text on the line that crosses the edge ("" when none is visible)
};

// Every window drawn in the current ImGui context's last frame (tooltips and
// windows that scroll sideways left out) whose content extends more than
// `tolerance_px` past its right edge, and every visible table column whose
// content does.
std::vector<ClippedItem> FindClippedItems(float tolerance_px = 0.5f);

std::string Describe(const ClippedItem& item);

// The text lines the last frame drew (visible glyphs read back from every
// window's draw list, a line per row of glyphs, words split where the gap is
// wider than a space's), for tests that check what a panel says.
std::vector<std::string> DrawnTextLines();
// Whether the drawn text holds `text` (spaces ignored on both sides, as the
// read-back guesses them from the gaps; a text wrapped over lines counts).
bool TextIsDrawn(const std::string& text);

}  // namespace tb
