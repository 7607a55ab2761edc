#include "view/viewer.h"

#include <glint/error.h>
#include <glint/explain.h>
#include <glint/gl.h>
#include <glint/io.h>

#include "gl/egl_context.h"
#include "gl/gl_api.h"
#include "gl/gl_program.h"
#include "gl/outline_pass.h"
#include "gl/scene_draw.h"
#include "io/atomic_file.h"
#include "view/tutor.h"
#include "view/tutor_panel.h"
#include "view/view_state.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <stb_easy_font.h>

#include <algorithm>
#include <array>
#include <cmath>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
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
  // `left`: where the area it is drawn in begins (the picture, right of the panel).
  void draw(const std::string& text, int width, int height, float scale, float left = 0.0f) {
    std::string copy = text;
    std::vector<char> quads(copy.size() * 300 + 1024);
    unsigned char white[4] = {255, 255, 255, 255};
    const int count = stb_easy_font_print(0.0f, 0.0f, copy.data(), white, quads.data(), int(quads.size()));
    const float margin = 8.0f, pad = 6.0f;
    width -= int(left);
    std::vector<Vertex> v;
    std::vector<std::uint32_t> idx;
    auto quad = [&](float x0, float y0, float x1, float y1, const std::uint8_t* c) {
      const auto base = std::uint32_t(v.size());
      v.push_back({left + x0, y0, {c[0], c[1], c[2], c[3]}});
      v.push_back({left + x1, y0, {c[0], c[1], c[2], c[3]}});
      v.push_back({left + x1, y1, {c[0], c[1], c[2], c[3]}});
      v.push_back({left + x0, y1, {c[0], c[1], c[2], c[3]}});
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
    width += int(left);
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

// The teaching views in the picture's framebuffer (docs/explain.md#teaching-views): a false-colour
// image (termImage) replacing the drawn colours, and lines (normals, the wireframe) depth-tested
// against the scene's depth, pulled towards the eye by 2^-12 of w so that lines on a surface win.
class TeachingDraw {
public:
  TeachingDraw() {
    const char* lineVs =
        "#version 330 core\n"
        "layout(location = 0) in vec3 position;  // world space\n"
        "uniform mat4 clipFromWorld;\n"
        "void main() {\n"
        "  gl_Position = clipFromWorld * vec4(position, 1.0);\n"
        "  gl_Position.z -= gl_Position.w * (1.0 / 4096.0);\n"
        "}\n";
    const char* lineFs =
        "#version 330 core\n"
        "uniform vec4 color;\n"
        "out vec4 fragColor;\n"
        "void main() { fragColor = color; }\n";
    lines_ = gl::linkProgram("teaching lines", lineVs, lineFs);
    clipFromWorld_ = glGetUniformLocation(lines_, "clipFromWorld");
    color_ = glGetUniformLocation(lines_, "color");
    const char* quadVs =
        "#version 330 core\n"
        "void main() {\n"
        "  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
        "  gl_Position = vec4(p, 0.0, 1.0);\n"
        "}\n";
    const char* quadFs =
        "#version 330 core\n"
        "uniform sampler2D image;  // rows bottom-up, one texel per pixel\n"
        "out vec4 fragColor;\n"
        "void main() { fragColor = texelFetch(image, ivec2(gl_FragCoord.xy), 0); }\n";
    quad_ = gl::linkProgram("teaching false colour", quadVs, quadFs);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glEnableVertexAttribArray(0);
    glBindVertexArray(0);
    glGenVertexArrays(1, &emptyVao_);
    glGenTextures(1, &texture_);
    gl::checkGlError("teaching views set-up");
  }
  ~TeachingDraw() {
    glDeleteProgram(lines_);
    glDeleteProgram(quad_);
    glDeleteBuffers(1, &vbo_);
    glDeleteVertexArrays(1, &vao_);
    glDeleteVertexArrays(1, &emptyVao_);
    glDeleteTextures(1, &texture_);
  }
  TeachingDraw(const TeachingDraw&) = delete;
  TeachingDraw& operator=(const TeachingDraw&) = delete;

  // The bound framebuffer's colours replaced by `image` (its size), depth kept.
  void drawImage(const Image& image) {
    bottomUp_.resize(image.rgba.size());
    const std::size_t row = std::size_t(image.width) * 4;
    for (int y = 0; y < image.height; ++y)
      std::memcpy(&bottomUp_[std::size_t(image.height - 1 - y) * row], image.pixel(0, y), row);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp_.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glUseProgram(quad_);
    glUniform1i(glGetUniformLocation(quad_, "image"), 0);
    glBindVertexArray(emptyVao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    gl::checkGlError("teaching false colour");
  }

  // Segments (two world points each) in `color`, depth-tested (LEQUAL, no depth writes).
  void drawLines(const std::vector<glm::vec3>& points, const glm::mat4& clipFromWorld, const glm::vec4& color) {
    if (points.empty()) return;
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(points.size() * sizeof(glm::vec3)), points.data(), GL_STREAM_DRAW);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glDisable(GL_BLEND);
    glUseProgram(lines_);
    glUniformMatrix4fv(clipFromWorld_, 1, GL_FALSE, &clipFromWorld[0][0]);
    glUniform4fv(color_, 1, &color[0]);
    glBindVertexArray(vao_);
    glDrawArrays(GL_LINES, 0, GLsizei(points.size()));
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    gl::checkGlError("teaching lines");
  }

private:
  unsigned lines_ = 0, quad_ = 0, vao_ = 0, vbo_ = 0, emptyVao_ = 0, texture_ = 0;
  int clipFromWorld_ = -1, color_ = -1;
  std::vector<std::uint8_t> bottomUp_;
};

class Viewer {
public:
  explicit Viewer(const ViewerOptions& options) : options_(options) {
    std::error_code ec;
    if (!std::filesystem::is_directory(options_.screenshotDir, ec))
      fail("the screenshot directory '" + options_.screenshotDir.string() + "' does not exist");
    adopt(load());
    traceWidgets_ = std::getenv("GLINT_VIEW_TRACE_WIDGETS") != nullptr;

    glfw_ = std::make_unique<Glfw>();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 0);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
    glfwWindowHint(GLFW_DEPTH_BITS, 0);  // the scene has its own depth buffer in the FBO
    const auto [width, height] = windowSize();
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
    // The panel: ImGui's GLFW backend chains the callbacks above (it calls them, then takes the
    // event itself), so every event reaches both; onKey leaves keys to a field being typed into.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
    ImGui::StyleColorsDark();
    imgui_ = ImGui_ImplGlfw_InitForOpenGL(window_, true) && ImGui_ImplOpenGL3_Init("#version 330 core");
    if (!imgui_) fail("cannot set up the panel (Dear ImGui's GLFW and OpenGL 3 backends)");
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { self(w)->presented_ = false; });
    glfwSetWindowRefreshCallback(window_, [](GLFWwindow* w) { self(w)->presented_ = false; });

    framebuffer_ = std::make_unique<gl::Framebuffer>(file_.image.width, file_.image.height);
    draw_ = std::make_unique<gl::SceneDraw>(applyView(file_, state_), /*surface=*/true);  // for render.outline
    overlay_ = std::make_unique<Overlay>();
    teaching_ = std::make_unique<TeachingDraw>();
  }

  ~Viewer() {
    if (window_) {
      glfwMakeContextCurrent(window_);
      if (imgui_) {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
      }
      if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
      overlay_.reset();
      teaching_.reset();
      draw_.reset();
      outline_.reset();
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
      if (state_.animate || wake_ > 0) {
        wake_ = std::max(0, wake_ - 1);
        glfwPollEvents();
      } else {
        glfwWaitEventsTimeout(0.25);
      }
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
      if (panel_ || dirty_ || !presented_) present();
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
    drawn_ = false;
    presented_ = false;
    glfwSetWindowTitle(window_, title().c_str());
    if (explained_) reexplain_ = true;  // the same pixel, once the new frame is drawn
  }

  // Draws the scene into the FBO when it changed (the panel's frames reuse the last one).
  void renderScene() {
    sync();
    if (drawn_) return;
    const Scene s = drawn();
    if (s.render.outline && !state_.wireframe) {  // as the gl backend draws it
      outlinePass(s).bindScene();
      draw_->draw(false);
      outline_->resolve(*framebuffer_);
    } else {
      framebuffer_->bind();
      draw_->draw(state_.wireframe);
    }
    drawTeaching();
    drawn_ = true;
    if (reexplain_) {
      reexplain_ = false;
      explain(explained_->first, explained_->second);
    }
  }

  // render.outline's pass for the scene drawn, made again only when what it reads changes (the
  // outline, the projection, the size, the encoding; not the camera's place, so orbiting is cheap).
  gl::OutlinePass& outlinePass(const Scene& s) {
    const int w = framebuffer_->width(), h = framebuffer_->height();
    const glm::mat4 clip = s.camera.clipFromEye(w, h);
    const Outline& o = *s.render.outline;
    std::ostringstream key;
    key.precision(9);
    key << w << ' ' << h << ' ' << int(o.mode) << ' ' << o.width << ' ' << o.depthThreshold << ' ' << o.creaseAngle << ' '
        << o.threshold << ' ' << int(s.image.encoding) << ' ' << draw_->framebufferExposure();
    for (int k = 0; k < 4; ++k) key << ' ' << o.color[k];
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) key << ' ' << clip[c][r];
    if (!outline_ || outlineKey_ != key.str()) {
      outline_ = std::make_unique<gl::OutlinePass>(w, h, o, clip, s.image.encoding, draw_->framebufferExposure());
      outlineKey_ = key.str();
    }
    return *outline_;
  }

  // The teaching views over the drawn picture (in the framebuffer, so screenshots have them).
  void drawTeaching() {
    const ViewState& v = state_;
    if (!v.term && !v.vertexNormals && !v.faceNormals && !v.wireOverlay) return;
    const Scene s = drawn();
    if (v.term) {
      try {
        teaching_->drawImage(termImage(s, *v.term, v.termLight));
      } catch (const Error& e) {
        state_.term.reset();
        report(std::string("false colour: ") + e.message(), true);
      }
    }
    const TeachingLines lines = teachingLines(s, v.vertexNormals, v.faceNormals, v.wireOverlay, normalLength(s));
    const glm::mat4 clipFromWorld = s.camera.clipFromEye(s.image.width, s.image.height) * s.camera.eyeFromWorld();
    teaching_->drawLines(lines.edges, clipFromWorld, glm::vec4(0.85f, 0.85f, 0.85f, 1.0f));
    teaching_->drawLines(lines.vertexNormals, clipFromWorld, glm::vec4(0.0f, 1.0f, 1.0f, 1.0f));
    teaching_->drawLines(lines.faceNormals, clipFromWorld, glm::vec4(1.0f, 0.0f, 1.0f, 1.0f));
  }

  // The image pixel under a window point (window coordinates, as the cursor's), if on the picture.
  std::optional<std::pair<int, int>> pixelAt(double wx, double wy) const {
    int fw = 0, fh = 0, ww = 0, wh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    glfwGetWindowSize(window_, &ww, &wh);
    const double dpi = ww > 0 ? double(fw) / double(ww) : 1.0;
    const auto [px, py, pw, ph] = placePicture(fw, fh);
    const double fx = wx * dpi - px, fy = wy * dpi - double(fh - py - ph);
    if (pw <= 0 || ph <= 0 || fx < 0 || fy < 0 || fx >= pw || fy >= ph) return std::nullopt;
    const int iw = framebuffer_->width(), ih = framebuffer_->height();
    return std::pair{std::min(iw - 1, int(fx * iw / pw)), std::min(ih - 1, int(fy * ih / ph))};
  }

  // Explains image pixel (x, y) of the drawn scene (docs/explain.md): the terms from the raster
  // backend, the pixel the viewer drew (its gl frame) beside the raster one; shown next to the
  // pointer and said as one line.
  void explain(int x, int y) {
    const Scene s = drawn();
    PixelExplanation e = explainPixel(s, x, y, Backend::Raster);
    std::uint8_t px[4] = {0, 0, 0, 0};
    framebuffer_->bind();
    glReadPixels(x, framebuffer_->height() - 1 - y, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
    gl::checkGlError("explain");
    e.backend = Backend::Gl;
    e.rgba8 = {px[0], px[1], px[2], px[3]};
    explained_ = std::pair{x, y};
    explanation_ = explanationText(s, e);
    if (state_.wireframe) explanation_ += "(wireframe: the terms are of the filled triangles)\n";
    char line[128];
    std::snprintf(line, sizeof line, "explain %d %d gl %d %d %d %d raster %d %d %d %d", x, y, e.rgba8[0], e.rgba8[1], e.rgba8[2],
                  e.rgba8[3], e.raster[0], e.raster[1], e.raster[2], e.raster[3]);
    say(line);
    presented_ = false;
  }

  // The explanation beside its pixel: a marker on the pixel and a window of the text.
  void drawExplanation(int fw, int fh) {
    const auto [px, py, pw, ph] = placePicture(fw, fh);
    const int iw = framebuffer_->width(), ih = framebuffer_->height();
    const float top = float(fh - py - ph);
    const float sx = float(pw) / float(iw), sy = float(ph) / float(ih);
    const ImVec2 a(float(px) + float(explained_->first) * sx, top + float(explained_->second) * sy);
    const ImVec2 b(a.x + std::max(sx, 1.0f), a.y + std::max(sy, 1.0f));
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    dl->AddRect(ImVec2(a.x - 3, a.y - 3), ImVec2(b.x + 3, b.y + 3), IM_COL32(255, 255, 0, 255), 0.0f, 0, 2.0f);
    const ImVec2 size(std::min(560.0f, float(fw) * 0.6f), std::min(440.0f, float(fh) * 0.8f));
    ImVec2 at(b.x + 12.0f, a.y - 20.0f);
    if (at.x + size.x > float(fw)) at.x = std::max(0.0f, a.x - 12.0f - size.x);
    at.y = std::clamp(at.y, 0.0f, std::max(0.0f, float(fh) - size.y));
    ImGui::SetNextWindowPos(at, ImGuiCond_Always);
    ImGui::SetNextWindowSize(size, ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.88f);
    bool open = true;
    const std::string title = "pixel " + std::to_string(explained_->first) + ", " + std::to_string(explained_->second) + "###explain";
    if (ImGui::Begin(title.c_str(), &open, ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_HorizontalScrollbar))
      ImGui::TextUnformatted(explanation_.c_str());
    ImGui::End();
    if (!open) {
      explained_.reset();
      presented_ = false;
    }
  }

  // Where the picture goes in a fw x fh framebuffer (GL's y up): the image fitted right of the
  // panel, aspect kept, 1:1 when it fits.
  std::array<int, 4> placePicture(int fw, int fh) const {
    const int iw = framebuffer_->width(), ih = framebuffer_->height();
    const int left = panel_ ? std::min(fw, kPanelWidth) : 0;
    const int aw = fw - left;
    if (aw <= 0 || fh <= 0) return {left, 0, 0, 0};
    const double s = std::min(double(aw) / iw, double(fh) / ih);
    const int w = std::max(1, int(std::lround(iw * s))), h = std::max(1, int(std::lround(ih * s)));
    return {left + (aw - w) / 2, (fh - h) / 2, w, h};
  }

  // Where the picture is in the window, as the gizmos' functions take it (framebuffer pixels, y down).
  PictureRect pictureRect(int fw, int fh) const {
    const auto [px, py, pw, ph] = placePicture(fw, fh);
    return {float(px), float(fh - py - ph), float(pw), float(ph)};
  }

  // Light gizmos over the picture (window only, never in screenshots): a disc at each positional
  // light in its diffuse colour with the spot cone as lines; for a directional light a disc on the
  // circle of directions (lightMarker: the centre is a light from the eye, the rim from the side;
  // hollow when it shines from behind the scene) with an arrow to the centre. Dragging a disc moves its
  // light (dragLight).
  void drawGizmos(int fw, int fh) {
    const PictureRect pr = pictureRect(fw, fh);
    if (pr.w <= 0 || pr.h <= 0) return;
    const Scene s = drawn();
    const glm::mat4 eyeFromWorld = s.camera.eyeFromWorld();
    const glm::mat4 clipFromEye = s.camera.clipFromEye(s.image.width, s.image.height);
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    dl->PushClipRect(ImVec2(pr.x, pr.y), ImVec2(pr.x + pr.w, pr.y + pr.h));
    auto toPixel = [&](const glm::vec4& eye, ImVec2& out) {
      const glm::vec4 c = clipFromEye * eye;
      if (!(c.w > 1e-6f)) return false;
      out = ImVec2(pr.x + (c.x / c.w * 0.5f + 0.5f) * pr.w, pr.y + (0.5f - c.y / c.w * 0.5f) * pr.h);
      return true;
    };
    const ImVec2 centre(pr.x + pr.w * 0.5f, pr.y + pr.h * 0.5f);
    bool directional = false;
    for (std::size_t i = 0; i < s.lights.size(); ++i) directional = directional || s.lights[i].position.w == 0.0f;
    if (directional) dl->AddCircle(centre, 0.4f * std::min(pr.w, pr.h), IM_COL32(255, 255, 255, 60), 64, 1.0f);
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
      const Light& l = s.lights[i];
      const std::optional<glm::vec2> m = lightMarker(s, i, pr);
      if (!m) continue;
      const ImVec2 at(m->x, m->y);
      const glm::mat4 toEye = (l.frame == LightFrame::World ? eyeFromWorld : glm::mat4(1.0f)) * l.transform;
      const glm::vec4 pos = toEye * l.position;
      const glm::vec4 c = glm::clamp(l.diffuse, 0.0f, 1.0f);
      const ImU32 fill = ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, l.enabled ? 1.0f : 0.35f));
      const ImU32 edge = IM_COL32(255, 255, 255, lightDrag_ && lightDrag_->index == i ? 255 : l.enabled ? 220 : 90);
      const std::string label = std::to_string(i + 1);
      if (pos.w == 0.0f) {
        // An arrow from the disc towards the centre: the way the light travels.
        dl->AddLine(centre, at, edge, 1.5f);
        const glm::vec2 along(centre.x - at.x, centre.y - at.y);
        if (glm::length(along) > 16.0f) {
          const glm::vec2 d = glm::normalize(along), n(-d.y, d.x);
          const glm::vec2 tip = glm::vec2(at.x, at.y) + along * 0.5f + d * 5.0f;
          dl->AddTriangleFilled(ImVec2(tip.x, tip.y), ImVec2(tip.x - d.x * 10 + n.x * 5, tip.y - d.y * 10 + n.y * 5),
                                ImVec2(tip.x - d.x * 10 - n.x * 5, tip.y - d.y * 10 - n.y * 5), edge);
        }
        if (pos.z < 0.0f) dl->AddCircle(at, 6.0f, fill, 0, 2.0f);
        else dl->AddCircleFilled(at, 6.0f, fill);
        dl->AddText(ImVec2(at.x + 8, at.y - 7), edge, label.c_str());
        continue;
      }
      if (l.spotCutoff != 180.0f) {
        // The cone: eight lines from the light, one unit long, at the cutoff angle.
        const glm::vec3 apex = glm::vec3(pos) / pos.w;
        const glm::vec3 axis = glm::normalize(glm::mat3(toEye) * l.spotDirection);
        const glm::vec3 a = glm::normalize(glm::cross(axis, std::abs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
        const glm::vec3 b = glm::cross(axis, a);
        const float t = glm::radians(l.spotCutoff);
        ImVec2 rim[8];
        bool ok[8];
        for (int k = 0; k < 8; ++k) {
          const float phi = float(k) * 3.14159265f / 4.0f;
          const glm::vec3 p = apex + axis * std::cos(t) + (a * std::cos(phi) + b * std::sin(phi)) * std::sin(t);
          ok[k] = toPixel(glm::vec4(p, 1.0f), rim[k]);
          if (ok[k]) dl->AddLine(at, rim[k], fill, 1.5f);
        }
        for (int k = 0; k < 8; ++k)
          if (ok[k] && ok[(k + 1) % 8]) dl->AddLine(rim[k], rim[(k + 1) % 8], fill, 1.0f);
      }
      dl->AddCircleFilled(at, 6.0f, fill);
      dl->AddCircle(at, 6.0f, edge, 0, 1.5f);
      dl->AddText(ImVec2(at.x + 8, at.y - 7), edge, label.c_str());
    }
    dl->PopClipRect();
  }

  // The window point (cursor coordinates) in framebuffer pixels.
  glm::vec2 framebufferPoint(double wx, double wy) const {
    int fw = 0, fh = 0, ww = 0, wh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    glfwGetWindowSize(window_, &ww, &wh);
    const double dpi = ww > 0 ? double(fw) / double(ww) : 1.0;
    return glm::vec2(float(wx * dpi), float(wy * dpi));
  }

  // The light whose gizmo marker is within 9 pixels of a window point, the nearest (gizmos shown).
  std::optional<std::size_t> gizmoAt(double wx, double wy) const {
    if (!gizmos_ || !panel_) return std::nullopt;
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const PictureRect pr = pictureRect(fw, fh);
    const glm::vec2 p = framebufferPoint(wx, wy);
    const Scene s = drawn();
    std::optional<std::size_t> best;
    float bestDistance = 9.0f;
    for (std::size_t i = 0; i < s.lights.size() && i < edits_.lights.size(); ++i)
      if (const auto m = lightMarker(s, i, pr);
          m && m->x >= pr.x && m->y >= pr.y && m->x <= pr.x + pr.w && m->y <= pr.y + pr.h && glm::length(*m - p) <= bestDistance) {
        bestDistance = glm::length(*m - p);
        best = i;
      }
    return best;
  }

  // A gizmo drag: the light moved under the pointer (an edit, as the panel's; one undo step).
  void dragGizmo(double wx, double wy) {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const Light moved = dragLight(drawn(), lightDrag_->index, pictureRect(fw, fh), framebufferPoint(wx, wy));
    edits_.lights[lightDrag_->index].position = moved.position;
    clampEdits(edits_);
    editsChanged();
  }

  void present() {
    PanelActions actions;
    if (panel_) {
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      // The pointer as this window's events put it (ImGui's backend asks only a focused window,
      // and without a window manager focus follows the pointer late or not at all).
      ImGuiIO& io = ImGui::GetIO();
      if (haveCursor_) io.MousePos = ImVec2(float(cursorX_), float(cursorY_));
      // ImGui 1.86 reads keys as held or not once a frame: a key pressed and released between two
      // frames (a quick Return) is held for this one and released after it.
      for (int key : releaseLater_) io.KeysDown[key] = true;
      ImGui::NewFrame();
      actions = runPanel();
      if (gizmos_ || explained_) {
        int gw = 0, gh = 0;
        glfwGetFramebufferSize(window_, &gw, &gh);
        if (gizmos_) drawGizmos(gw, gh);
        if (explained_) drawExplanation(gw, gh);
      }
      ImGui::Render();
      for (int key : releaseLater_) io.KeysDown[key] = false;
      if (!releaseLater_.empty()) wake_ = std::max(wake_, 2);
      releaseLater_.clear();
      pressedSinceFrame_.clear();
    }
    renderScene();
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const int iw = framebuffer_->width(), ih = framebuffer_->height();
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const int left = panel_ ? std::min(fw, kPanelWidth) : 0;
    if (fw - left > 0 && fh > 0) {
      // The image fitted into the window right of the panel, aspect kept; 1:1 when the sizes agree.
      const auto [x, y, w, h] = placePicture(fw, fh);
      const std::array<int, 4> picture = {x, fh - y - h, w, h};
      if (picture != picture_) {
        picture_ = picture;
        say("picture " + std::to_string(x) + " " + std::to_string(fh - y - h) + " " + std::to_string(w) + " " + std::to_string(h));
      }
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
        overlay_->draw(status + "\n\n" + helpText(), fw, fh, 1.5f * dpi, float(left));
      }
    }
    if (panel_) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    gl::checkGlError("present");
    glfwSwapBuffers(window_);
    presented_ = true;
    if (actions.save) save();
    if (actions.undo) undo();
    if (actions.redo) redo();
    if (actions.copyGlCalls) copy(glCalls(), "gl calls");
    if (actions.copyGlsl) copy(glsl(), "glsl");
    if (actions.exportGlCalls) exportGlCalls();
    if (actions.exportGlsl) exportGlsl();
  }

  // The window: the picture (the image, scaled down to fit 90% of the screen) and the panel left
  // of it, at least kPanelMinHeight tall; without the panel, the picture alone.
  std::pair<int, int> windowSize() const {
    const int iw = file_.image.width, ih = file_.image.height;
    double maxW = 1e9, maxH = 1e9;
    if (const GLFWvidmode* mode = glfwGetVideoMode(glfwGetPrimaryMonitor())) {
      maxW = 0.9 * mode->width;
      maxH = 0.9 * mode->height;
    }
    const int extra = panel_ ? kPanelWidth : 0;
    // Larger than the screen: shown scaled down (the FBO and screenshots keep the image size).
    const double fit = std::max(0.05, std::min({1.0, (maxW - extra) / iw, maxH / ih}));
    int w = std::max(1, int(iw * fit)), h = std::max(1, int(ih * fit));
    if (panel_) {
      w += kPanelWidth;
      h = std::max(h, std::min(kPanelMinHeight, int(maxH)));
    }
    return {w, h};
  }

  // The scene as drawn: the edited file with the view's toggles, orbit and spin.
  Scene drawn() const { return applyView(file_, state_); }

  std::string glCalls() const {
    const std::string name = options_.scenePath.empty() ? "default scene" : options_.scenePath.filename().string();
    return glCallsText(drawn(), name);
  }

  std::string glsl() const {
    try {
      std::string out;
      for (const ShaderFile& f : exportShaders(drawn(), GlslVersion::Glsl330)) {
        if (f.name == "uniforms.json") continue;
        out += "// ---- " + f.name + "\n" + f.text + (f.text.empty() || f.text.back() == '\n' ? "" : "\n") + "\n";
      }
      return out;
    } catch (const Error& e) {
      return std::string("// ") + e.what() + "\n";
    }
  }

  PanelActions runPanel() {
    const Edits before = edits_;
    PanelInput in;
    in.slots = &slots_;
    in.glCalls = [this] { return glCalls(); };
    in.glsl = [this] { return glsl(); };
    in.saveable = doc_.has_value();
    in.canUndo = !history_.undo.empty() || !sameEdits(stable_, edits_);
    in.canRedo = !history_.redo.empty();
    in.status = status_;
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    in.height = fh;
    in.traceWidgets = traceWidgets_;
    in.gizmos = &gizmos_;
    ViewState view = state_;
    in.view = &view;
    in.lights = int(file_.lights.size());
    PanelActions actions = drawPanel(edits_, in);
    if (view.vertexNormals != state_.vertexNormals || view.faceNormals != state_.faceNormals ||
        view.wireOverlay != state_.wireOverlay || view.term != state_.term || view.termLight != state_.termLight) {
      state_ = view;
      dirty_ = true;
    }
    if (!sameEdits(before, edits_)) {
      dropOverrides(before, edits_);
      editsChanged();
    }
    // One undo step per finished edit: recorded once no control is held (a drag's end).
    if (!ImGui::IsAnyItemActive() && !lightDrag_) commitEdit();
    return actions;
  }

  // A panel edit of a value a key overrides takes over from the key.
  void dropOverrides(const Edits& a, const Edits& b) {
    for (std::size_t i = 0; i < a.lights.size() && i < b.lights.size() && i < std::size_t(kToggleLights); ++i)
      if (a.lights[i].enabled != b.lights[i].enabled) state_.lightEnabled[i].reset();
    if (a.shading != b.shading) {
      state_.flat.reset();
      state_.perFragment.reset();
    }
    if (a.reflection != b.reflection) state_.reflection.reset();
    if (a.lightModel.localViewer != b.lightModel.localViewer) state_.localViewer.reset();
    if (a.lightModel.twoSide != b.lightModel.twoSide) state_.twoSide.reset();
  }

  void editsChanged() {
    file_ = applyEdits(base_, slots_, edits_);
    dirty_ = true;
  }

  void commitEdit() {
    if (sameEdits(stable_, edits_)) return;
    history_.record(stable_);
    stable_ = edits_;
  }

  void undo() {
    commitEdit();
    if (!history_.stepBack(edits_)) return;
    stable_ = edits_;
    editsChanged();
    say("undo");
  }

  void redo() {
    commitEdit();
    if (!history_.stepForward(edits_)) return;
    stable_ = edits_;
    editsChanged();
    say("redo");
  }

  void report(const std::string& message, bool error) {
    status_ = message;
    if (error) {
      std::fprintf(stderr, "glint: error: view: %s\n", message.c_str());
      std::fflush(stderr);
    } else {
      say(message);
    }
  }

  // The scene file as a JSON document, to patch on save; none for no file or one that is not JSON.
  std::optional<Document> readDocument() const {
    if (options_.scenePath.empty()) return std::nullopt;
    std::ifstream in(options_.scenePath, std::ios::binary);
    if (!in) return std::nullopt;
    std::stringstream text;
    text << in.rdbuf();
    try {
      Document doc = Document::parse(text.str());
      if (doc.is_object()) return doc;
    } catch (const std::exception&) {
    }
    return std::nullopt;
  }

  // A freshly loaded scene becomes the base of the panel's edits (the history starts again).
  void adopt(Scene scene) {
    base_ = std::move(scene);
    doc_ = readDocument();
    slots_ = materialSlots(base_, doc_ ? &*doc_ : nullptr);
    edits_ = baseEdits_ = stable_ = editsOf(base_, slots_);
    history_ = History{};
    file_ = base_;
  }

  // Ctrl+S: the file read again, only the edited values patched in, written atomically.
  void save() {
    commitEdit();
    if (!doc_) {
      report(options_.scenePath.empty() ? "no scene file to save to (the default scene)"
                                        : "cannot save '" + options_.scenePath.string() + "': it is not a JSON scene file",
             true);
      return;
    }
    if (sameEdits(baseEdits_, edits_)) {
      report("saved " + options_.scenePath.string() + " (no changes: the file is as it was)", false);
      return;
    }
    std::optional<Document> doc = readDocument();
    if (!doc) {
      report("cannot save: '" + options_.scenePath.string() + "' can no longer be read as JSON", true);
      return;
    }
    patchDocument(*doc, slots_, baseEdits_, edits_);
    const std::string text = sceneText(*doc);
    try {
      writeFileAtomically(options_.scenePath, std::vector<unsigned char>(text.begin(), text.end()));
    } catch (const Error& e) {
      report(e.what(), true);
      return;
    }
    doc_ = std::move(doc);
    base_ = file_;
    baseEdits_ = edits_;
    // Our own write is not a change to reload.
    for (auto& [path, st] : watched_)
      if (path == options_.scenePath) stamp(path, st);
    report("saved " + options_.scenePath.string(), false);
  }

  std::filesystem::path besideScene(const std::string& suffix) const {
    if (options_.scenePath.empty()) return options_.screenshotDir / ("default-scene" + suffix);
    return options_.scenePath.parent_path() / (options_.scenePath.stem().string() + suffix);
  }

  void exportGlCalls() {
    const std::filesystem::path path = besideScene(".gl.c");
    const std::string text = glCalls();
    try {
      writeFileAtomically(path, std::vector<unsigned char>(text.begin(), text.end()));
      report("exported " + path.string(), false);
    } catch (const Error& e) {
      report(e.what(), true);
    }
  }

  void exportGlsl() {
    const std::filesystem::path dir = besideScene(".shaders");
    try {
      writeShaderFiles(exportShaders(drawn(), GlslVersion::Glsl330), dir);
      report("exported " + dir.string(), false);
    } catch (const Error& e) {
      report(e.what(), true);
    }
  }

  void copy(const std::string& text, const char* what) {
    glfwSetClipboardString(window_, text.c_str());
    report(std::string("copied ") + what + " (" + std::to_string(text.size()) + " bytes)", false);
  }

  void togglePanel() {
    panel_ = !panel_;
    const auto [w, h] = windowSize();
    glfwSetWindowSize(window_, w, h);
    presented_ = false;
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
      adopt(std::move(fresh));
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
    if (key >= 0 && key < int(IM_ARRAYSIZE(ImGuiIO::KeysDown))) {
      if (action == GLFW_PRESS) pressedSinceFrame_.push_back(key);
      if (action == GLFW_RELEASE && std::find(pressedSinceFrame_.begin(), pressedSinceFrame_.end(), key) != pressedSinceFrame_.end())
        releaseLater_.push_back(key);
    }
    if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
    const bool repeatable = key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT || key == GLFW_KEY_UP || key == GLFW_KEY_DOWN;
    if (action == GLFW_REPEAT && !repeatable) return;
    wake_ = 3;
    // A field of the panel being typed into (or a control held) has the keyboard.
    if (panel_ && ImGui::GetIO().WantCaptureKeyboard) return;
    if ((mods & GLFW_MOD_CONTROL) && !(mods & (GLFW_MOD_ALT | GLFW_MOD_SUPER))) {
      if (action != GLFW_PRESS) return;
      if (key == GLFW_KEY_S) save();
      if (key == GLFW_KEY_Z && (mods & GLFW_MOD_SHIFT)) redo();
      else if (key == GLFW_KEY_Z) undo();
      if (key == GLFW_KEY_Y) redo();
      return;
    }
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
      case GLFW_KEY_N: cycleNormals(state_); break;
      case GLFW_KEY_O: state_.wireOverlay = !state_.wireOverlay; break;
      case GLFW_KEY_V: cycleTerm(state_); break;
      case GLFW_KEY_A: state_.animate = !state_.animate; break;
      case GLFW_KEY_LEFT: state_.spinYaw = std::remainder(state_.spinYaw - kSpinStep, 360.0f); break;
      case GLFW_KEY_RIGHT: state_.spinYaw = std::remainder(state_.spinYaw + kSpinStep, 360.0f); break;
      case GLFW_KEY_UP: state_.spinPitch = std::remainder(state_.spinPitch - kSpinStep, 360.0f); break;
      case GLFW_KEY_DOWN: state_.spinPitch = std::remainder(state_.spinPitch + kSpinStep, 360.0f); break;
      case GLFW_KEY_R: reset(state_); dragging_ = false; break;
      case GLFW_KEY_H: state_.help = !state_.help; break;
      case GLFW_KEY_TAB:
        togglePanel();
        changed = false;
        break;
      case GLFW_KEY_G:
        exportGlCalls();
        changed = false;
        break;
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

  bool overPanel() const { return panel_ && haveCursor_ && cursorX_ < kPanelWidth; }

  void onButton(int button, int action) {
    wake_ = 3;
    if (button != GLFW_MOUSE_BUTTON_LEFT) return;
    if (action == GLFW_PRESS && overPanel()) return;  // the panel's
    if (action == GLFW_PRESS && haveCursor_)
      if (const auto light = gizmoAt(cursorX_, cursorY_)) {
        lightDrag_ = LightDrag{*light};
        return;
      }
    if (action == GLFW_RELEASE && lightDrag_) {
      const std::size_t i = lightDrag_->index;
      lightDrag_.reset();
      commitEdit();
      const glm::vec4& p = edits_.lights[i].position;
      char line[160];
      std::snprintf(line, sizeof line, "moved light %zu to %.9g %.9g %.9g %.9g", i + 1, double(p.x), double(p.y), double(p.z), double(p.w));
      say(line);
      presented_ = false;
      return;
    }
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
      // A click (no drag) on the picture explains the pixel under the pointer.
      if (dragging_ && haveCursor_ && std::abs(cursorX_ - dragX_) < 3.0 && std::abs(cursorY_ - dragY_) < 3.0)
        if (const auto p = pixelAt(cursorX_, cursorY_)) {
          renderScene();
          explain(p->first, p->second);
        }
      dragging_ = false;
    }
  }

  void onCursor(double x, double y) {
    cursorX_ = x;
    cursorY_ = y;
    haveCursor_ = true;
    if (panel_) wake_ = 3;
    if (lightDrag_) {
      dragGizmo(x, y);
      return;
    }
    if (!dragging_) return;
    orbit(state_, dragStart_, file_, x - dragX_, y - dragY_);
    dirty_ = true;
  }

  void onScroll(double notches) {
    wake_ = 3;
    if (overPanel()) return;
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
  Scene base_;  // as loaded
  Scene file_;  // with the panel's edits: what Ctrl+S writes
  std::optional<Document> doc_;
  std::vector<MaterialSlot> slots_;
  Edits edits_, baseEdits_, stable_;
  History history_;
  std::string status_;
  bool panel_ = true, imgui_ = false, traceWidgets_ = false, gizmos_ = false, drawn_ = false;
  int wake_ = 0;
  std::vector<int> pressedSinceFrame_, releaseLater_;  // keys for ImGui (present())
  std::array<int, 4> picture_{};
  std::vector<std::pair<std::filesystem::path, FileStamp>> watched_;
  ViewState state_, dragStart_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<gl::Framebuffer> framebuffer_;
  std::unique_ptr<gl::SceneDraw> draw_;
  std::unique_ptr<gl::OutlinePass> outline_;  // render.outline (outlinePass)
  std::string outlineKey_;
  std::unique_ptr<Overlay> overlay_;
  std::unique_ptr<TeachingDraw> teaching_;
  bool dirty_ = false, presented_ = false, reloadFailed_ = false, dragging_ = false;
  double dragX_ = 0, dragY_ = 0, cursorX_ = 0, cursorY_ = 0;
  bool haveCursor_ = false;
  // The pixel explained (a click on the picture) and its text; re-explained after every change.
  struct LightDrag {
    std::size_t index;  // the light whose gizmo is dragged
  };
  std::optional<LightDrag> lightDrag_;
  std::optional<std::pair<int, int>> explained_;
  std::string explanation_;
  bool reexplain_ = false;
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
