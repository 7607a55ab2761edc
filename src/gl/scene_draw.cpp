// The scene's generated GLSL 3.30 programs fed the same matrices and per-vertex data as the
// software rasterizer, drawn in the current context.
#include "gl/scene_draw.h"

#include <glint/error.h>
#include <glint/image.h>

#include "gl/egl_context.h"
#include "gl/gl_api.h"
#include "gl/gl_program.h"

#include <algorithm>
#include <cstring>

namespace glint::gl {

namespace {

// Binds a uniform block to its binding point and checks that GL's std140 size is the generator's.
void bindBlock(GLuint prog, const char* name, GLuint binding, std::size_t expectedSize) {
  const GLuint index = glGetUniformBlockIndex(prog, name);
  if (index == GL_INVALID_INDEX) return;  // optimized away (unused)
  glUniformBlockBinding(prog, index, binding);
  GLint size = 0;
  glGetActiveUniformBlockiv(prog, index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
  GLINT_CHECK(std::size_t(size) == expectedSize);
}

// Copies block members into a std140 buffer image at their offsets.
void pack(std::vector<std::uint8_t>& buffer, std::size_t base, const std::vector<glsl::UniformValue>& values,
          const char* block) {
  for (const glsl::UniformValue& u : values) {
    if (u.block != block) continue;
    const std::size_t bytes = u.value.size() * sizeof(float);
    GLINT_CHECK(base + u.offset + bytes <= buffer.size());
    std::memcpy(&buffer[base + u.offset], u.value.data(), bytes);
  }
}

void uploadUniformBuffer(GLuint& ubo, const std::vector<std::uint8_t>& data) {
  if (data.empty()) return;
  if (!ubo) glGenBuffers(1, &ubo);
  glBindBuffer(GL_UNIFORM_BUFFER, ubo);
  glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(data.size()), data.data(), GL_DYNAMIC_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
}

}  // namespace

SceneDraw::SceneDraw(const Scene& scene) : scene_(scene) { build(); }

SceneDraw::~SceneDraw() {
  for (auto& [text, prog] : programCache_) glDeleteProgram(prog);
  for (auto& [key, m] : meshes_) release(m);
  if (lightsUbo_) glDeleteBuffers(1, &lightsUbo_);
  if (materialsUbo_) glDeleteBuffers(1, &materialsUbo_);
}

void SceneDraw::update(const Scene& scene) {
  scene_ = scene;
  build();
}

void SceneDraw::build() {
  // The generated shade() is straight-line code per light: its compile time grows with the light
  // count (llvmpipe: 6 s for 100 lights), so past kMaxGlLights a scene is refused, not hung.
  const auto enabled = std::count_if(scene_.lights.begin(), scene_.lights.end(), [](const Light& l) { return l.enabled; });
  if (std::size_t(enabled) > kMaxGlLights)
    fail("the gl backend draws at most " + std::to_string(kMaxGlLights) + " enabled lights (its shaders are specialised per light); this scene has " +
         std::to_string(enabled) + ": use --backend raster");
  shaders_ = generateSceneShaders(scene_, Dialect::Glsl330);

  GLint maxBlock = 0, alignment = 1;
  glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &maxBlock);
  glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &alignment);

  // Programs: reuse those whose text is unchanged, link the new ones, drop the rest.
  std::map<std::string, unsigned> cache;
  programs_.clear();
  for (const ProgramText& p : shaders_.programs) {
    for (std::size_t size : {p.lightsBlockSize, p.materialsBlockSize})
      if (size > std::size_t(maxBlock))
        fail("the " + p.name + " program needs a " + std::to_string(size) + "-byte uniform block; this GL allows " +
             std::to_string(maxBlock) + " (GL_MAX_UNIFORM_BLOCK_SIZE): fewer lights or mesh materials");
    std::string key = p.vertex + "\n//--\n" + p.fragment;
    unsigned id = 0;
    if (auto it = programCache_.find(key); it != programCache_.end()) {
      id = it->second;
      programCache_.erase(it);
    } else if (auto jt = cache.find(key); jt != cache.end()) {
      id = jt->second;
    } else {
      id = linkProgram(p.name, p.vertex, p.fragment);
      bindBlock(id, "Lights", kLightsBinding, p.lightsBlockSize);
      bindBlock(id, "Materials", kMaterialsBinding, p.materialsBlockSize);
    }
    cache.emplace(std::move(key), id);
    programs_.push_back(id);
  }
  for (auto& [text, prog] : programCache_) glDeleteProgram(prog);
  programCache_ = std::move(cache);

