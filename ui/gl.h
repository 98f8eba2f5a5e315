// The one place that includes OpenGL. We link libOpenGL (glvnd), which
// exports every core entry point and dispatches to whichever context is
// current, so the same code runs under a GLFW/GLX window and an EGL surfaceless
// context without a loader.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
