// The scene's generated GLSL 3.30 programs fed the same matrices and per-vertex data as the
// software rasterizer, drawn in the current context.
#include "gl/scene_draw.h"

#include <glint/error.h>
#include <glint/image.h>

#include "gl/egl_context.h"
#include "gl/gl_api.h"
#include "gl/gl_program.h"
#include "gl/light_clusters.h"
#include "raster/shadow_maps.h"

#include <algorithm>
#include <cfloat>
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

GLint glFilter(TextureFilter f) {
  switch (f) {
    case TextureFilter::Nearest: return GL_NEAREST;
    case TextureFilter::Linear: return GL_LINEAR;
    case TextureFilter::NearestMipmapNearest: return GL_NEAREST_MIPMAP_NEAREST;
    case TextureFilter::LinearMipmapNearest: return GL_LINEAR_MIPMAP_NEAREST;
    case TextureFilter::NearestMipmapLinear: return GL_NEAREST_MIPMAP_LINEAR;
    case TextureFilter::LinearMipmapLinear: return GL_LINEAR_MIPMAP_LINEAR;
  }
  return GL_LINEAR;
}
GLint glWrap(TextureWrap w) {
  switch (w) {
    case TextureWrap::Repeat: return GL_REPEAT;
    case TextureWrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
  }
  return GL_REPEAT;
}

// The texture object's sampling state from a material's Texture (§3.8.4), set at each bind: one
// image may be sampled differently by two materials.
// glAlphaFunc's reference for a material of an object: its cutoff under mask, else one that
// never discards.
float cutoffOf(const Object& o, std::size_t material) {
  const Material& m = o.useMeshMaterials && o.mesh && material < o.mesh->materials.size() ? o.mesh->materials[material] : o.material;
  return m.alphaMode == AlphaMode::Mask ? m.alphaCutoff : kNoAlphaTest;
}

void setTextureParameters(const Texture& t) {
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, glFilter(t.minFilter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, t.magFilter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(t.wrapS));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(t.wrapT));
}

}  // namespace

SceneDraw::SceneDraw(const Scene& scene, bool surface) : scene_(scene), surface_(surface) { build(); }

SceneDraw::~SceneDraw() {
  for (auto& [text, prog] : programCache_) glDeleteProgram(prog);
  for (auto& [key, m] : meshes_) release(m);
  for (auto& [key, t] : textures_) glDeleteTextures(1, &t.id);
  if (lightsUbo_) glDeleteBuffers(1, &lightsUbo_);
  if (materialsUbo_) glDeleteBuffers(1, &materialsUbo_);
  if (shadowTexture_) glDeleteTextures(1, &shadowTexture_);
  if (shadowFbo_) glDeleteFramebuffers(1, &shadowFbo_);
  if (shadowDepth_) glDeleteRenderbuffers(1, &shadowDepth_);
  if (depthProgram_) glDeleteProgram(depthProgram_);
  glDeleteTextures(3, clusterTextures_);
  glDeleteBuffers(3, clusterBuffers_);
  if (materialTable_) glDeleteTextures(1, &materialTable_);
  if (materialTableBuffer_) glDeleteBuffers(1, &materialTableBuffer_);
  if (gbufferFbo_) glDeleteFramebuffers(1, &gbufferFbo_);
  glDeleteTextures(4, gbufferTargets_);
  if (gbufferDepth_) glDeleteRenderbuffers(1, &gbufferDepth_);
  if (emptyVao_) glDeleteVertexArrays(1, &emptyVao_);
}

void SceneDraw::update(const Scene& scene) {
  scene_ = scene;
  build();
}

