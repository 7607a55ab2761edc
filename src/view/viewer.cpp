#include "view/viewer.h"

#include <glint/error.h>
#include <glint/io.h>

#include "gl/egl_context.h"
#include "gl/gl_api.h"
#include "gl/gl_program.h"
#include "gl/scene_draw.h"
#include "view/view_state.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstdio>
#include <exception>
#include <memory>
#include <system_error>

namespace glint::view {

namespace {

std::string lastGlfwError = "unknown GLFW error";

void glfwError(int code, const char* description) {
  lastGlfwError = description ? description : ("GLFW error " + std::to_string(code));
}

[[noreturn]] void fail(const std::string& message) { throw Error("", "", "view: " + message, ErrorKind::Io); }

void say(const std::string& line) {
  std::fprintf(stdout, "glint view: %s\n", line.c_str());
  std::fflush(stdout);
}

// The file's identity for change detection: modification time and size (missing: unchanged, as
// while an editor replaces it).
struct FileStamp {
  std::filesystem::file_time_type time{};
  std::uintmax_t size = 0;
  bool operator==(const FileStamp&) const = default;
};

bool stamp(const std::filesystem::path& path, FileStamp& out) {
  std::error_code ec;
  const auto time = std::filesystem::last_write_time(path, ec);
  if (ec) return false;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return false;
  out = {time, size};
  return true;
}

// The help overlay: stb_easy_font's quads in window pixels over a dark backdrop.
class Overlay {
public:
  Overlay() {
    const char* vs =
        "#version 330 core\n"
        "layout(location = 0) in vec2 position;  // window pixels, y down\n"
        "layout(location = 1) in vec4 color;\n"
        "uniform vec2 viewport;\n"
        "out vec4 vColor;\n"
        "void main() {\n"
        "  gl_Position = vec4(position.x / viewport.x * 2.0 - 1.0, 1.0 - position.y / viewport.y * 2.0, 0.0, 1.0);\n"
        "  vColor = color;\n"
        "}\n";
    const char* fs =
        "#version 330 core\n"
        "in vec4 vColor;\n"
        "out vec4 fragColor;\n"
        "void main() { fragColor = vColor; }\n";
    program_ = gl::linkProgram("help overlay", vs, fs);
    viewport_ = glGetUniformLocation(program_, "viewport");
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glGenBuffers(1, &ebo_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
    glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, rgba)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
    glBindVertexArray(0);
    gl::checkGlError("help overlay set-up");
  }
  ~Overlay() {
    glDeleteProgram(program_);
    glDeleteBuffers(1, &vbo_);
    glDeleteBuffers(1, &ebo_);
    glDeleteVertexArrays(1, &vao_);
  }
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  // Draws `text` at the top left of a width x height framebuffer, `scale` pixels per font unit.
  void draw(const std::string& text, int width, int height, float scale) {
    std::string copy = text;
    std::vector<char> quads(copy.size() * 300 + 1024);
    unsigned char white[4] = {255, 255, 255, 255};
    const int count = stb_easy_font_print(0.0f, 0.0f, copy.data(), white, quads.data(), int(quads.size()));
    const float margin = 8.0f, pad = 6.0f;
    std::vector<Vertex> v;
    std::vector<std::uint32_t> idx;
    auto quad = [&](float x0, float y0, float x1, float y1, const std::uint8_t* c) {
      const auto base = std::uint32_t(v.size());
      v.push_back({x0, y0, {c[0], c[1], c[2], c[3]}});
      v.push_back({x1, y0, {c[0], c[1], c[2], c[3]}});
      v.push_back({x1, y1, {c[0], c[1], c[2], c[3]}});
      v.push_back({x0, y1, {c[0], c[1], c[2], c[3]}});
      for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) idx.push_back(base + k);
    };
    // Shrunk to fit a small window, down to the font's own size.
    const float fontW = float(stb_easy_font_width(copy.data())), fontH = float(stb_easy_font_height(copy.data()));
    const float fit = std::min((float(width) - 2 * (margin + pad)) / fontW, (float(height) - 2 * (margin + pad)) / fontH);
    scale = std::max(1.0f, std::min(scale, fit));
    const float textW = fontW * scale, textH = fontH * scale;
    const std::uint8_t backdrop[4] = {0, 0, 0, 190};
    quad(margin, margin, margin + textW + 2 * pad, margin + textH + 2 * pad, backdrop);
    // stb_easy_font: 4 vertices per quad, each x, y, z (float) and 4 colour bytes.
    struct FontVertex {
      float x, y, z;
      std::uint8_t c[4];
    };
    const auto* fv = reinterpret_cast<const FontVertex*>(quads.data());
    for (int q = 0; q < count; ++q) {
      const FontVertex* p = fv + 4 * q;
      quad(margin + pad + p[0].x * scale, margin + pad + p[0].y * scale, margin + pad + p[2].x * scale,
           margin + pad + p[2].y * scale, p[0].c);
    }
    glViewport(0, 0, width, height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(program_);
    glUniform2f(viewport_, float(width), float(height));
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(Vertex)), v.data(), GL_STREAM_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(std::uint32_t)), idx.data(), GL_STREAM_DRAW);
    glDrawElements(GL_TRIANGLES, GLsizei(idx.size()), GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_BLEND);
    gl::checkGlError("help overlay");
  }

