// One frame of user input, filled by a platform (a GLFW window or a scripted
// headless driver). The workbench feeds it to ImGui and to the 3D view, so
// real and synthetic input take the same path.
#pragma once

#include <string>
#include <vector>

namespace tb {

// Key codes: the printable ASCII range for letters/digits, and these for the
// rest (same values as GLFW's key tokens, so the GLFW platform passes them on).
enum Key : int {
  kKeySpace = 32, kKeyEscape = 256, kKeyEnter = 257, kKeyTab = 258, kKeyBackspace = 259,
  kKeyInsert = 260, kKeyDelete = 261, kKeyRight = 262, kKeyLeft = 263, kKeyDown = 264,
  kKeyUp = 265, kKeyPageUp = 266, kKeyPageDown = 267, kKeyHome = 268, kKeyEnd = 269,
  kKeyF1 = 290, kKeyLeftShift = 340, kKeyLeftControl = 341, kKeyLeftAlt = 342,
  kKeyCount = 512
};

struct InputFrame {
  double dt = 1.0 / 60.0;              // s since the previous frame
  int window_width = 1280, window_height = 720;   // logical size
  int framebuffer_width = 1280, framebuffer_height = 720;  // pixels
  double mouse_x = -1, mouse_y = -1;   // logical px, y down; < 0 outside
  bool mouse_down[3] = {false, false, false};  // left, right, middle
  double wheel = 0;                    // steps, > 0 away from the user
  bool keys_down[kKeyCount] = {};
  bool ctrl = false, shift = false, alt = false;
  std::vector<unsigned int> chars;     // typed characters (UTF-32)
  bool close_requested = false;
};

}  // namespace tb