void SceneDraw::build() {
  // The generated shade() is straight-line code per light: its compile time grows with the light
  // count (llvmpipe: 6 s for 100 lights), so past kMaxGlLights a scene is refused, not hung.
  // Clustered and deferred loop over a light table instead (any number, up to the format's limit).
  const auto enabled = std::count_if(scene_.lights.begin(), scene_.lights.end(), [](const Light& l) { return l.enabled; });
  const bool clustered = scene_.render.gl.lighting != GlLighting::Forward;
  if (!clustered && std::size_t(enabled) > kMaxGlLights)
    fail("render.gl.lighting \"forward\" draws at most " + std::to_string(kMaxGlLights) +
         " enabled lights (its shaders are specialised per light); this scene has " + std::to_string(enabled) +
         ": set render.gl.lighting \"clustered\" (or \"deferred\"), or use --backend raster");
  // Alpha (docs/scene-format.md#alpha): drawn in drawOrder, blend parts last, back to front.
  drawn_ = sceneHasAlpha(scene_) ? sceneInDrawOrder(scene_, scene_.camera.eyeFromWorld()) : scene_;
  shadows_.reset();
  if (scene_.render.shadows == Shadows::Map) {
    shadows_ = std::make_unique<ShadowMaps>(drawn_, sceneView(drawn_), 1, /*render=*/false);
    if (!shadows_->any()) shadows_.reset();
  }
  shaders_ = generateSceneShaders(drawn_, Dialect::Glsl330, surface_, shadows_.get(), scene_.render.gl.lighting);

  GLint maxBlock = 0, alignment = 1;
  glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &maxBlock);
  glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &alignment);

  // Programs: reuse those whose text is unchanged, link the new ones, drop the rest. `linked`
  // gives the program of a text: the one kept from the last build, one linked earlier in this
  // build, or a new link (then *fresh is set, for the caller to bind its blocks).
  std::map<std::string, unsigned> cache;
  auto linked = [&](const std::string& name, const std::string& vertex, const std::string& fragment,
                    bool* fresh = nullptr) {
    std::string key = vertex + "\n//--\n" + fragment;
    unsigned id = 0;
    if (fresh) *fresh = false;
    if (auto it = programCache_.find(key); it != programCache_.end()) {
      id = it->second;
      programCache_.erase(it);
    } else if (auto jt = cache.find(key); jt != cache.end()) {
      id = jt->second;
    } else {
      id = linkProgram(name, vertex, fragment);
      if (fresh) *fresh = true;
    }
    cache.emplace(std::move(key), id);
    return id;
  };
  programs_.clear();
  for (const ProgramText& p : shaders_.programs) {
    for (std::size_t size : {p.lightsBlockSize, p.materialsBlockSize})
      if (size > std::size_t(maxBlock))
        fail("the " + p.name + " program needs a " + std::to_string(size) + "-byte uniform block; this GL allows " +
             std::to_string(maxBlock) + " (GL_MAX_UNIFORM_BLOCK_SIZE): fewer lights or mesh materials");
    bool fresh = false;
    const unsigned id = linked(p.name, p.vertex, p.fragment, &fresh);
    if (fresh) {
      bindBlock(id, "Lights", kLightsBinding, p.lightsBlockSize);
      bindBlock(id, "Materials", kMaterialsBinding, p.materialsBlockSize);
    }
    programs_.push_back(id);
  }
  // Deferred: each G-buffer stage (with its program's vertex stage), and the lighting pass, which
  // goes last in programs_ so that the cluster and shadow uniforms reach it too.
  std::vector<unsigned> gbufferPrograms(shaders_.programs.size(), 0);
  for (std::size_t i = 0; i < shaders_.programs.size(); ++i)
    if (!shaders_.programs[i].gbufferFragment.empty())
      gbufferPrograms[i] = linked(shaders_.programs[i].name + "_gbuffer", shaders_.programs[i].vertex, shaders_.programs[i].gbufferFragment);
  deferredProgram_ = 0;
  if (!shaders_.deferredFragment.empty()) {
    deferredProgram_ = linked("deferred", shaders_.deferredVertex, shaders_.deferredFragment);
    programs_.push_back(deferredProgram_);
    glUseProgram(deferredProgram_);
    const char* targets[kGbufferTargets] = {"gPosition", "gNormal", "gColor", "gMaterial"};
    for (int k = 0; k < kGbufferTargets; ++k)
      if (const GLint l = glGetUniformLocation(deferredProgram_, targets[k]); l >= 0) glUniform1i(l, kGbufferTextureUnit + k);
    if (const GLint l = glGetUniformLocation(deferredProgram_, "materialTable"); l >= 0) glUniform1i(l, kMaterialTableTextureUnit);
    glUseProgram(0);
  }
  for (auto& [text, prog] : programCache_) glDeleteProgram(prog);
  programCache_ = std::move(cache);

  if (clustered) uploadClusters();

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
  std::vector<float> materialTable;  // deferred
  std::map<MeshKey, MeshBuffers> meshes;
  std::map<const TextureImage*, TextureObject> textures;
  draws_.clear();
  for (std::size_t i = 0; i < drawn_.objects.size(); ++i) {
    const Object& o = drawn_.objects[i];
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
    d.eyeFromObject = drawn_.camera.eyeFromWorld() * o.worldFromObject;
    const bool colors = colorMaterial && u.meshColors;
    const MeshLayout layout = lit ? (u.meshMaterials ? (colors ? MeshLayout::LitMaterialsColors : MeshLayout::LitMaterials)
                                                     : (colors ? MeshLayout::LitColors : MeshLayout::Lit))
                                  : (u.meshColors ? MeshLayout::UnlitColors : MeshLayout::Unlit);
    const bool textured = shaders_.programs[u.program].textured;
    d.blend = triangleAlphaMode(o, 0) == AlphaMode::Blend;  // a part's triangles agree (drawOrder)
    d.alphaCutoffLocation = glGetUniformLocation(programs_[u.program], "alphaCutoff");
    const bool texcoords = textured && !mesh->texcoords.empty();
    if (texcoords && mesh->texcoords.size() != mesh->positions.size())
      fail("object '" + o.name + "': its mesh has " + std::to_string(mesh->texcoords.size()) + " texture coordinates for " +
           std::to_string(mesh->positions.size()) + " positions");
    const bool mapped = shaders_.programs[u.program].mapped;
    const bool tangents = mapped && mesh->hasTangents();
    const MeshKey key{mesh, layout, texcoords, tangents};
    auto found = meshes.find(key);
    if (found == meshes.end()) {
      if (auto old = meshes_.find(key); old != meshes_.end()) {
        found = meshes.emplace(key, std::move(old->second)).first;
        meshes_.erase(old);
      } else {
        found = meshes.emplace(key, upload(o.mesh, layout, texcoords, tangents)).first;
      }
    }
    d.vao = found->second.vao;
    d.count = found->second.count;
    // Runs of one texture and alpha cutoff: textured programs bind each run's texture, and with a
    // mask material anywhere in the scene every program sets each run's alpha cutoff.
    if (textured || d.alphaCutoffLocation >= 0) {
      d.textureEnvLocation = glGetUniformLocation(programs_[u.program], "textureEnv");
      d.textureMatrixLocation = glGetUniformLocation(programs_[u.program], "textureMatrix");
      d.emissionFactorLocation = glGetUniformLocation(programs_[u.program], "emissionFactor");
      d.mapFlagsLocation = glGetUniformLocation(programs_[u.program], "mapFlags");
      d.mapScalesLocation = glGetUniformLocation(programs_[u.program], "mapScales");
      glUseProgram(programs_[u.program]);
      for (auto [name, unit] : {std::pair{"tex", kTextureUnit}, std::pair{"emissionTex", kEmissionTextureUnit},
                                std::pair{"metallicRoughnessTex", kMetallicRoughnessTextureUnit},
                                std::pair{"normalTex", kNormalTextureUnit}, std::pair{"occlusionTex", kOcclusionTextureUnit}})
        if (const GLint sampler = glGetUniformLocation(programs_[u.program], name); sampler >= 0) glUniform1i(sampler, unit);
      glUseProgram(0);
      auto addRun = [&](long first, int count, std::size_t material) {
        TextureRun r;
        r.firstByte = first;
        r.count = count;
        r.texture = textured ? materialTexture(o, material) : nullptr;
        if (r.texture) r.id = textureObject(r.texture->image, textures);
        r.alphaCutoff = cutoffOf(o, material);
        r.emission = textured ? materialEmissionTexture(o, material) : nullptr;
        if (r.emission) {
          r.emissionId = textureObject(r.emission->image, textures);
          r.emissionFactor = materialEmissionFactor(drawn_, o, material);
        }
        if (mapped) {
          r.maps = objectMaterialMaps(o, material);
          const Texture* maps[3] = {r.maps.metallicRoughness, r.maps.normal, r.maps.occlusion};
          for (int k = 0; k < 3; ++k)
            if (maps[k]) r.mapIds[k] = textureObject(maps[k]->image, textures);
        }
        d.runs.push_back(r);
      };
      if (u.meshMaterials) {
        for (int t = 0; t + 2 < d.count; t += 3) {
          const std::size_t m = mesh->vertexMaterial[mesh->indices[std::size_t(t) + 2]];
          if (d.runs.empty() || (textured ? materialTexture(o, m) : nullptr) != d.runs.back().texture ||
              cutoffOf(o, m) != d.runs.back().alphaCutoff ||
              (textured ? materialEmissionTexture(o, m) : nullptr) != d.runs.back().emission ||
              (textured && materialEmissionFactor(drawn_, o, m) != d.runs.back().emissionFactor) ||
              (mapped && objectMaterialMaps(o, m) != d.runs.back().maps))
            addRun(long(std::size_t(t) * sizeof(std::uint32_t)), 0, m);
          d.runs.back().count += 3;
        }
      } else {
        addRun(0, d.count, 0);
      }
    }
    // Deferred: opaque (no blend, no alpha test) Phong objects without textures light in the
    // lighting pass; the rest are drawn forward (clustered) after it.
    const ProgramText& program = shaders_.programs[u.program];
    d.deferred = gbufferPrograms[u.program] != 0 && !d.blend &&
                 std::all_of(d.runs.begin(), d.runs.end(), [](const TextureRun& r) { return r.alphaCutoff == kNoAlphaTest; });
    if (d.deferred) {
      d.gbufferProgram = gbufferPrograms[u.program];
      for (const glsl::UniformValue& v : u.uniforms)
        if (v.block.empty()) d.gbufferUniforms.push_back({glGetUniformLocation(d.gbufferProgram, v.name.c_str()), &v});
      d.materialBaseLocation = glGetUniformLocation(d.gbufferProgram, "materialBase");
      // The table: a header (materials, colour material, model rows, model code), then the object's block.
      d.materialBase = float(materialTable.size() / 4);
      materialTable.insert(materialTable.end(), {float(program.materials), program.colorMaterial ? 1.0f : 0.0f,
                                                 program.modelRows ? 1.0f : 0.0f, program.modelCode});
      const std::size_t floats = program.materialsBlockSize / sizeof(float);
      const std::size_t first = materialTable.size();
      materialTable.resize(first + floats);
      std::memcpy(&materialTable[first], &materialData[std::size_t(d.materialsOffset)], program.materialsBlockSize);
    }
    draws_.push_back(std::move(d));
  }
  anyDeferred_ = std::any_of(draws_.begin(), draws_.end(), [](const ObjectDraw& d) { return d.deferred; });
  if (anyDeferred_) {
    if (materialTable.size() / 4 >= (1u << 24)) fail("the deferred material table is over 2^24 texels: fewer objects or mesh materials");
    if (!materialTableBuffer_) glGenBuffers(1, &materialTableBuffer_);
    if (!materialTable_) glGenTextures(1, &materialTable_);
    glBindBuffer(GL_TEXTURE_BUFFER, materialTableBuffer_);
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(materialTable.size() * sizeof(float)), materialTable.data(), GL_DYNAMIC_DRAW);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    glActiveTexture(GL_TEXTURE0 + kMaterialTableTextureUnit);
    glBindTexture(GL_TEXTURE_BUFFER, materialTable_);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, materialTableBuffer_);
    glActiveTexture(GL_TEXTURE0 + kTextureUnit);
  }
  for (auto& [key, m] : meshes_) release(m);
  meshes_ = std::move(meshes);
  for (auto& [key, t] : textures_) glDeleteTextures(1, &t.id);
  textures_ = std::move(textures);
  uploadUniformBuffer(materialsUbo_, materialData);
  if (shadows_) renderShadowMaps();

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

