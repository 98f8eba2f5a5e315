#include "app/gui_main.h"

#include "ui/glfw_window.h"
#include "ui/panels/panels.h"
#include "ui/workbench.h"

namespace tb {

int RunGui(const std::string& scene_path, int width, int height) {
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
