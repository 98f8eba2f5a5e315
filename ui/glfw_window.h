// The GUI platform: a GLFW window with a GL 3.3 core context, turning GLFW
// callbacks into InputFrames. GLFW types stay in glfw_window.cc.
#pragma once

#include <memory>
#include <string>

#include "ui/input.h"

namespace tb {

class GlfwWindow {
 public:
  // Throws std::runtime_error when no display or no GL 3.3 context is available.
  GlfwWindow(int width, int height, const std::string& title);
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  // Polls events and fills `frame`; returns false once the window should close.
  bool poll(InputFrame& frame);
  void swap();
  void setTitle(const std::string& title);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// True when a display is reachable (DISPLAY or WAYLAND_DISPLAY set and GLFW initialises).
bool DisplayAvailable();

}  // namespace tb