void SceneDraw::renderShadowMaps() {
  std::vector<const ShadowView*> views;
  for (std::size_t i = 0; i < shadows_->lightCount(); ++i)
    for (const ShadowView& v : shadows_->light(i).views) views.push_back(&v);
  const int size = shadows_->settings().resolution, layers = int(views.size());
  GLint maxSize = 0, maxLayers = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  if (size > maxSize) fail("render.shadow_map.resolution " + std::to_string(size) + " is over this GL's GL_MAX_TEXTURE_SIZE " + std::to_string(maxSize));
  if (layers > maxLayers) fail(std::to_string(layers) + " shadow-map views are over this GL's GL_MAX_ARRAY_TEXTURE_LAYERS");
  if (!depthProgram_) {
    const char* vs =
        "#version 330 core\n"
        "// glint: a shadow map's depth pass (RasterRenderer::renderViewDepth): -z of the light camera.\n"
        "layout(location = 0) in vec3 position;\n"
        "uniform mat4 clipFromObject;\n"
        "uniform mat4 viewFromObject;\n"
        "out float vDepth;\n"
        "void main() {\n"
        "  gl_Position = clipFromObject * vec4(position, 1.0);\n"
        "  vDepth = -(viewFromObject * vec4(position, 1.0)).z;\n"
        "}\n";
    const char* fs =
        "#version 330 core\n"
        "in float vDepth;\n"
        "layout(location = 0) out float depth;\n"
        "void main() { depth = vDepth; }\n";
    depthProgram_ = linkProgram("shadow depth", vs, fs);
    glGenFramebuffers(1, &shadowFbo_);
  }
  if (size != shadowSize_ || layers != shadowLayers_) {
    if (shadowTexture_) glDeleteTextures(1, &shadowTexture_);
    if (shadowDepth_) glDeleteRenderbuffers(1, &shadowDepth_);
    glGenTextures(1, &shadowTexture_);
    glBindTexture(GL_TEXTURE_2D_ARRAY, shadowTexture_);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R32F, size, size, layers, 0, GL_RED, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    glGenRenderbuffers(1, &shadowDepth_);
    glBindRenderbuffer(GL_RENDERBUFFER, shadowDepth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, size, size);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    shadowSize_ = size;
    shadowLayers_ = layers;
  }
  GLint previous = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
  glBindFramebuffer(GL_FRAMEBUFFER, shadowFbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, shadowDepth_);
  glViewport(0, 0, size, size);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);  // both faces cast
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glUseProgram(depthProgram_);
  const GLint clipLoc = glGetUniformLocation(depthProgram_, "clipFromObject"), viewLoc = glGetUniformLocation(depthProgram_, "viewFromObject");
  for (int layer = 0; layer < layers; ++layer) {
    const ShadowView& v = *views[std::size_t(layer)];
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, shadowTexture_, 0, layer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) fail("the shadow map's framebuffer (R32F + DEPTH_COMPONENT24) is incomplete");
    const float none[4] = {FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX};  // no surface: lit
    glClearBufferfv(GL_COLOR, 0, none);
    glClear(GL_DEPTH_BUFFER_BIT);
    for (const ObjectDraw& d : draws_) {
      if (d.blend) continue;  // blended surfaces cast nothing (they write no depth)
      const glm::mat4 view = v.viewFromEye * d.eyeFromObject, clip = v.clipFromView * view;
      glUniformMatrix4fv(clipLoc, 1, GL_FALSE, &clip[0][0]);
      glUniformMatrix4fv(viewLoc, 1, GL_FALSE, &view[0][0]);
      glBindVertexArray(d.vao);
      glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, nullptr);
    }
  }
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
  // The lookup's uniforms (glsl shadowFunctions), the same for every program.
  std::vector<float> viewFromEye, clipFromView, info, axis;
  for (const ShadowView* v : views) {
    viewFromEye.insert(viewFromEye.end(), &v->viewFromEye[0][0], &v->viewFromEye[0][0] + 16);
    clipFromView.insert(clipFromView.end(), &v->clipFromView[0][0], &v->clipFromView[0][0] + 16);
    info.insert(info.end(), {v->texel, v->ortho ? 1.0f : 0.0f, v->far, float(v->size)});
    axis.insert(axis.end(), {v->axisEye.x, v->axisEye.y, v->axisEye.z, 0.0f});
  }
  const glm::mat3 worldFromEye = glm::mat3(glm::inverse(drawn_.camera.eyeFromWorld()));
  for (unsigned prog : programs_) {
    glUseProgram(prog);
    auto loc = [&](const char* name) { return glGetUniformLocation(prog, name); };
    if (const GLint l = loc("shadowMaps"); l >= 0) glUniform1i(l, kShadowTextureUnit);
    if (const GLint l = loc("shadowViewFromEye"); l >= 0) glUniformMatrix4fv(l, layers, GL_FALSE, viewFromEye.data());
    if (const GLint l = loc("shadowClipFromView"); l >= 0) glUniformMatrix4fv(l, layers, GL_FALSE, clipFromView.data());
    if (const GLint l = loc("shadowInfo"); l >= 0) glUniform4fv(l, layers, info.data());
    if (const GLint l = loc("shadowAxis"); l >= 0) glUniform4fv(l, layers, axis.data());
    if (const GLint l = loc("shadowWorldFromEye"); l >= 0) glUniformMatrix3fv(l, 1, GL_FALSE, &worldFromEye[0][0]);
  }
  glUseProgram(0);
  checkGlError("shadow maps");
}

