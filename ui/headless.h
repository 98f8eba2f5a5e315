// Headless mode: the same renderer and workbench as the GUI, drawn into an
// offscreen framebuffer of an EGL surfaceless context and read back.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/scene/camera.h"
#include "ui/egl_context.h"
#include "ui/image.h"
#include "ui/input.h"
#include "ui/renderer.h"
#include "ui/workbench.h"

namespace tb {

// Parses a --camera value: a preset ("iso", "front", "side", "top", "scene")
// or "yaw_deg,pitch_deg,distance[,tx,ty,tz]". Throws UserError on bad input.
// Returns false for "scene" (keep the scene's own camera).
bool ParseCameraOption(const std::string& text, CameraDesc* camera);

// A calibrated skeleton frame to show beside the scene's workflow robot
// (TeachMe: the person the NAO imitates).
struct SkeletonShow {
  std::string path;  // NTU .skeleton file
  int frame = -1;    // 0-based frame index in the file (a kept frame); -1: the first kept
};

// Renders the 3D view of a scene alone (no UI), with `skeleton` beside the
// scene's workflow robot when given. Throws UserError for a bad scene or clip.
Image RenderScene(const std::string& scene_path, int width, int height, const std::string& camera_option,
                  const SkeletonShow* skeleton = nullptr);
// What RenderScene draws, for a simulation in any state: its 3D view seen by
// `camera_option` (as above), drawn with `renderer` into `target` (both made
// in the GL context current on this thread) and read back. The Python API's
// Simulation.render keeps one renderer and target per simulation.
Image RenderSimulation(const Simulation& sim, Renderer& renderer, OffscreenTarget& target,
                       const std::string& camera_option, const SkeletonShow* skeleton = nullptr);

// Runs the full GUI shell headless: one offscreen target, synthetic input per frame.
class HeadlessWorkbench {
 public:
  HeadlessWorkbench(int width, int height, const Workbench::Options& options);
  ~HeadlessWorkbench();
  // Draws one frame with `input` (its sizes are overwritten with ours).
  bool frame(InputFrame input);
  // Helpers for scripted input: move, press and release over several frames.
  void moveMouse(double x, double y, bool left = false, bool right = false);
  void click(double x, double y);
  void drag(double x0, double y0, double x1, double y1, int steps, int button = 0);
  Image capture();
  Workbench& workbench() { return *workbench_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  std::unique_ptr<EglContext> egl_;
  std::unique_ptr<OffscreenTarget> target_;
  std::unique_ptr<Workbench> workbench_;
  InputFrame last_;
};

}  // namespace tb
