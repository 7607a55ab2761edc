// The GLSL of the lighting equation (src/shading/lighting_glsl.cpp, its uniforms from
// src/gl/glsl_layout.cpp) against glint::shade() (src/shading/lighting_model.cpp): the emitted
// shade() runs on the GL in a vertex shader, its results come back through transform feedback and
// must equal the C++ for random points, normals and lighting states covering every specialisation
// (directional or positional, spot, attenuated, local or infinite viewer, Blinn-Phong or Phong,
// single or separate specular, zero lights), and GGX (issue 11 §4) alone and beside the GL models.
#include "gl/egl_context.h"
#include "gl/gl_api.h"
#include "gl/glsl_layout.h"
#include "shading/lighting_glsl.h"

#include <glint/image.h>
#include <glint/lighting.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

namespace glint::gltest {
namespace {

using glsl::Dialect;

// Per channel. The GLSL and C++ evaluate the same formulas in float, but the GL's exp2, log2 and
// normalize are not correctly rounded (llvmpipe approximates exp2/log2 with polynomials), and a
// specular power of up to 128 amplifies a relative error of log2 128-fold. 2e-4 is under a
// twentieth of an 8-bit level.
constexpr float kMaxDiff = 2e-4f;
// GGX: D = a2 / (pi q^2) turns an error e in n.h into a relative error of up to 4 e / q, and q
// falls to a2 = roughness^4 at the peak of the lobe (4e-6 at the lowest roughness), so the GL's
// normalize() (not correctly rounded) costs the sharp lobes more than the GL models' powers. Seen
// on llvmpipe: 3.1e-4 at roughness 0.13, under 3e-5 at roughness 0.3 and above. The limit is a
// tenth of an 8-bit level.
constexpr float kGgxMaxDiff = 0.1f / 255.0f;

GLuint compile(GLenum type, const std::string& src) {
  GLuint s = glCreateShader(type);
  const char* text = src.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    ADD_FAILURE() << "compile failed: " << log << "\n" << src;
  }
  return s;
}

struct Sample {
  glm::vec3 p, n;
};

struct Case {
  LightingState state;
  PreparedMaterial material;
};

EyeLight randomLight(std::mt19937& rng, bool directional, bool spot, bool attenuated) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f), s(-1.0f, 1.0f);
  Light l;
  const glm::vec3 dir = glm::normalize(glm::vec3(s(rng), s(rng), s(rng)) + glm::vec3(0.0f, 0.0f, 0.3f));
  l.position = directional ? glm::vec4(dir * (0.5f + 2.0f * u(rng)), 0.0f)
                           : glm::vec4(4.0f * s(rng), 4.0f * s(rng), 4.0f * s(rng) - 2.0f, 1.0f) * (u(rng) < 0.3f ? 2.0f : 1.0f);
  l.ambient = {0.3f * u(rng), 0.3f * u(rng), 0.3f * u(rng), 1.0f};
  l.diffuse = {u(rng), u(rng), u(rng), 1.0f};
  l.specular = {u(rng), u(rng), u(rng), 1.0f};
  if (spot) {
    // Aim at the sample volume so that the cone boundary crosses it.
    l.spotDirection = glm::normalize(glm::vec3(s(rng), s(rng), -4.0f) - (directional ? -dir * 4.0f : glm::vec3(l.position) / l.position.w));
    const float r = u(rng);
    l.spotCutoff = r < 0.2f ? 90.0f : 5.0f + 80.0f * u(rng);
    l.spotExponent = r < 0.4f ? 0.0f : r < 0.5f ? 128.0f : 64.0f * u(rng);
  }
  if (attenuated) l.attenuation = {0.5f + u(rng), 0.3f * u(rng), 0.1f * u(rng)};
  return resolveLight(l, glm::mat4(1.0f));
}

