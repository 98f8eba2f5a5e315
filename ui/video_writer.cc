#include "ui/video_writer.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>

#include "engine/core/error.h"
#include "ui/egl_context.h"
#include "ui/gl.h"
#include "ui/headless.h"
#include "ui/image.h"
#include "ui/renderer.h"

namespace tb {

namespace fs = std::filesystem;

struct VideoWriter::Impl {
  std::unique_ptr<EglContext> egl;
  std::unique_ptr<OffscreenTarget> target;
  std::unique_ptr<Renderer> renderer;
  DrawList list;  // reused: no per-frame growth once sized
  Image image;
};

VideoWriter::VideoWriter(const std::string& dir, const VideoWriterOptions& options)
    : impl_(std::make_unique<Impl>()), dir_(dir), options_(options) {
  options_.width += options_.width % 2;
  options_.height += options_.height % 2;
  std::error_code ec;
  fs::create_directories(options_.png_frames ? fs::path(dir) / "frames" : fs::path(dir), ec);
  if (ec) ThrowUserError(dir, "", "cannot create the video folder: " + ec.message());
  if (options_.own_context) impl_->egl = std::make_unique<EglContext>();
  impl_->target = std::make_unique<OffscreenTarget>(options_.width, options_.height);
  impl_->renderer = std::make_unique<Renderer>();
  if (options_.video && ::access(options_.ffmpeg.c_str(), X_OK) == 0) {
    char cmd[2048];
    std::snprintf(cmd, sizeof cmd,
                  "'%s' -loglevel error -y -f rawvideo -pix_fmt rgba -s %dx%d -r %g -i - -pix_fmt yuv420p '%s'",
                  options_.ffmpeg.c_str(), options_.width, options_.height, options_.fps, videoPath().c_str());
    std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg must not kill us; fwrite reports it
    pipe_ = ::popen(cmd, "w");
  }
}

VideoWriter::~VideoWriter() { close(); }

std::string VideoWriter::videoPath() const { return (fs::path(dir_) / "video.mp4").string(); }

void VideoWriter::addFrame(const Simulation& sim, const OrbitCamera* camera) {
  if (closed_) return;
  if (impl_->egl) impl_->egl->makeCurrent();
  GLint previous_fbo = 0, previous_viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous_fbo);
  glGetIntegerv(GL_VIEWPORT, previous_viewport);
  const SceneRuntime& scene = sim.scene();
  CameraDesc cam = scene.desc().camera;
  ParseCameraOption(options_.camera, &cam);
  if (camera) cam = camera->desc();
  impl_->list.clear();
  sim.appendDrawList(impl_->list, false);
  RenderSettings settings;
  settings.light_direction = scene.desc().light_direction;
  settings.ground_grid = scene.desc().ground;
  scene.bounds(impl_->list, &settings.scene_center, &settings.scene_radius);
  impl_->target->bind();
  impl_->renderer->render(impl_->list, scene.meshes(), OrbitCamera(cam), settings, 0, 0, options_.width,
                          options_.height);
  impl_->image.width = options_.width;
  impl_->image.height = options_.height;
  impl_->image.rgba = impl_->target->readPixels();
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous_fbo));
  glViewport(previous_viewport[0], previous_viewport[1], previous_viewport[2], previous_viewport[3]);
  if (options_.png_frames) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", frames_);
    WritePng((fs::path(dir_) / "frames" / name).string(), impl_->image);
  }
  if (pipe_) {
    const size_t n = impl_->image.rgba.size();
    if (std::fwrite(impl_->image.rgba.data(), 1, n, pipe_) != n) {
      ::pclose(pipe_);
      pipe_ = nullptr;
      ok_ = false;
    }
  }
  ++frames_;
}

bool VideoWriter::close() {
  if (closed_) return ok_;
  closed_ = true;
  if (pipe_) {
    int status = ::pclose(pipe_);
    pipe_ = nullptr;
    if (status != 0) ok_ = false;
  }
  return ok_;
}

}  // namespace tb
