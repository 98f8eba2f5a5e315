#include "ui/widgets/layout_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include <imgui.h>
#include <imgui_internal.h>

namespace tb {
namespace {

void AppendUtf8(std::string& s, unsigned c) {
  if (c < 0x80) {
    s += char(c);
  } else if (c < 0x800) {
    s += char(0xC0 | (c >> 6));
    s += char(0x80 | (c & 0x3F));
  } else {
    s += char(0xE0 | (c >> 12));
    s += char(0x80 | ((c >> 6) & 0x3F));
    s += char(0x80 | (c & 0x3F));
  }
}

using GlyphsByUv = std::map<std::pair<float, float>, const ImFontGlyph*>;

struct Glyph {
  float x0, x1, y0;
  unsigned codepoint;
};

// The glyph quads of a draw list (ImFont::RenderText writes each as four
// vertices with the glyph's corner UVs, in this order).
std::vector<Glyph> Glyphs(const ImDrawList& dl, const GlyphsByUv& by_uv) {
  std::vector<Glyph> out;
  const ImVector<ImDrawVert>& v = dl.VtxBuffer;
  for (int i = 0; i + 3 < v.Size; ++i) {
    const auto it = by_uv.find({v[i].uv.x, v[i].uv.y});
    if (it == by_uv.end()) continue;
    const ImFontGlyph& g = *it->second;
    if (v[i + 1].uv.x != g.U1 || v[i + 1].uv.y != g.V0 || v[i + 2].uv.x != g.U1 || v[i + 2].uv.y != g.V1 ||
        v[i + 3].uv.x != g.U0 || v[i + 3].uv.y != g.V1)
      continue;
    out.push_back({v[i].pos.x, v[i + 1].pos.x, v[i].pos.y - g.Y0, g.Codepoint});
    i += 3;
  }
  return out;
}

GlyphsByUv FontGlyphs(ImGuiContext& g) {
  GlyphsByUv by_uv;
  for (ImFont* font : g.IO.Fonts->Fonts)
    for (const ImFontGlyph& glyph : font->Glyphs)
      if (glyph.Visible) by_uv.emplace(std::make_pair(glyph.U0, glyph.V0), &glyph);
  return by_uv;
}

std::string Joined(std::vector<Glyph> line) {
  std::sort(line.begin(), line.end(), [](const Glyph& a, const Glyph& b) { return a.x0 < b.x0; });
  std::string s;
  for (size_t k = 0; k < line.size(); ++k) {
    if (k > 0 && line[k].x0 - line[k - 1].x1 > 2.5f) s += ' ';  // spaces draw no quad
    AppendUtf8(s, line[k].codepoint);
  }
  return s;
}

std::string NoSpaces(const std::string& s) {
  std::string out;
  for (char c : s)
    if (c != ' ') out += c;
  return out;
}

// The visible text of every line of `glyphs` that crosses x = `edge`
// between `top` and `bottom`, joined by " | ".
std::string LinesAcross(const std::vector<Glyph>& glyphs, float edge, float top, float bottom) {
  std::vector<float> rows;
  for (const Glyph& g : glyphs)
    if (g.x1 > edge && g.y0 >= top - 1 && g.y0 <= bottom &&
        std::none_of(rows.begin(), rows.end(), [&](float y) { return std::abs(y - g.y0) < 1.0f; }))
      rows.push_back(g.y0);
  std::sort(rows.begin(), rows.end());
  std::string out;
  for (float y : rows) {
    std::vector<Glyph> line;
    for (const Glyph& g : glyphs)
      if (std::abs(g.y0 - y) < 1.0f) line.push_back(g);
    out += (out.empty() ? "" : " | ") + Joined(line);
  }
  return out;
}

}  // namespace

std::vector<std::string> DrawnTextLines() {
  std::vector<std::string> out;
  ImGuiContext* ctx = ImGui::GetCurrentContext();
  if (!ctx) return out;
  const GlyphsByUv by_uv = FontGlyphs(*ctx);
  for (ImGuiWindow* w : ctx->Windows) {
    if (w->LastFrameActive != ctx->FrameCount || w->Hidden) continue;
    std::vector<Glyph> glyphs = Glyphs(*w->DrawList, by_uv);
    std::sort(glyphs.begin(), glyphs.end(), [](const Glyph& a, const Glyph& b) { return a.y0 < b.y0; });
    for (size_t i = 0; i < glyphs.size();) {
      size_t j = i;
      while (j < glyphs.size() && glyphs[j].y0 - glyphs[i].y0 < 1.0f) ++j;
      out.push_back(Joined(std::vector<Glyph>(glyphs.begin() + long(i), glyphs.begin() + long(j))));
      i = j;
    }
  }
  return out;
}

bool TextIsDrawn(const std::string& text) {
  // lines in drawing order, joined: a wrapped text reads on across its lines
  const std::string want = NoSpaces(text);
  std::string all;
  for (const std::string& line : DrawnTextLines()) all += NoSpaces(line) + "\n";
  all.erase(std::remove(all.begin(), all.end(), '\n'), all.end());
  return all.find(want) != std::string::npos;
}

std::vector<ClippedItem> FindClippedItems(float tolerance) {
  std::vector<ClippedItem> out;
  ImGuiContext* ctx = ImGui::GetCurrentContext();
  if (!ctx) return out;
  ImGuiContext& g = *ctx;
  const GlyphsByUv by_uv = FontGlyphs(g);

  for (ImGuiWindow* w : g.Windows) {
    if (w->LastFrameActive != g.FrameCount || w->Hidden || !w->WasActive) continue;
    if (w->Flags & (ImGuiWindowFlags_Tooltip | ImGuiWindowFlags_HorizontalScrollbar | ImGuiWindowFlags_AlwaysAutoResize))
      continue;
    if (w->ScrollbarX) continue;
    const float edge = w->WorkRect.Max.x;
    const float over = w->DC.CursorMaxPos.x - edge;
    if (over <= tolerance) continue;
    ClippedItem c;
    c.window = w->Name;
    c.overflow_px = over;
    c.text = LinesAcross(Glyphs(*w->DrawList, by_uv), edge + tolerance, w->InnerClipRect.Min.y, w->InnerClipRect.Max.y);
    out.push_back(c);
  }
  for (int n = 0; n < g.Tables.GetMapSize(); ++n) {
    ImGuiTable* t = g.Tables.TryGetMapData(n);
    if (!t || t->LastFrameActive != g.FrameCount || !t->OuterWindow) continue;
    for (int k = 0; k < t->ColumnsCount; ++k) {
      const ImGuiTableColumn& col = t->Columns[k];
      if (!col.IsEnabled || !col.IsVisibleX) continue;
      const float edge = col.ClipRect.Max.x;
      const float over = std::max(col.ContentMaxXUnfrozen, col.ContentMaxXHeadersIdeal) - edge;
      if (over <= tolerance) continue;
      ClippedItem c;
      c.window = t->InnerWindow ? t->InnerWindow->Name : t->OuterWindow->Name;
      char id[32];
      std::snprintf(id, sizeof id, "0x%08X", t->ID);
      c.table = id;
      c.column = k;
      c.overflow_px = over;
      const ImGuiWindow* host = t->InnerWindow ? t->InnerWindow : t->OuterWindow;
      c.text = LinesAcross(Glyphs(*host->DrawList, by_uv), edge + tolerance, t->OuterRect.Min.y, t->OuterRect.Max.y);
      out.push_back(c);
    }
  }
  return out;
}

std::string Describe(const ClippedItem& c) {
  char b[96];
  std::snprintf(b, sizeof b, "%.1f px past the edge", c.overflow_px);
  std::string s = "window '" + c.window + "'";
  if (!c.table.empty()) s += " table " + c.table + " column " + std::to_string(c.column);
  s += ": " + std::string(b);
  s += c.text.empty() ? " (no visible text on the edge)" : ": \"" + c.text + "\"";
  return s;
}

}  // namespace tb