Case randomCase(std::mt19937& rng, Reflection reflection, bool localViewer, bool separate, int lightCopies) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Case c;
  c.state.reflection = reflection;
  c.state.model.localViewer = localViewer;
  c.state.model.colorControl = separate ? ColorControl::SeparateSpecular : ColorControl::Single;
  c.state.model.ambient = {0.2f * u(rng), 0.2f * u(rng), 0.2f * u(rng), 1.0f};
  // Every specialisation: directional, directional spot, positional, attenuated, spot, attenuated spot.
  for (int copy = 0; copy < lightCopies; ++copy)
    for (auto [directional, spot, attenuated] : {std::tuple{true, false, false}, std::tuple{true, true, false},
                                                 std::tuple{false, false, false}, std::tuple{false, false, true},
                                                 std::tuple{false, true, false}, std::tuple{false, true, true}})
      c.state.lights.push_back(randomLight(rng, directional, spot, attenuated));
  Material m;
  m.ambient = {u(rng), u(rng), u(rng), 1.0f};
  m.diffuse = {u(rng), u(rng), u(rng), u(rng)};
  m.specular = {u(rng), u(rng), u(rng), 1.0f};
  m.emission = {0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng), 1.0f};
  const float r = u(rng);
  m.shininess = r < 0.15f ? 0.0f : r < 0.3f ? 128.0f : 100.0f * u(rng);
  c.material = prepareMaterial(c.state, m);
  return c;
}

std::vector<Sample> randomSamples(std::mt19937& rng, int n) {
  std::uniform_real_distribution<float> s(-1.0f, 1.0f);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    glm::vec3 nrm(s(rng), s(rng), s(rng));
    nrm = glm::length(nrm) > 1e-3f ? glm::normalize(nrm) : glm::vec3(0, 0, 1);
    out.push_back({{3.0f * s(rng), 3.0f * s(rng), -4.5f + 3.5f * s(rng)}, nrm});
  }
  return out;
}

// Runs `body` (GLSL statements over inputs `a`, `b`, assigning out0 and out1) on the GL for every
// sample; returns out0, out1 per sample. `declarations` precede main.
std::vector<glm::vec4> runVertexShader(Dialect dialect, const std::string& declarations, const std::string& body,
                                       const std::vector<Sample>& samples, const std::vector<glsl::UniformValue>& uniforms,
                                       std::size_t lightsSize, std::size_t materialsSize) {
  const std::string vs = glsl::versionHeader(dialect, false) + declarations +
                         "layout(location = 0) in vec3 a;\nlayout(location = 1) in vec3 b;\nout vec4 out0;\nout vec4 out1;\n"
                         "void main() {\n" + body + "  gl_Position = vec4(0.0);\n}\n";
  const std::string fs = glsl::versionHeader(dialect, true) + "out vec4 color;\nvoid main() { color = vec4(0.0); }\n";
  const GLuint prog = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(prog, v);
  glAttachShader(prog, f);
  const char* varyings[] = {"out0", "out1"};
  glTransformFeedbackVaryings(prog, 2, varyings, GL_INTERLEAVED_ATTRIBS);
  glLinkProgram(prog);
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(prog, sizeof log, nullptr, log);
    ADD_FAILURE() << "link failed: " << log << "\n" << vs;
    return {};
  }
  glUseProgram(prog);
  // Surfaceless contexts have no default framebuffer; drawing needs a complete one even with
  // rasterizer discard.
  gl::Framebuffer fbo(1, 1);
  fbo.bind();
  GLuint buffers[4];
  glGenBuffers(4, buffers);
  // Uniform blocks, from the same values the gl backend and `glint shaders` use.
  std::vector<std::uint8_t> lights(std::max<std::size_t>(lightsSize, 16), 0), materials(std::max<std::size_t>(materialsSize, 16), 0);
  for (const glsl::UniformValue& u : uniforms) {
    auto& dst = u.block == "Lights" ? lights : materials;
    std::memcpy(&dst[u.offset], u.value.data(), u.value.size() * sizeof(float));
  }
  if (lightsSize) {
    glUniformBlockBinding(prog, glGetUniformBlockIndex(prog, "Lights"), 0);
    glBindBuffer(GL_UNIFORM_BUFFER, buffers[0]);
    glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(lights.size()), lights.data(), GL_STATIC_DRAW);
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, buffers[0]);
  }
  if (materialsSize) {
    glUniformBlockBinding(prog, glGetUniformBlockIndex(prog, "Materials"), 1);
    glBindBuffer(GL_UNIFORM_BUFFER, buffers[1]);
    glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(materials.size()), materials.data(), GL_STATIC_DRAW);
    glBindBufferBase(GL_UNIFORM_BUFFER, 1, buffers[1]);
  }
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[2]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(samples.size() * sizeof(Sample)), samples.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Sample), nullptr);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Sample), reinterpret_cast<void*>(sizeof(glm::vec3)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  const std::size_t outBytes = samples.size() * 2 * sizeof(glm::vec4);
  glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffers[3]);
  glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(outBytes), nullptr, GL_STATIC_READ);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffers[3]);
  glEnable(GL_RASTERIZER_DISCARD);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, GLsizei(samples.size()));
  glEndTransformFeedback();
  glDisable(GL_RASTERIZER_DISCARD);
  std::vector<glm::vec4> out(samples.size() * 2);
  const void* mapped = glMapBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, GLsizeiptr(outBytes), GL_MAP_READ_BIT);
  EXPECT_NE(mapped, nullptr);
  if (mapped) std::memcpy(out.data(), mapped, outBytes);
  glUnmapBuffer(GL_TRANSFORM_FEEDBACK_BUFFER);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  glBindVertexArray(0);
  glDeleteVertexArrays(1, &vao);
  glDeleteBuffers(4, buffers);
  glDeleteShader(v);
  glDeleteShader(f);
  glDeleteProgram(prog);
  return out;
}

