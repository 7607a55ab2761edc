// render.outline in the gl backend: the scene drawn into a colour texture and a surface texture
// (the generated shaders' attachment 1: unit eye normal, eye depth), then a full-screen pass
// applying include/glint/outline.h's rule in GLSL into the backend's framebuffer.
#pragma once
#include <glint/scene.h>

#include "gl/egl_context.h"

namespace glint::gl {

class OutlinePass {
public:
  // For frames of width x height seen through clipFromEye; `exposure` scales the outline colour
  // as the framebuffer's values are scaled (SceneDraw::framebufferExposure). Throws glint::Error
  // (Io) when the textures cannot be made complete or the program fails to compile.
  OutlinePass(int width, int height, const Outline& outline, const glm::mat4& clipFromEye, Encoding encoding, float exposure);
  ~OutlinePass();
  OutlinePass(const OutlinePass&) = delete;
  OutlinePass& operator=(const OutlinePass&) = delete;

  // Binds the scene's target (colour attachments 0: RGBA8, 1: RGBA32F surface; depth 24) for SceneDraw.
  void bindScene() const;
  // Draws the outlined frame into `out` (same size).
  void resolve(const Framebuffer& out) const;

  static std::string fragmentShader();  // the rule in GLSL 3.30

private:
  int width_, height_;
  unsigned fbo_ = 0, color_ = 0, surface_ = 0, depth_ = 0, program_ = 0, vao_ = 0;
};

}  // namespace glint::gl