void SceneDraw::uploadClusters() {
  const ClusterGrid grid = clusterGrid(drawn_.camera, scene_.image.width, scene_.image.height);
  const ClusterLists lists = buildClusterLists(grid, shaders_.eyeLights, scene_.render.lightCulling);
  GLint maxTexels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &maxTexels);
  if (lists.indices.size() > std::size_t(maxTexels))
    fail("the cluster lists hold " + std::to_string(lists.indices.size()) + " entries; this GL's texture buffers hold " +
         std::to_string(maxTexels) + " (GL_MAX_TEXTURE_BUFFER_SIZE): fewer lights or smaller ranges");
  // An empty buffer cannot back a texture: one texel of zeros stands for no lights.
  std::vector<float> table = shaders_.lightTable;
  if (table.empty()) table.assign(4, 0.0f);
  const void* data[3] = {table.data(), lists.cells.data(), lists.indices.data()};
  const std::size_t bytes[3] = {table.size() * sizeof(float), lists.cells.size() * sizeof(std::uint32_t),
                                lists.indices.empty() ? sizeof(std::uint32_t) : lists.indices.size() * sizeof(std::uint32_t)};
  const std::uint32_t zero = 0;
  const GLenum formats[3] = {GL_RGBA32F, GL_RG32UI, GL_R32UI};
  const int units[3] = {kLightTableTextureUnit, kClusterCellsTextureUnit, kClusterListsTextureUnit};
  for (int k = 0; k < 3; ++k) {
    if (!clusterBuffers_[k]) glGenBuffers(1, &clusterBuffers_[k]);
    if (!clusterTextures_[k]) glGenTextures(1, &clusterTextures_[k]);
    glBindBuffer(GL_TEXTURE_BUFFER, clusterBuffers_[k]);
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(bytes[k]), k == 2 && lists.indices.empty() ? &zero : data[k], GL_DYNAMIC_DRAW);
    glActiveTexture(GL_TEXTURE0 + GLenum(units[k]));
    glBindTexture(GL_TEXTURE_BUFFER, clusterTextures_[k]);
    glTexBuffer(GL_TEXTURE_BUFFER, formats[k], clusterBuffers_[k]);
  }
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  glActiveTexture(GL_TEXTURE0 + kTextureUnit);
  for (unsigned prog : programs_) {
    glUseProgram(prog);
    auto loc = [&](const char* name) { return glGetUniformLocation(prog, name); };
    if (const GLint l = loc("lightTable"); l >= 0) glUniform1i(l, kLightTableTextureUnit);
    if (const GLint l = loc("clusterCells"); l >= 0) glUniform1i(l, kClusterCellsTextureUnit);
    if (const GLint l = loc("clusterLists"); l >= 0) glUniform1i(l, kClusterListsTextureUnit);
    if (const GLint l = loc("clusterGrid"); l >= 0) glUniform4i(l, grid.tilesX, grid.tilesY, grid.slices, grid.tileSize);
    if (const GLint l = loc("clusterDepth"); l >= 0) glUniform4f(l, grid.near, grid.scale, grid.far, grid.linear ? 1.0f : 0.0f);
    if (const GLint l = loc("clusterScreen"); l >= 0) glUniform2f(l, float(grid.width), float(grid.height));
  }
  glUseProgram(0);
  checkGlError("cluster lists");
}

