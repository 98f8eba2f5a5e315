// A widget's screen rectangle, kept by panels for tests and scripts that
// click their buttons (itemRect("name")).
#pragma once

#include <map>
#include <string>

namespace tb {

// Logical px, from the top-left, in the last frame.
struct UiRect {
  double x = 0, y = 0, w = 0, h = 0;
  bool valid() const { return w > 0 && h > 0; }
  double cx() const { return x + w / 2; }
  double cy() const { return y + h / 2; }
};

// The named widgets of a panel: rememberLastItem(name) right after drawing a
// widget keeps ImGui's rectangle of it; find(name) is invalid until then.
class ItemRects {
 public:
  void rememberLastItem(const std::string& name);
  UiRect find(const std::string& name) const {
    auto it = rects_.find(name);
    return it == rects_.end() ? UiRect() : it->second;
  }

 private:
  std::map<std::string, UiRect> rects_;
};

}  // namespace tb