// shade() of the case on the GL for every sample, held against the C++; returns the largest difference.
float compareShade(Dialect dialect, const Case& c, const std::vector<Sample>& samples, const std::string& label) {
  const glsl::LightingShape shape = glsl::shapeOf(c.state);
  const std::string decl = glsl::lightingDeclarations(shape, dialect, 1, false) + glsl::shadeFunction(shape);
  std::vector<glsl::UniformValue> uniforms = glsl::lightUniforms(c.state, dialect);
  for (auto& u : glsl::materialUniforms({c.material}, {}, 1, c.state.lights.size(), dialect)) uniforms.push_back(u);
  const std::vector<glm::vec4> gl =
      runVertexShader(dialect, decl, "  LitColor c = shade(frontMaterial[0], a, b);\n  out0 = c.primary;\n  out1 = c.secondary;\n",
                      samples, uniforms, c.state.lights.size() * glsl::lightStride(),
                      glsl::materialBlockSize(1, c.state.lights.size(), false));
  if (gl.size() != samples.size() * 2) return INFINITY;
  float worst = 0.0f;
  std::size_t worstAt = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const LitColor want = shade(c.state, c.material, samples[i].p, samples[i].n);
    for (int k = 0; k < 4; ++k) {
      const float d = std::max(std::abs(gl[2 * i][k] - want.primary[k]), std::abs(gl[2 * i + 1][k] - want.secondary[k]));
      if (!(d <= worst)) {
        worst = d;
        worstAt = i;
      }
    }
  }
  const LitColor w = shade(c.state, c.material, samples[worstAt].p, samples[worstAt].n);
  EXPECT_LE(worst, kMaxDiff) << label << ": sample " << worstAt << " GLSL primary (" << gl[2 * worstAt].r << ", "
                             << gl[2 * worstAt].g << ", " << gl[2 * worstAt].b << ", " << gl[2 * worstAt].a
                             << ") secondary (" << gl[2 * worstAt + 1].r << ", " << gl[2 * worstAt + 1].g << ", "
                             << gl[2 * worstAt + 1].b << ") C++ primary (" << w.primary.r << ", " << w.primary.g << ", "
                             << w.primary.b << ", " << w.primary.a << ") secondary (" << w.secondary.r << ", "
                             << w.secondary.g << ", " << w.secondary.b << ")";
  return worst;
}

