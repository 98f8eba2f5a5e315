// Records the 3D view of a running simulation: each frame is rendered
// offscreen (EGL, the GUI's renderer), written as DIR/frames/000000.png and,
// when the ffmpeg program exists, streamed as raw RGBA on a pipe to
// `ffmpeg -f rawvideo ... DIR/video.mp4`. Frames are never kept in memory.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "engine/scene/camera.h"
#include "engine/scene/simulation.h"

namespace tb {

struct VideoWriterOptions {
  int width = 640, height = 360;       // px (even, for yuv420p)
  double fps = 30.0;                   // frames per second of the video
  bool png_frames = true;              // DIR/frames/%06d.png
  bool video = true;                   // DIR/video.mp4 when ffmpeg exists
  std::string ffmpeg = "/usr/bin/ffmpeg";
  std::string camera = "scene";        // see ParseCameraOption
  // Offscreen rendering needs its own EGL context; a GUI that already has a
  // current GL context sets this false and renders into that one.
  bool own_context = true;
};

class VideoWriter {
 public:
  // Creates DIR (and DIR/frames), starts ffmpeg. Throws UserError when the
  // folder cannot be written, std::runtime_error when no GL context can be made.
  VideoWriter(const std::string& dir, const VideoWriterOptions& options);
  ~VideoWriter();  // close()
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Renders the simulation's current state as the next frame, seen by
  // `camera` (null: the options' camera). Leaves the caller's framebuffer
  // binding and viewport as they were (the GUI records inside its frame).
  void addFrame(const Simulation& sim, const OrbitCamera* camera = nullptr);
  // Waits for ffmpeg; returns false when it failed (the PNG frames stay).
  bool close();
  int frames() const { return frames_; }
  bool encoding() const { return pipe_ != nullptr; }
  std::string videoPath() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string dir_;
  VideoWriterOptions options_;
  FILE* pipe_ = nullptr;
  int frames_ = 0;
  bool closed_ = false, ok_ = true;
};

}  // namespace tb