// A texture image with every level it carries (GL_TEXTURE_MAX_LEVEL = levels - 1), RGBA8 from
// tightly packed bytes; never glGenerateMipmap, so that GL samples glint's own mipmaps.
unsigned SceneDraw::textureObject(const std::shared_ptr<const TextureImage>& image,
                                  std::map<const TextureImage*, TextureObject>& textures) {
  if (auto it = textures.find(image.get()); it != textures.end()) return it->second.id;
  if (auto old = textures_.find(image.get()); old != textures_.end()) {
    const unsigned id = old->second.id;
    textures.emplace(image.get(), std::move(old->second));
    textures_.erase(old);
    return id;
  }
  const TextureImage& img = *image;
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  for (std::size_t k = 0; k < img.levels.size(); ++k) {
    const TextureLevel& l = img.levels[k];
    const int w = k == 0 ? l.width : std::max(1, img.levels[k - 1].width / 2);
    const int h = k == 0 ? l.height : std::max(1, img.levels[k - 1].height / 2);
    if (l.width <= 0 || l.height <= 0 || l.width != w || l.height != h || l.rgba.size() != std::size_t(w) * std::size_t(h) * 4)
      fail("texture '" + img.name + "': level " + std::to_string(k) + " is " + std::to_string(l.width) + "x" +
           std::to_string(l.height) + " with " + std::to_string(l.rgba.size()) + " bytes; expected " + std::to_string(w) +
           "x" + std::to_string(h) + " RGBA8");
    if (l.width > maxSize || l.height > maxSize)
      fail("texture '" + img.name + "': " + std::to_string(l.width) + "x" + std::to_string(l.height) +
           " is over this GL's GL_MAX_TEXTURE_SIZE " + std::to_string(maxSize));
  }
  TextureObject t;
  t.image = image;
  glGenTextures(1, &t.id);
  glActiveTexture(GL_TEXTURE0 + kTextureUnit);
  glBindTexture(GL_TEXTURE_2D, t.id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  for (std::size_t k = 0; k < img.levels.size(); ++k) {
    const TextureLevel& l = img.levels[k];
    glTexImage2D(GL_TEXTURE_2D, GLint(k), GL_RGBA8, l.width, l.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, l.rgba.data());
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(img.levels.size()) - 1);
  glBindTexture(GL_TEXTURE_2D, 0);
  checkGlError("texture upload");
  const unsigned id = t.id;
  textures.emplace(image.get(), std::move(t));
  return id;
}

SceneDraw::MeshBuffers SceneDraw::upload(const std::shared_ptr<const Mesh>& shared, MeshLayout layout, bool texcoords,
                                         bool tangents) {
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
  if (texcoords) arrayBuffer(mesh.texcoords.data(), mesh.texcoords.size() * sizeof(glm::vec2), kTexcoordLocation, 2);
  if (tangents) arrayBuffer(mesh.tangents.data(), mesh.tangents.size() * sizeof(glm::vec4), kTangentLocation, 4);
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
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);  // the blend pass's (§4.1.8)
  glBlendEquation(GL_FUNC_ADD);
  glDisable(GL_DITHER);  // glint writes exact rounded values; dithering may perturb them
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_FRAMEBUFFER_SRGB);
  glDisable(GL_MULTISAMPLE);
  glFrontFace(GL_CCW);
  glProvokingVertex(GL_LAST_VERTEX_CONVENTION);  // flat: the last vertex of each triangle (§2.14.7)
  glVertexAttrib1f(kMaterialIndexLocation, 0.0f);  // objects without mesh materials: material 0
  glVertexAttrib2f(kTexcoordLocation, 0.0f, 0.0f);  // meshes without texture coordinates: GL's current (0, 0)
  glVertexAttrib4f(kTangentLocation, 0.0f, 0.0f, 0.0f, 1.0f);  // meshes without tangents: no normal map
  if (shadows_) {
    glActiveTexture(GL_TEXTURE0 + kShadowTextureUnit);
    glBindTexture(GL_TEXTURE_2D_ARRAY, shadowTexture_);
  }
  const int clusterUnits[3] = {kLightTableTextureUnit, kClusterCellsTextureUnit, kClusterListsTextureUnit};
  for (int k = 0; k < 3; ++k)
    if (clusterTextures_[k]) {
      glActiveTexture(GL_TEXTURE0 + GLenum(clusterUnits[k]));
      glBindTexture(GL_TEXTURE_BUFFER, clusterTextures_[k]);
    }
  glActiveTexture(GL_TEXTURE0 + kTextureUnit);

  glClearColor(clearColor_[0], clearColor_[1], clearColor_[2], clearColor_[3]);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (surface_) {
    const float none[4] = {0.0f, 0.0f, 0.0f, -1e30f};  // glint::kNoSurface
    glClearBufferfv(GL_COLOR, 1, none);
  }
  if (lightsUbo_) glBindBufferBase(GL_UNIFORM_BUFFER, kLightsBinding, lightsUbo_);

  if (anyDeferred_) drawDeferred(wireframe);
  drawPasses(wireframe, false);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  checkGlError("draw");
}