private:
  struct Vertex {
    float x, y;
    std::uint8_t rgba[4];
  };
  GLuint program_ = 0, vao_ = 0, vbo_ = 0, ebo_ = 0;
  GLint viewport_ = -1;
};

class Viewer {
public:
  explicit Viewer(const ViewerOptions& options) : options_(options) {
    std::error_code ec;
    if (!std::filesystem::is_directory(options_.screenshotDir, ec))
      fail("the screenshot directory '" + options_.screenshotDir.string() + "' does not exist");
    file_ = load();

    glfw_ = std::make_unique<Glfw>();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 0);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
    glfwWindowHint(GLFW_DEPTH_BITS, 0);  // the scene has its own depth buffer in the FBO
    int width = file_.image.width, height = file_.image.height;
    if (const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor())) {
      // Larger than the screen: shown scaled down (the FBO and screenshots keep the image size).
      const double fit = std::min({1.0, 0.9 * mode->width / width, 0.9 * mode->height / height});
      width = std::max(1, int(width * fit));
      height = std::max(1, int(height * fit));
    }
    window_ = glfwCreateWindow(width, height, title().c_str(), nullptr, nullptr);
    if (!window_) fail("cannot open a window with OpenGL 3.3 core: " + lastGlfwError);
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
      self(w)->guard([&] { self(w)->onKey(key, action, mods); });
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
      self(w)->guard([&] { self(w)->onButton(button, action); });
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double x, double y) { self(w)->guard([&] { self(w)->onCursor(x, y); }); });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double y) { self(w)->guard([&] { self(w)->onScroll(y); }); });
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { self(w)->presented_ = false; });
    glfwSetWindowRefreshCallback(window_, [](GLFWwindow* w) { self(w)->presented_ = false; });

    framebuffer_ = std::make_unique<gl::Framebuffer>(file_.image.width, file_.image.height);
    draw_ = std::make_unique<gl::SceneDraw>(applyView(file_, state_));
    overlay_ = std::make_unique<Overlay>();
  }

  ~Viewer() {
    if (window_) {
      glfwMakeContextCurrent(window_);
      overlay_.reset();
      draw_.reset();
      framebuffer_.reset();
      glfwDestroyWindow(window_);
    }
  }
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  void run() {
    present();
    glFinish();
    say("ready");
    double last = glfwGetTime(), lastCheck = last;
    while (!glfwWindowShouldClose(window_)) {
      if (state_.animate)
        glfwPollEvents();
      else
        glfwWaitEventsTimeout(0.25);
      if (error_) std::rethrow_exception(error_);
      const double now = glfwGetTime();
      if (state_.animate) {
        state_.spinYaw = std::remainder(state_.spinYaw + kSpinRate * float(now - last), 360.0f);
        dirty_ = true;
      }
      last = now;
      if (now - lastCheck >= 0.25) {
        lastCheck = now;
        reloadIfChanged();
      }
      if (dirty_ || !presented_) present();
    }
  }