// shade() on the GL for scene materials `ms` (any reflection models) in one program whose shape
// holds every model they use, each material k through frontMaterial[k] with its model rows, held
// against the C++ shade(); returns the largest difference.
float compareMaterials(Dialect dialect, const LightingState& state, const std::vector<Material>& ms,
                       const std::vector<Sample>& samples, const std::string& label) {
  glsl::LightingShape shape = glsl::shapeOf(state);
  std::vector<PreparedMaterial> cpu, gpu;
  std::vector<glsl::ModelRows> rows;
  shape.blinnPhong = shape.phong = shape.ggx = false;
  for (const Material& m : ms) {
    cpu.push_back(prepareMaterial(state, m));
    shape.use(cpu.back().reflection);
    rows.push_back(glsl::modelRows(state, m, cpu.back().reflection));
    gpu.push_back(cpu.back().reflection == Reflection::Ggx ? glsl::ggxLightTerms(state, rows.back()) : cpu.back());
  }
  const int count = int(ms.size());
  const std::string decl = glsl::lightingDeclarations(shape, dialect, count, false) + glsl::shadeFunction(shape);
  std::vector<glsl::UniformValue> uniforms = glsl::lightUniforms(state, dialect);
  for (auto& u : glsl::materialUniforms(gpu, {}, count, state.lights.size(), dialect, shape.modelRows() ? &rows : nullptr))
    uniforms.push_back(u);
  float worst = 0.0f;
  for (int k = 0; k < count; ++k) {
    const std::string body = "  LitColor c = shade(frontMaterial[" + std::to_string(k) +
                             "], a, b);\n  out0 = c.primary;\n  out1 = c.secondary;\n";
    const std::vector<glm::vec4> gl =
        runVertexShader(dialect, decl, body, samples, uniforms, state.lights.size() * glsl::lightStride(),
                        glsl::materialBlockSize(count, state.lights.size(), false, false, shape.modelRows()));
    if (gl.size() != samples.size() * 2) return INFINITY;
    float worstHere = 0.0f;
    std::size_t at = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const LitColor want = shade(state, cpu[k], samples[i].p, samples[i].n);
      for (int j = 0; j < 4; ++j) {
        const float d = std::max(std::abs(gl[2 * i][j] - want.primary[j]), std::abs(gl[2 * i + 1][j] - want.secondary[j]));
        if (!(d <= worstHere)) worstHere = d, at = i;
      }
    }
    const LitColor w = shade(state, cpu[k], samples[at].p, samples[at].n);
    const float limit = cpu[k].reflection == Reflection::Ggx ? kGgxMaxDiff : kMaxDiff;
    EXPECT_LE(worstHere, limit) << label << " material " << k << ": sample " << at << " GLSL primary ("
                                   << gl[2 * at].r << ", " << gl[2 * at].g << ", " << gl[2 * at].b << ", " << gl[2 * at].a
                                   << ") secondary (" << gl[2 * at + 1].r << ", " << gl[2 * at + 1].g << ", "
                                   << gl[2 * at + 1].b << ") C++ primary (" << w.primary.r << ", " << w.primary.g << ", "
                                   << w.primary.b << ", " << w.primary.a << ") secondary (" << w.secondary.r << ", "
                                   << w.secondary.g << ", " << w.secondary.b << ")";
    worst = std::max(worst, worstHere);
  }
  return worst;
}

// A GGX material with random metallic-roughness values (roughness 0 now and then: raised to
// kGgxMinRoughness) and GL terms that GGX must not read.
Material randomGgxMaterial(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Material m;
  m.reflection = Reflection::Ggx;
  PbrMaterial p;
  p.baseColor = {u(rng), u(rng), u(rng), u(rng)};
  p.metallic = u(rng) < 0.3f ? 1.0f : u(rng);
  p.roughness = u(rng) < 0.1f ? 0.0f : u(rng);
  p.emissive = {0.05f * u(rng), 0.05f * u(rng), 0.05f * u(rng)};
  p.ao = u(rng);
  m.pbr = p;
  m.ambient = {0.9f, 0.1f, 0.5f, 1.0f};
  m.diffuse = {0.1f, 0.9f, 0.3f, 0.25f};
  m.emission = {0.3f, 0.0f, 0.0f, 1.0f};
  m.shininess = 10.0f;
  return m;
}

