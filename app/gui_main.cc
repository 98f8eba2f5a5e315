#include "app/gui_main.h"

#include "ui/glfw_window.h"
#include "ui/gui_settings.h"
#include "ui/panels/panels.h"
#include "ui/workbench.h"

namespace tb {

int RunGui(const std::string& scene_path, int width, int height) {
  if (width <= 0 || height <= 0) {
    const GuiSettings saved = LoadGuiSettings(DefaultConfigDir(), nullptr);
    width = saved.window_width >= 320 ? saved.window_width : 1280;
    height = saved.window_height >= 240 ? saved.window_height : 720;
  }
  GlfwWindow window(width, height, "teachbench");
  Workbench::Options opt;
  opt.scene_path = scene_path;
  Workbench bench(opt);
  AddWorkflowPanels(bench);
  InputFrame in;
  while (window.poll(in)) {
    if (!bench.frame(in)) break;
    window.swap();
  }
  return 0;
}

}  // namespace tb