void SceneDraw::drawPasses(bool wireframe, bool gbuffer) {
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
    drawObjects(gbuffer);
  } else {
    if (cull != Cull::Front) {
      glPolygonMode(GL_FRONT_AND_BACK, glMode(modes.front));
      setCull(Cull::Back);
      drawObjects(gbuffer);
    }
    if (cull != Cull::Back) {
      glPolygonMode(GL_FRONT_AND_BACK, glMode(modes.back));
      setCull(Cull::Front);
      drawObjects(gbuffer);
    }
  }
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
}

void SceneDraw::drawDeferred(bool wireframe) {
  const int w = scene_.image.width, h = scene_.image.height;
  GLint previous = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
  if (!gbufferFbo_) glGenFramebuffers(1, &gbufferFbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, gbufferFbo_);
  if (w != gbufferWidth_ || h != gbufferHeight_) {
    glDeleteTextures(4, gbufferTargets_);
    if (gbufferDepth_) glDeleteRenderbuffers(1, &gbufferDepth_);
    glGenTextures(4, gbufferTargets_);
    for (int k = 0; k < kGbufferTargets; ++k) {
      glBindTexture(GL_TEXTURE_2D, gbufferTargets_[k]);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + GLenum(k), GL_TEXTURE_2D, gbufferTargets_[k], 0);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenRenderbuffers(1, &gbufferDepth_);
    glBindRenderbuffer(GL_RENDERBUFFER, gbufferDepth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gbufferDepth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) fail("the deferred G-buffer (4 x RGBA32F + DEPTH_COMPONENT24) is incomplete");
    gbufferWidth_ = w;
    gbufferHeight_ = h;
  }
  const GLenum targets[kGbufferTargets] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
  glDrawBuffers(kGbufferTargets, targets);
  const float zero[4] = {0, 0, 0, 0};  // gMaterial.w 0: no deferred surface
  for (int k = 0; k < kGbufferTargets; ++k) glClearBufferfv(GL_COLOR, k, zero);
  glClear(GL_DEPTH_BUFFER_BIT);
  drawPasses(wireframe, true);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));

  // The lighting pass: every covered pixel, its colour and the G-buffer's depth (the forward
  // objects drawn after are depth-tested against it).
  glDisable(GL_CULL_FACE);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glDepthFunc(GL_ALWAYS);
  glDepthMask(GL_TRUE);
  for (int k = 0; k < kGbufferTargets; ++k) {
    glActiveTexture(GL_TEXTURE0 + GLenum(kGbufferTextureUnit + k));
    glBindTexture(GL_TEXTURE_2D, gbufferTargets_[k]);
  }
  glActiveTexture(GL_TEXTURE0 + kMaterialTableTextureUnit);
  glBindTexture(GL_TEXTURE_BUFFER, materialTable_);
  glActiveTexture(GL_TEXTURE0 + kTextureUnit);
  if (!emptyVao_) glGenVertexArrays(1, &emptyVao_);
  glBindVertexArray(emptyVao_);
  glUseProgram(deferredProgram_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glUseProgram(0);
  glBindVertexArray(0);
  glDepthFunc(GL_LESS);
  checkGlError("deferred lighting");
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

void SceneDraw::drawObjects(bool gbuffer) {
  std::size_t current = SIZE_MAX;
  bool blending = false;
  for (const ObjectDraw& d : draws_) {
    if (d.deferred != gbuffer) continue;
    if (gbuffer) {  // the G-buffer stage: matrices and the material table's offset; no blending, no runs
      glUseProgram(d.gbufferProgram);
      current = SIZE_MAX;
      for (const PlainUniform& u : d.gbufferUniforms) {
        if (u.location < 0) continue;
        const float* v = u.value->value.data();
        if (u.value->type == "mat4") glUniformMatrix4fv(u.location, 1, GL_FALSE, v);
        else if (u.value->type == "mat3") glUniformMatrix3fv(u.location, 1, GL_FALSE, v);
      }
      if (d.materialBaseLocation >= 0) glUniform1f(d.materialBaseLocation, d.materialBase);
      if (d.constantColor) glVertexAttrib4fv(kColorLocation, &d.color[0]);
      glBindVertexArray(d.vao);
      glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, nullptr);
      continue;
    }
    if (d.blend != blending) {  // the blend pass: blending on, depth tested but not written
      blending = d.blend;
      if (blending)
        glEnable(GL_BLEND);
      else
        glDisable(GL_BLEND);
      glDepthMask(blending ? GL_FALSE : GL_TRUE);
      // The outline sees the opaque and alpha-tested surfaces only.
      if (surface_) glColorMaski(1, !blending, !blending, !blending, !blending);
    }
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
    if (d.runs.empty()) {
      glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, nullptr);
      continue;
    }
    for (const TextureRun& r : d.runs) {
      if (d.alphaCutoffLocation >= 0) glUniform1f(d.alphaCutoffLocation, r.alphaCutoff);
      if (r.texture) {
        glBindTexture(GL_TEXTURE_2D, r.id);
        setTextureParameters(*r.texture);
      } else {
        glBindTexture(GL_TEXTURE_2D, 0);
      }
      if (d.textureEnvLocation >= 0) glUniform1f(d.textureEnvLocation, r.texture ? textureEnvValue(r.texture->env) : kTextureEnvOff);
      if (d.emissionFactorLocation >= 0) {
        glActiveTexture(GL_TEXTURE0 + kEmissionTextureUnit);
        glBindTexture(GL_TEXTURE_2D, r.emission ? r.emissionId : 0);
        if (r.emission) setTextureParameters(*r.emission);
        glActiveTexture(GL_TEXTURE0 + kTextureUnit);
        glUniform3fv(d.emissionFactorLocation, 1, &r.emissionFactor[0]);
      }
      if (d.mapFlagsLocation >= 0) {
        const Texture* maps[3] = {r.maps.metallicRoughness, r.maps.normal, r.maps.occlusion};
        const int units[3] = {kMetallicRoughnessTextureUnit, kNormalTextureUnit, kOcclusionTextureUnit};
        for (int k = 0; k < 3; ++k) {
          glActiveTexture(GL_TEXTURE0 + GLenum(units[k]));
          glBindTexture(GL_TEXTURE_2D, maps[k] ? r.mapIds[k] : 0);
          if (maps[k]) setTextureParameters(*maps[k]);
        }
        glActiveTexture(GL_TEXTURE0 + kTextureUnit);
        const float flags[4] = {r.maps.base ? 1.0f : 0.0f, maps[0] ? 1.0f : 0.0f, maps[1] ? 1.0f : 0.0f, maps[2] ? 1.0f : 0.0f};
        glUniform4fv(d.mapFlagsLocation, 1, flags);
        if (d.mapScalesLocation >= 0) glUniform2f(d.mapScalesLocation, r.maps.normalScale, r.maps.occlusionStrength);
      }
      const glm::mat4 matrix = r.texture ? r.texture->matrix : glm::mat4(1.0f);  // glMatrixMode(GL_TEXTURE)
      if (d.textureMatrixLocation >= 0) glUniformMatrix4fv(d.textureMatrixLocation, 1, GL_FALSE, &matrix[0][0]);
      glDrawElements(GL_TRIANGLES, r.count, GL_UNSIGNED_INT, reinterpret_cast<const void*>(std::uintptr_t(r.firstByte)));
    }
  }
  if (blending) {
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    if (surface_) glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  }
  for (int unit : {kEmissionTextureUnit, kMetallicRoughnessTextureUnit, kNormalTextureUnit, kOcclusionTextureUnit}) {
    glActiveTexture(GL_TEXTURE0 + GLenum(unit));
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  glActiveTexture(GL_TEXTURE0 + kTextureUnit);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindVertexArray(0);
  glUseProgram(0);
}

void requireForwardLightCount(const Scene& scene, const std::string& who) {
  const auto enabled = std::count_if(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.enabled; });
  if (std::size_t(enabled) > kMaxGlLights)
    throw Error("", "", who + " writes forward programs, specialised per light, for at most " + std::to_string(kMaxGlLights) +
                            " enabled lights; this scene has " + std::to_string(enabled));
}

}  // namespace glint::gl
