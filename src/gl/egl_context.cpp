#include "gl/egl_context.h"

#include "gl/gl_api.h"

#include <glint/error.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace glint::gl {

namespace {

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "EGL error 0x%x", unsigned(e));
      return buf;
    }
  }
}

bool inList(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// The process's EGL display, chosen and initialized once. It is never terminated: other code in
// the process (the Mesa reference renderer of the tests) may share the same display, and
// eglTerminate would pull it from under them.
struct Display {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;
  std::string error;  // why none could be opened
};

bool initialize(EGLDisplay d) {
  EGLint major = 0, minor = 0;
  return d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor);
}

// Mesa's surfaceless display, initialized; EGL_NO_DISPLAY with the reason in `why` otherwise.
EGLDisplay surfacelessDisplay(std::string& why) {
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);  // null without client extensions
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getPlatformDisplay || !inList(clientExt, "EGL_EXT_platform_base") ||
      !inList(clientExt, "EGL_MESA_platform_surfaceless")) {
    why = "EGL_MESA_platform_surfaceless not supported";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (initialize(d)) return d;
  why = eglErrorName(eglGetError());
  return EGL_NO_DISPLAY;
}

Display openDisplay() {
  Display out;
  std::string tried;
  auto note = [&](const std::string& what) { tried += (tried.empty() ? "" : "; ") + what; };
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);  // null without client extensions
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  const bool platforms = getPlatformDisplay && inList(clientExt, "EGL_EXT_platform_base");

  // EGL devices, hardware ones first (Mesa marks its software device EGL_MESA_device_software).
  std::vector<EGLDeviceEXT> hardware, software;
  if (platforms && inList(clientExt, "EGL_EXT_platform_device") && inList(clientExt, "EGL_EXT_device_enumeration")) {
    auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto queryDeviceString =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    EGLint count = 0;
    if (queryDevices && queryDevices(0, nullptr, &count) && count > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count), nullptr);
      queryDevices(count, devices.data(), &count);
      devices.resize(std::size_t(count));
      for (EGLDeviceEXT dev : devices) {
        const char* ext = queryDeviceString ? queryDeviceString(dev, EGL_EXTENSIONS) : nullptr;
        (inList(ext, "EGL_MESA_device_software") ? software : hardware).push_back(dev);
      }
    }
  }
  auto tryDevice = [&](EGLDeviceEXT dev) {
    EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, dev, nullptr);
    if (initialize(d)) return d;
    note("device: " + eglErrorName(eglGetError()));
    return EGLDisplay(EGL_NO_DISPLAY);
  };

  // 1. Mesa's surfaceless platform.
  std::string why;
  if (EGLDisplay d = surfacelessDisplay(why); d != EGL_NO_DISPLAY) {
    // A software driver while a hardware EGL device exists (e.g. NVIDIA's, which Mesa cannot
    // drive): prefer the device, unless software rendering was asked for.
    bool isSoftware = false;
    if (inList(eglQueryString(d, EGL_EXTENSIONS), "EGL_MESA_query_driver")) {
      using GetDriverName = const char* (*)(EGLDisplay);
      auto name = reinterpret_cast<GetDriverName>(eglGetProcAddress("eglGetDisplayDriverName"));
      const char* driver = name ? name(d) : nullptr;
      isSoftware = driver && (std::strcmp(driver, "swrast") == 0 || std::strcmp(driver, "kms_swrast") == 0);
    }
    const char* forceSoftware = std::getenv("LIBGL_ALWAYS_SOFTWARE");
    if (isSoftware && !hardware.empty() && !(forceSoftware && *forceSoftware && std::strcmp(forceSoftware, "0") != 0)) {
      for (EGLDeviceEXT dev : hardware)
        if (EGLDisplay hd = tryDevice(dev); hd != EGL_NO_DISPLAY) return {hd, "device", ""};
    }
    return {d, "surfaceless", ""};
  }
  note("surfaceless: " + why);
  // 2. EGL devices.
  if (hardware.empty() && software.empty()) note("device: no EGL_EXT_platform_device devices");
  for (auto* list : {&hardware, &software})
    for (EGLDeviceEXT dev : *list)
      if (EGLDisplay d = tryDevice(dev); d != EGL_NO_DISPLAY) return {d, "device", ""};
  // 3. The default display.
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (initialize(d)) return {d, "default", ""};
  note("default: " + eglErrorName(eglGetError()));
  out.error = "no EGL display could be opened (" + tried + "); on Debian install libegl1 libegl-mesa0 libgl1-mesa-dri";
  return out;
}

// Mesa's surfaceless platform alone, whatever else the machine has.
Display openSurfaceless() {
  std::string why;
  if (EGLDisplay d = surfacelessDisplay(why); d != EGL_NO_DISPLAY) return {d, "surfaceless", ""};
  return {EGL_NO_DISPLAY, "", "the EGL surfaceless display could not be opened (" + why +
                                  "); on Debian install libegl-mesa0 libgl1-mesa-dri"};
}

const Display& sharedDisplay(DisplayChoice choice) {
  static std::once_flag bestOnce, surfacelessOnce;
  static Display best, surfaceless;
  Display* display = nullptr;
  if (choice == DisplayChoice::Best) {
    std::call_once(bestOnce, [] { best = openDisplay(); });
    display = &best;
  } else {
    std::call_once(surfacelessOnce, [] { surfaceless = openSurfaceless(); });
    display = &surfaceless;
  }
  if (display->display == EGL_NO_DISPLAY) fail(display->error);
  return *display;
}

