// The OpenGL 3.3 core renderer: lit meshes with a shadowing directional light,
// a ground grid, per-object colour and debug lines. It draws a DrawList from
// the engine into whatever framebuffer is bound (a window or an offscreen FBO).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/scene/camera.h"
#include "engine/scene/draw_list.h"

namespace tb {

struct RenderSettings {
  Eigen::Vector3d light_direction = Eigen::Vector3d(-0.4, -0.3, -1.0);
  bool shadows = true;
  bool ground_grid = true;
  Eigen::Vector3f clear_top{0.22f, 0.25f, 0.30f};     // background gradient
  Eigen::Vector3f clear_bottom{0.10f, 0.11f, 0.13f};
  // shadow volume: a sphere around the scene that the light's frustum covers
  Eigen::Vector3d scene_center = Eigen::Vector3d(0, 0, 0.5);
  double scene_radius = 2.5;
};

class Renderer {
 public:
  Renderer();   // needs a current GL 3.3 core context
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws into the bound framebuffer, in the viewport (x, y from bottom-left, w, h) in pixels.
  void render(const DrawList& list, const MeshLibrary& meshes, const OrbitCamera& camera,
              const RenderSettings& settings, int x, int y, int w, int h);

  // Shadow-map work so far: passes over the still casters (redrawn when one
  // of them or the light moves) and updates of the map (the still casters'
  // depth copied, the moving ones drawn on top; none while nothing moves).
  struct ShadowStats {
    int still_passes = 0, map_updates = 0;
  };
  ShadowStats shadowStats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// An offscreen colour+depth framebuffer (for headless mode and screenshots).
class OffscreenTarget {
 public:
  OffscreenTarget(int width, int height);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;
  void bind();
  int width() const { return width_; }
  int height() const { return height_; }
  // Reads the pixels back as RGBA8, top row first.
  std::vector<uint8_t> readPixels() const;

 private:
  int width_, height_;
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
};

// Reads the bound framebuffer's (x, y, w, h) region as RGBA8, top row first.
std::vector<uint8_t> ReadFramebuffer(int x, int y, int w, int h);

}  // namespace tb