// Lights bright enough that GGX's values spread over [0, 1] (the GL lights' products carry
// d_l * intensity; a point light 3 units away needs about 10).
LightingState ggxState(std::mt19937& rng, bool localViewer, bool separate, int lightCopies) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  LightingState s = randomCase(rng, Reflection::BlinnPhong, localViewer, separate, lightCopies).state;
  std::vector<EyeLight> lights;
  for (EyeLight l : s.lights) {
    l.intensity = l.directional ? 0.5f + 2.0f * u(rng) : 2.0f + 20.0f * u(rng);
    lights.push_back(l);
  }
  s.lights = lights;
  return s;
}

gl::EglContext& coreContext() {
  static gl::EglContext context(gl::Api::GlCore33);
  context.makeCurrent();
  return context;
}

TEST(LightingGlsl, ShadeMatchesTheCxxForEverySpecialisation) {
  coreContext();
  std::mt19937 rng(20261214);
  float worst = 0.0f;
  int cases = 0;
  for (Reflection reflection : {Reflection::BlinnPhong, Reflection::Phong})
    for (bool localViewer : {false, true})
      for (bool separate : {false, true})
        for (int seed = 0; seed < 4; ++seed) {
          const Case c = randomCase(rng, reflection, localViewer, separate, 1 + seed % 2);
          const std::vector<Sample> samples = randomSamples(rng, 2048);
          const std::string label = std::string(reflection == Reflection::BlinnPhong ? "blinn-phong" : "phong") +
                                    (localViewer ? " local" : " infinite") + (separate ? " separate" : " single") +
                                    " seed " + std::to_string(seed);
          worst = std::max(worst, compareShade(Dialect::Glsl330, c, samples, label));
          ++cases;
        }
  std::printf("[ stats    ] %d lighting states x 2048 samples: largest |GLSL - C++| %.3g\n", cases, worst);
}

TEST(LightingGlsl, ShadeWithoutLightsIsTheSceneColour) {
  coreContext();
  std::mt19937 rng(7);
  Case c = randomCase(rng, Reflection::BlinnPhong, false, true, 1);
  c.state.lights.clear();
  Material m;
  m.emission = {0.3f, 0.2f, 0.1f, 1.0f};
  c.material = prepareMaterial(c.state, m);
  compareShade(Dialect::Glsl330, c, randomSamples(rng, 64), "no lights");
}

// A light whose position and normal make the specular base exactly 0 or negative, points on the
// cone boundary of a 90-degree spot, and shininess 0 (x^0 = 1, also for x = 0).
TEST(LightingGlsl, EdgeCasesMatch) {
  coreContext();
  Case c;
  Light spot;
  spot.position = {0.0f, 0.0f, 0.0f, 1.0f};
  spot.spotDirection = {0.0f, 0.0f, -1.0f};
  spot.spotCutoff = 90.0f;
  c.state.lights.push_back(resolveLight(spot, glm::mat4(1.0f)));
  Light dir;
  dir.position = {0.0f, 1.0f, 0.0f, 0.0f};
  c.state.lights.push_back(resolveLight(dir, glm::mat4(1.0f)));
  Material m;
  m.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  m.shininess = 0.0f;
  c.material = prepareMaterial(c.state, m);
  const std::vector<Sample> samples = {{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}},   // on the cone boundary
                                       {{0.0f, 0.0f, -2.0f}, {1.0f, 0.0f, 0.0f}},  // n.L = 0 for the spot
                                       {{0.0f, 0.0f, -2.0f}, {0.0f, -1.0f, 0.0f}},  // facing away from both
                                       {{0.0f, 0.0f, -2.0f}, {0.0f, 0.0f, 1.0f}}};
  for (Reflection r : {Reflection::BlinnPhong, Reflection::Phong})
    for (bool local : {false, true}) {
      c.state.reflection = r;
      c.state.model.localViewer = local;
      compareShade(Dialect::Glsl330, c, samples, "edge cases");
    }
}