  // The lights: one block shared by every program.
  // (A scene with lights but nothing to draw has no programs, and needs no block.)
  // (Nor does one whose objects are all unlit: unlit programs read no block.)
  std::size_t lightsBlockSize = 0;
  for (const ProgramText& p : shaders_.programs) lightsBlockSize = std::max(lightsBlockSize, p.lightsBlockSize);
  if (!shaders_.lights.empty() && lightsBlockSize > 0) {
    std::vector<std::uint8_t> data(lightsBlockSize, 0);
    pack(data, 0, shaders_.lights, "Lights");
    uploadUniformBuffer(lightsUbo_, data);
  }

  // Materials: one Materials block per object, at aligned offsets of one buffer; meshes uploaded
  // once, kept while some object draws them.
  std::vector<std::uint8_t> materialData;
  std::map<MeshKey, MeshBuffers> meshes;
  draws_.clear();
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const Object& o = scene_.objects[i];
    const ObjectUniforms& u = shaders_.objects[i];
    const Mesh* mesh = o.mesh.get();
    if (!mesh || mesh->indices.size() < 3) continue;
    const bool lit = shaders_.programs[u.program].lit;
    if (lit && mesh->normals.size() != mesh->positions.size())
      fail("object '" + o.name + "': its mesh has " + std::to_string(mesh->normals.size()) + " normals for " +
           std::to_string(mesh->positions.size()) + " positions");
    ObjectDraw d;
    d.program = u.program;
    const std::size_t blockSize = shaders_.programs[u.program].materialsBlockSize;
    const std::size_t at = (materialData.size() + std::size_t(alignment) - 1) / std::size_t(alignment) * std::size_t(alignment);
    materialData.resize(at + blockSize, 0);
    pack(materialData, at, u.uniforms, "Materials");
    d.materialsOffset = long(at);
    for (const glsl::UniformValue& v : u.uniforms)
      if (v.block.empty()) d.uniforms.push_back({glGetUniformLocation(programs_[u.program], v.name.c_str()), &v});
    const bool colorMaterial = shaders_.programs[u.program].colorMaterial;
    d.constantColor = (!lit || colorMaterial) && !u.meshColors;
    d.color = u.color;
    const bool colors = colorMaterial && u.meshColors;
    const MeshLayout layout = lit ? (u.meshMaterials ? (colors ? MeshLayout::LitMaterialsColors : MeshLayout::LitMaterials)
                                                     : (colors ? MeshLayout::LitColors : MeshLayout::Lit))
                                  : (u.meshColors ? MeshLayout::UnlitColors : MeshLayout::Unlit);
    const MeshKey key{mesh, layout};
    auto found = meshes.find(key);
    if (found == meshes.end()) {
      if (auto old = meshes_.find(key); old != meshes_.end()) {
        found = meshes.emplace(key, std::move(old->second)).first;
        meshes_.erase(old);
      } else {
        found = meshes.emplace(key, upload(o.mesh, layout)).first;
      }
    }
    d.vao = found->second.vao;
    d.count = found->second.count;
    draws_.push_back(std::move(d));
  }
  for (auto& [key, m] : meshes_) release(m);
  meshes_ = std::move(meshes);
  uploadUniformBuffer(materialsUbo_, materialData);

  glm::vec4 bg = scene_.image.background;
  // The shaders encode their output; the clear colour is encoded the same way (the rasterizer's
  // background), and GL converts it to 8 bits with the same rounding. A framebuffer of exposed
  // values (every object unlit) has its background exposed too.
  if (const float e = shaders_.framebufferExposure; e != 1.0f) bg = glm::vec4(glm::vec3(bg) * e, bg.a);
  const bool srgb = scene_.image.encoding == Encoding::Srgb;
  const glm::vec4 c = srgb ? glm::vec4(linearToSrgb(bg.r), linearToSrgb(bg.g), linearToSrgb(bg.b), bg.a) : bg;
  for (int k = 0; k < 4; ++k) clearColor_[k] = c[k];
  checkGlError("set-up");
}

SceneDraw::MeshBuffers SceneDraw::upload(const std::shared_ptr<const Mesh>& shared, MeshLayout layout) {
  const Mesh& mesh = *shared;
  MeshBuffers m;
  m.mesh = shared;
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  auto arrayBuffer = [&](const void* data, std::size_t bytes, GLuint location, GLint components) {
    GLuint b = 0;
    glGenBuffers(1, &b);
    m.buffers.push_back(b);
    glBindBuffer(GL_ARRAY_BUFFER, b);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
    glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(location);
  };
  arrayBuffer(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3), kPositionLocation, 3);
  const bool litLayout = layout != MeshLayout::Unlit && layout != MeshLayout::UnlitColors;
  const bool materialLayout = layout == MeshLayout::LitMaterials || layout == MeshLayout::LitMaterialsColors;
  if (litLayout) arrayBuffer(mesh.normals.data(), mesh.normals.size() * sizeof(glm::vec3), kNormalLocation, 3);
  if (materialLayout) {
    std::vector<float> index(mesh.vertexMaterial.begin(), mesh.vertexMaterial.end());
    arrayBuffer(index.data(), index.size() * sizeof(float), kMaterialIndexLocation, 1);
  }
  if (layout == MeshLayout::UnlitColors || layout == MeshLayout::LitColors || layout == MeshLayout::LitMaterialsColors)
    arrayBuffer(mesh.colors.data(), mesh.colors.size() * sizeof(glm::vec4), kColorLocation, 4);
  GLuint ebo = 0;
  glGenBuffers(1, &ebo);
  m.buffers.push_back(ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(std::uint32_t)), mesh.indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  checkGlError("vertex buffer upload");
  m.count = int(mesh.indices.size() / 3 * 3);
  return m;
}

