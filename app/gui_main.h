// The GUI main loop: a GLFW window driving the workbench.
#pragma once

#include <string>

namespace tb {
// width, height <= 0: the size the window had when the GUI last closed
// (settings.json, ui/gui_settings.h), else 1280 x 720.
int RunGui(const std::string& scene_path, int width, int height);
}  // namespace tb
