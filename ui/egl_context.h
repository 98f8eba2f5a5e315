// A headless OpenGL 3.3 core context on EGL with no surface (Mesa llvmpipe
// works), for tests, CI and batch rendering. Rendering goes into an
// OffscreenTarget. EGL types stay in egl_context.cc.
#pragma once

#include <memory>
#include <string>

namespace tb {

class EglContext {
 public:
  // Throws std::runtime_error with a readable reason when no context can be made.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  void makeCurrent();
  std::string rendererName() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