void SceneDraw::release(MeshBuffers& m) {
  if (!m.buffers.empty()) glDeleteBuffers(GLsizei(m.buffers.size()), m.buffers.data());
  if (m.vao) glDeleteVertexArrays(1, &m.vao);
  m.buffers.clear();
  m.vao = 0;
}

void SceneDraw::draw(bool wireframe) {
  // Fixed state, as the rasterizer defines it.
  glViewport(0, 0, scene_.image.width, scene_.image.height);
  glDepthRange(0.0, 1.0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);  // glint writes exact rounded values; dithering may perturb them
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_FRAMEBUFFER_SRGB);
  glDisable(GL_MULTISAMPLE);
  glFrontFace(GL_CCW);
  glProvokingVertex(GL_LAST_VERTEX_CONVENTION);  // flat: the last vertex of each triangle (§2.14.7)
  glVertexAttrib1f(kMaterialIndexLocation, 0.0f);  // objects without mesh materials: material 0

  glClearColor(clearColor_[0], clearColor_[1], clearColor_[2], clearColor_[3]);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (lightsUbo_) glBindBufferBase(GL_UNIFORM_BUFFER, kLightsBinding, lightsUbo_);

  // render.polygon_mode (§3.5.4), or the viewer's wireframe (lines on both faces). The core
  // profile's glPolygonMode takes GL_FRONT_AND_BACK only, so different modes for the two faces
  // are two passes, each culling the other face: the same fragments as one compatibility-profile
  // pass, except that where a front and a back primitive reach a pixel at exactly equal depth the
  // front one wins (in one pass, the one drawn first).
  const PolygonModes modes = wireframe ? PolygonModes{PolygonMode::Line, PolygonMode::Line} : scene_.render.polygonMode;
  auto glMode = [](PolygonMode m) { return m == PolygonMode::Line ? GL_LINE : m == PolygonMode::Point ? GL_POINT : GL_FILL; };
  const Cull cull = scene_.render.cull;
  if (modes.front == modes.back) {
    glPolygonMode(GL_FRONT_AND_BACK, glMode(modes.front));
    setCull(cull);
    drawObjects();
  } else {
    if (cull != Cull::Front) {
      glPolygonMode(GL_FRONT_AND_BACK, glMode(modes.front));
      setCull(Cull::Back);
      drawObjects();
    }
    if (cull != Cull::Back) {
      glPolygonMode(GL_FRONT_AND_BACK, glMode(modes.back));
      setCull(Cull::Front);
      drawObjects();
    }
  }
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  checkGlError("draw");
}

void SceneDraw::setCull(Cull cull) {
  switch (cull) {
    case Cull::None: glDisable(GL_CULL_FACE); break;
    case Cull::Back:
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      break;
    case Cull::Front:
      glEnable(GL_CULL_FACE);
      glCullFace(GL_FRONT);
      break;
  }
}

void SceneDraw::drawObjects() {
  std::size_t current = SIZE_MAX;
  for (const ObjectDraw& d : draws_) {
    if (d.program != current) {
      glUseProgram(programs_[d.program]);
      current = d.program;
    }
    for (const PlainUniform& u : d.uniforms) {
      if (u.location < 0) continue;
      const float* v = u.value->value.data();
      if (u.value->type == "mat4")
        glUniformMatrix4fv(u.location, 1, GL_FALSE, v);
      else if (u.value->type == "mat3")
        glUniformMatrix3fv(u.location, 1, GL_FALSE, v);
      else
        glUniform4fv(u.location, 1, v);
    }
    const std::size_t size = shaders_.programs[d.program].materialsBlockSize;
    if (size)
      glBindBufferRange(GL_UNIFORM_BUFFER, kMaterialsBinding, materialsUbo_, GLintptr(d.materialsOffset), GLsizeiptr(size));
    // The current value of a disabled attribute is context state, not the VAO's: set per object.
    if (d.constantColor) glVertexAttrib4fv(kColorLocation, &d.color[0]);
    glBindVertexArray(d.vao);
    glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace glint::gl