private:
  static Viewer* self(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

  // Exceptions must not unwind through GLFW's C frames: kept and rethrown by run().
  template <class F>
  void guard(F&& f) {
    if (error_) return;
    try {
      f();
    } catch (...) {
      error_ = std::current_exception();
      glfwSetWindowShouldClose(window_, GLFW_TRUE);
    }
  }

  std::string title() const {
    const std::string name = options_.scenePath.empty() ? "default scene" : options_.scenePath.filename().string();
    return "glint view - " + name + " - " + describe(state_, file_) + (reloadFailed_ ? " (reload failed)" : "");
  }

  // Brings the GL programs and uniforms up to the view state.
  void sync() {
    if (!dirty_) return;
    draw_->update(applyView(file_, state_));
    dirty_ = false;
    presented_ = false;
    glfwSetWindowTitle(window_, title().c_str());
  }

  void renderScene() {
    sync();
    framebuffer_->bind();
    draw_->draw(state_.wireframe);
  }

  void present() {
    renderScene();
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const int iw = framebuffer_->width(), ih = framebuffer_->height();
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (fw > 0 && fh > 0) {
      // The image fitted into the window, aspect kept; 1:1 when the sizes agree.
      const double s = std::min(double(fw) / iw, double(fh) / ih);
      const int w = std::max(1, int(std::lround(iw * s))), h = std::max(1, int(std::lround(ih * s)));
      const int x = (fw - w) / 2, y = (fh - h) / 2;
      glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_->id());
      glBlitFramebuffer(0, 0, iw, ih, x, y, x + w, y + h, GL_COLOR_BUFFER_BIT,
                        w == iw && h == ih ? GL_NEAREST : GL_LINEAR);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
      if (state_.help) {
        int ww = 0, wh = 0;
        glfwGetWindowSize(window_, &ww, &wh);
        const float dpi = ww > 0 ? float(fw) / float(ww) : 1.0f;
        std::string status = describe(state_, file_);
        for (std::size_t at; (at = status.find(", ")) != std::string::npos;) status.replace(at, 2, "\n");
        overlay_->draw(status + "\n\n" + helpText(), fw, fh, 1.5f * dpi);
      }
    }
    gl::checkGlError("present");
    glfwSwapBuffers(window_);
    presented_ = true;
  }

  void screenshot() {
    renderScene();
    glFinish();
    Image image;
    framebuffer_->read(image);
    std::filesystem::path path;
    for (int n = 1; n <= 99999; ++n) {
      char name[32];
      std::snprintf(name, sizeof name, "glint-view-%04d.png", n);
      std::error_code ec;
      if (!std::filesystem::exists(options_.screenshotDir / name, ec)) {
        path = options_.screenshotDir / name;
        break;
      }
    }
    if (path.empty()) {
      std::fprintf(stderr, "glint: error: view: no free screenshot name in '%s'\n", options_.screenshotDir.c_str());
      return;
    }
    try {
      writePng(path.string(), image);
      say("screenshot " + path.string());
    } catch (const Error& e) {
      std::fprintf(stderr, "glint: error: %s\n", e.what());
    }
  }

  // Loads the scene and notes the files to watch: the scene file and the model files it imported
  // (an OBJ's MTL files and a glTF's buffers are read through those and not watched). Files
  // already watched keep the stamps reloadIfChanged took before this read, so an edit made while
  // loading still triggers the next reload; only newly named model files are stamped after it.
  Scene load() {
    std::vector<std::pair<std::filesystem::path, FileStamp>> before = watched_;
    if (before.empty() && !options_.scenePath.empty()) {
      before.push_back({options_.scenePath, {}});
      stamp(options_.scenePath, before.back().second);
    }
    ImportReport report;
    Scene scene = options_.load(&report);
    auto stampOf = [&](const std::filesystem::path& path) {
      for (const auto& [p, st] : before)
        if (p == path) return st;
      FileStamp st;
      stamp(path, st);
      return st;
    };
    watched_.clear();
    if (!options_.scenePath.empty()) {
      watched_.push_back({options_.scenePath, stampOf(options_.scenePath)});
      for (const ImportReport::File& f : report.files) watched_.push_back({f.path, stampOf(f.path)});
    }
    return scene;
  }

  void reloadIfChanged() {
    bool changed = false;
    for (auto& [path, st] : watched_) {
      FileStamp now;
      if (stamp(path, now) && !(now == st)) {
        st = now;
        changed = true;
      }
    }
    if (!changed) return;
    try {
      Scene fresh = load();
      if (fresh.image.width != framebuffer_->width() || fresh.image.height != framebuffer_->height())
        framebuffer_ = std::make_unique<gl::Framebuffer>(fresh.image.width, fresh.image.height);
      file_ = std::move(fresh);
      reloadFailed_ = false;
      dirty_ = true;
      sync();
      say("reloaded " + options_.scenePath.string());
    } catch (const Error& e) {
      // Keep drawing the last good scene; the next change of the file tries again.
      reloadFailed_ = true;
      glfwSetWindowTitle(window_, title().c_str());
      std::fprintf(stderr, "glint: error: %s\n", e.what());
      std::fflush(stderr);
    }
  }

  void onKey(int key, int action, int mods) {
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    const bool repeatable = key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT || key == GLFW_KEY_UP || key == GLFW_KEY_DOWN;
    if (action == GLFW_REPEAT && !repeatable) return;
    if (mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER)) return;
    bool changed = true;
    switch (key) {
      case GLFW_KEY_1: case GLFW_KEY_2: case GLFW_KEY_3: case GLFW_KEY_4:
      case GLFW_KEY_5: case GLFW_KEY_6: case GLFW_KEY_7: case GLFW_KEY_8:
        toggleLight(state_, file_, key - GLFW_KEY_1);
        break;
      case GLFW_KEY_F: toggleFlat(state_, file_); break;
      case GLFW_KEY_P: togglePerFragment(state_, file_); break;
      case GLFW_KEY_B: toggleReflection(state_, file_); break;
      case GLFW_KEY_L: toggleLocalViewer(state_, file_); break;
      case GLFW_KEY_T: toggleTwoSide(state_, file_); break;
      case GLFW_KEY_W: state_.wireframe = !state_.wireframe; break;
      case GLFW_KEY_A: state_.animate = !state_.animate; break;
      case GLFW_KEY_LEFT: state_.spinYaw = std::remainder(state_.spinYaw - kSpinStep, 360.0f); break;
      case GLFW_KEY_RIGHT: state_.spinYaw = std::remainder(state_.spinYaw + kSpinStep, 360.0f); break;
      case GLFW_KEY_UP: state_.spinPitch = std::remainder(state_.spinPitch - kSpinStep, 360.0f); break;
      case GLFW_KEY_DOWN: state_.spinPitch = std::remainder(state_.spinPitch + kSpinStep, 360.0f); break;
      case GLFW_KEY_R: reset(state_); dragging_ = false; break;
      case GLFW_KEY_H: state_.help = !state_.help; break;
      case GLFW_KEY_S:
        screenshot();  // now, so that keys after it in the same batch of events are not in it
        changed = false;
        break;
      case GLFW_KEY_Q:
      case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window_, GLFW_TRUE);
        changed = false;
        break;
      default: changed = false;
    }
    if (changed) {
      dirty_ = true;
      if (key == GLFW_KEY_W || key == GLFW_KEY_H) presented_ = false;
    }
  }

  void onButton(int button, int action) {
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    if (action == GLFW_PRESS) {
      dragging_ = true;
      dragStart_ = state_;
      // Where the pointer was at this event: the last motion event's position (glfwGetCursorPos
      // asks the server where it is now, which may be further along a fast drag).
      if (haveCursor_) {
        dragX_ = cursorX_;
        dragY_ = cursorY_;
      } else {
        glfwGetCursorPos(window_, &dragX_, &dragY_);
      }
    } else if (action == GLFW_RELEASE) {
      dragging_ = false;
    }
  }

  void onCursor(double x, double y) {
    cursorX_ = x;
    cursorY_ = y;
    haveCursor_ = true;
    if (!dragging_) return;
    orbit(state_, dragStart_, file_, x - dragX_, y - dragY_);
    dirty_ = true;
  }

  void onScroll(double notches) {
    zoom(state_, notches);
    dirty_ = true;
  }

  // GLFW's lifetime: initialised first, terminated last (after the window and its GL objects).
  struct Glfw {
    Glfw() {
      glfwSetErrorCallback(glfwError);
      if (!glfwInit()) fail("cannot open a window: " + lastGlfwError);
    }
    ~Glfw() { glfwTerminate(); }
  };

  ViewerOptions options_;
  std::unique_ptr<Glfw> glfw_;
  Scene file_;
  std::vector<std::pair<std::filesystem::path, FileStamp>> watched_;
  ViewState state_, dragStart_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<gl::Framebuffer> framebuffer_;
  std::unique_ptr<gl::SceneDraw> draw_;
  std::unique_ptr<Overlay> overlay_;
  bool dirty_ = false, presented_ = false, reloadFailed_ = false, dragging_ = false;
  double dragX_ = 0, dragY_ = 0, cursorX_ = 0, cursorY_ = 0;
  bool haveCursor_ = false;
  std::exception_ptr error_;
};

}  // namespace

void runViewer(const ViewerOptions& options) {
#if defined(__GLIBC__)
  // llvmpipe mallocs and frees its vertex buffers on every draw; glibc's default 128 KiB trim
  // threshold hands those pages back each frame and faults them in again on the next (up to
  // 2.6x the frame time on many small triangles, docs/PERFORMANCE.md). This process only draws.
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
#endif
  Viewer viewer(options);
  viewer.run();
}

}  // namespace glint::view
