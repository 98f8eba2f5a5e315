#include "ui/glfw_window.h"

#include <GLFW/glfw3.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace tb {

struct GlfwWindow::Impl {
  GLFWwindow* window = nullptr;
  double last_time = 0;
  double wheel = 0;
  std::vector<unsigned int> chars;
  bool keys[kKeyCount] = {};
};

namespace {
GlfwWindow::Impl* From(GLFWwindow* w) { return static_cast<GlfwWindow::Impl*>(glfwGetWindowUserPointer(w)); }
}  // namespace

bool DisplayAvailable() {
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  if ((!x || !*x) && (!wl || !*wl)) return false;
  if (!glfwInit()) return false;
  return true;
}

GlfwWindow::GlfwWindow(int width, int height, const std::string& title) : impl_(std::make_unique<Impl>()) {
  if (!glfwInit()) throw std::runtime_error("cannot initialise GLFW (no display?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  impl_->window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!impl_->window) {
    glfwWindowHint(GLFW_SAMPLES, 0);
    impl_->window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  }
  if (!impl_->window) throw std::runtime_error("cannot create a GL 3.3 core window");
  glfwMakeContextCurrent(impl_->window);
  // 4x MSAA multiplies the fragment work of a software rasteriser; on
  // llvmpipe/softpipe recreate the window without it (TEACHBENCH_MSAA=1 keeps it)
  using GetString = const unsigned char* (*)(unsigned int);
  auto get_string = reinterpret_cast<GetString>(glfwGetProcAddress("glGetString"));
  const char* renderer = get_string ? reinterpret_cast<const char*>(get_string(0x1F01 /* GL_RENDERER */)) : nullptr;
  const char* keep = std::getenv("TEACHBENCH_MSAA");
  if (renderer && (std::strstr(renderer, "llvmpipe") || std::strstr(renderer, "softpipe")) && !(keep && *keep == '1')) {
    glfwDestroyWindow(impl_->window);
    glfwWindowHint(GLFW_SAMPLES, 0);
    impl_->window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!impl_->window) throw std::runtime_error("cannot create a GL 3.3 core window");
    glfwMakeContextCurrent(impl_->window);
  }
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(impl_->window, impl_.get());
  glfwSetScrollCallback(impl_->window, [](GLFWwindow* w, double, double dy) { From(w)->wheel += dy; });
  glfwSetCharCallback(impl_->window, [](GLFWwindow* w, unsigned int c) { From(w)->chars.push_back(c); });
  glfwSetKeyCallback(impl_->window, [](GLFWwindow* w, int key, int, int action, int) {
    if (key >= 0 && key < kKeyCount) From(w)->keys[key] = action != GLFW_RELEASE;
  });
  impl_->last_time = glfwGetTime();
}

GlfwWindow::~GlfwWindow() {
  if (impl_->window) glfwDestroyWindow(impl_->window);
  glfwTerminate();
}

bool GlfwWindow::poll(InputFrame& f) {
  glfwPollEvents();
  double now = glfwGetTime();
  f.dt = std::max(1e-4, now - impl_->last_time);
  impl_->last_time = now;
  glfwGetWindowSize(impl_->window, &f.window_width, &f.window_height);
  glfwGetFramebufferSize(impl_->window, &f.framebuffer_width, &f.framebuffer_height);
  if (glfwGetWindowAttrib(impl_->window, GLFW_FOCUSED) || glfwGetWindowAttrib(impl_->window, GLFW_HOVERED)) {
    glfwGetCursorPos(impl_->window, &f.mouse_x, &f.mouse_y);
  } else {
    f.mouse_x = f.mouse_y = -1;
  }
  f.mouse_down[0] = glfwGetMouseButton(impl_->window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  f.mouse_down[1] = glfwGetMouseButton(impl_->window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  f.mouse_down[2] = glfwGetMouseButton(impl_->window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  f.wheel = impl_->wheel;
  impl_->wheel = 0;
  std::copy(std::begin(impl_->keys), std::end(impl_->keys), std::begin(f.keys_down));
  f.ctrl = impl_->keys[GLFW_KEY_LEFT_CONTROL] || impl_->keys[GLFW_KEY_RIGHT_CONTROL];
  f.shift = impl_->keys[GLFW_KEY_LEFT_SHIFT] || impl_->keys[GLFW_KEY_RIGHT_SHIFT];
  f.alt = impl_->keys[GLFW_KEY_LEFT_ALT] || impl_->keys[GLFW_KEY_RIGHT_ALT];
  f.chars.swap(impl_->chars);
  impl_->chars.clear();
  f.close_requested = glfwWindowShouldClose(impl_->window);
  return !f.close_requested;
}

void GlfwWindow::swap() { glfwSwapBuffers(impl_->window); }

void GlfwWindow::setTitle(const std::string& title) { glfwSetWindowTitle(impl_->window, title.c_str()); }

}  // namespace tb