TEST(LightingGlsl, SrgbAndCombineMatch) {
  coreContext();
  std::vector<Sample> samples;
  for (int i = 0; i <= 1000; ++i) {
    const float x = float(i) / 1000.0f;
    samples.push_back({{x, x * 0.01f, 1.2f * x - 0.1f}, {0.7f * x, 1.0f - x, 0.5f}});
  }
  const std::vector<glm::vec4> gl = runVertexShader(
      Dialect::Glsl330, glsl::srgbFunction() + glsl::litColorDeclaration() + glsl::combineFunction(),
      "  out0 = vec4(linearToSrgb(a), 0.0);\n  out1 = combine(LitColor(vec4(a, b.x), vec4(b, 0.0)));\n", samples, {}, 0, 0);
  ASSERT_EQ(gl.size(), samples.size() * 2);
  float worst = 0.0f;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(gl[2 * i][k] - linearToSrgb(samples[i].p[k])));
    LitColor c{glm::vec4(samples[i].p, samples[i].n.x), glm::vec4(samples[i].n, 0.0f)};
    const glm::vec4 want = combine(c);
    for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(gl[2 * i + 1][k] - want[k]));
  }
  EXPECT_LE(worst, kMaxDiff);
}

// GLSL ES 3.00 through an OpenGL ES 3 context (transform feedback exists there too).
TEST(LightingGlsl, Essl300ShadeMatchesTheCxx) {
  gl::EglContext es(gl::Api::Gles3);
  std::mt19937 rng(300);
  for (Reflection reflection : {Reflection::BlinnPhong, Reflection::Phong})
    for (bool local : {false, true}) {
      const Case c = randomCase(rng, reflection, local, local, 1);
      compareShade(Dialect::Essl300, c, randomSamples(rng, 1024), "300 es");
    }
  const LightingState state = ggxState(rng, false, true, 1);
  compareMaterials(Dialect::Essl300, state, {randomGgxMaterial(rng), randomGgxMaterial(rng)}, randomSamples(rng, 1024),
                   "300 es ggx");
}

// GGX (issue 11 §4): the generated shadeGgx against the C++ shadeGgx over every light
// specialisation, both colour controls and both viewer models (GGX ignores the viewer model).
TEST(LightingGlsl, GgxMatchesTheCxx) {
  coreContext();
  std::mt19937 rng(2026122311);
  float worst = 0.0f;
  for (bool localViewer : {false, true})
    for (bool separate : {false, true})
      for (int seed = 0; seed < 3; ++seed) {
        const LightingState state = ggxState(rng, localViewer, separate, 1 + seed % 2);
        const std::vector<Material> ms = {randomGgxMaterial(rng), randomGgxMaterial(rng), randomGgxMaterial(rng)};
        const std::string label = std::string("ggx") + (localViewer ? " local" : " infinite") +
                                  (separate ? " separate" : " single") + " seed " + std::to_string(seed);
        worst = std::max(worst, compareMaterials(Dialect::Glsl330, state, ms, randomSamples(rng, 2048), label));
      }
  std::printf("[ stats    ] GGX: 12 lighting states x 3 materials x 2048 samples: largest |GLSL - C++| %.3g\n", worst);
}

// A program holding Blinn-Phong, Phong and GGX materials picks each material's model by its
// Material.pbr.w; the GL models keep their exact values beside GGX.
TEST(LightingGlsl, MixedModelsPickEachMaterialsOwn) {
  coreContext();
  std::mt19937 rng(31);
  for (bool localViewer : {false, true}) {
    const LightingState state = ggxState(rng, localViewer, true, 1);
    Material blinn = randomGgxMaterial(rng), phong = randomGgxMaterial(rng);
    blinn.reflection = Reflection::BlinnPhong;
    phong.reflection = Reflection::Phong;
    blinn.specular = phong.specular = {0.8f, 0.7f, 0.6f, 1.0f};
    compareMaterials(Dialect::Glsl330, state, {blinn, randomGgxMaterial(rng), phong}, randomSamples(rng, 1024),
                     localViewer ? "mixed local" : "mixed infinite");
    // Blinn-Phong and Phong alone (no GGX) also share a program through the model rows.
    compareMaterials(Dialect::Glsl330, state, {phong, blinn}, randomSamples(rng, 512), "blinn-phong and phong");
  }
}

