// A headless OpenGL context through EGL, and a framebuffer object to render into.
// The display is chosen in this order: EGL_PLATFORM_SURFACELESS_MESA (Mesa: llvmpipe, or the
// Mesa hardware driver of a render node), then EGL_EXT_platform_device (a vendor driver such as
// NVIDIA's), then the default display. When the surfaceless display is a software renderer and
// an EGL device with a hardware driver exists, that device is used instead.
#pragma once
#include <glint/image.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace glint::gl {

enum class Api {
  GlCore33,  // OpenGL 3.3 core profile (the gl backend)
  GlCompat,  // OpenGL compatibility profile: legacy glLight/glMaterial (the Mesa reference renderer)
  Gles3,     // OpenGL ES 3.0 (GLSL ES 3.00)
  Gles2,     // OpenGL ES 2.0 (GLSL ES 1.00)
};

enum class DisplayChoice {
  Best,             // the order above: the vendor driver where one exists
  MesaSurfaceless,  // Mesa's surfaceless platform only (llvmpipe without a GPU): the reference
};

// Throws glint::Error (ErrorKind::Io) naming every display it tried when none can be opened, or
// the EGL error when the context cannot be created. Current on the creating thread after
// construction; makeCurrent() before use when other contexts share the thread. Displays are
// opened once per process and never terminated (contexts of both choices may share one).
class EglContext {
public:
  explicit EglContext(Api api = Api::GlCore33, DisplayChoice choice = DisplayChoice::Best);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void makeCurrent() const;
  std::string renderer() const;  // GL_RENDERER
  std::string version() const;   // GL_VERSION
  const std::string& platform() const;  // "surfaceless", "device", "default"
  bool hasExtension(const char* name) const;  // a GL extension of the current context

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// An RGBA8 + DEPTH_COMPONENT24 framebuffer object in the current context.
class Framebuffer {
public:
  Framebuffer(int width, int height);  // throws glint::Error (Io) over GL_MAX_RENDERBUFFER_SIZE
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  void bind() const;
  unsigned id() const { return fbo_; }
  // glReadPixels of the colour buffer into `out` (resized), rows flipped to top-row-first.
  void read(Image& out) const;
  int width() const { return width_; }
  int height() const { return height_; }

private:
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_, height_;
  mutable std::vector<std::uint8_t> bottomUp_;
};

// Throws glint::Error (Io) "gl: MESSAGE": the one way the gl backend reports a GL or EGL failure.
[[noreturn]] void fail(const std::string& message);

// Throws glint::Error (Io) "gl: WHAT: GL error 0x0502" when glGetError reports one.
void checkGlError(const char* what);

}  // namespace glint::gl
