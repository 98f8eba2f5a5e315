// A widget's screen rectangle, kept by panels for tests and scripts that
// click their buttons (itemRect("name")).
#pragma once

namespace tb {

// Logical px, from the top-left, in the last frame.
struct UiRect {
  double x = 0, y = 0, w = 0, h = 0;
  bool valid() const { return w > 0 && h > 0; }
  double cx() const { return x + w / 2; }
  double cy() const { return y + h / 2; }
};

}  // namespace tb
