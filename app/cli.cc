#include "app/cli.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli_util.h"
#include "app/command.h"
#include "app/gui_main.h"
#include "engine/core/error.h"
#include "engine/core/version.h"
#include "engine/scene/scene.h"
#include "engine/workflows/workflows.h"
#include "ui/glfw_window.h"
#include "ui/headless.h"
#include "ui/panels/panels.h"
#include "engine/core/atomic_file.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
const char* kDefaultScene = "bed_bathing";

}  // namespace

void CheckSize(int w, int h) {
  if (w < 16 || w > 8192) ThrowUserError("--width", "", std::to_string(w) + " is out of range; use 16..8192 pixels");
  if (h < 16 || h > 8192) ThrowUserError("--height", "", std::to_string(h) + " is out of range; use 16..8192 pixels");
}

Stepper ParseStepperOption(const std::string& text) {
  try {
    return ParseStepper(text);
  } catch (const std::invalid_argument& e) {
    ThrowUserError("--stepper", "", e.what());
  }
}

void SayStepperNote(const std::string& note) {
  if (!note.empty()) std::fprintf(stderr, "teachbench: note: %s\n", note.c_str());
}

void WarnUnconverged(unsigned long long unconverged, unsigned long long solves, double worst_residual) {
  if (unconverged > 0)
    std::fprintf(stderr,
                 "teachbench: warning: %llu of %llu contact solves ended above the solver's tolerance (worst residual "
                 "%.3g); their forces were applied as they were\n",
                 unconverged, solves, worst_residual);
}

void EnsureParent(const std::string& out) {
  fs::path parent = fs::path(out).parent_path();
  if (parent.empty()) return;
  // A file where a folder should be: say which, as a user error (exit 2).
  for (fs::path p = parent; !p.empty(); p = p.parent_path()) {
    std::error_code ec;
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec))
        ThrowUserError(out, "", "'" + p.string() + "' is a file, not a folder; choose another output path");
      break;
    }
    if (p == p.parent_path()) break;
  }
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) ThrowUserError(out, "", "cannot create the folder '" + parent.string() + "': " + ec.message());
}

namespace {

int RunHeadless(const std::string& scene, const std::string& out, int w, int h, int frames) {
  CheckSize(w, h);
  Workbench::Options opt;
  opt.scene_path = CheckedScenePath(scene);
  HeadlessWorkbench hw(w, h, opt);
  AddWorkflowPanels(hw.workbench());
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
  RegisterWorkflows();  // their replay-script drivers, before any script is read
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

  CommandRegistry reg;
  RegisterRenderCommand(app, reg);
  RegisterDmpCommands(app, reg);
  RegisterExportCommand(app, reg);
  RegisterReplayCommand(app, reg);
  RegisterSimCommands(app, reg);
  RegisterSkeletonCommands(app, reg);
  RegisterTeachMeCommands(app, reg);
  RegisterAmiCommands(app, reg);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  for (auto& [sub, run] : reg.commands)
    if (sub->parsed()) return run();
  if (headless || !DisplayAvailable()) {
    if (!headless) std::fprintf(stderr, "teachbench: no display found; rendering headless instead\n");
    return RunHeadless(scene, out, width, height, frames);
  }
  // the window opens at its last size unless the size was given
  const bool sized = app.get_option("--width")->count() > 0 || app.get_option("--height")->count() > 0;
  return RunGui(CheckedScenePath(scene), sized ? width : 0, sized ? height : 0);
}

}  // namespace tb