TEST(LightingGlsl, GgxEdgeCasesMatch) {
  coreContext();
  LightingState state;
  Light head;  // directional along +z: n = v = L at the centre sample
  head.intensity = 1.0f;
  state.lights.push_back(resolveLight(head, glm::mat4(1.0f)));
  Light point;
  point.position = {0.0f, 1.2f, -2.4f, 1.0f};
  point.intensity = 2.0f;
  state.lights.push_back(resolveLight(point, glm::mat4(1.0f)));
  Material m;
  m.reflection = Reflection::Ggx;
  PbrMaterial p;
  p.baseColor = {0.8f, 0.3f, 0.2f, 1.0f};
  p.roughness = 0.0f;  // raised to kGgxMinRoughness: the sharpest lobe
  m.pbr = p;
  Material rough = m;
  rough.pbr->roughness = 1.0f;
  rough.pbr->metallic = 1.0f;
  const std::vector<Sample> samples = {{{0.0f, 0.0f, -4.0f}, {0.0f, 0.0f, 1.0f}},   // n = v = L of the directional light
                                       {{0.0f, 0.0f, -4.0f}, {0.0f, 0.0f, -1.0f}},  // facing away from the eye and light
                                       {{0.0f, 0.0f, -4.0f}, {0.0f, 0.6f, -0.8f}},  // n.v < 0, n.L > 0 for the point
                                       {{0.0f, 0.0f, -4.0f}, {1.0f, 0.0f, 0.0f}}};  // n.L = 0 for both
  compareMaterials(Dialect::Glsl330, state, {m, rough}, samples, "ggx edge cases");
}

// GLSL ES 1.00 has no transform feedback: its declarations and shade() must compile in an
// OpenGL ES 2 context (the images are compared by the export round trip).
TEST(LightingGlsl, Essl100Compiles) {
  gl::EglContext es(gl::Api::Gles2);
  std::mt19937 rng(100);
  for (bool twoSide : {false, true}) {
    const Case c = randomCase(rng, Reflection::Phong, true, true, 2);
    const glsl::LightingShape shape = glsl::shapeOf(c.state);
    const std::string src = glsl::versionHeader(Dialect::Essl100, false) +
                            glsl::lightingDeclarations(shape, Dialect::Essl100, 3, twoSide) + glsl::shadeFunction(shape) +
                            "attribute vec3 a;\nvarying vec4 c;\nvoid main() {\n  c = shade(frontMaterial[2], a, a).primary;\n"
                            "  gl_Position = vec4(a, 1.0);\n}\n";
    const GLuint s = compile(GL_VERTEX_SHADER, src);
    glDeleteShader(s);
  }
  // With GGX and Phong materials: both shade functions and the model rows.
  const LightingState state = ggxState(rng, true, false, 1);
  glsl::LightingShape shape = glsl::shapeOf(state);
  shape.use(Reflection::Ggx);
  shape.use(Reflection::Phong);
  const std::string src = glsl::versionHeader(Dialect::Essl100, false) +
                          glsl::lightingDeclarations(shape, Dialect::Essl100, 2, true) + glsl::shadeFunction(shape) +
                          "attribute vec3 a;\nvarying vec4 c;\nvoid main() {\n  c = shade(backMaterial[1], a, a).primary;\n"
                          "  gl_Position = vec4(a, 1.0);\n}\n";
  glDeleteShader(compile(GL_VERTEX_SHADER, src));
}

}  // namespace
}  // namespace glint::gltest
