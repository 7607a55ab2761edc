// The outline rule of src/raster/outline.cpp (include/glint/outline.h) in GLSL: a change there is a
// change here.
#include "gl/outline_pass.h"

#include <glint/outline.h>

#include "gl/gl_api.h"
#include "gl/gl_program.h"
#include "shading/lighting_glsl.h"

#include <cmath>
#include <string>

namespace glint::gl {

std::string OutlinePass::fragmentShader() {
  return "#version 330 core\n"
         "// glint: render.outline (include/glint/outline.h), applied over the finished frame.\n"
         "uniform sampler2D colorTex;    // the frame, RGBA8 (encoded)\n"
         "uniform sampler2D surfaceTex;  // per pixel: unit eye normal (0: none), eye depth -z_eye; w < -0.5e30: none\n"
         "uniform int mode;              // 0 image, 1 object\n"
         "uniform float width;           // image: the neighbours dx^2 + dy^2 <= width^2\n"
         "uniform int radius;            // floor(width)\n"
         "uniform float depthThreshold;  // image: q farther than p's depth plus this times |p's|\n"
         "uniform float cosCrease;       // image: n_p.n_q below it is a crease\n"
         "uniform float threshold;       // object: |n.v| below it\n"
         "uniform vec4 color;            // linear, the framebuffer's exposure applied\n"
         "uniform mat4 eyeFromClip;\n"
         "uniform vec2 size;\n"
         "uniform int srgb;\n"
         "layout(location = 0) out vec4 fragColor;\n"
         "\n" +
         glsl::srgbFunction() +
         "float srgbToLinear(float c) { return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4); }\n"
         "bool covered(vec4 s) { return s.w > -0.5e30; }\n"
         "\n"
         "// 0 none, 1 background, 2 depth, 3 crease, 4 grazing (glint::OutlineEdge)\n"
         "int edge(ivec2 p) {\n"
         "  vec4 sp = texelFetch(surfaceTex, p, 0);\n"
         "  if (!covered(sp)) return 0;\n"
         "  vec3 np = sp.xyz;\n"
         "  if (mode == 1) {\n"
         "    if (np == vec3(0.0)) return 0;\n"
         "    vec2 ndc = gl_FragCoord.xy / size * 2.0 - 1.0;\n"
         "    vec4 a = eyeFromClip * vec4(ndc, -1.0, 1.0), b = eyeFromClip * vec4(ndc, 1.0, 1.0);\n"
         "    vec3 v = normalize(a.xyz / a.w - b.xyz / b.w);  // towards the viewer\n"
         "    return abs(dot(np, v)) < threshold ? 4 : 0;\n"
         "  }\n"
         "  float farther = sp.w + depthThreshold * abs(sp.w);\n"
         "  bool depth = false, crease = false;\n"
         "  for (int dy = -radius; dy <= radius; ++dy)\n"
         "    for (int dx = -radius; dx <= radius; ++dx) {\n"
         "      if ((dx == 0 && dy == 0) || float(dx * dx + dy * dy) > width * width) continue;\n"
         "      ivec2 q = p + ivec2(dx, dy);\n"
         "      if (q.x < 0 || q.y < 0 || q.x >= int(size.x) || q.y >= int(size.y)) continue;\n"
         "      vec4 sq = texelFetch(surfaceTex, q, 0);\n"
         "      if (!covered(sq)) return 1;\n"
         "      if (sq.w > farther) depth = true;\n"
         "      if (np != vec3(0.0) && sq.xyz != vec3(0.0) && dot(np, sq.xyz) < cosCrease && sq.w >= sp.w) crease = true;\n"
         "    }\n"
         "  return depth ? 2 : crease ? 3 : 0;\n"
         "}\n"
         "\n"
         "void main() {\n"
         "  ivec2 p = ivec2(gl_FragCoord.xy);\n"
         "  vec4 c = texelFetch(colorTex, p, 0);\n"
         "  if (edge(p) == 0) {\n"
         "    fragColor = c;  // the same byte again\n"
         "    return;\n"
         "  }\n"
         "  // mix(pixel, colour, colour.a) in linear values, encoded again.\n"
         "  vec3 lin = srgb == 1 ? vec3(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b)) : c.rgb;\n"
         "  vec3 rgb = color.rgb * color.a + lin * (1.0 - color.a);\n"
         "  fragColor = vec4(srgb == 1 ? linearToSrgb(rgb) : rgb, color.a * color.a + c.a * (1.0 - color.a));\n"
         "}\n";
}

namespace {

const char* const kVertexShader =
    "#version 330 core\n"
    "// glint: a triangle covering the viewport.\n"
    "void main() {\n"
    "  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
    "  gl_Position = vec4(p, 0.0, 1.0);\n"
    "}\n";

unsigned texture(GLenum internal, GLenum format, GLenum type, int width, int height) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), width, height, 0, format, type, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  return t;
}

}  // namespace

OutlinePass::OutlinePass(int width, int height, const Outline& o, const glm::mat4& clipFromEye, Encoding encoding, float exposure)
    : width_(width), height_(height) {
  color_ = texture(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, width, height);
  surface_ = texture(GL_RGBA32F, GL_RGBA, GL_FLOAT, width, height);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, surface_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  checkGlError("outline framebuffer allocation");
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    fail("the outline's framebuffer (RGBA8 + RGBA32F + DEPTH_COMPONENT24) is incomplete");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  program_ = linkProgram("outline", kVertexShader, fragmentShader());
  glGenVertexArrays(1, &vao_);
  glUseProgram(program_);
  auto loc = [&](const char* name) { return glGetUniformLocation(program_, name); };
  glUniform1i(loc("colorTex"), 0);
  glUniform1i(loc("surfaceTex"), 1);
  glUniform1i(loc("mode"), o.mode == OutlineMode::Object ? 1 : 0);
  glUniform1f(loc("width"), o.width);
  glUniform1i(loc("radius"), int(std::floor(o.width)));
  glUniform1f(loc("depthThreshold"), o.depthThreshold);
  glUniform1f(loc("cosCrease"), float(std::cos(double(o.creaseAngle) * 3.14159265358979323846 / 180.0)));
  glUniform1f(loc("threshold"), o.threshold);
  glUniform4f(loc("color"), o.color.r * exposure, o.color.g * exposure, o.color.b * exposure, o.color.a);
  const glm::mat4 eyeFromClip(glm::inverse(glm::dmat4(clipFromEye)));
  glUniformMatrix4fv(loc("eyeFromClip"), 1, GL_FALSE, &eyeFromClip[0][0]);
  glUniform2f(loc("size"), float(width), float(height));
  glUniform1i(loc("srgb"), encoding == Encoding::Srgb ? 1 : 0);
  glUseProgram(0);
  checkGlError("outline program set-up");
}

OutlinePass::~OutlinePass() {
  glDeleteProgram(program_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteFramebuffers(1, &fbo_);
  glDeleteTextures(1, &color_);
  glDeleteTextures(1, &surface_);
  glDeleteRenderbuffers(1, &depth_);
}

void OutlinePass::bindScene() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

void OutlinePass::resolve(const Framebuffer& out) const {
  out.bind();
  glViewport(0, 0, width_, height_);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glUseProgram(program_);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, surface_);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, color_);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0);
  glUseProgram(0);
  glEnable(GL_DEPTH_TEST);
  checkGlError("outline pass");
}

}  // namespace glint::gl
