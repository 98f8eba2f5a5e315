#include "app/cli.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "app/gui_main.h"
#include "engine/core/error.h"
#include "engine/core/version.h"
#include "engine/scene/scene.h"
#include "ui/glfw_window.h"
#include "ui/headless.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
const char* kDefaultScene = "bed_bathing";

void CheckSize(int w, int h) {
  if (w < 16 || w > 8192) ThrowUserError("--width", "", std::to_string(w) + " is out of range; use 16..8192 pixels");
  if (h < 16 || h > 8192) ThrowUserError("--height", "", std::to_string(h) + " is out of range; use 16..8192 pixels");
}

std::string CheckedScenePath(const std::string& scene) {
  std::string p = ResolveScenePath(scene);
  if (!fs::exists(p))
    ThrowUserError(p, "", "scene file not found (give a path or a bundled scene name: see " + AssetsDir() + "/scenes)");
  return p;
}

void EnsureParent(const std::string& out) {
  fs::path parent = fs::path(out).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
}

int RunHeadless(const std::string& scene, const std::string& out, int w, int h, int frames) {
  CheckSize(w, h);
  Workbench::Options opt;
  opt.scene_path = CheckedScenePath(scene);
  HeadlessWorkbench hw(w, h, opt);
  for (const Message& m : hw.workbench().messages())
    if (m.level == Message::kError) ThrowUserError(opt.scene_path, "", m.text);
  for (int i = 0; i < std::max(1, frames); ++i) hw.moveMouse(-1, -1);
  EnsureParent(out);
  WritePng(out, hw.capture());
  std::printf("%s\n", fs::absolute(out).string().c_str());
  return 0;
}

}  // namespace

int RunCli(int argc, char** argv) {
  CLI::App app{"teachbench: teach robots motions by hand, edit them and replay adapted ones (ODE simulation)"};
  app.set_version_flag("--version", std::string("teachbench ") + ProgramVersion());
  app.require_subcommand(0, 1);

  bool headless = false;
  std::string scene = kDefaultScene, out = "out/teachbench_headless.png";
  int width = 1280, height = 720, frames = 3;
  app.add_flag("--headless", headless, "Run without a window: render the GUI offscreen (EGL) to a PNG");
  app.add_option("--scene", scene, "Scene file or bundled scene name")->capture_default_str();
  app.add_option("--out", out, "PNG written in headless mode")->capture_default_str();
  app.add_option("--width", width, "Width in pixels")->capture_default_str();
  app.add_option("--height", height, "Height in pixels")->capture_default_str();
  app.add_option("--frames", frames, "Frames to run headless before the capture")->capture_default_str();

  auto* render = app.add_subcommand("render", "Render a scene's 3D view to a PNG (headless, EGL)");
  std::string r_scene, r_out, r_camera = "scene";
  int r_w = 1280, r_h = 720;
  render->add_option("SCENE", r_scene, "Scene file or bundled scene name")->required();
  render->add_option("--out", r_out, "Output PNG")->required();
  render->add_option("--width", r_w, "Width in pixels")->capture_default_str();
  render->add_option("--height", r_h, "Height in pixels")->capture_default_str();
  render->add_option("--camera", r_camera,
                     "Preset (scene, iso, front, side, top) or yaw_deg,pitch_deg,distance[,tx,ty,tz]")
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (render->parsed()) {
    CheckSize(r_w, r_h);
    std::string path = CheckedScenePath(r_scene);
    Image img = RenderScene(path, r_w, r_h, r_camera);
    EnsureParent(r_out);
    WritePng(r_out, img);
    std::printf("%s\n", fs::absolute(r_out).string().c_str());
    return 0;
  }
  if (headless || !DisplayAvailable()) {
    if (!headless) std::fprintf(stderr, "teachbench: no display found; rendering headless instead\n");
    return RunHeadless(scene, out, width, height, frames);
  }
  return RunGui(CheckedScenePath(scene), width, height);
}

}  // namespace tb