EGLenum eglApi(Api api) { return api == Api::GlCore33 || api == Api::GlCompat ? EGL_OPENGL_API : EGL_OPENGL_ES_API; }

const char* apiName(Api api) {
  switch (api) {
    case Api::GlCore33: return "OpenGL 3.3 core";
    case Api::GlCompat: return "OpenGL compatibility profile";
    case Api::Gles3: return "OpenGL ES 3.0";
    case Api::Gles2: return "OpenGL ES 2.0";
  }
  return "";
}

}  // namespace

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  Api api = Api::GlCore33;
  std::string platform;
};

EglContext::EglContext(Api api, DisplayChoice choice) : impl_(std::make_unique<Impl>()) {
  const Display& d = sharedDisplay(choice);
  Impl& s = *impl_;
  s.display = d.display;
  s.platform = d.platform;
  s.api = api;
  if (!inList(eglQueryString(s.display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
    fail("the EGL display (" + s.platform + ") lacks EGL_KHR_surfaceless_context");
  if (!eglBindAPI(eglApi(api))) fail(std::string("eglBindAPI for ") + apiName(api) + " failed (" + eglErrorName(eglGetError()) + ")");
  const EGLint renderable = api == Api::GlCore33 || api == Api::GlCompat ? EGL_OPENGL_BIT
                            : api == Api::Gles3                          ? EGL_OPENGL_ES3_BIT
                                                                         : EGL_OPENGL_ES2_BIT;
  EGLConfig config = nullptr;
  EGLint count = 0;
  // Rendering goes to a framebuffer object; a pbuffer-capable config is only asked for first
  // because some drivers list nothing else.
  for (EGLint surfaceType : {EGLint(EGL_PBUFFER_BIT), EGLint(EGL_DONT_CARE)}) {
    const EGLint attribs[] = {EGL_SURFACE_TYPE, surfaceType, EGL_RENDERABLE_TYPE, renderable, EGL_RED_SIZE, 8,
                              EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_NONE};
    if (eglChooseConfig(s.display, attribs, &config, 1, &count) && count > 0) break;
  }
  if (count == 0) fail(std::string("no EGL config for ") + apiName(api) + " with 8-bit RGBA (" + s.platform + " display)");
  std::vector<EGLint> attribs;
  if (api == Api::GlCore33)
    attribs = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  else if (api == Api::GlCompat)  // legacy glLight, glMaterial and feedback: only here
    attribs = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
  else
    attribs = {EGL_CONTEXT_MAJOR_VERSION, api == Api::Gles3 ? 3 : 2, EGL_NONE};
  s.context = eglCreateContext(s.display, config, EGL_NO_CONTEXT, attribs.data());
  if (s.context == EGL_NO_CONTEXT)
    fail(std::string("eglCreateContext for ") + apiName(api) + " failed (" + eglErrorName(eglGetError()) + ", " +
         s.platform + " display)");
  makeCurrent();
}

EglContext::~EglContext() {
  Impl& s = *impl_;
  if (s.context == EGL_NO_CONTEXT) return;
  if (eglGetCurrentContext() == s.context) {
    eglBindAPI(eglApi(s.api));
    eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(s.display, s.context);
}

void EglContext::makeCurrent() const {
  const Impl& s = *impl_;
  if (eglGetCurrentContext() == s.context) return;
  eglBindAPI(eglApi(s.api));
  if (!eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context))
    fail("eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")");
}

static std::string glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

std::string EglContext::renderer() const {
  makeCurrent();
  return glString(GL_RENDERER);
}

std::string EglContext::version() const {
  makeCurrent();
  return glString(GL_VERSION);
}

const std::string& EglContext::platform() const { return impl_->platform; }

bool EglContext::hasExtension(const char* name) const {
  makeCurrent();
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const GLubyte* e = glGetStringi(GL_EXTENSIONS, GLuint(i));
    if (e && std::strcmp(reinterpret_cast<const char*>(e), name) == 0) return true;
  }
  return false;
}

void fail(const std::string& message) { throw Error("", "", "gl: " + message, ErrorKind::Io); }

void checkGlError(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "GL error 0x%04x", unsigned(e));
  fail(std::string(what) + ": " + buf);
}

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  if (width <= 0 || height <= 0 || width > maxSize || height > maxSize)
    fail("image size " + std::to_string(width) + "x" + std::to_string(height) + " is outside this GL's 1.." +
         std::to_string(maxSize) + " (GL_MAX_RENDERBUFFER_SIZE)");
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  checkGlError("framebuffer allocation");
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    fail("framebuffer RGBA8 + DEPTH_COMPONENT24 is incomplete");
}

Framebuffer::~Framebuffer() {
  glDeleteFramebuffers(1, &fbo_);
  glDeleteRenderbuffers(1, &color_);
  glDeleteRenderbuffers(1, &depth_);
}

void Framebuffer::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

void Framebuffer::read(Image& out) const {
  if (out.width != width_ || out.height != height_ || out.rgba.size() != std::size_t(width_) * std::size_t(height_) * 4)
    out = Image(width_, height_);
  const std::size_t row = std::size_t(width_) * 4;
  bottomUp_.resize(row * std::size_t(height_));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp_.data());
  checkGlError("glReadPixels");
  // GL returns the bottom row first; glint::Image holds the top row first.
  for (int y = 0; y < height_; ++y)
    std::memcpy(out.pixel(0, y), &bottomUp_[std::size_t(height_ - 1 - y) * row], row);
}

}  // namespace glint::gl
