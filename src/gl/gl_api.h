// The EGL and OpenGL (core profile) headers, with prototypes: GLVND's libOpenGL exports every
// entry point, and dispatches it to the driver of the current context (GL or GLES alike).
#pragma once
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>
